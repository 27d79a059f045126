#pragma once
/** @file
 * The storm track: per time step, where the near-surface pressure is lowest.
 */
#include <string>
#include <vector>

#include "atmoglobe/core/result.hpp"
#include "atmoglobe/data/dataset.hpp"

namespace atmo::data {

/** @brief The storm centre at one step. */
struct TrackPoint {
  std::size_t step = 0;
  double longitudeDeg = 0.0, latitudeDeg = 0.0;
  double value = 0.0;  ///< the pressure there, in the variable's units
  /** @brief How far it lies below its surroundings at its own level (the mean of the valid
   * values on a ring of columns around it), in the variable's units (Pa). */
  double depth = 0.0;
  std::string label;   ///< the step's time label
};

struct StormTrack {
  std::string variable;  ///< the pressure variable used
  std::vector<TrackPoint> points;
};

/** @brief Pressure variables tried, in order, when none is named. */
inline const std::vector<std::string> kTrackPressureNames = {"P", "PSFC", "ps", "slp", "msl",
                                                               "psl", "pres"};

/** @brief The least depth of a storm's centre below its surroundings, Pa: a tropical
 * depression's is a few hPa, Isabel's some 50; over mountains the lowest near-surface pressure
 * is the highest ground's, with no depression at its own level. */
inline constexpr double kTrackMinDepthPa = 500.0;

/**
 * @brief For each step, the column whose lowest valid value among the lowest @p levels levels
 * is smallest (the storm's centre of low pressure), and its depth below a ring of columns
 * around it at the same level (an eighth to a quarter of the grid's smaller side away). Errors
 * when the dataset has none of the pressure variables (or not @p variable, when named), and
 * when there is no storm: fewer than half of the steps' centres at least kTrackMinDepthPa below
 * their surroundings (a line drawn over a plateau's highest ground means nothing).
 */
Result<StormTrack> computeTrack(const Dataset& dataset, const std::string& variable = "",
                                std::size_t levels = 3);

}  // namespace atmo::data
