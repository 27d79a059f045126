// atmoglobe bench: the paper's performance experiment (its Fig. 13) with the error axis it
// lacks. The protocol, the run and the report live in engine/bench; this command chooses what
// to run, prints progress, and writes the files.
#include <fmt/format.h>
#include <spawn.h>
#include <spdlog/spdlog.h>
#include <sys/wait.h>

#include <chrono>
#include <cstdio>
#include <algorithm>
#include <filesystem>
#include <memory>

#include "atmoglobe/bench/report.hpp"
#include "atmoglobe/bench/runner.hpp"
#include "atmoglobe/gl/headless_context.hpp"
#include "atmoglobe/io/atomic_file.hpp"
#include "cli/command_line.hpp"
#include "cli/options.hpp"
#include "cli/report.hpp"
#include "commands/bench.hpp"
#include "commands/commands.hpp"
#include "commands/headless.hpp"

extern char** environ;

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

// The configurations of a suite: --only's (@p only, parsed once), or the suite's own.
std::vector<bench::Configuration> configurationsFor(const std::vector<bench::Configuration>& only,
                                                    const std::vector<std::string>& own) {
  return only.empty() ? parseLabels(own).value() : only;  // the suites' own labels parse
}

// The real file of the exploration suite (Debian's libncarg-data): ECHAM5 temperature on a
// global Gaussian grid, 192 × 96 × 17 pressure levels.
constexpr const char* kEchamFile = "/usr/share/ncarg/data/nug/rectilinear_grid_3D.nc";

// A field of the exploration suite besides DATA.
struct ExtraField {
  std::string tag, spec;
  volume::VolumeRequest request;
};

// The real WRF run of the exploration suite: Hurricane Katrina's moving Mercator nest, cloud
// water at its last step (the eyewall, cut by the file's corner; docs/DATA.md).
constexpr const char* kKatrinaFile = ATMO_WRF_SAMPLE;
constexpr double kKatrinaStep = 3.0;

// With the default DATA, exploration also runs on the storm with grid-scale detail, on the
// ECHAM5 file (where it is installed) and on the Katrina WRF file (in the source tree); with
// another DATA, on that alone.
std::vector<ExtraField> extraFields(const ViewOptions& options, bool quick) {
  std::vector<ExtraField> out;
  if (quick || options.dataSpec != "synthetic:isabel") return out;
  out.push_back({"detail", "synthetic:isabel:detail", options.volume});
  std::error_code ec;
  if (std::filesystem::is_regular_file(kEchamFile, ec)) {
    volume::VolumeRequest t;
    t.variable = "t";
    out.push_back({"echam5", kEchamFile, t});
  } else {
    spdlog::warn("bench: {} is not installed (Debian package libncarg-data); exploration runs "
                 "without the real global field",
                 kEchamFile);
  }
  if (std::filesystem::is_regular_file(kKatrinaFile, ec)) {
    volume::VolumeRequest q;
    q.variable = "QCLOUD";
    q.time = kKatrinaStep;
    out.push_back({"katrina", kKatrinaFile, q});
  } else {
    spdlog::warn("bench: {} is missing (the source tree's tests/data/wrf); exploration runs "
                 "without the real WRF field",
                 kKatrinaFile);
  }
  return out;
}

// The exploration views of a field at --vscales (or the suite's own k).
std::vector<bench::View> explorationViewsFor(const BenchCommand& cmd,
                                             const volume::VolumePlacement& placement) {
  return bench::explorationViews(
      placement,
      cmd.exaggerations.empty() ? bench::explorationExaggerations(cmd.quick) : cmd.exaggerations,
      cmd.quick);
}

// --workloads: which of the suite's workloads to build. Every name the suite offers is
// recorded, built or not, so that an unknown name is answered with the whole list; a field
// none of whose workloads is asked for is not loaded.
struct WorkloadFilter {
  std::vector<std::string> asked;    // empty: all
  std::vector<std::string> offered;  // in the suite's order

  bool wants(const std::string& name) const {
    return asked.empty() || std::find(asked.begin(), asked.end(), name) != asked.end();
  }
  // Records @p name as offered; true if it is to be built.
  bool offer(const std::string& name) {
    offered.push_back(name);
    return wants(name);
  }
};

std::string explorationName(const std::string& tag, const std::string& transfer) {
  return "explore-" + tag + "-" + transfer;
}

std::vector<std::string> explorationTransfers(const BenchCommand& cmd) {
  // Quick: the sharp transfer function alone, where methods differ.
  return cmd.quick ? std::vector<std::string>{"sharp"} : bench::kExplorationTransfers;
}

