#include "atmoglobe/globe/culling.hpp"

#include <algorithm>
#include <cmath>

#include <glm/geometric.hpp>

namespace atmo::globe {

SurfaceBound capBound(const glm::dvec3& direction, double angularRadius, double rLo, double rHi) {
  SurfaceBound b;
  b.direction = direction;
  b.angularRadius = angularRadius;
  b.maxRadius = rHi;
  if (angularRadius >= 0.5 * 3.141592653589793) {  // a hemisphere or more: the whole ball
    b.centre = glm::dvec3(0.0);
    b.radius = rHi;
    return b;
  }
  b.centre = direction * rHi;
  const double c = std::cos(angularRadius);
  auto reach = [&](double r) { return std::sqrt(std::max(r * r + rHi * rHi - 2.0 * r * rHi * c, 0.0)); };
  // 1 m more than the exact reach: the float directions the pieces are built from.
  b.radius = std::max(reach(rLo), reach(rHi)) * (1.0 + 1e-6) + 1.0;
  return b;
}

ViewCuller::ViewCuller(const geo::Camera& camera, double occluderRadius)
    : camera_(camera.positionMeters()), forward_(camera.forward()), occluder_(occluderRadius) {
  cameraDistance_ = glm::length(camera_);
  cameraDirection_ = camera_ / cameraDistance_;
  const double tanY = std::tan(0.5 * camera.verticalFovRadians());
  const double tanX = tanY * camera.aspect();
  planes_[0] = glm::normalize(camera.right() - camera.forward() * tanX);
  planes_[1] = glm::normalize(-camera.right() - camera.forward() * tanX);
  planes_[2] = glm::normalize(camera.up() - camera.forward() * tanY);
  planes_[3] = glm::normalize(-camera.up() - camera.forward() * tanY);
}

Culled ViewCuller::test(const SurfaceBound& b) const {
  const glm::dvec3 rel = b.centre - camera_;
  bool outside = glm::dot(rel, forward_) < -b.radius;
  for (const auto& n : planes_) outside = outside || glm::dot(rel, n) > b.radius;
  if (outside) return Culled::Frustum;
  if (cameraDistance_ > occluder_ && b.maxRadius > occluder_) {
    const double theta =
        std::acos(std::clamp(glm::dot(cameraDirection_, b.direction), -1.0, 1.0));
    const double horizon =
        std::acos(occluder_ / cameraDistance_) + std::acos(occluder_ / b.maxRadius);
    if (theta - b.angularRadius > horizon) return Culled::Horizon;
  }
  return Culled::No;
}

}  // namespace atmo::globe
