#include "stats.hpp"

#include <nlohmann/json.hpp>

#include "atmoglobe/io/atomic_file.hpp"

namespace atmo::app {

Status writeStats(const std::string& path, const FrameStats& s) {
  nlohmann::ordered_json passes = nlohmann::ordered_json::array();
  double gpuTotal = 0.0;
  for (const auto& p : s.passes) {
    passes.push_back({{"name", p.pass}, {"gpu_ms", p.milliseconds}});
    gpuTotal += p.milliseconds;
  }
  const nlohmann::ordered_json j = {
      {"renderer",
       {{"vendor", s.gl.vendor},
        {"renderer", s.gl.renderer},
        {"version", s.gl.version},
        {"glsl", s.gl.glslVersion},
        {"platform", s.gl.platform}}},
      {"size", {{"width", s.widthPx}, {"height", s.heightPx}}},
      {"frames", s.frames},
      {"passes", passes},
      {"gpu_ms_total", gpuTotal},
      {"total_ms", s.totalMs},
  };
  return io::writeFileAtomic(path, j.dump(2) + "\n");
}

}  // namespace atmo::app
