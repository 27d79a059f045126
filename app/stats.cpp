#include "stats.hpp"

#include <cmath>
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
  nlohmann::ordered_json j = {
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
  if (s.volume) {
    j["volume"] = {{"variable", s.variable},
                   {"time", s.timeLabel},
                   {"method", s.method},
                   {"format", s.format},
                   {"quantization_error", s.quantizationError},
                   {"covered_pixels", s.coveredPixels},
                   {"samples_per_pixel", s.samplesPerPixel}};
  }
  if (s.playback) {
    j["playback"] = {{"first_time", s.playback->firstTime},
                     {"last_time", s.playback->lastTime},
                     {"waited_frames", s.playback->waitedFrames},
                     {"step_hits", s.playback->hits},
                     {"step_misses", s.playback->misses}};
  }
  if (s.comparison) {
    const double psnr = s.comparison->psnr;
    j["compare"] = {{"rmse", s.comparison->rmse},
                    {"max_err", s.comparison->maxError},
                    {"psnr", std::isfinite(psnr) ? nlohmann::ordered_json(psnr)
                                                 : nlohmann::ordered_json(nullptr)}};
  }
  return io::writeFileAtomic(path, j.dump(2) + "\n");
}

}  // namespace atmo::app
