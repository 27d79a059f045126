#include "measuring.hpp"

#include <algorithm>
#include <chrono>

#include "atmoglobe/bench/report.hpp"

namespace atmo::bench {

Result<FrameTimes> timeFrames(scene::Renderer& renderer, const geo::Camera& camera,
                              const scene::FrameSettings& frame, int frames) {
  std::vector<double> totals, walls;
  std::vector<std::pair<std::string, std::vector<double>>> passes;
  for (int f = 0; f < frames + kWarmUpFrames; ++f) {
    const auto start = std::chrono::steady_clock::now();
    if (auto s = renderer.render(camera, frame); !s) return s.error();
    const auto& measured = renderer.passTimes(true);  // waits for the frame's last pass
    const double wall =
        std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
    if (passes.size() != measured.size()) {
      passes.clear();
      for (const auto& p : measured) passes.push_back({p.pass, {}});
    }
    double total = 0.0;
    for (std::size_t i = 0; i < measured.size(); ++i) {
      total += measured[i].milliseconds;
      if (f >= kWarmUpFrames) passes[i].second.push_back(measured[i].milliseconds);
    }
    if (f >= kWarmUpFrames) {
      totals.push_back(total);
      walls.push_back(wall);
    }
  }
  FrameTimes t;
  t.gpuMedian = median(totals);
  t.gpuMin = *std::min_element(totals.begin(), totals.end());
  t.gpuMax = *std::max_element(totals.begin(), totals.end());
  t.wallMedian = median(walls);
  for (const auto& [pass, ms] : passes)
    if (!ms.empty()) t.passes.push_back({pass, median(ms)});
  return t;
}

scene::FrameSettings volumeFrame(const volume::VolumePlacement& placement, double k,
                                 const volume::RayCastSettings& rayCast) {
  scene::FrameSettings frame;
  frame.layers = scene::Layers::parse("volume").value();
  frame.exaggeration = k;
  frame.placement = placement;
  frame.rayCast = rayCast;
  return frame;
}

reference::ReferenceScene comparisonScene(const volume::LoadedVolume& volume,
                                          const volume::TransferFunction& transfer,
                                          volume::TextureFormat format) {
  reference::ReferenceScene scene = reference::sceneOf(volume, &transfer);
  scene.format = format;
  scene.iso = {};
  scene.sphereLinear =
      glm::dvec3(scene::kComparisonSphereLinear[0], scene::kComparisonSphereLinear[1],
                 scene::kComparisonSphereLinear[2]);
  return scene;
}

}  // namespace atmo::bench
