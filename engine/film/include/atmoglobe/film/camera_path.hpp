#pragma once
/** @file
 * A camera path: keyframes on a film's time line, each a view in the view state's words (the
 * camera's ground point, range, heading, pitch; roll and field of view; the data time; the
 * exaggeration), and how each segment moves. The file format (`"format": "atmoglobe camera
 * path"`, version 1) is described in docs/RECORDING.md; interpolation.hpp turns a path into
 * a camera at any film time.
 */
#include <optional>
#include <string>
#include <vector>

#include "atmoglobe/core/parse.hpp"
#include "atmoglobe/core/result.hpp"
#include "atmoglobe/geo/camera.hpp"

namespace atmo::film {

/** @brief How a segment's time maps onto its way: evenly, or starting and/or stopping slowly. */
enum class Easing { Linear, EaseIn, EaseOut, EaseInOut };
const char* toString(Easing e);
Result<Easing> parseEasing(const std::string& text);
/** @brief The eased fraction of a segment at its time fraction @p u (0..1 → 0..1; smoothstep
 * for in-out, quadratic for in and out). */
double ease(Easing e, double u);

inline constexpr Limits<double> kFpsLimits{1.0, 240.0};
/** @brief Pixels a side of a film's frames (the largest picture a GL is asked for). */
inline constexpr Limits<long long> kFilmSideLimits{2, 16384};
inline constexpr Limits<double> kFovDegreesLimits{5.0, 120.0};
/** @brief Full turns a segment may add to its heading change, either way. */
inline constexpr Limits<int> kTurnLimits{-10, 10};

struct Keyframe {
  double timeSeconds = 0.0;  ///< on the film, strictly increasing from key to key
  geo::LookAt camera;
  double rollRadians = 0.0;
  double fovRadians = 0.0;             ///< vertical field of view
  std::optional<double> dataTime;      ///< 0-based fractional step; empty: the previous key's
  std::optional<double> exaggeration;  ///< empty: the previous key's
  /** @brief The segment from this key to the next: its easing, whether it moves at constant
   * speed (arc length), and full turns added to its heading change (+: clockwise). */
  Easing easing = Easing::Linear;
  bool constantSpeed = false;
  int turns = 0;
};

struct Film {
  double fps = 30.0;
  int widthPx = 1280, heightPx = 720;
};

/** @brief Where a model moving on the film is at a key: degrees, metres above sea level (its
 * altitude exaggerated with the scene); heading empty: along its way; pitch and roll. */
struct ModelKey {
  double timeSeconds = 0.0;
  double longitudeDeg = 0.0, latitudeDeg = 0.0, altitudeMeters = 0.0;
  std::optional<double> headingDeg;
  double pitchDeg = 0.0, rollDeg = 0.0;
};
/**
 * @brief A glTF model moving along the film (an aircraft flying a track through the eye): its
 * file (relative to the path file's folder unless absolute), scale and keys (at least one,
 * times increasing). Between keys linear in longitude (the short way), latitude and altitude;
 * held before the first key and after the last.
 */
struct ModelTrack {
  std::string file;
  double scale = 1.0;
  std::vector<ModelKey> keys;
};
/** @brief A track's model at a film time: degrees and metres, heading clockwise from north. */
struct ModelPose {
  double longitudeDeg = 0.0, latitudeDeg = 0.0, altitudeMeters = 0.0;
  double headingDeg = 0.0, pitchDeg = 0.0, rollDeg = 0.0;
};
/** @brief @p track at film time @p seconds; a key without a heading heads along its segment
 * (the first segment's before it, the last's after; north with one key). */
ModelPose modelPoseAt(const ModelTrack& track, double seconds);

struct CameraPath {
  std::vector<Keyframe> keys;  ///< at least 2
  std::vector<ModelTrack> models;  ///< "models": glTF models moving on the film (may be none)
  Film film;
  double durationSeconds() const { return keys.back().timeSeconds - keys.front().timeSeconds; }
  /** @brief Frames of the film: one at each 1/fps from the first key to the last, both ends. */
  std::size_t frameCount() const;
};

/**
 * @brief A path from its JSON text; errors name @p source, the key and the field ("keys[2]
 * .time_s 5: expected more than keys[1]'s 6"), as usage errors.
 */
Result<CameraPath> parseCameraPath(const std::string& json, const std::string& source);
/** @brief parseCameraPath of a file's text (a missing file is an error naming it). */
Result<CameraPath> loadCameraPath(const std::string& path);
/** @brief The path as its JSON text (parseCameraPath reads it back). */
std::string toJson(const CameraPath& path);

}  // namespace atmo::film
