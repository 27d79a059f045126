#pragma once
/** @file
 * A wind field as the integrator sees it (no GL): the velocity at a point of the Earth-centred
 * frame and a time, with whether the point is inside the data and the wind there valid. The data's
 * own wind (DataWind, data_wind.hpp) and the analytic flows the integrator is checked against
 * (analytic_wind.hpp) are both WindFields.
 */
#include <glm/vec3.hpp>
#include <vector>

#include "atmoglobe/core/result.hpp"

namespace atmo::flow {

/** @brief The wind at one point and time. */
struct WindSample {
  enum class Status { Value, Missing, Outside };
  Status status = Status::Outside;
  /** @brief Earth-centred (the frame of geo::toCartesian at k = 1), metres per second. */
  glm::dvec3 velocity{0.0};
};

/** @brief A velocity field over space and time. Sampling is const and may run on many threads
 * at once; prepare() is not and runs on one. */
class WindField {
 public:
  virtual ~WindField() = default;
  /** @brief The wind at @p positionMeters (Earth-centred, true heights) and @p timeSeconds
   * (the field's own time axis). */
  virtual WindSample at(const glm::dvec3& positionMeters, double timeSeconds) const = 0;
  /** @brief Makes the field ready to be sampled at times in [t0, t1] (t0 ≤ t1; a field read
   * from data loads the steps around them and lets go of the others). An error names what
   * could not be read. */
  virtual Status prepare(double t0, double t1) {
    (void)t0;
    (void)t1;
    return Ok{};
  }
  /** @brief The times strictly between @p t0 and @p t1 where the field's pieces meet (a data
   * field's steps, between which it is linear in time), ascending: the integrator stops at
   * each, so that no step straddles a kink in time. */
  virtual std::vector<double> breaks(double t0, double t1) const {
    (void)t0;
    (void)t1;
    return {};
  }
  /** @brief The last time the field has (pathlines end there); +∞ where it has no end. */
  virtual double lastTime() const;
  /** @brief The first time the field has (a backward pathline ends there); −∞ where none. */
  virtual double firstTime() const;
};

/** @brief @p field held at the time @p timeSeconds whatever time it is asked at: a streamline's
 * field (the flow at one instant). */
class FrozenWind final : public WindField {
 public:
  FrozenWind(WindField& field, double timeSeconds) : field_(field), time_(timeSeconds) {}
  WindSample at(const glm::dvec3& positionMeters, double) const override {
    return field_.at(positionMeters, time_);
  }
  Status prepare(double, double) override { return field_.prepare(time_, time_); }

 private:
  WindField& field_;
  double time_;
};

}  // namespace atmo::flow
