// atmoglobe cache: builds the levels of detail of a data file ahead, into the level cache
// (docs/DATA.md, "The level cache"), so that a long run is ready before anyone opens it; on a
// cluster one share of the steps a task (--shard, scripts/slurm/cache_shard.sbatch).
#include <fmt/format.h>
#include <spdlog/spdlog.h>

#include <cstdio>

#include "atmoglobe/data/dataset.hpp"
#include "atmoglobe/data/levels.hpp"
#include "atmoglobe/volume/level_choice.hpp"
#include "atmoglobe/volume/memory_plan.hpp"
#include "cli/command_line.hpp"
#include "cli/options.hpp"
#include "cli/report.hpp"
#include "commands/commands.hpp"
#include "commands/progress.hpp"

namespace atmo::app {

namespace {

struct CacheCommand {
  std::string data;
  std::string vars;   // empty: every variable
  std::string steps;  // "A:B", 0-based half open; empty: all
  std::string shard;  // "K/N"
  std::string fromLevel = "auto";
};

// --from-level: a level 1 … kMostDetailLevel, or auto: the finest a picture command draws
// the data at within the default budget (the levels anything will read).
Result<int> firstLevel(const std::string& text, const data::Dataset& d) {
  if (text == "auto") {
    auto choice = volume::chooseLevel(
        d, levelLimits(volume::defaultViewerBudget(), volume::kPictureBytesPerPoint));
    if (!choice) return choice.error();
    return std::max(choice->finestFitting, 1);
  }
  const auto n = parseInteger(text);
  if (!n || *n < 1 || *n > data::kMostDetailLevel)
    return makeUsageError(
        fmt::format("--from-level '{}': expected auto or 1 .. {}", text, data::kMostDetailLevel));
  return int(*n);
}

Status runCache(const CacheCommand& cmd) {
  const std::filesystem::path root = data::levelCacheFolder();
  if (root.empty())
    return makeUsageError(
        "the level cache is off ($ATMOGLOBE_CACHE_DIR=off, or no $HOME); "
        "expected a folder to keep the levels in");
  auto opened = data::openDataset(cmd.data);
  if (!opened) return opened.error();
  const data::Dataset& d = *opened.value();
  std::vector<std::string> vars;
  if (cmd.vars.empty()) {
    for (const auto& v : d.variables()) vars.push_back(v.name);
  } else {
    for (const std::string& name : splitList(cmd.vars, ',')) {
      if (auto v = d.variable(name); !v) return makeUsageError("--var: " + v.error().message);
      vars.push_back(name);
    }
  }
  auto from = firstLevel(cmd.fromLevel, d);
  if (!from) return from.error();
  const std::size_t steps = std::max<std::size_t>(d.time().size(), 1);
  auto range = indexRange(cmd.steps, cmd.shard, steps, "--steps", "the data's steps, 0-based");
  if (!range) return range.error();
  const auto [first, end] = range.value();
  const auto progress = progressBar("cache", vars.size() * (end - first), "steps");
  std::size_t done = 0, built = 0, reused = 0;
  for (const std::string& v : vars)
    for (std::size_t s = first; s < end; ++s) {
      auto made = data::buildLevelCache(d, v, s, *from, root);
      if (!made) return asFailure(made.error());
      built += made->built;
      reused += made->reused;
      progress(++done, vars.size() * (end - first));
    }
  std::printf("levels %d and coarser: %zu built, %zu already kept, in %s\n", *from, built, reused,
              root.string().c_str());
  return Ok{};
}

CLI::App* addCache(CLI::App& app, CacheCommand& cmd) {
  CLI::App* c = app.add_subcommand(
      "cache", "Build a data file's levels of detail ahead, into the level cache");
  addDataArgument(*c, cmd.data, true);
  c->add_option("--var", cmd.vars, "Comma-separated variables (default: every one)");
  c->add_option("--steps", cmd.steps, "Steps A:B, 0-based, half open (B may be empty: to the end)");
  c->add_option("--shard", cmd.shard,
                "K/N: the K-th of N equal shares of the steps (a Slurm array task's)");
  c->add_option("--from-level", cmd.fromLevel,
                "The finest level to build: auto (the finest a picture draws within the "
                "default memory budget) or 1 (every level) .. 12")
      ->capture_default_str();
  return c;
}

}  // namespace

std::unique_ptr<Command> makeCacheCommand() { return commandOf<CacheCommand>(addCache, runCache); }

}  // namespace atmo::app
