#include "cli/stats.hpp"

#include <algorithm>
#include <cmath>
#include <map>
#include <optional>
#include <string>
#include <nlohmann/json.hpp>

#include "atmoglobe/io/atomic_file.hpp"

namespace atmo::app {

double quantile(std::vector<double> values, double q) {
  if (values.empty()) return std::nan("");
  std::sort(values.begin(), values.end());
  const double at = std::clamp(q, 0.0, 1.0) * double(values.size() - 1);
  const std::size_t i = std::size_t(at);
  const double f = at - double(i);
  return i + 1 < values.size() ? values[i] * (1.0 - f) + values[i + 1] * f : values[i];
}

namespace {

// Percentiles of the frames of one kind (all kinds when @p kind is empty) after the warm-up.
nlohmann::ordered_json frameSummary(const FrameStats& s, std::optional<FrameStats::FrameKind> kind) {
  std::vector<double> wall, prepare, draw, swap;
  std::map<std::string, std::vector<double>> passes;
  double started = 0.0;  // seconds from the first frame's start to this one's
  for (const auto& f : s.frameTimes) {
    const bool warmup = started < s.warmupSeconds;
    started += f.wallMs / 1000.0;
    if (warmup || (kind && f.kind != *kind)) continue;
    wall.push_back(f.wallMs);
    prepare.push_back(f.prepareMs);
    draw.push_back(f.drawMs);
    swap.push_back(f.swapMs);
    for (const auto& p : f.passes) passes[p.pass].push_back(p.milliseconds);
  }
  const auto num = [](double v) {
    return std::isfinite(v) ? nlohmann::ordered_json(v) : nlohmann::ordered_json(nullptr);
  };
  return {{"frames", wall.size()},
          {"p50_ms", num(quantile(wall, 0.5))},
          {"p95_ms", num(quantile(wall, 0.95))},
          {"p99_ms", num(quantile(wall, 0.99))},
          {"max_ms", num(quantile(wall, 1.0))},
          {"prepare_p50_ms", num(quantile(prepare, 0.5))},
          {"draw_p50_ms", num(quantile(draw, 0.5))},
          {"swap_p50_ms", num(quantile(swap, 0.5))},
          {"gpu_p50_ms", [&] {
             nlohmann::ordered_json g = nlohmann::ordered_json::object();
             for (const auto& [name, ms] : passes) g[name] = num(quantile(ms, 0.5));
             return g;
           }()}};
}

// The memory samples, and the frame times by kind (the viewer's).
void addFrames(const FrameStats& s, nlohmann::ordered_json& j) {
  if (!s.memory.empty()) {
    auto& m = j["memory"] = nlohmann::ordered_json::array();
    for (const auto& x : s.memory)
      m.push_back({{"frame", x.frame},
                   {"seconds", x.seconds},
                   {"data_time", x.dataTime},
                   {"resident_bytes", x.residentBytes},
                   {"gpu_bytes", x.gpuBytes},
                   {"steps_bytes", x.stepsBytes}});
  }
  if (!s.frameTimes.empty()) {
    using Kind = FrameStats::FrameKind;
    auto& f = j["frame_times"];
    f["warmup_seconds"] = s.warmupSeconds;
    f["all"] = frameSummary(s, std::nullopt);
    f["moving"] = frameSummary(s, Kind::Moving);
    f["converged"] = frameSummary(s, Kind::Converged);
    f["reused"] = frameSummary(s, Kind::Reused);
    auto& each = f["each"] = nlohmann::ordered_json::array();
    for (const auto& x : s.frameTimes)
      each.push_back({{"kind", x.kind == Kind::Moving ? "moving" : x.kind == Kind::Reused ? "reused" : "converged"},
                      {"wall_ms", x.wallMs},
                      {"prepare_ms", x.prepareMs},
                      {"draw_ms", x.drawMs},
                      {"swap_ms", x.swapMs},
                      {"reduction", x.reduction}});
  }
}

// The peak resident size and how the memory budget was shared out.
void addMemoryBudget(const FrameStats& s, nlohmann::ordered_json& j) {
  if (s.peakResidentBytes > 0) {
    j["memory_peak"] = {{"resident_bytes", s.peakResidentBytes}};
    if (s.memoryBudgetBytes > 0)
      j["memory_peak"]["within_budget"] = s.peakResidentBytes <= s.memoryBudgetBytes;
  }
  if (s.memoryBudgetBytes > 0) {
    // How the budget was shared out (volume/memory_plan.hpp; README, "--stats").
    auto& b = j["memory_budget"] = {{"budget_bytes", s.memoryBudgetBytes}};
    if (const auto& p = s.memoryPlan) {
      b["base_bytes"] = p->needs.baseBytes;
      b["step_bytes"] = p->needs.stepBytes;
      b["held_steps"] = p->heldSteps;
      b["steps_bytes"] = p->stepsBytes;
      b["read_ahead"] = p->readAhead;
      b["texture_bytes"] = p->needs.textureBytes;
      b["texture_count"] = p->needs.textureCount;
      b["texture_reserve_bytes"] = p->textureReserveBytes;
      b["textures_in_cpu_memory"] = p->needs.texturesInCpuMemory;
      b["staging_bytes"] = p->needs.stagingBytes;
      b["planned_bytes"] = p->plannedBytes();
    }
  }
}

// The playback's waits and reads.
void addPlayback(const FrameStats& s, nlohmann::ordered_json& j) {
  if (s.playback) {
    const auto perRead = [&](double seconds) {
      return s.playback->reads > 0 ? 1e3 * seconds / double(s.playback->reads) : 0.0;
    };
    j["playback"] = {{"first_time", s.playback->firstTime},
                     {"last_time", s.playback->lastTime},
                     {"waited_frames", s.playback->waitedFrames},
                     {"waited_frames_after_first_second", s.playback->waitedAfterFirstSecond},
                     {"playing_seconds", s.playback->playingSeconds},
                     {"steps_played", s.playback->stepsPlayed},
                     {"steps_per_second", s.playback->playingSeconds > 0.0
                                              ? s.playback->stepsPlayed / s.playback->playingSeconds
                                              : 0.0},
                     {"step_hits", s.playback->hits},
                     {"step_misses", s.playback->misses},
                     {"step_reads", s.playback->reads},
                     // Per read (and prepare): its wall time, and the reading thread's CPU time
                     // (less than the wall where the thread waited for a core).
                     {"read_ms_mean", perRead(s.playback->readSeconds)},
                     {"read_cpu_ms_mean", perRead(s.playback->readCpuSeconds)}};
  }
}

// --compare's errors, over the picture and over the pixels the volume covers.
void addComparison(const FrameStats& s, nlohmann::ordered_json& j) {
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
}

}  // namespace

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
  if (s.firstFrameSeconds > 0.0) j["first_frame_s"] = s.firstFrameSeconds;
  if (s.firstFinalSeconds > 0.0) j["first_final_frame_s"] = s.firstFinalSeconds;
  if (s.volume) {
    j["volume"] = {{"variable", s.variable},
                   {"time", s.timeLabel},
                   {"method", s.method},
                   {"format", s.format},
                   {"quantization_error", s.quantizationError},
                   {"covered_pixels", s.coveredPixels},
                   {"samples_per_pixel", s.samplesPerPixel}};
  }
  if (s.level) {
    const volume::LevelChoice& l = *s.level;
    j["level"] = {{"level", l.level},
                  {"grid", {l.grid.x.points, l.grid.y.points, l.grid.z.points}},
                  {"finest_fitting", l.finestFitting},
                  {"wanted", l.wanted},  // -1: chosen without a view
                  {"voxel_pixels", l.voxelPixels},
                  {"nearest_m", l.nearestMeters}};
    // The part of the level's columns drawn, where not all of them: first column, first row,
    // columns, rows.
    if (l.window)
      j["level"]["window"] = {l.window->x0, l.window->y0, l.window->nx, l.window->ny};
  }
  if (s.detail) {
    const volume::LevelChoice& d = *s.detail;
    j["detail"] = {{"level", d.level}, {"voxel_pixels", d.voxelPixels}};
    if (d.window) j["detail"]["window"] = {d.window->x0, d.window->y0, d.window->nx, d.window->ny};
  }
  addFrames(s, j);
  addMemoryBudget(s, j);
  addPlayback(s, j);
  addComparison(s, j);
  return io::writeFileAtomic(path, j.dump(2) + "\n");
}

}  // namespace atmo::app
