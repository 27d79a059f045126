// atmoglobe: command line entry. `atmoglobe [view] [DATA]`, `atmoglobe render [DATA] --out F`.
#include <spdlog/sinks/stdout_color_sinks.h>
#include <spdlog/spdlog.h>
#include <CLI/CLI.hpp>
#include <cctype>
#include <cstdio>
#include <fmt/format.h>
#include <regex>
#include <filesystem>
#include <exception>
#include <new>
#include <string>
#include <vector>

#include "atmoglobe/core/large_buffer.hpp"
#include "atmoglobe/data/netcdf_lock.hpp"
#include "atmoglobe/io/interrupt.hpp"
#include "commands/commands.hpp"
#include "cli/view_state.hpp"

namespace atmo::app {

void printError(const std::string& command, const std::string& message) {
  std::fprintf(stderr, "atmoglobe %s: error: %s\n", command.c_str(), message.c_str());
}

// Each subcommand's options, registered on @p app into the command's struct; the subcommand.
CLI::App* addViewCommand(CLI::App& app, ViewCommand& view) {
  CLI::App* viewCmd = app.add_subcommand("view", "Open the interactive viewer window (default)");
  viewCmd->fallthrough();  // --log-level may follow the subcommand
  addViewOptions(*viewCmd, view.view, "1280x720");
  auto* framesOpt =
      viewCmd->add_option("--frames", view.frames, "Render this many frames, then exit")
          ->check(CLI::Range(1, 1000000));
  viewCmd
      ->add_option("--screenshot", view.screenshotPath,
                   "After the last frame, save the window (with its panel) as this PNG")
      ->needs(framesOpt);
  viewCmd->add_flag("--play", view.play, "Start playing the time steps");
  viewCmd->add_option("--play-speed", view.playSpeed, "Playback speed, steps per second (as the panel's Speed)")
      ->check(CLI::Range(0.1, 12.0));
  viewCmd
      ->add_option("--memory-budget", view.memoryBudgetGb,
                   "Memory the viewer may use, GB, for the whole process (default 1.5, or a "
                   "quarter of this machine's memory if less): steps are read ahead within it")
      ->check(CLI::Range(0.05, 65536.0));
  viewCmd->add_option("--path", view.pathFile,
                      "A camera path file to load into the panel's Path section (docs/RECORDING.md)");
  viewCmd->add_flag("--play-path", view.playPath,
                    "Play the --path from its start (with --frames: one film frame per window "
                    "frame, as record draws them)");
  viewCmd->add_option("--save-state", view.saveStatePath,
                      "When the window closes, save the view state (camera, time, transfer "
                      "function, ...) to this JSON file for view/render --state");

  return viewCmd;
}

CLI::App* addRenderCommand(CLI::App& app, RenderCommand& render) {
  CLI::App* renderCmd = app.add_subcommand("render", "Draw one picture headless (EGL) to a PNG");
  renderCmd->fallthrough();
  addViewOptions(*renderCmd, render.view, "1280x720");
  renderCmd->add_option("--out", render.outPath, "Output PNG file")->required();
  renderCmd
      ->add_option("--renderer", render.renderer,
                   "gpu, or reference (CPU double precision, comparison scene only)")
      ->capture_default_str();
  renderCmd
      ->add_option("--reference-step", render.referenceStep,
                   "Step of the reference renderer in voxels (1/64 .. 1/8)")
      ->check(CLI::Range(1.0 / 64.0, 0.125))
      ->capture_default_str();
  renderCmd->add_option("--compare", render.comparePath,
                        "Report RMSE, max error and PSNR (8-bit units) against this PNG");

  return renderCmd;
}

CLI::App* addInfoCommand(CLI::App& app, InfoCommand& info) {
  CLI::App* infoCmd = app.add_subcommand("info", "Summarise a dataset (axes, extent, variables)");
  infoCmd->fallthrough();
  infoCmd->add_option("DATA", info.data, "NetCDF file, folder of Isabel files, or synthetic:isabel")
      ->required();
  infoCmd->add_option("--var", info.variable, "Only this variable");
  infoCmd->add_option("--grid", info.grid,
                      "Grid of synthetic:isabel, NXxNYxNZ (default 500x500x100)");
  infoCmd->add_flag("--json", info.json, "One JSON object on stdout");

  return infoCmd;
}

CLI::App* addProbeCommand(CLI::App& app, ProbeCommand& probe) {
  CLI::App* probeCmd = app.add_subcommand(
      "probe", "A variable's value at points, sampled exactly as the renderers sample it");
  probeCmd->fallthrough();
  probeCmd->add_option("DATA", probe.data, "NetCDF file, folder of Isabel files, or synthetic:isabel")
      ->required();
  probeCmd->add_option("--var", probe.variable, "Variable")->capture_default_str();
  probeCmd->add_option("--time", probe.time, "Time step, 0-based (fractions blend two steps)")
      ->capture_default_str();
  probeCmd->add_option("--at", probe.at, "A point LON,LAT,ALT_M (degrees, metres above sea level); repeatable");
  probeCmd->add_option("--points", probe.points, "A CSV file of points, one LON,LAT,ALT_M per line");
  probeCmd->add_option("--grid", probe.grid, "Grid of synthetic:isabel, NXxNYxNZ");
  probeCmd->add_flag("--json", probe.json, "One JSON object on stdout");
  return probeCmd;
}

CLI::App* addRecordCommand(CLI::App& app, RecordCommand& record) {
  CLI::App* c = app.add_subcommand(
      "record", "A camera path's frames, headless (EGL): resumable, deterministic, split by "
                "--frames or --shard");
  c->fallthrough();
  c->add_option("PATH", record.path, "The camera path file (docs/RECORDING.md)");
  addViewOptions(*c, record.view, "1280x720");
  c->add_option("--out", record.out,
                "DIR: the folder for frame_NNNNNN.png and the manifest; FILE.mp4: the film "
                "(H.264, through ffmpeg)");
  c->add_option("--encode", record.encode,
                "DIR: join the frames of a finished folder (shards included) into --out FILE.mp4");
  c->add_option("--crf", record.crf, "The MP4's quality, x264's CRF (0 lossless .. 51)")
      ->capture_default_str();
  c->add_option("--supersample", record.supersample,
                "S: render S×S times the pixels and filter down (clean thin lines), 1..4")
      ->capture_default_str();
  c->add_option("--fps", record.fps, "Frames per second (default: the path's)");
  c->add_option("--frames", record.frames, "A:B: only frames A .. B-1 of the film (B may be empty)");
  c->add_option("--shard", record.shard, "K/N: only the K-th (0-based) of N equal shares of the frames");
  c->add_option("--cameras", record.cameras,
                "FILE.csv: every frame's camera (lon, lat, height, heading, pitch, roll, data time, k)");
  return c;
}

CLI::App* addSectionCommand(CLI::App& app, SectionCommand& section) {
  CLI::App* c = app.add_subcommand(
      "section", "A vertical section along great-circle segments, exported as a picture "
                 "(distance against altitude, axes, colour bar), CSV and NetCDF");
  c->fallthrough();
  c->add_option("DATA", section.data, "NetCDF file, folder of Isabel files, or synthetic:isabel")
      ->required();
  c->add_option("--var", section.variable, "Variable")->capture_default_str();
  c->add_option("--time", section.time, "Time step, 0-based (fractions blend two steps)")
      ->capture_default_str();
  c->add_option("--points", section.points,
                fmt::format("The path: \"LON,LAT;LON,LAT;...\" (2 to {} points, degrees)",
                            atmo::volume::kMaxSectionPoints))
      ->required();
  c->add_option("--out", section.out,
                "FILE.png (the picture), FILE.csv (distance_km,lon_deg,lat_deg,alt_m,VALUE per "
                "sample and level) or FILE.nc; repeatable, one of each kind")
      ->required();
  c->add_option("--size", section.size, "The picture's WxH in pixels")->capture_default_str();
  c->add_option("--tf", section.tf, "The picture's colours: a preset or FILE.json (default viridis)");
  c->add_option("--range", section.range, "MIN,MAX of the colours (default: the step's valid range)");
  c->add_option("--grid", section.grid, "Grid of synthetic:isabel, NXxNYxNZ");
  return c;
}

CLI::App* addMakeIsabelCommand(CLI::App& app, MakeIsabelCommand& make) {
  CLI::App* makeCmd = app.add_subcommand(
      "make-isabel", "Write the synthetic hurricane to disk (Isabel raw format)");
  makeCmd->fallthrough();
  makeCmd->add_option("--out", make.out, "Output folder (created if missing)")->required();
  makeCmd->add_option("--format", make.format, "raw (Isabel's VARfNN.bin) or nc")
      ->check(CLI::IsMember({"raw", "nc"}))
      ->capture_default_str();
  makeCmd->add_option("--steps", make.steps, "Hours A-B, 1-based (default 1-48)");
  makeCmd->add_option("--vars", make.vars, "Comma-separated variables (default all)");
  makeCmd->add_option("--grid", make.grid, "Grid NXxNYxNZ (default 500x500x100)");

  return makeCmd;
}

CLI::App* addBenchCommand(CLI::App& app, BenchCommand& bench) {
  bench.volume.time = 24.0;  // the mature storm
  CLI::App* benchCmd = app.add_subcommand(
      "bench",
      "Speed against error: the paper's Fig. 13 views and the views users fly, every method "
      "side by side");
  benchCmd->fallthrough();
  benchCmd->add_option("DATA", bench.data, "Dataset (default synthetic:isabel)");
  benchCmd->add_option("--out", bench.out, "Output folder (results.csv, summary.md, plots)")
      ->required();
  benchCmd->add_flag("--quick", bench.quick, "A small subset in seconds (for CI)");
  benchCmd
      ->add_option("--suite", bench.suite,
                   "fig13 (the paper's views), explore (oblique, inside and grazing views with "
                   "sharp transfer functions), stability (k = 1 .. 1000 at the equator, the "
                   "poles, grazing and inside; --quick: k = 200), iso (isosurfaces alone and with the "
                   "volume at the exploration views), all (--quick: fig13, explore and iso), or "
                   "interactive (the viewer's window: frame times moving and still, playback, "
                   "memory; needs a display; not in all)")
      ->capture_default_str();
  benchCmd->add_option("--raw", bench.rawFolder,
                       "The interactive suite's raw Isabel folder to play (default: 12 steps of "
                       "QCLOUD made in --out and removed after)");
  benchCmd->add_option("--netcdf", bench.netcdfFile,
                       "The interactive suite's NetCDF file to play, with QCLOUD (default: the raw "
                       "folder's steps written deflated by make-isabel --format nc, removed after)");
  benchCmd->add_option("--frames", bench.frames, "Measured frames per view (default 10, --quick 3)")
      ->check(CLI::Range(1, 1000));
  benchCmd->add_option("--size", bench.size, "Image size WxH")->capture_default_str();
  benchCmd
      ->add_option("--only", bench.only,
                   "Run only these configurations, comma-separated labels as in summary.md "
                   "(e.g. paper/128,adaptive/0.5)")
      ->delimiter(',');
  benchCmd
      ->add_option("--workloads", bench.workloads,
                   "Run only these workloads, comma-separated names as in summary.md (e.g. "
                   "explore-storm-default)")
      ->delimiter(',');
  benchCmd
      ->add_option("--distances", bench.distancesKm,
                   "Only these camera distances of the fig13 views, km (default: 13 from 17832 to "
                   "2000)")
      ->delimiter(',')
      ->check(CLI::Range(10.0, 100000.0));
  benchCmd
      ->add_option("--vscales", bench.exaggerations,
                   "Only these vertical exaggerations (default: fig13 1,5,10,15,20,25; explore "
                   "1,5,20)")
      ->delimiter(',')
      ->check(CLI::Range(0.01, 1000.0));
  benchCmd->add_option("--var", bench.volume.variable, "Variable")->capture_default_str();
  benchCmd->add_option("--time", bench.volume.time, "Time step")->capture_default_str();
  benchCmd->add_option("--grid", bench.volume.grid, "Grid of synthetic:isabel, NXxNYxNZ");
  benchCmd->add_option("--tf", bench.volume.transfer, "Transfer function preset or JSON file");

  return benchCmd;
}

// An option's value that is another option ("--camera --out x.png": the camera's value is
// missing) is refused as such, instead of being taken as the value and the option after it
// reported missing. Negative numbers ("-74.5") start with one dash and pass.
void refuseOptionsAsValues(CLI::App& command) {
  static const CLI::Validator notAnOption(
      [](std::string& value) -> std::string {
        if (value.size() > 2 && value.starts_with("--") && std::isalpha(static_cast<unsigned char>(value[2])))
          return "'" + value + "': expected a value, not an option (the value is missing)";
        return {};
      },
      "", "not an option");
  for (CLI::Option* o : command.get_options())
    if (o->get_type_size() > 0 && !o->get_positional()) o->check(notAnOption);
}

// CLI11's wording in the project's: "Could not convert: --vscale = --out" becomes
// "--vscale '--out': expected a number" (the option's value was another option), "--out: At
// Most 1 required but received 2" becomes "--out: given 2 times; expected it once".
std::string parseErrorText(const CLI::ParseError& e) {
  static const std::regex convert(R"(^Could not convert: (\S+) = (.*)$)");
  std::smatch m;
  const std::string what = e.what();
  if (std::regex_match(what, m, convert))
    return fmt::format("{} '{}': expected a number{}", m[1].str(), m[2].str(),
                       m[2].str().starts_with("-") ? " (the value is missing)" : "");
  // A validator's "--camera: '--out': expected ..." as "--camera '--out': expected ...".
  static const std::regex validated(R"(^(--\S+): ('[^']*': .*)$)");
  if (std::regex_match(what, m, validated)) return m[1].str() + " " + m[2].str();
  // "--out: At Most 1 required but received 2": an option given twice.
  static const std::regex repeated(R"(^(--\S+): At Most 1 required but received (\d+).*$)");
  if (std::regex_match(what, m, repeated))
    return fmt::format("{}: given {} times; expected it once", m[1].str(), m[2].str());
  return what;
}

}  // namespace atmo::app

