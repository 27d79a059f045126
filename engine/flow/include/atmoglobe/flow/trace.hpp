#pragma once
/** @file
 * Streamlines and pathlines (trajectories) through a WindField, integrated in the Earth-centred
 * frame (no pole is special there) by Dormand–Prince 5(4) with the local error held to a stated
 * number of metres, or by classic RK4 at a fixed step (what the error table compares). Every
 * line ends for a stated reason: its duration, leaving the data, missing wind, the data's time
 * running out, or its point limit (docs/RENDERING.md, "Streamlines and trajectories").
 */
#include <cstddef>
#include <functional>
#include <glm/vec3.hpp>
#include <vector>

#include "atmoglobe/core/parse.hpp"
#include "atmoglobe/core/result.hpp"
#include "atmoglobe/flow/wind.hpp"

namespace atmo::flow {

/** @brief Why a line stopped. */
enum class LineEnd { Duration, LeftData, MissingWind, DataTimeEnd, PointLimit };
/** @brief "duration", "left the data", "missing wind", "end of the data's time", "point limit". */
const char* describe(LineEnd end);

/** @brief One point of a line: seconds since the seed was released (negative going backward)
 * and where, Earth-centred metres (true heights). */
struct TracePoint {
  double timeSeconds = 0.0;
  glm::dvec3 positionMeters{0.0};
};

struct TraceLine {
  std::vector<TracePoint> points;  ///< the seed first; every accepted step after it
  LineEnd end = LineEnd::Duration;
};

/** @brief How lines are integrated. */
struct TraceSettings {
  /** @brief How long each line runs, seconds (a trace's `--duration`). */
  double durationSeconds = 6.0 * 3600.0;
  /** @brief The local error one step may make, metres (Dormand–Prince's 4th- against 5th-order
   * solutions): 1 m is far below a grid cell of any atmospheric model. */
  double toleranceMeters = 1.0;
  /** @brief > 0: classic RK4 at this fixed step instead (seconds), no error control. */
  double fixedStepSeconds = 0.0;
  /** @brief Backward in time (the air's origin: a back-trajectory). */
  bool backward = false;
  /** @brief A line stops at this many points (its end says so). */
  std::size_t maxPoints = 100000;
  /** @brief The longest adaptive step, seconds: a line's points are no further apart in time. */
  double maxStepSeconds = 600.0;
  /** @brief A step that keeps meeting the edge of the data or missing wind is halved down to
   * this (seconds); the line ends there, within |wind| × this of where the data stops. */
  double minStepSeconds = 0.25;
};
/** @brief A trace's `--hours` (each line's duration): up to 30 days. */
inline constexpr Limits<double> kHoursLimits{1.0 / 3600.0, 720.0};
/** @brief A trace's `--max-points` (a line's point limit). */
inline constexpr Limits<long long> kMaxPointsLimits{2, 10000000};
/** @brief A trace's `--seed-count` (points along `--seed-line`). */
inline constexpr Limits<long long> kSeedCountLimits{1, 100000};
/** @brief `--tolerance`'s range, metres. */
inline constexpr Limits<double> kToleranceLimits{1e-3, 1e5};
/** @brief `--step`'s range, seconds (RK4 at a fixed step). */
inline constexpr Limits<double> kFixedStepLimits{1e-3, 86400.0};

/**
 * @brief Integrates a line from every seed (Earth-centred metres), released at the field's time
 * @p startSeconds: pathlines where @p field varies in time, streamlines through a FrozenWind.
 * Lines advance together between the field's breaks (its steps), so a data field holds only the
 * two steps around the time reached; each span's lines run on all cores. @p progress (optional)
 * is told the seconds integrated of the duration. Fails only where the field cannot prepare.
 */
Result<std::vector<TraceLine>> trace(WindField& field, const std::vector<glm::dvec3>& seeds,
                                     double startSeconds, const TraceSettings& settings,
                                     const std::function<void(double done, double total)>& progress = {});

}  // namespace atmo::flow