// The exploration suite's workloads on one field: one per transfer function.
Status addExploration(const BenchCommand& cmd, const std::string& tag, const std::string& name,
                      std::shared_ptr<const volume::LoadedVolume> field,
                      const std::vector<bench::Configuration>& configs, WorkloadFilter& filter,
                      bench::Protocol& p) {
  const auto views = explorationViewsFor(cmd, field->placement);
  for (const std::string& tf : explorationTransfers(cmd)) {
    if (!filter.offer(explorationName(tag, tf))) continue;
    auto transfer = bench::workloadTransfer(tf, field->transfer);
    if (!transfer) return transfer.error();
    p.workloads.push_back(
        {explorationName(tag, tf), "explore", name, field, tf, transfer.value(), views, configs});
  }
  return Ok{};
}

// The stability suite's fields (tests/volume/test_stability.cpp draws the same): the ECHAM5
// file closed to its poles with its own transfer function; a coarse global synthetic field
// whose edge rows lie on the poles, and the storm's cloud placed as a cap over the north pole
// (its columns wrap round the pole), both with the strong transfer function.
struct StabilityField {
  std::string tag, spec, grid, variable, transfer;
  std::optional<geo::GeoExtent> extent;
};

Status addStability(const BenchCommand& cmd, const std::vector<bench::Configuration>& only,
                    WorkloadFilter& filter, bench::Protocol& p) {
  const auto configs = configurationsFor(only, {"adaptive/0.5", "paper/128"});
  std::vector<StabilityField> fields = {
      {"global", "synthetic:isabel", "72x36x12", "QVAPOR", "strong",
       geo::GeoExtent::fromDegrees(-180, -90, 180, 90).value()},
      {"storm-over-pole", "synthetic:isabel", "96x96x32", "QCLOUD", "strong",
       geo::GeoExtent::fromDegrees(-180, 72, 180, 90).value()}};
  std::error_code ec;
  if (std::filesystem::is_regular_file(kEchamFile, ec))
    fields.insert(fields.begin(), {"echam5", kEchamFile, "", "t", "default", std::nullopt});
  else
    spdlog::warn("bench: {} is not installed (Debian package libncarg-data); the stability "
                 "suite runs without the real global field",
                 kEchamFile);
  const std::vector<double> ks = !cmd.exaggerations.empty() ? cmd.exaggerations
                                 : cmd.quick                 ? std::vector<double>{200.0}
                                                             : bench::stabilityExaggerations();
  for (const StabilityField& f : fields) {
    if (!filter.offer("stability-" + f.tag)) continue;
    data::OpenOptions open;
    if (!f.grid.empty()) open.syntheticGrid = data::GridSize::parse(f.grid).value();
    auto dataset = data::openDataset(f.spec, open);
    if (!dataset) return dataset.error();
    std::shared_ptr<const data::Dataset> shared(std::move(dataset.value()));
    volume::VolumeRequest request;
    request.variable = f.variable;
    request.time = f.spec == kEchamFile ? 0.0 : 23.0;
    request.extent = f.extent;
    auto loaded = volume::loadVolume(shared, request);
    if (!loaded) return loaded.error();
    const auto field = std::make_shared<const volume::LoadedVolume>(std::move(*loaded));
    auto transfer = bench::workloadTransfer(f.transfer, field->transfer);
    if (!transfer) return transfer.error();
    bench::Workload w{"stability-" + f.tag,
                      "stability",
                      fmt::format("{}{} {} {}", f.spec, f.grid.empty() ? "" : " " + f.grid,
                                  field->variable, field->timeLabel),
                      field,
                      f.transfer,
                      transfer.value(),
                      bench::stabilityViews(field->placement, ks),
                      configs};
    // Long grazing paths through coarse cells: the default 1/8-voxel reference is not
    // converged there (tests/volume/test_stability.cpp).
    w.referenceStepVoxels = 1.0 / 32.0;
    p.workloads.push_back(std::move(w));
  }
  return Ok{};
}

