#pragma once
/** @file
 * View culling shared by the terrain tiles and the vector overlays: a piece of the globe is
 * skipped when its bounding sphere lies outside the view frustum or all of it lies beyond the
 * horizon of the occluding sphere. Both tests are conservative: nothing that could show is
 * skipped.
 */
#include <glm/vec3.hpp>

#include "atmoglobe/geo/camera.hpp"

namespace atmo::globe {

/** @brief What a culling test needs of a piece of the globe. */
struct SurfaceBound {
  glm::dvec3 centre{0.0};  ///< bounding sphere, scene metres
  double radius = 0.0;
  glm::dvec3 direction{0.0, 0.0, 1.0};  ///< unit, the piece's middle
  double angularRadius = 0.0;  ///< largest angle from direction to the piece's points
  double maxRadius = 0.0;      ///< largest distance of the piece's points from the Earth's centre
};

/**
 * @brief The bound of the points whose directions lie within @p angularRadius of the unit
 * @p direction, at distances rLo..rHi from the Earth's centre: the sphere about the cap's top
 * centre reaching its farthest corner (the farthest point is at the cap's rim, at rLo or rHi).
 */
SurfaceBound capBound(const glm::dvec3& direction, double angularRadius, double rLo, double rHi);

/** @brief Why a piece is not drawn. */
enum class Culled { No, Frustum, Horizon };

/** @brief The tests for one camera. */
class ViewCuller {
 public:
  /** @param occluderRadius the sphere that hides what lies beyond its horizon (the lowest
   * ground drawn, at the frame's exaggeration). */
  ViewCuller(const geo::Camera& camera, double occluderRadius);
  Culled test(const SurfaceBound& bound) const;

 private:
  glm::dvec3 camera_, cameraDirection_, forward_;
  double cameraDistance_ = 0.0, occluder_ = 0.0;
  glm::dvec3 planes_[4];
};

}  // namespace atmo::globe
