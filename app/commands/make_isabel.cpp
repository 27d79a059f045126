// atmoglobe make-isabel: the synthetic storm written to disk, as Isabel's raw bricks or one
// deflated NetCDF file, with a progress bar; a failure takes back the folder it made.
#include <fmt/format.h>

#include <cstdio>
#include <filesystem>

#include "atmoglobe/core/parse.hpp"
#include "atmoglobe/data/isabel.hpp"
#include "atmoglobe/data/rotated.hpp"
#include "atmoglobe/geo/grid_rotation.hpp"
#include "cli/command_line.hpp"
#include "cli/options.hpp"
#include "cli/report.hpp"
#include "commands/commands.hpp"
#include "commands/progress.hpp"

namespace atmo::app {

namespace {

struct MakeIsabelCommand {
  std::string out;
  std::string format = "raw";
  std::string steps;
  std::string vars;
  bool varsGiven = false;  // --vars was given (empty is then an error, not "all")
  std::string grid;
  std::string rotatedPole;  // --rotated-pole LON,LAT: CF's grid_north_pole_longitude/latitude
};

// --rotated-pole: the storm on a grid about that pole, centred on its (0, 0) (data/rotated.hpp);
// only NetCDF can say so (CORDEX's layout).
Result<std::shared_ptr<const data::Dataset>> placed(const MakeIsabelCommand& cmd,
                                                   std::shared_ptr<const data::Dataset> d) {
  if (cmd.rotatedPole.empty()) return d;
  if (cmd.format != "nc")
    return makeUsageError("--rotated-pole: only --format nc can describe a rotated grid; "
                          "expected --format nc");
  auto v = parseNumberList("--rotated-pole", cmd.rotatedPole, 2,
                           "LON,LAT of the grid's North Pole in degrees");
  if (!v) return makeUsageError(v.error().message);
  auto turn = geo::GridRotation::fromCf(geo::radians((*v)[0]), geo::radians((*v)[1]));
  if (!turn) return makeUsageError("--rotated-pole " + cmd.rotatedPole + ": " + turn.error().message);
  auto rotated = data::aboutRotatedPole(std::move(d), turn.value());
  if (!rotated) return makeUsageError("--rotated-pole: " + rotated.error().message);
  return std::shared_ptr<const data::Dataset>(std::move(rotated.value()));
}

// --vars: every variable when not given; otherwise each name, checked against the dataset.
Result<std::vector<std::string>> chosenVariables(const MakeIsabelCommand& cmd,
                                                 const data::Dataset& d) {
  std::vector<std::string> vars;
  if (!cmd.varsGiven) {
    for (const auto& v : d.variables()) vars.push_back(v.name);
    return vars;
  }
  for (const std::string& name : splitList(cmd.vars, ',')) {
    if (name.empty())
      return makeUsageError(fmt::format(
          "--vars '{}': an empty name; expected a comma-separated list of variables", cmd.vars));
    if (auto v = d.variable(name); !v) return makeUsageError("--vars: " + v.error().message);
    vars.push_back(name);
  }
  return vars;
}

// The steps written into the folder --out: raw bricks, or isabel.nc; the path written.
Result<std::string> writeSteps(const MakeIsabelCommand& cmd, const data::Dataset& d,
                               const std::vector<std::string>& vars, std::size_t first,
                               std::size_t last) {
  const auto progress = progressBar("make-isabel", vars.size() * (last - first + 1), "steps");
  if (cmd.format == "nc") {
    const std::string file = (std::filesystem::path(cmd.out) / "isabel.nc").string();
    if (auto s = data::isabel::writeNetcdf(d, file, vars, first - 1, last - 1, progress); !s)
      return asFailure(s.error());
    return file;
  }
  if (auto s = data::isabel::writeRaw(d, cmd.out, vars, first - 1, last - 1, progress); !s)
    return asFailure(s.error());
  return cmd.out;
}

Status runMakeIsabel(const MakeIsabelCommand& cmd) {
  auto options = parseOpenOptions(cmd.grid);
  if (!options) return asUsage(options.error());
  auto steps = parseStepSpan(cmd.steps, data::isabel::kSteps);  // 1-based hours of the 48
  if (!steps) return steps.error();
  const auto [first, last] = steps.value();
  auto opened = data::openDataset("synthetic:isabel", options.value());
  if (!opened) return opened.error();
  auto dataset = placed(cmd, std::shared_ptr<const data::Dataset>(std::move(opened.value())));
  if (!dataset) return dataset.error();
  auto vars = chosenVariables(cmd, *dataset.value());
  if (!vars) return vars.error();
  std::error_code ec;
  const bool existed = std::filesystem::exists(cmd.out, ec);
  std::filesystem::create_directories(cmd.out, ec);
  if (ec || !std::filesystem::is_directory(cmd.out))
    return makeError(fmt::format("--out {}: cannot create folder: {}", cmd.out,
                                 ec ? ec.message() : "not a folder"));
  auto written = writeSteps(cmd, *dataset.value(), *vars, first, last);
  if (!written) {
    // A failure takes back the folder it made, when nothing else is in it.
    if (!existed && std::filesystem::is_empty(cmd.out, ec)) std::filesystem::remove(cmd.out, ec);
    return written.error();
  }
  std::printf("%s\n", written->c_str());
  return Ok{};
}

CLI::App* addMakeIsabel(CLI::App& app, MakeIsabelCommand& cmd) {
  CLI::App* makeCmd = app.add_subcommand(
      "make-isabel", "Write the synthetic hurricane to disk (Isabel raw format)");
  makeCmd->add_option("--out", cmd.out, "Output folder (created if missing)")->required();
  makeCmd->add_option("--format", cmd.format, "raw (Isabel's VARfNN.bin) or nc")
      ->check(CLI::IsMember({"raw", "nc"}))
      ->capture_default_str();
  makeCmd->add_option("--steps", cmd.steps, "Hours A-B, 1-based (default 1-48)");
  makeCmd->add_option("--vars", cmd.vars, "Comma-separated variables (default all)");
  addGridOption(*makeCmd, cmd.grid);
  makeCmd->add_option("--rotated-pole", cmd.rotatedPole,
                      "LON,LAT: write the storm on a grid about that pole (CF "
                      "rotated_latitude_longitude, CORDEX's layout; --format nc), centred on "
                      "its (0, 0); e.g. -162,39.25 puts it over Europe");

  return makeCmd;
}

// --vars given (empty is then an error, not every variable), then make-isabel.
Status runMakeIsabelParsed(MakeIsabelCommand& cmd, const CLI::App& parsed) {
  cmd.varsGiven = parsed.count("--vars") > 0;
  return runMakeIsabel(cmd);
}

}  // namespace

std::unique_ptr<Command> makeMakeIsabelCommand() {
  return commandOf<MakeIsabelCommand>(addMakeIsabel, runMakeIsabelParsed);
}

}  // namespace atmo::app
