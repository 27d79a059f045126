// bench --suite interactive: what a user feels in the window, measured by the window itself.
// Each scenario is one viewer process (`view ... --stats`), so that its peak memory is its own
// and nothing one scenario loaded helps the next; this process only runs them, one at a time,
// and gathers their statistics into interactive.csv and interactive.md (docs/BENCHMARKS.md,
// "Session 13", says how to read them). The viewer needs a display: under Xvfb here.

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include <cmath>
#include <limits>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "atmoglobe/io/atomic_file.hpp"
#include "cli/report.hpp"
#include "commands/bench.hpp"
#include "commands/child_process.hpp"

namespace atmo::app {

namespace {

namespace fs = std::filesystem;

// The storm view of issue 16 and the docs: oblique, 1 200 km, k = 20, the mature storm.
constexpr const char* kStormView = "-74.5,30.5,1200,-20,-50";

struct Scenario {
  std::string name;  // e.g. "path 640x360"
  std::string kind;  // path, still, play
  std::string data;  // what it shows: "synthetic storm", "raw folder (12 steps)"
  std::string size;
  std::vector<std::string> args;  // the view command's, without --size and --stats
};

std::vector<Scenario> scenarios(const BenchCommand& cmd, const std::string& raw,
                                std::size_t rawSteps, const std::string& netcdf) {
  const std::vector<std::string> sizes =
      cmd.quick ? std::vector<std::string>{"640x360"} : std::vector<std::string>{"640x360", "1280x720"};
  const int pathFrames = cmd.frames > 0 ? cmd.frames : cmd.quick ? 20 : 150;
  const int stillFrames = cmd.quick ? 8 : 40;
  const int playFrames = cmd.frames > 0 ? cmd.frames : cmd.quick ? 30 : 300;
  std::vector<std::string> grid;
  if (!cmd.volume.grid.empty()) grid = {"--grid", cmd.volume.grid};
  const auto with = [&](std::vector<std::string> a, bool synthetic) {
    if (synthetic) a.insert(a.end(), grid.begin(), grid.end());
    return a;
  };
  std::vector<Scenario> out;
  for (const std::string& size : sizes) {
    out.push_back({"path " + size, "path", "synthetic storm", size,
                   with({"--path", ATMO_BUNDLED_PATH, "--play-path", "--frames",
                         std::to_string(pathFrames)}, true)});
    out.push_back({"still " + size, "still", "synthetic storm", size,
                   with({"--camera", kStormView, "--vscale", "20", "--time", "24", "--frames",
                         std::to_string(stillFrames)}, true)});
  }
  out.push_back({"play synthetic 640x360", "play", "synthetic storm (48 steps, made as read)",
                 "640x360", with({"--play", "--frames", std::to_string(playFrames)}, true)});
  for (const std::string& size : sizes)
    out.push_back({"play raw " + size, "play", fmt::format("raw folder ({} steps)", rawSteps), size,
                   {raw, "--play", "--frames", std::to_string(playFrames)}});
  out.push_back({"play netcdf 640x360", "play", "NetCDF file (deflated)", "640x360",
                 {netcdf, "--var", "QCLOUD", "--play", "--frames", std::to_string(playFrames)}});
  return out;
}

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// A summary's number, or NaN where the kind had no frames (null in the JSON).
double number(const nlohmann::json& j, const char* kind, const char* key) {
  if (!j.contains("frame_times") || !j["frame_times"].contains(kind)) return kNaN;
  const auto& k = j["frame_times"][kind];
  return k.contains(key) && k[key].is_number() ? k[key].get<double>() : kNaN;
}

std::string cell(double x, int decimals = 1) {
  return std::isfinite(x) ? fmt::format("{:.{}f}", x, decimals) : "";
}

struct Row {
  Scenario scenario;
  nlohmann::json stats;
};

std::string csvOf(const std::vector<Row>& rows) {
  std::ostringstream out;
  out << "scenario,kind,data,size,frames,moving_frames,moving_p50_ms,moving_p95_ms,moving_p99_ms,"
         "moving_max_ms,converged_frames,converged_p50_ms,converged_max_ms,reused_p50_ms,"
         "steps_per_second,waited_frames_after_first_second,peak_resident_bytes,budget_bytes,"
         "within_budget,gpu_bytes_max,renderer\n";
  for (const Row& r : rows) {
    const auto& j = r.stats;
    double gpuMax = 0.0;
    for (const auto& m : j.value("memory", nlohmann::json::array()))
      gpuMax = std::max(gpuMax, m.value("gpu_bytes", 0.0));
    const auto& p = j.value("playback", nlohmann::json::object());
    out << fmt::format(
        "{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{:.0f},\"{}\"\n",
        r.scenario.name, r.scenario.kind, r.scenario.data, r.scenario.size, j.value("frames", 0),
        cell(number(j, "moving", "frames"), 0), cell(number(j, "moving", "p50_ms")),
        cell(number(j, "moving", "p95_ms")), cell(number(j, "moving", "p99_ms")),
        cell(number(j, "moving", "max_ms")), cell(number(j, "converged", "frames"), 0),
        cell(number(j, "converged", "p50_ms")), cell(number(j, "converged", "max_ms")),
        cell(number(j, "reused", "p50_ms")),
        r.scenario.kind == "play" ? cell(p.value("steps_per_second", kNaN), 2) : "",
        r.scenario.kind == "play" ? std::to_string(p.value("waited_frames_after_first_second", 0)) : "",
        j["memory_peak"].value("resident_bytes", 0.0),
        j.value("memory_budget", nlohmann::json::object()).value("budget_bytes", 0.0),
        j["memory_peak"].value("within_budget", false) ? "true" : "false", gpuMax,
        j["renderer"].value("renderer", ""));
  }
  return out.str();
}

// The summary: a row per scenario, and issue 16's targets checked where they apply.
std::string markdownOf(const std::vector<Row>& rows) {
  std::ostringstream out;
  out << "# Interactive frames (`bench --suite interactive`)\n\n";
  if (!rows.empty())
    out << "Renderer: " << rows.front().stats["renderer"].value("renderer", "?") << " ("
        << rows.front().stats["renderer"].value("platform", "?") << "). Frame times are whole "
        << "loop iterations (events to the swap's return); the first second of each run is left "
        << "out of the percentiles.\n\n";
  out << "| scenario | data | moving p50 / p95 / p99 ms | converged ms (max) | still, shown again "
         "p50 ms | steps/s, waited after 1 s | peak RSS GB (budget) |\n|---|---|---|---|---|---|---|\n";
  for (const Row& r : rows) {
    const auto& j = r.stats;
    const auto& p = j.value("playback", nlohmann::json::object());
    out << fmt::format(
        "| {} | {} | {} / {} / {} | {} ({}) | {} | {} | {:.2f} ({:.2f}{}) |\n", r.scenario.name,
        r.scenario.data, cell(number(j, "moving", "p50_ms")), cell(number(j, "moving", "p95_ms")),
        cell(number(j, "moving", "p99_ms")), cell(number(j, "converged", "p50_ms"), 0),
        cell(number(j, "converged", "max_ms"), 0), cell(number(j, "reused", "p50_ms")),
        r.scenario.kind == "play"
            ? fmt::format("{:.2f}, {}", p.value("steps_per_second", 0.0),
                          p.value("waited_frames_after_first_second", 0))
            : "",
        j["memory_peak"].value("resident_bytes", 0.0) / 1e9,
        j.value("memory_budget", nlohmann::json::object()).value("budget_bytes", 0.0) / 1e9,
        j["memory_peak"].value("within_budget", false) ? "" : ", over");
  }
  // Issue 16's targets, at 640×360 on this machine.
  out << "\nTargets (issue 16, 640×360): moving p50 ≤ 66.7 ms (15 FPS) and p95 ≤ 100 ms; a still "
         "view converges in ≤ 1 s; a raw folder (and a NetCDF file) plays at 2 steps/s waiting on ≤ 2 "
         "frames after the first second; peak RSS ≤ 1.5 GB.\n\n";
  for (const Row& r : rows) {
    if (r.scenario.size != "640x360") continue;
    const auto& j = r.stats;
    std::string verdict;
    if (r.scenario.kind == "path")
      verdict = number(j, "moving", "p50_ms") <= 1000.0 / 15.0 && number(j, "moving", "p95_ms") <= 100.0
                    ? "met"
                    : "not met";
    else if (r.scenario.kind == "still")
      verdict = number(j, "converged", "max_ms") <= 1000.0 ? "met" : "not met";
    else
      verdict = j["playback"].value("waited_frames_after_first_second", 1000) <= 2 ? "met" : "not met";
    const bool memory = j["memory_peak"].value("resident_bytes", 1e18) <= 1.5e9;
    out << fmt::format("- {}: {}; memory {}\n", r.scenario.name, verdict, memory ? "met" : "not met");
  }
  return out.str();
}

// The inputs the scenarios play: a raw folder and a NetCDF file, each given or made by
// make-isabel (steps 1-12 of QCLOUD, 1-4 with --quick) in --out and removed after the run.
struct ScenarioInputs {
  std::string raw, netcdf;
  std::size_t rawSteps = 0;
  fs::path madeRaw, madeNetcdf;  // empty: given, not made

