// atmoglobe bench: the paper's performance experiment (its Fig. 13) with the error axis it
// lacks. The protocol, the run and the report live in engine/bench; this command chooses what
// to run, prints progress, and writes the files.
#include <fmt/format.h>
#include <spdlog/spdlog.h>

#include <chrono>
#include <cstdio>
#include <algorithm>
#include <filesystem>
#include <memory>

#include "atmoglobe/bench/protocol.hpp"
#include "atmoglobe/bench/report.hpp"
#include "atmoglobe/bench/runner.hpp"
#include "atmoglobe/bench/scale.hpp"
#include "atmoglobe/io/atomic_file.hpp"
#include "cli/command_line.hpp"
#include "cli/options.hpp"
#include "cli/report.hpp"
#include "commands/bench.hpp"
#include "commands/child_process.hpp"
#include "commands/commands.hpp"
#include "commands/headless.hpp"

namespace atmo::app {

namespace {

// Configurations from labels; errors name --only.
Result<std::vector<bench::Configuration>> parseLabels(const std::vector<std::string>& labels) {
  std::vector<bench::Configuration> out;
  for (const std::string& label : labels) {
    auto c = bench::parseConfiguration(label);
    if (!c) return makeUsageError("--only: " + c.error().message);
    out.push_back(c.value());
  }
  return out;
}

Status writeReport(const std::filesystem::path& out, const bench::Results& results) {
  const auto summaries = bench::summarize(results);
  const std::pair<const char*, std::string> files[] = {
      {"results.csv", bench::resultsCsv(results)},
      {"passes.csv", bench::passesCsv(results)},
      {"pareto.csv", bench::paretoCsv(summaries)},
      {"pareto_front.csv", bench::paretoCsv(summaries, true)},
      {"fps.csv", bench::fpsCsv(results)},
      {"curves.csv", bench::curvesCsv(summaries)},
      {"summary.md", bench::summaryMarkdown(results, summaries)},
      {"plots.gp", bench::gnuplotScript(out, results)},
  };
  for (const auto& [name, text] : files)
    if (auto s = io::writeFileAtomic(out / name, text); !s) return s;
  // Plots with gnuplot when it is installed (gnuplot-nox); the numbers do not depend on them.
  if (runChild({"gnuplot", (out / "plots.gp").string()}) != 0)
    spdlog::warn("bench: gnuplot did not run, plots skipped (install the Debian package gnuplot-nox)");
  return Ok{};
}

// What the suite is asked, from the options.
bench::ProtocolRequest protocolRequest(const BenchCommand& cmd,
                                       const std::vector<bench::Configuration>& only,
                                       const ViewOptions& options) {
  bench::ProtocolRequest r;
  r.suite = cmd.suite;
  r.quick = cmd.quick;
  r.frames = cmd.frames;
  r.only = only;
  r.distancesKm = cmd.distancesKm;
  r.exaggerations = cmd.exaggerations;
  r.widthPx = options.widthPx;
  r.heightPx = options.heightPx;
  r.verticalFovRadians = geo::radians(kFovYDegrees);
  r.dataSpec = options.dataSpec;
  r.open = options.open;
  // The exploration benchmark's real WRF field (tests/data/wrf/README.md: source and licence).
  r.katrinaFile = ATMO_WRF_SAMPLE;
  return r;
}

// A folder it cannot write to is found now, not after the run.
Status checkWritable(const std::string& folder) {
  const std::filesystem::path probe = std::filesystem::path(folder) / ".atmoglobe-write-test";
  if (auto s = io::writeFileAtomic(probe, std::string_view("")); !s)
    return makeError(fmt::format("--out {}: cannot write there ({})", folder, s.error().message));
  std::error_code ec;
  std::filesystem::remove(probe, ec);
  return Ok{};
}

// The scale suite: its own grids (--scale-data), each drawn at the level and part its view
// wants, as render draws it (engine/bench/include/atmoglobe/bench/scale.hpp).
Status runScaleBench(const BenchCommand& cmd, const ViewOptions& options) {
  if (cmd.scaleData.empty())
    return makeUsageError(
        "--suite scale: expected --scale-data FILE,... (the grids to draw; "
        "scripts/bench_scale.sh makes them)");
  for (const std::string& d : cmd.scaleDrawings)
    if (d != "levels" && d != "bricks" && d != "bricks-pixels")
      return makeUsageError("--scale-drawings '" + d + "': expected levels, bricks and/or bricks-pixels");
  if (cmd.scaleDrawings.empty())
    return makeUsageError("--scale-drawings: expected levels, bricks and/or bricks-pixels");
  bench::ScaleRequest r;
  r.data = cmd.scaleData;
  r.drawings = cmd.scaleDrawings;
  r.open = options.open;
  r.variable = options.volume.variable;
  r.time = cmd.timeGiven ? options.volume.time : 0.0;
  r.transfer = options.volume.transfer;
  if (!cmd.distancesKm.empty()) r.distancesKm = cmd.distancesKm;
  if (!cmd.exaggerations.empty()) r.exaggeration = cmd.exaggerations.front();
  if (cmd.quick) {
    r.pixelErrors = {1.0};
    r.supersample = 2;
  }
  r.frames = cmd.frames > 0 ? cmd.frames : cmd.quick ? 3 : 10;
  r.widthPx = options.widthPx;
  r.heightPx = options.heightPx;
  r.verticalFovRadians = geo::radians(kFovYDegrees);
  r.limits = levelLimits(options.levelBudgetBytes, volume::kPictureBytesPerPoint);
  auto headless = startHeadless(options, options.widthPx, options.heightPx, "--size");
  if (!headless) return headless.error();
  const auto start = std::chrono::steady_clock::now();
  auto rows = bench::runScale(*headless->renderer, r,
                              [](std::size_t row, std::size_t total, const bench::ScaleRow& w) {
                                std::fprintf(stderr, "bench [%zu/%zu] scale %zux%zux%zu: %s, %g px, %s\n",
                                             row, total, w.nx, w.ny, w.nz, w.view.c_str(),
                                             w.pixelError, w.drawing.c_str());
                              });
  if (!rows) return asFailure(rows.error());
  const std::filesystem::path out(cmd.out);
  const std::string renderer = headless->device().info().renderer;
  for (const auto& [name, text] :
       {std::pair<const char*, std::string>{"scale.csv", bench::scaleCsv(rows.value())},
        {"scale.md", bench::scaleMarkdown(rows.value(), renderer)}})
    if (auto s = io::writeFileAtomic(out / name, text); !s) return asFailure(s.error());
  std::printf("%s (%zu rows in %.0f s)\n", (out / "scale.csv").string().c_str(), rows->size(),
              std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count());
  return Ok{};
}

Status runBench(const BenchCommand& cmd) {
  ViewOptionsText text;
  text.data = cmd.data;
  text.size = cmd.size;
  text.layers = "volume";
  text.volume = cmd.volume;
  auto options = validate(text);
  if (!options) return asUsage(options.error());
  // The benchmark measures the grid it is given: the file's level, unless --level says
  // another (a level chosen by the view would change what each row measures).
  if (!options->volume.level) options->volume.level = 0;
  options->levelByView = false;  // every workload's camera sees the whole grid it was given
  // The workloads keep the range they were measured with since the first session: the step's
  // whole valid range, not the viewer's percentile default (docs/BENCHMARKS.md).
  options->volume.transfer.defaultRange = volume::TransferRequest::Default::WholeRange;
  if (cmd.suite == "interactive") return runInteractiveBench(cmd);
  if (!cmd.rawFolder.empty() || !cmd.netcdfFile.empty()) {
    return makeUsageError(std::string(cmd.rawFolder.empty() ? "--netcdf" : "--raw") +
                            ": only for --suite interactive");
  }
  if (cmd.suite != "scale" &&
      std::find(bench::kSuites.begin(), bench::kSuites.end(), cmd.suite) == bench::kSuites.end()) {
    return makeUsageError("--suite '" + cmd.suite +
                            "': expected fig13, explore, stability, iso, all, scale or interactive");
  }
  if (cmd.suite != "scale" && !cmd.scaleData.empty())
    return makeUsageError("--scale-data: only for --suite scale");
  const auto only = parseLabels(cmd.only);
  if (!only) return asUsage(only.error());
  std::error_code ec;
  const bool existed = std::filesystem::exists(cmd.out, ec);
  std::filesystem::create_directories(cmd.out, ec);
  // A failed run leaves no folder it made: removed (when still empty) unless the run succeeds.
  struct MadeFolder {
    std::filesystem::path path;
    bool remove;
    ~MadeFolder() {
      std::error_code e;
      if (remove) std::filesystem::remove(path, e);  // removes an empty folder only
    }
  } made{cmd.out, !existed};
  if (ec || !std::filesystem::is_directory(cmd.out)) {
    return makeError(fmt::format("--out {}: cannot create folder", cmd.out));
  }
  if (auto s = checkWritable(cmd.out); !s) return s;
  if (cmd.suite == "scale") {
    const Status s = runScaleBench(cmd, *options);
    if (s) made.remove = false;
    return s;
  }
  if (auto s = openData(text.globe, *options); !s) return s.error();
  auto headless = startHeadless(*options, options->widthPx, options->heightPx, "--size");
  if (!headless) return headless.error();
  gl::Device& device = headless->device();
  if (!options->loaded) return makeError("bench: no volume was loaded");
  const auto field = std::make_shared<const volume::LoadedVolume>(std::move(*options->loaded));
  options->loaded.reset();
  bench::WorkloadFilter filter{cmd.workloads, {}};
  auto protocol = bench::buildProtocol(protocolRequest(cmd, only.value(), *options), field,
                                       options->volume, filter);
  if (!protocol) return protocol.error();
  if (auto s = filter.check(cmd.suite); !s) return s;
  const auto start = std::chrono::steady_clock::now();
  auto results = bench::run(
      device, *headless->renderer, protocol.value(),
      [](std::size_t view, std::size_t views, const bench::Workload& w, const bench::View& v) {
        std::fprintf(stderr, "bench [%zu/%zu] %s: %s, k=%g\n", view, views, w.name.c_str(),
                     v.name.c_str(), v.exaggeration);
      });
  if (!results) return asFailure(results.error());
  const std::filesystem::path out(cmd.out);
  if (auto s = writeReport(out, results.value()); !s) return asFailure(s.error());
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  made.remove = false;
  std::printf("%s (%zu measurements in %.0f s)\n", (out / "results.csv").string().c_str(),
              results->rows.size(), seconds);
  return Ok{};
}

CLI::App* addBench(CLI::App& app, BenchCommand& cmd) {
  cmd.volume.time = 24.0;  // the mature storm
  CLI::App* benchCmd = app.add_subcommand(
      "bench",
      "Speed against error: the paper's Fig. 13 views and the views users fly, every method "
      "side by side");
  addDataArgument(*benchCmd, cmd.data, false);
  benchCmd->add_option("--out", cmd.out, "Output folder (results.csv, summary.md, plots)")
      ->required();
  benchCmd->add_flag("--quick", cmd.quick, "A small subset in seconds (for CI)");
  benchCmd
      ->add_option("--suite", cmd.suite,
                   "fig13 (the paper's views), explore (oblique, inside and grazing views with "
                   "sharp transfer functions), stability (k = 1 .. 1000 at the equator, the "
                   "poles, grazing and inside; --quick: k = 200), iso (isosurfaces alone and with the "
                   "volume at the exploration views), all (--quick: fig13, explore and iso), "
                   "scale (one view at three distances over the grids of --scale-data, each as "
                   "render draws it at 0.5, 1, 2 and 4 px; not in all), or "
                   "interactive (the viewer's window: frame times moving and still, playback, "
                   "memory; needs a display; not in all)")
      ->capture_default_str();
  benchCmd->add_option("--raw", cmd.rawFolder,
                       "The interactive suite's raw Isabel folder to play (default: 12 steps of "
                       "QCLOUD made in --out and removed after)");
  benchCmd->add_option("--netcdf", cmd.netcdfFile,
                       "The interactive suite's NetCDF file to play, with QCLOUD (default: the raw "
                       "folder's steps written deflated by make-isabel --format nc, removed after)");
  benchCmd->add_option("--frames", cmd.frames, "Measured frames per view (default 10, --quick 3)")
      ->check(within(bench::kMeasuredFramesLimits));
  benchCmd->add_option("--size", cmd.size, "Image size WxH")->capture_default_str();
  benchCmd
      ->add_option("--only", cmd.only,
                   "Run only these configurations, comma-separated labels as in summary.md "
                   "(e.g. paper/128,adaptive/0.5)")
      ->delimiter(',');
  benchCmd
      ->add_option("--workloads", cmd.workloads,
                   "Run only these workloads, comma-separated names as in summary.md (e.g. "
                   "explore-storm-default)")
      ->delimiter(',');
  benchCmd
      ->add_option("--distances", cmd.distancesKm,
                   "Only these camera distances of the fig13 views, km (default: 13 from 17832 to "
                   "2000)")
      ->delimiter(',')
      ->check(within(bench::kDistanceKmLimits));
  benchCmd
      ->add_option("--vscales", cmd.exaggerations,
                   "Only these vertical exaggerations (default: fig13 1,5,10,15,20,25; explore "
                   "1,5,20)")
      ->delimiter(',')
      ->check(exaggerationCheck());
  addVariableOption(*benchCmd, cmd.volume.variable);
  addTimeOption(*benchCmd, cmd.volume.time, cmd.volume.date)->each([&cmd](const std::string&) {
    cmd.timeGiven = true;
  });
  benchCmd
      ->add_option("--scale-data", cmd.scaleData,
                   "The scale suite's grids, comma-separated DATA (files as render takes them), "
                   "smallest first; the views are on the first one's centre (default step: 0)")
      ->delimiter(',');
  benchCmd
      ->add_option("--scale-drawings", cmd.scaleDrawings,
                   "How the scale suite draws each picture, a row each: levels (one level over "
                   "the part in view, render's default), bricks (render --level bricks) and/or "
                   "bricks-pixels (--brick-rule pixels)")
      ->delimiter(',')
      ->capture_default_str();
  addGridOption(*benchCmd, cmd.volume.grid);
  benchCmd->add_option("--tf", cmd.volume.transfer,
                       transferHelp("Transfer function", "default by variable"));

  return benchCmd;
}

}  // namespace

std::unique_ptr<Command> makeBenchCommand() { return commandOf<BenchCommand>(addBench, runBench); }

}  // namespace atmo::app