int main(int argc, char** argv) {
  using namespace atmo::app;
  atmo::tuneAllocatorForStreaming();  // before anything large is allocated
  // Logs go to stderr so stdout carries only results (written file paths, reports).
  spdlog::set_default_logger(spdlog::stderr_color_mt("atmoglobe"));
  spdlog::set_pattern("[%l] %v");
  atmo::data::prepareNetcdfProcess();
  // Interrupted, a command leaves no temporary file behind (atmoglobe/io/interrupt.hpp).
  atmo::io::installInterruptCleanup();

  // `atmoglobe [DATA] [options]` means `atmoglobe view ...`.
  std::vector<std::string> args(argv + 1, argv + argc);
  const std::vector<std::string> commands = {"view",        "render", "info",
                                             "make-isabel", "bench",  "probe", "section", "record"};
  const bool topLevel =
      !args.empty() && (args[0] == "--help" || args[0] == "-h" || args[0] == "--version");
  const bool isCommand =
      !args.empty() && std::find(commands.begin(), commands.end(), args[0]) != commands.end();
  // A bare word that is no command and no file ("rendr") is a mistyped command, not DATA.
  if (!topLevel && !isCommand && !args.empty() && !args[0].starts_with("-") &&
      args[0].find_first_of("/.:") == std::string::npos) {
    std::error_code ec;
    if (!std::filesystem::exists(args[0], ec)) {
      std::fprintf(stderr,
                   "atmoglobe: error: unknown command '%s' (expected view, render, info, "
                   "make-isabel, bench, probe, section or record; or DATA: a file, a folder or synthetic:isabel)\n",
                   args[0].c_str());
      return kExitUsage;
    }
  }
  if (!topLevel && !isCommand) args.insert(args.begin(), "view");

  CLI::App app{"atmoglobe: 3D atmospheric data on a virtual globe (spherical volume textures)"};
  app.set_version_flag("--version", "atmoglobe 0.1.0");
  app.require_subcommand(1);
  std::string logLevel = "info";
  app.add_option("--log-level", logLevel, "trace, debug, info, warn, error or off")
      ->check(CLI::IsMember({"trace", "debug", "info", "warn", "error", "off"}));

  ViewCommand view;
  RenderCommand render;
  InfoCommand info;
  MakeIsabelCommand make;
  BenchCommand bench;
  ProbeCommand probe;
  SectionCommand section;
  RecordCommand record;
  CLI::App* viewCmd = addViewCommand(app, view);
  CLI::App* renderCmd = addRenderCommand(app, render);
  CLI::App* infoCmd = addInfoCommand(app, info);
  CLI::App* makeCmd = addMakeIsabelCommand(app, make);
  CLI::App* benchCmd = addBenchCommand(app, bench);
  CLI::App* probeCmd = addProbeCommand(app, probe);
  CLI::App* sectionCmd = addSectionCommand(app, section);
  CLI::App* recordCmd = addRecordCommand(app, record);

  for (CLI::App* c : {viewCmd, renderCmd, infoCmd, makeCmd, benchCmd, probeCmd, sectionCmd, recordCmd})
    refuseOptionsAsValues(*c);

  std::vector<const char*> cargs{argv[0]};
  for (const auto& a : args) cargs.push_back(a.c_str());
  try {
    app.parse(int(cargs.size()), cargs.data());
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForVersion& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    std::string name;
    for (const CLI::App* c : {viewCmd, renderCmd, infoCmd, makeCmd, benchCmd, probeCmd, sectionCmd, recordCmd})
      if (c->parsed()) name = c->get_name();
    std::fprintf(stderr, "atmoglobe%s%s: error: %s (see --help)\n", name.empty() ? "" : " ",
                 name.c_str(), parseErrorText(e).c_str());
    return kExitUsage;
  }
  spdlog::set_level(spdlog::level::from_str(logLevel));
  make.varsGiven = makeCmd->count("--vars") > 0;
  record.sizeGiven = recordCmd->count("--size") > 0;

  // A state file fills the options not given on the command line.
  for (auto [command, text] : {std::pair{renderCmd, &render.view}, std::pair{viewCmd, &view.view}}) {
    if (!command->parsed() || text->statePath.empty()) continue;
    auto state = loadState(text->statePath);
    if (!state) {
      printError(command->get_name(), state.error().message);
      return kExitFailure;
    }
    applyState(state.value(), *command, *text);
  }

  // The last line of defence: whatever a command did not foresee (memory that ran out, a
  // library's exception) ends as one line and exit 1, never as an abort.
  const std::string name =
      renderCmd->parsed() ? "render" : infoCmd->parsed() ? "info"
      : makeCmd->parsed() ? "make-isabel" : benchCmd->parsed() ? "bench"
      : probeCmd->parsed() ? "probe" : sectionCmd->parsed() ? "section"
      : recordCmd->parsed() ? "record" : "view";
  try {
    if (renderCmd->parsed()) return runRender(render);
    if (infoCmd->parsed()) return runInfo(info);
    if (makeCmd->parsed()) return runMakeIsabel(make);
    if (benchCmd->parsed()) return runBench(bench);
    if (probeCmd->parsed()) return runProbe(probe);
    if (sectionCmd->parsed()) return runSection(section);
    if (recordCmd->parsed()) return runRecord(record);
    return runView(view);
  } catch (const std::bad_alloc&) {
    printError(name, "out of memory (the data, grid or picture asked for more than this machine "
                     "could allocate)");
  } catch (const std::exception& e) {
    printError(name, std::string("unexpected failure: ") + e.what());
  }
  return kExitFailure;
}