// The workloads of --suite on the loaded field (and the exploration's other fields), with
// --quick, --only, --distances, --vscales and --workloads (@p filter) applied.
Result<bench::Protocol> protocolFor(const BenchCommand& cmd,
                                    const std::vector<bench::Configuration>& only,
                                    ViewOptions& options, WorkloadFilter& filter) {
  bench::Protocol p;
  p.frames = cmd.frames > 0 ? cmd.frames : cmd.quick ? 3 : 10;
  p.widthPx = options.widthPx;
  p.heightPx = options.heightPx;
  p.verticalFovRadians = geo::radians(kFovYDegrees);
  p.referenceConvergence = !cmd.quick;
  if (!options.loaded) return makeError("bench: no volume was loaded");
  const auto field = std::make_shared<const volume::LoadedVolume>(std::move(*options.loaded));
  options.loaded.reset();
  const auto nameOf = [](const std::string& spec, const volume::LoadedVolume& v) {
    return fmt::format("{} {} {}", spec, v.variable, v.timeLabel);
  };
  // --quick: the stability suite only when asked for, at k = 200 (where the sparkles were).
  if (cmd.suite == "stability" || (cmd.suite == "all" && !cmd.quick))
    if (auto s = addStability(cmd, only, filter, p); !s) return s.error();
  if (cmd.suite == "stability") return p;
  if ((cmd.suite == "fig13" || cmd.suite == "all") && filter.offer("fig13")) {
    const auto configs = configurationsFor(only, bench::protocolLabels(cmd.quick));
    bench::Workload w{"fig13", "fig13", nameOf(options.dataSpec, *field), field, "default",
                      field->transfer, {}, configs};
    w.views = bench::fig13Views(
        field->placement,
        cmd.distancesKm.empty() ? bench::fig13Distances(cmd.quick) : cmd.distancesKm,
        cmd.exaggerations.empty() ? bench::fig13Exaggerations(cmd.quick) : cmd.exaggerations);
    p.workloads.push_back(std::move(w));
  }
  if (cmd.suite == "fig13") return p;
  // Isosurfaces: the field's surface (--iso's, or bench::workloadIso) at the exploration
  // views, drawn with the volume's own transfer function.
  const std::string isoName =
      "iso-" + std::string(options.dataSpec == "synthetic:isabel" ? "storm" : "data");
  if ((cmd.suite == "iso" || cmd.suite == "all") && filter.offer(isoName)) {
    const auto isoConfigs = configurationsFor(only, bench::isoLabels(cmd.quick));
    bench::Workload w{isoName,
                      "iso",
                      nameOf(options.dataSpec, *field),
                      field,
                      "default",
                      field->transfer,
                      explorationViewsFor(cmd, field->placement),
                      isoConfigs};
    w.iso = field->rayCast.iso.empty() ? bench::workloadIso(field->variable, field->transfer)
                                       : field->rayCast.iso.surfaces;
    p.workloads.push_back(std::move(w));
  }
  if (cmd.suite == "iso") return p;
  const auto configs = configurationsFor(only, bench::explorationLabels(cmd.quick));
  const std::string tag = options.dataSpec == "synthetic:isabel" ? "storm" : "data";
  if (auto s = addExploration(cmd, tag, nameOf(options.dataSpec, *field), field, configs, filter,
                              p);
      !s)
    return s.error();
  for (const ExtraField& extra : extraFields(options, cmd.quick)) {
    const auto transfers = explorationTransfers(cmd);
    if (std::none_of(transfers.begin(), transfers.end(), [&](const std::string& tf) {
          return filter.wants(explorationName(extra.tag, tf));
        })) {
      for (const std::string& tf : transfers) filter.offer(explorationName(extra.tag, tf));
      continue;  // not loaded
    }
    auto dataset = data::openDataset(extra.spec, options.open);
    if (!dataset) return dataset.error();
    std::shared_ptr<const data::Dataset> shared(std::move(dataset.value()));
    auto loaded = volume::loadVolume(shared, extra.request);
    if (!loaded) return loaded.error();
    const auto extraField = std::make_shared<const volume::LoadedVolume>(std::move(*loaded));
    if (auto s = addExploration(cmd, extra.tag, nameOf(extra.spec, *extraField), extraField,
                                configs, filter, p);
        !s)
      return s.error();
  }
  return p;
}

