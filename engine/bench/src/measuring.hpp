#pragma once
// What the benchmark's suites share in measuring (runner.cpp, scale.cpp): how frames are timed
// (warm-up frames first, then the GPU time of every pass and the whole frame's wall time) and
// the reference scene a picture is compared with.
#include <string>
#include <utility>
#include <vector>

#include "atmoglobe/core/result.hpp"
#include "atmoglobe/geo/camera.hpp"
#include "atmoglobe/reference/reference_renderer.hpp"
#include "atmoglobe/scene/renderer.hpp"

namespace atmo::bench {

/** @brief Frames drawn before any is measured (shaders compiled, caches filled). */
inline constexpr int kWarmUpFrames = 2;

/** @brief What timeFrames measured, in milliseconds. */
struct FrameTimes {
  double gpuMedian = 0.0, gpuMin = 0.0, gpuMax = 0.0;  ///< all passes of a frame, GPU
  /** @brief A frame from the call to render() to its last pass finished on the GPU. */
  double wallMedian = 0.0;
  std::vector<std::pair<std::string, double>> passes;  ///< median GPU ms per pass
};

/** @brief Draws kWarmUpFrames and then @p frames (≥ 1) measured frames. */
Result<FrameTimes> timeFrames(scene::Renderer& renderer, const geo::Camera& camera,
                              const scene::FrameSettings& frame, int frames);

/** @brief The comparison scene's frame: the volume alone at @p placement, drawn at k = @p k
 * with @p rayCast (a suite sets what else it varies). */
scene::FrameSettings volumeFrame(const volume::VolumePlacement& placement, double k,
                                 const volume::RayCastSettings& rayCast);

/** @brief The CPU reference's scene of @p volume drawn with @p transfer stored as @p format: the
 * comparison scene's sphere behind it, no isosurfaces (a configuration adds its own). */
reference::ReferenceScene comparisonScene(const volume::LoadedVolume& volume,
                                          const volume::TransferFunction& transfer,
                                          volume::TextureFormat format);

}  // namespace atmo::bench
