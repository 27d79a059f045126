#pragma once
/** @file
 * Flows whose paths are known in closed form, for checking the integrator (tests/flow and the
 * error table of docs/RENDERING.md): solid-body rotation on the sphere (circles), a uniform
 * updraft (straight up), and a rotation whose speed varies in time (pathlines).
 */
#include <glm/vec3.hpp>

#include "atmoglobe/flow/wind.hpp"

namespace atmo::flow {

/**
 * @brief v = ω(t) â × p: every point turns about the axis â (unit) at the angular speed
 * ω(t) = ω₀ (1 + ε sin(2π t / T)) rad/s (ε = 0: steady); a point keeps its height and its
 * distance from the axis. Inside everywhere below @p topMeters of height (outside above it).
 */
class SolidBodyRotation final : public WindField {
 public:
  SolidBodyRotation(const glm::dvec3& axis, double omegaRadiansPerSecond, double epsilon = 0.0,
                    double periodSeconds = 86400.0, double topMeters = 1e6);
  WindSample at(const glm::dvec3& positionMeters, double timeSeconds) const override;
  /** @brief Where the point at @p p0 at time 0 is at time @p t (Rodrigues' rotation by the
   * integral of ω). */
  glm::dvec3 positionAt(const glm::dvec3& p0, double t) const;
  /** @brief The angle turned from time 0 to @p t, radians. */
  double angleAt(double t) const;

 private:
  glm::dvec3 axis_;
  double omega_, epsilon_, period_, top_;
};

/** @brief v = w û (û the local up): every point rises at @p w m/s, straight up; inside from
 * the sea to @p topMeters of height, outside above it (a line ends at the top). */
class UniformUpdraft final : public WindField {
 public:
  UniformUpdraft(double wMetersPerSecond, double topMeters)
      : w_(wMetersPerSecond), top_(topMeters) {}
  WindSample at(const glm::dvec3& positionMeters, double timeSeconds) const override;

 private:
  double w_, top_;
};

}  // namespace atmo::flow
