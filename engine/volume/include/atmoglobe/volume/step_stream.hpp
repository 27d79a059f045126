#pragma once
/** @file
 * A variable's prepared steps streamed from its dataset (data::StepCache of PreparedVolume),
 * and the pair of steps to draw at a fractional time, waited for or not.
 */
#include <memory>
#include <optional>
#include <string>

#include "atmoglobe/data/step_cache.hpp"
#include "atmoglobe/volume/polar_caps.hpp"
#include "atmoglobe/volume/prepared_volume.hpp"

namespace atmo::volume {

/**
 * @brief The prepared steps of one variable, streamed: read and prepared on one worker within a
 * memory budget, the next steps ahead of the current one (data::StepCache). The frame loop asks
 * with tryGet() and never waits; headless commands wait with get().
 */
class StepStream : public data::StepCache<PreparedVolume> {
 public:
  /** @brief Steps of @p variable, each closed to the poles of @p caps (closePoles). */
  StepStream(std::shared_ptr<const data::Dataset> dataset, const std::string& variable,
             Options options = {}, PolarCaps caps = {});
  const data::Dataset& dataset() const { return *dataset_; }
  PolarCaps caps() const { return caps_; }

 private:
  std::shared_ptr<const data::Dataset> dataset_;
  PolarCaps caps_;
};

/** @brief A stream that reads only the steps asked for: what a headless command needs. */
inline constexpr data::StepCacheBase::Options kNoReadAhead{.prefetch = 0};

/** @brief The steps to draw at fractional @p time (0 ≤ time ≤ last step), waiting for them
 * (headless commands: a picture never shows a stale step). */
Result<VolumeSteps> stepsAt(StepStream& stream, double time);

/** @brief The steps to draw at fractional @p time (0 ≤ time ≤ last step), if the stream has
 * them (never waits); the next step is asked for only when the fraction is above 1e-6. */
std::optional<VolumeSteps> tryStepsAt(StepStream& stream, double time, int direction);

}  // namespace atmo::volume
