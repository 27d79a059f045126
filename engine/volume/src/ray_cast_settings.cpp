#include "atmoglobe/volume/ray_cast_settings.hpp"

#include <fmt/format.h>

namespace atmo::volume {

const char* toString(Method method) { return method == Method::Paper ? "paper" : "adaptive"; }

Result<Method> parseMethod(const std::string& text) {
  if (text == "paper") return Method::Paper;
  if (text == "adaptive") return Method::Adaptive;
  return makeError(fmt::format("--method '{}': expected paper or adaptive", text));
}

Status RayCastSettings::validate() const {
  if (!kSampleLimits.contains(samples))
    return makeError(fmt::format("--samples {}: expected {}..{}", samples, kSampleLimits.min,
                                 kSampleLimits.max));
  if (!kStepVoxelLimits.contains(stepVoxels))
    return makeError(fmt::format("--step {}: expected {}..{} voxels", stepVoxels,
                                 kStepVoxelLimits.min, kStepVoxelLimits.max));
  if (!iso.empty() && method != Method::Adaptive)
    return makeError("--iso: isosurfaces are found by the adaptive march: expected --method adaptive");
  if (iso.empty() && !iso.showVolume)
    return makeError("--iso-only: expected --iso values to draw without the volume");
  return Ok{};
}

}  // namespace atmo::volume