  ~ScenarioInputs() {
    std::error_code ec;
    if (!madeRaw.empty()) fs::remove_all(madeRaw, ec);
    if (!madeNetcdf.empty()) fs::remove_all(madeNetcdf, ec);
  }
};

// make-isabel's steps into @p folder as raw bricks or deflated NetCDF, in a child process.
Status makeSteps(const BenchCommand& cmd, const fs::path& self, const fs::path& folder,
                 const char* format, const std::string& what) {
  const std::string steps = fmt::format("1-{}", cmd.quick ? 4 : 12);
  std::vector<std::string> args = {self.string(), "make-isabel", "--out", folder.string(),
                                   "--format", format, "--steps", steps, "--vars", "QCLOUD",
                                   "--log-level", "warn"};
  if (!cmd.volume.grid.empty()) args.insert(args.end(), {"--grid", cmd.volume.grid});
  std::fprintf(stderr, "bench interactive: making %s (QCLOUD, steps %s)\n", what.c_str(),
               steps.c_str());
  if (runChild(args) == 0) return Ok{};
  std::error_code ec;
  fs::remove_all(folder, ec);
  return makeError(fmt::format("--suite interactive: make-isabel could not write {}", what));
}

// The raw folder and NetCDF file given, or made now in @p out.
Status prepareInputs(const BenchCommand& cmd, const fs::path& self, const fs::path& out,
                     ScenarioInputs& in) {
  in.raw = cmd.rawFolder;
  if (in.raw.empty()) {
    const fs::path made = out / "interactive" / "raw";
    in.raw = made.string();
    if (auto s = makeSteps(cmd, self, made, "raw", "the raw folder " + in.raw); !s) return s;
    in.madeRaw = made;
    in.rawSteps = cmd.quick ? 4 : 12;
  }
  in.netcdf = cmd.netcdfFile;
  if (in.netcdf.empty()) {
    const fs::path made = out / "interactive" / "netcdf";
    in.netcdf = (made / "isabel.nc").string();
    if (auto s = makeSteps(cmd, self, made, "nc", "the NetCDF file " + in.netcdf); !s) return s;
    in.madeNetcdf = made;
  }
  return Ok{};
}

// Each scenario in a child viewer, its --stats JSON read back.
Result<std::vector<Row>> runScenarios(const std::vector<Scenario>& list, const fs::path& self,
                                      const fs::path& out) {
  std::vector<Row> rows;
  for (std::size_t i = 0; i < list.size(); ++i) {
    const Scenario& s = list[i];
    std::string file = s.name;
    for (char& c : file)
      if (c == ' ') c = '_';
    const fs::path stats = out / "interactive" / (file + ".json");
    std::vector<std::string> args = {self.string(), "view", "--size", s.size, "--stats",
                                     stats.string(), "--log-level", "warn"};
    args.insert(args.end(), s.args.begin(), s.args.end());
    std::fprintf(stderr, "bench interactive [%zu/%zu] %s\n", i + 1, list.size(), s.name.c_str());
    if (const int status = runChild(args); status != 0)
      return makeError(fmt::format(
          "--suite interactive: scenario '{}': the viewer exited with {}", s.name, status));
    std::ifstream in(stats);
    auto j = nlohmann::json::parse(in, nullptr, false);
    if (j.is_discarded())
      return makeError(fmt::format("--suite interactive: scenario '{}': {} is not JSON", s.name,
                                   stats.string()));
    rows.push_back({s, std::move(j)});
  }
  return rows;
}

}  // namespace

Status runInteractiveBench(const BenchCommand& cmd) {
  const char* display = std::getenv("DISPLAY");
  if (display == nullptr || *display == '\0') {
    return makeUsageError("--suite interactive: the viewer's window needs a display ($DISPLAY is not "
                        "set; run it under Xvfb, e.g. xvfb-run -s '-screen 0 1920x1080x24')");
  }
  if (!cmd.data.empty()) {
    return makeUsageError("--suite interactive: DATA is not used (the scenarios are the synthetic "
                        "storm and a raw folder, --raw DIR)");
  }
  if (!fs::exists(ATMO_BUNDLED_PATH)) {
    return makeError(fmt::format("--suite interactive: the bundled path {} is missing",
                                    ATMO_BUNDLED_PATH));
  }
  std::error_code ec;
  // The inputs given are checked before anything is made.
  std::size_t rawSteps = 0;
  if (!cmd.rawFolder.empty()) {
    for (const auto& e : fs::directory_iterator(cmd.rawFolder, ec))
      rawSteps += e.path().filename().string().starts_with("QCLOUDf") ? 1 : 0;
    if (ec || rawSteps == 0) {
      return makeUsageError(fmt::format("--raw {}: expected a folder of Isabel QCLOUDfNN.bin files",
                                      cmd.rawFolder));
    }
  }
  if (!cmd.netcdfFile.empty() && !fs::is_regular_file(cmd.netcdfFile, ec)) {
    return makeUsageError(fmt::format("--netcdf {}: no such file (expected a NetCDF file with QCLOUD)",
                                    cmd.netcdfFile));
  }
  const fs::path out(cmd.out);
  const bool existed = fs::exists(out, ec);
  fs::create_directories(out / "interactive", ec);
  if (ec) return makeError(fmt::format("--out {}: cannot create folder", cmd.out));
  const fs::path self = fs::read_symlink("/proc/self/exe", ec);
  if (ec) return makeError("--suite interactive: cannot find this program (/proc/self/exe)");
  Status result = [&]() -> Status {
    ScenarioInputs inputs;
    inputs.rawSteps = rawSteps;
    if (auto s = prepareInputs(cmd, self, out, inputs); !s) return s;
    auto rows = runScenarios(scenarios(cmd, inputs.raw, inputs.rawSteps, inputs.netcdf), self, out);
    if (!rows) return rows.error();
    for (const auto& [name, text] :
         {std::pair<const char*, std::string>{"interactive.csv", csvOf(*rows)},
          {"interactive.md", markdownOf(*rows)}})
      if (auto s = io::writeFileAtomic(out / name, text); !s) return asFailure(s.error());
    std::printf("%s (%zu scenarios)\n", (out / "interactive.csv").string().c_str(), rows->size());
    return Ok{};
  }();
  if (!result && !existed) fs::remove_all(out, ec);
  return result;
}

}  // namespace atmo::app
