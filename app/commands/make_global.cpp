// atmoglobe make-global: the synthetic global model (data/global.hpp) written as one chunked,
// deflated netCDF-4 file, a chunk's levels at a time, with a progress bar: data of any size to
// try the levels of detail on (docs/DATA.md).
#include <fmt/format.h>

#include <cstdio>

#include "atmoglobe/core/parse.hpp"
#include "atmoglobe/data/global.hpp"
#include "atmoglobe/data/isabel.hpp"
#include "cli/command_line.hpp"
#include "cli/outputs.hpp"
#include "cli/report.hpp"
#include "commands/commands.hpp"
#include "commands/progress.hpp"

namespace atmo::app {

namespace {

struct MakeGlobalCommand {
  std::string out;
  std::string grid = "1440x720x40";
  std::string steps;
  std::string vars = "QCLOUD";
};

Status runMakeGlobal(const MakeGlobalCommand& cmd) {
  auto grid = data::GridSize::parse(cmd.grid);
  if (!grid) return makeUsageError(grid.error().message);
  auto steps = parseStepSpan(cmd.steps, data::global::kSteps);
  if (!steps) return steps.error();
  if (auto s = checkOutputs({{"--out", cmd.out, ".nc"}}, {}); !s) return asUsage(s.error());
  data::OpenOptions open;
  open.syntheticGrid = grid.value();
  auto dataset = data::openDataset("synthetic:global", open);
  if (!dataset) return dataset.error();
  std::vector<std::string> vars;
  for (const std::string& name : splitList(cmd.vars, ',')) {
    if (auto v = dataset.value()->variable(name); !v || name.empty())
      return makeUsageError(fmt::format("--vars '{}': expected names among QCLOUD, T", cmd.vars));
    vars.push_back(name);
  }
  const auto [first, last] = steps.value();
  // Chunks of 8 levels of 256×256 columns (2 MB as float): a brick's worth of the file a read
  // of a few levels, or of a region, decompresses without the rest.
  data::isabel::NetcdfLayout layout;
  layout.title = "atmoglobe synthetic global model";
  layout.timeUnits = "hours since 2026-01-01 00:00:00";
  layout.chunkLevels = 8;
  const auto progress = progressBar("make-global", vars.size() * (last - first + 1), "steps");
  if (auto s = data::isabel::writeNetcdf(*dataset.value(), cmd.out, vars, first - 1, last - 1,
                                         progress, layout);
      !s)
    return asFailure(s.error());
  std::printf("%s\n", cmd.out.c_str());
  return Ok{};
}

CLI::App* addMakeGlobal(CLI::App& app, MakeGlobalCommand& cmd) {
  CLI::App* c = app.add_subcommand(
      "make-global", "Write a synthetic global model of any size as one netCDF-4 file");
  c->add_option("--out", cmd.out, "Output file, .nc")->required();
  c->add_option("--grid", cmd.grid, "NXxNYxNZ: columns around, rows pole to pole, levels")
      ->capture_default_str();
  c->add_option("--steps", cmd.steps,
                fmt::format("Steps A-B, 1-based (default 1-{})", data::global::kSteps));
  c->add_option("--vars", cmd.vars, "Comma-separated variables: QCLOUD, T")->capture_default_str();
  return c;
}

}  // namespace

std::unique_ptr<Command> makeMakeGlobalCommand() {
  return commandOf<MakeGlobalCommand>(addMakeGlobal, runMakeGlobal);
}

}  // namespace atmo::app
