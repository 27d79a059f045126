#pragma once
/** @file
 * A camera path at any film time, moving as a camera operator would (docs/RECORDING.md,
 * "Interpolation"):
 * - the eye's position on a Catmull-Rom spline in (longitude, latitude, ln height) with
 *   tangents in film time, so the path is C1 across keys on linear segments, never below the
 *   sphere, and a long hop rises along its way (by sin² of the segment's fraction: C1 kept);
 * - the orientation as a quaternion in the eye's local east-north-up frame, slerped the short
 *   way (a heading of 350° to 10° turns +20°) plus the segment's full turns: no flip at nadir;
 * - easing per segment, and constant speed by arc length where asked;
 * - the data time, the exaggeration and the field of view linear in the eased fraction.
 */
#include <vector>

#include <glm/gtc/quaternion.hpp>
#include <glm/vec3.hpp>

#include "atmoglobe/film/camera_path.hpp"

namespace atmo::film {

/** @brief The camera at one film time. */
struct Pose {
  glm::dvec3 positionMeters{0.0};  ///< scene space (Earth-centred)
  glm::dvec3 forward{0.0, 0.0, -1.0}, up{0.0, 1.0, 0.0};  ///< unit, orthogonal
  double fovRadians = 0.0;
  double dataTime = 0.0;
  double exaggeration = 1.0;
  // The eye in the view state's words, for `--cameras` and checks.
  double longitudeRadians = 0.0, latitudeRadians = 0.0, heightMeters = 0.0;
  double headingRadians = 0.0, pitchRadians = 0.0, rollRadians = 0.0;
  /** @brief The camera on a viewport. */
  geo::Camera camera(int widthPx, int heightPx) const {
    return geo::Camera::fromPose(positionMeters, forward, up, widthPx, heightPx, fovRadians);
  }
};

class PathInterpolator {
 public:
  /** @brief @p defaultDataTime and @p defaultExaggeration stand in for a first key without
   * them (the command line's --time and --vscale). */
  PathInterpolator(const CameraPath& path, double defaultDataTime, double defaultExaggeration);
  /** @brief The pose at film time @p seconds (clamped to the path's ends). */
  Pose at(double seconds) const;
  /** @brief The pose of frame @p frame at the path's fps. */
  Pose frame(std::size_t frame) const { return at(keys_.front().time + double(frame) / fps_); }

 private:
  struct Key {
    double time;
    glm::dvec3 coords;  // longitude (unwrapped), latitude, ln(height above the sphere)
    glm::dquat orientation;  // camera basis in the eye's east-north-up frame
    double fov, dataTime, exaggeration;
    Easing easing;
    bool constantSpeed;
    int turns;
    double hopLift;  // of the segment starting here: ln(apex height / the higher end's), ≥ 0
  };
  glm::dvec3 tangent(std::size_t i) const;  // d coords / d t at key i
  glm::dvec3 coordsAt(std::size_t segment, double s) const;
  // The eased fraction of a segment's way at its time fraction u (arc length for constant
  // speed, from the table built at construction).
  double wayFraction(std::size_t segment, double u) const;
  std::vector<Key> keys_;
  std::vector<std::vector<double>> arcLength_;  // per constant-speed segment: cumulative, 0..1
  double fps_ = 30.0;
};

}  // namespace atmo::film