// Runs a program with arguments (no shell) and waits; false when it cannot start or fails.
bool runProgram(std::vector<std::string> args) {
  std::vector<char*> argv;
  for (std::string& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  pid_t pid = 0;
  if (posix_spawnp(&pid, argv[0], nullptr, nullptr, argv.data(), environ) != 0) return false;
  int status = 0;
  return waitpid(pid, &status, 0) == pid && WIFEXITED(status) && WEXITSTATUS(status) == 0;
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
  if (!runProgram({"gnuplot", (out / "plots.gp").string()}))
    spdlog::warn("bench: gnuplot did not run, plots skipped (install the Debian package gnuplot-nox)");
  return Ok{};
}

// Every --workloads name is one the suite offers (a typo is refused with the list).
Status checkWorkloads(const BenchCommand& cmd, const WorkloadFilter& filter) {
  for (const std::string& name : cmd.workloads)
    if (std::find(filter.offered.begin(), filter.offered.end(), name) == filter.offered.end()) {
      std::string names;
      for (const std::string& n : filter.offered) names += (names.empty() ? "" : ", ") + n;
      return makeUsageError("--workloads: no workload '" + name + "' in --suite " + cmd.suite +
                            " (expected one of: " + names + ")");
    }
  return Ok{};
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

Status runBench(const BenchCommand& cmd) {
  ViewOptionsText text;
  text.data = cmd.data;
  text.size = cmd.size;
  text.layers = "volume";
  text.volume = cmd.volume;
  auto options = validate(text);
  if (!options) return asUsage(options.error());
  if (cmd.suite == "interactive") return runInteractiveBench(cmd);
  if (!cmd.rawFolder.empty() || !cmd.netcdfFile.empty()) {
    return makeUsageError(std::string(cmd.rawFolder.empty() ? "--netcdf" : "--raw") +
                            ": only for --suite interactive");
  }
  if (std::find(bench::kSuites.begin(), bench::kSuites.end(), cmd.suite) == bench::kSuites.end()) {
    return makeUsageError("--suite '" + cmd.suite +
                            "': expected fig13, explore, stability, iso, all or interactive");
  }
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
  if (auto s = openData(text.globe, *options); !s) return s.error();
  auto headless = startHeadless(*options, options->widthPx, options->heightPx, "--size");
  if (!headless) return headless.error();
  gl::Device& device = headless->device();
  WorkloadFilter filter{cmd.workloads, {}};
  auto protocol = protocolFor(cmd, only.value(), *options, filter);
  if (!protocol) return protocol.error();
  if (auto s = checkWorkloads(cmd, filter); !s) return s;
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

class Bench final : public Command {
 public:
  CLI::App* add(CLI::App& app) override {
    cmd_.volume.time = 24.0;  // the mature storm
    CLI::App* benchCmd = app.add_subcommand(
        "bench",
        "Speed against error: the paper's Fig. 13 views and the views users fly, every method "
        "side by side");
    benchCmd->fallthrough();
    addDataArgument(*benchCmd, cmd_.data, false);
    benchCmd->add_option("--out", cmd_.out, "Output folder (results.csv, summary.md, plots)")
        ->required();
    benchCmd->add_flag("--quick", cmd_.quick, "A small subset in seconds (for CI)");
    benchCmd
        ->add_option("--suite", cmd_.suite,
                     "fig13 (the paper's views), explore (oblique, inside and grazing views with "
                     "sharp transfer functions), stability (k = 1 .. 1000 at the equator, the "
                     "poles, grazing and inside; --quick: k = 200), iso (isosurfaces alone and with the "
                     "volume at the exploration views), all (--quick: fig13, explore and iso), or "
                     "interactive (the viewer's window: frame times moving and still, playback, "
                     "memory; needs a display; not in all)")
        ->capture_default_str();
    benchCmd->add_option("--raw", cmd_.rawFolder,
                         "The interactive suite's raw Isabel folder to play (default: 12 steps of "
                         "QCLOUD made in --out and removed after)");
    benchCmd->add_option("--netcdf", cmd_.netcdfFile,
                         "The interactive suite's NetCDF file to play, with QCLOUD (default: the raw "
                         "folder's steps written deflated by make-isabel --format nc, removed after)");
    benchCmd->add_option("--frames", cmd_.frames, "Measured frames per view (default 10, --quick 3)")
        ->check(within(bench::kMeasuredFramesLimits));
    benchCmd->add_option("--size", cmd_.size, "Image size WxH")->capture_default_str();
    benchCmd
        ->add_option("--only", cmd_.only,
                     "Run only these configurations, comma-separated labels as in summary.md "
                     "(e.g. paper/128,adaptive/0.5)")
        ->delimiter(',');
    benchCmd
        ->add_option("--workloads", cmd_.workloads,
                     "Run only these workloads, comma-separated names as in summary.md (e.g. "
                     "explore-storm-default)")
        ->delimiter(',');
    benchCmd
        ->add_option("--distances", cmd_.distancesKm,
                     "Only these camera distances of the fig13 views, km (default: 13 from 17832 to "
                     "2000)")
        ->delimiter(',')
        ->check(within(bench::kDistanceKmLimits));
    benchCmd
        ->add_option("--vscales", cmd_.exaggerations,
                     "Only these vertical exaggerations (default: fig13 1,5,10,15,20,25; explore "
                     "1,5,20)")
        ->delimiter(',')
        ->check(exaggerationCheck());
    addVariableOption(*benchCmd, cmd_.volume.variable);
    addTimeOption(*benchCmd, cmd_.volume.time);
    addGridOption(*benchCmd, cmd_.volume.grid);
    benchCmd->add_option("--tf", cmd_.volume.transfer, "Transfer function preset or JSON file");

    return benchCmd;
  }
  Status run([[maybe_unused]] const CLI::App& parsed) override {
    return runBench(cmd_);
  }

 private:
  BenchCommand cmd_;
};

}  // namespace

std::unique_ptr<Command> makeBenchCommand() { return std::make_unique<Bench>(); }

}  // namespace atmo::app
