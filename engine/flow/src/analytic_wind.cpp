#include "atmoglobe/flow/analytic_wind.hpp"

#include <cmath>
#include <glm/geometric.hpp>
#include <numbers>

#include "atmoglobe/geo/earth.hpp"

namespace atmo::flow {

using glm::dvec3;

SolidBodyRotation::SolidBodyRotation(const dvec3& axis, double omega, double epsilon,
                                     double period, double top)
    : axis_(glm::normalize(axis)), omega_(omega), epsilon_(epsilon), period_(period), top_(top) {}

WindSample SolidBodyRotation::at(const dvec3& p, double t) const {
  if (glm::length(p) - geo::kEarthRadiusMeters > top_) return {};
  const double w = omega_ * (1.0 + epsilon_ * std::sin(2.0 * std::numbers::pi * t / period_));
  return {WindSample::Status::Value, w * glm::cross(axis_, p)};
}

double SolidBodyRotation::angleAt(double t) const {
  const double a = 2.0 * std::numbers::pi / period_;
  return omega_ * (t + epsilon_ * (1.0 - std::cos(a * t)) / a);
}

dvec3 SolidBodyRotation::positionAt(const dvec3& p0, double t) const {
  const double th = angleAt(t);
  const double c = std::cos(th), s = std::sin(th);
  return p0 * c + glm::cross(axis_, p0) * s + axis_ * glm::dot(axis_, p0) * (1.0 - c);
}

WindSample UniformUpdraft::at(const dvec3& p, double) const {
  const double r = glm::length(p);
  const double h = r - geo::kEarthRadiusMeters;
  if (h < -1e-6 || h > top_) return {};
  return {WindSample::Status::Value, w_ * p / r};
}

}  // namespace atmo::flow
