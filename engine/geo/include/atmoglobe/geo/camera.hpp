#pragma once
/** @file
 * Camera math in double precision. The GPU gets camera-relative float matrices: the camera is the
 * origin of every shader's space, axes stay the Earth-centred ones, so no Earth-scale coordinate
 * is ever stored in float32. Depth is reversed-Z with an infinite far plane (glClipControl
 * ZERO_TO_ONE, clear 0, GREATER): float depth then has ~2^-24 relative precision at every
 * distance, which is what keeps 17 000 km and 5 km views free of z-fighting.
 */
#include <optional>

#include <glm/mat4x4.hpp>
#include <glm/vec2.hpp>
#include <glm/vec3.hpp>

#include "atmoglobe/core/result.hpp"
#include "atmoglobe/geo/earth.hpp"
#include "atmoglobe/geo/extent.hpp"

namespace atmo::geo {

/**
 * @brief Where the camera looks from: a ground point, the distance to it, and two angles.
 *
 * Heading 0 puts north up on the screen and grows clockwise (90° = east up); pitch −90° looks
 * straight down, 0° looks level at the target.
 */
struct LookAt {
  double longitudeRadians = 0.0;
  double latitudeRadians = 0.0;
  double targetHeightMeters = 0.0;
  double rangeMeters = 1.0e7;
  double headingRadians = 0.0;
  double pitchRadians = -0.5 * kPi;

  /** @brief Validated construction from CLI/UI units (degrees, kilometres). */
  static Result<LookAt> fromDegrees(double lonDeg, double latDeg, double rangeKm,
                                    double headingDeg = 0.0, double pitchDeg = -90.0);
  bool operator==(const LookAt&) const = default;
};

/** @brief Largest range accepted anywhere (CLI, UI): 100 000 km, beyond any useful view. */
inline constexpr double kMaxRangeMeters = 1.0e8;
/** @brief Largest |longitude| and |heading| a look-at accepts, degrees (ten turns). */
inline constexpr double kMaxTurnDegrees = 3600.0;

/** @brief A pinhole camera with a vertical field of view, looking from a scene-space position. */
class Camera {
 public:
  /**
   * @brief Camera for a look-at description on a viewport.
   * @param verticalFovRadians in (0, π); @param widthPx, heightPx > 0.
   * @param exaggeration the scene's k, applied to the target's height.
   */
  static Camera fromLookAt(const LookAt& lookAt, int widthPx, int heightPx,
                           double verticalFovRadians = radians(45.0), double exaggeration = 1.0);

  /**
   * @brief A camera at scene-space @p positionMeters looking along @p forward with @p up
   * (orthonormalised against forward; both need not be unit). Its target is where the view
   * axis meets the sphere, or the point 1 000 km ahead when it misses.
   */
  static Camera fromPose(const glm::dvec3& positionMeters, const glm::dvec3& forward,
                         const glm::dvec3& up, int widthPx, int heightPx,
                         double verticalFovRadians = radians(45.0));

  /** @brief The same pose on another viewport (same vertical field of view). */
  Camera resized(int widthPx, int heightPx) const;
  /** @brief Scene-space position, metres from the Earth's centre. */
  const glm::dvec3& positionMeters() const { return position_; }
  /** @brief Unit view direction, up and right vectors in scene axes. */
  const glm::dvec3& forward() const { return forward_; }
  const glm::dvec3& up() const { return up_; }
  const glm::dvec3& right() const { return right_; }
  /** @brief The ground point looked at, scene space. */
  const glm::dvec3& targetMeters() const { return target_; }

  int widthPx() const { return widthPx_; }
  int heightPx() const { return heightPx_; }
  double aspect() const { return double(widthPx_) / double(heightPx_); }
  double verticalFovRadians() const { return fovY_; }
  /** @brief Near plane distance in metres (the far plane is at infinity). */
  double nearMeters() const { return near_; }
  /** @brief Height of the camera above the sphere, metres (true, not exaggerated). */
  double heightAboveSphereMeters() const;

  /** @brief Rotation from camera-relative scene axes to eye space (looking down −z). */
  glm::dmat4 viewRotation() const;
  /** @brief Reversed-Z infinite perspective: depth 1 at the near plane, → 0 at infinity. */
  glm::dmat4 projection() const;
  /** @brief projection · viewRotation, as float for the GPU: input is (p − camera), metres. */
  glm::mat4 viewProjectionRelative() const;
  /** @brief Inverse of viewProjectionRelative (clip → camera-relative direction), float. */
  glm::mat4 inverseViewProjectionRelative() const;

  /**
   * @brief Projects a scene-space point: x right and y down in pixels (pixel centres at .5),
   * z = reversed-Z depth in [0, 1] for points in front of the camera, negative behind it.
   */
  glm::dvec3 projectToPixel(const glm::dvec3& pointMeters) const;
  /** @brief Unit direction of the ray through a pixel position (x right, y down, pixels). */
  glm::dvec3 rayDirection(double xPx, double yPx) const;
  /** @brief Where the ray through a pixel position first meets the sea-level sphere (scene
   * metres); none where it misses it (the sky). What picking, zooming to the cursor, the
   * scale bar and framing beside the panel ask. */
  std::optional<glm::dvec3> groundAt(double xPx, double yPx) const;

  /** @brief The same pose, frustum and size (the same rays). */
  bool operator==(const Camera&) const = default;

 private:
  glm::dvec3 position_{0.0};
  glm::dvec3 target_{0.0};
  glm::dvec3 forward_{0.0, 0.0, -1.0};
  glm::dvec3 up_{0.0, 1.0, 0.0};
  glm::dvec3 right_{1.0, 0.0, 0.0};
  int widthPx_ = 1;
  int heightPx_ = 1;
  double fovY_ = radians(45.0);
  double near_ = 1.0;
};

/**
 * @brief A look-at that frames an extent: straight down at its centre, from the range at which it
 * fills @p fillFraction of the smaller screen dimension (so the globe around it gives context).
 */
LookAt frameExtent(const GeoExtent& extent, double verticalFovRadians, double aspect,
                   double fillFraction = 0.35);

/**
 * @brief frameExtent within the columns [@p x0Px, @p x1Px) of a @p widthPx × @p heightPx view
 * (the part a panel leaves free): the range fills @p fillFraction of that part, and the look-at
 * moves across the screen until the extent's centre lands at the part's middle column (within
 * half a pixel where the globe allows; a few iterations of the ground point under the error).
 */
LookAt frameExtentIn(const GeoExtent& extent, double verticalFovRadians, int widthPx,
                     int heightPx, double x0Px, double x1Px, double fillFraction = 0.35);

/**
 * @brief Distance along a ray to its first hit with a sphere centred at the Earth's centre, or a
 * negative number on a miss. Stable near grazing and for an origin near the surface: it uses
 * c = (|o| − r)(|o| + r) and the root form that avoids cancellation.
 */
double intersectSphere(const glm::dvec3& originMeters, const glm::dvec3& unitDirection,
                       double radiusMeters);

}  // namespace atmo::geo
