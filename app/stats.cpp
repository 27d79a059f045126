#include "stats.hpp"

#include <unistd.h>

#include <cmath>
#include <fstream>
#include <nlohmann/json.hpp>

#include "atmoglobe/io/atomic_file.hpp"

namespace atmo::app {

std::uint64_t residentBytes() {
  std::ifstream in("/proc/self/statm");
  std::uint64_t size = 0, resident = 0;
  if (!(in >> size >> resident)) return 0;
  const long page = ::sysconf(_SC_PAGESIZE);
  return resident * std::uint64_t(page > 0 ? page : 4096);
}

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
  if (!s.memory.empty()) {
    auto& m = j["memory"] = nlohmann::ordered_json::array();
    for (const auto& x : s.memory)
      m.push_back({{"frame", x.frame},
                   {"seconds", x.seconds},
                   {"data_time", x.dataTime},
                   {"resident_bytes", x.residentBytes},
                   {"gpu_bytes", x.gpuBytes}});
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
    // Over the pixels the volume covers in the compared picture (null where too few).
    const reference::ImageError& e = *s.comparison;
    const auto covered = [&](double v) {
      return e.enoughCoverage() ? nlohmann::ordered_json(v) : nlohmann::ordered_json(nullptr);
    };
    if (e.coverageMeasured) {
      j["compare"]["covered_pixels"] = e.coveredPixels;
      j["compare"]["covered_fraction"] = e.coveredFraction;
      j["compare"]["rmse_covered"] = covered(e.rmseCovered);
      j["compare"]["p99_err"] = covered(e.p99Covered);
      j["compare"]["max_err_covered"] = covered(e.maxCovered);
    }
  }
  return io::writeFileAtomic(path, j.dump(2) + "\n");
}

}  // namespace atmo::app
