// atmoglobe trace: streamlines and trajectories through the data's wind (engine/flow), exported
// as CSV and CF trajectory NetCDF: seeds at points, along a line or over a box; streamlines of
// the flow at one time, or pathlines through the steps (--pathlines), forward or backward.
#include <fmt/format.h>
#include <spdlog/spdlog.h>

#include <cstdio>

#include "atmoglobe/core/parse.hpp"
#include "atmoglobe/data/trajectory_file.hpp"
#include "atmoglobe/flow/data_wind.hpp"
#include "atmoglobe/flow/seeds.hpp"
#include "atmoglobe/flow/trace.hpp"
#include "cli/command_line.hpp"
#include "cli/outputs.hpp"
#include "cli/points.hpp"
#include "cli/report.hpp"
#include "cli/volume_options.hpp"
#include "commands/commands.hpp"
#include "commands/progress.hpp"

namespace atmo::app {

namespace {

struct TraceCommand {
  DataText source;  // DATA, --time, --grid, --resample (no --var: --wind and --sample)
  std::string wind;   // "U,V[,W]"
  std::string seeds;  // "LON,LAT,ALT_M;..."
  std::string seedLine, seedBox;  // "A;B" each
  long long seedCount = 10;
  std::string seedGrid = "4x4x2";
  bool pathlines = false, backward = false;
  double hours = 6.0;
  double tolerance = 1.0;  // metres
  double step = 0.0;       // s; > 0: RK4 at this step
  long long maxPoints = 100000;
  std::string sample;  // "VAR,..."
  std::vector<std::string> out;
};

// Every seed the options give, in order: --seeds, then --seed-line's, then --seed-box's (each
// as the one seed syntax of cli/points.hpp).
Result<std::vector<geo::Cartographic>> seedsOf(const TraceCommand& cmd) {
  std::vector<geo::Cartographic> seeds;
  if (!cmd.seedBox.empty())
    if (auto n = parseSeedGrid("--seed-grid", cmd.seedGrid); !n) return n.error();
  const std::pair<std::string, std::string> specs[] = {
      {"--seeds", cmd.seeds},
      {"--seed-line", cmd.seedLine.empty() ? "" : fmt::format("line:{}:{}", cmd.seedLine, cmd.seedCount)},
      {"--seed-box", cmd.seedBox.empty() ? "" : fmt::format("box:{}:{}", cmd.seedBox, cmd.seedGrid)}};
  for (const auto& [option, spec] : specs) {
    if (spec.empty()) continue;
    auto more = parseSeedSpec(option, spec);
    if (!more) return more.error();
    seeds.insert(seeds.end(), more->begin(), more->end());
  }
  if (seeds.empty())
    return makeUsageError("expected seeds: --seeds \"LON,LAT,ALT_M;...\", --seed-line or --seed-box");
  if (seeds.size() > kMaxSeeds)
    return makeUsageError(fmt::format("{} seeds: expected {} at most", seeds.size(), kMaxSeeds));
  return seeds;
}

struct TraceOutputs {
  std::string csv, nc;
};

Result<TraceOutputs> traceOutputs(const std::vector<std::string>& outs) {
  TraceOutputs o;
  for (const std::string& out : outs) {
    const std::string e = extensionOf(out);
    std::string* slot = e == ".csv" ? &o.csv : e == ".nc" ? &o.nc : nullptr;
    if (slot == nullptr)
      return makeUsageError(fmt::format("--out '{}': expected a file ending in .csv or .nc", out));
    if (!slot->empty())
      return makeUsageError(fmt::format("--out '{}': a {} file is already asked for ('{}')", out, e, *slot));
    *slot = out;
  }
  if (o.csv.empty() && o.nc.empty())
    return makeUsageError("--out: expected FILE.csv, FILE.nc or both");
  return o;
}

flow::TraceSettings settingsOf(const TraceCommand& cmd) {
  flow::TraceSettings s;
  s.durationSeconds = cmd.hours * 3600.0;
  s.toleranceMeters = cmd.tolerance;
  s.fixedStepSeconds = cmd.step;
  s.backward = cmd.backward;
  s.maxPoints = std::size_t(cmd.maxPoints);
  return s;
}

std::string methodOf(const TraceCommand& cmd) {
  const std::string how = cmd.step > 0.0 ? fmt::format("RK4, fixed step {} s", cmd.step)
                                         : fmt::format("Dormand-Prince 5(4), local error {} m", cmd.tolerance);
  return fmt::format("{} {} for {} h, {}", cmd.backward ? "backward" : "forward",
                     cmd.pathlines ? "pathlines" : "streamlines", cmd.hours, how);
}

// The data's step to release at: --time as a step or a date, on the time axis.
Result<double> releaseStep(const TraceCommand& cmd, const data::Dataset& d) {
  volume::VolumeRequest r;
  r.time = cmd.source.time;
  r.date = cmd.source.date;
  if (auto s = resolveTime(r, d); !s) return s.error();
  const double last = double(std::max<std::size_t>(d.time().size(), 1) - 1);
  if (r.time < 0.0 || r.time > last)
    return makeUsageError(fmt::format("--time {}: expected a step within 0..{}", r.time, last));
  return r.time;
}

Status writeOutputs(const TraceOutputs& o, const data::TrajectoryTable& table) {
  WrittenFiles written;
  if (!o.csv.empty()) {
    if (auto s = data::writeTrajectoryCsv(table, o.csv); !s) return s;
    written.add(o.csv);
  }
  if (!o.nc.empty()) {
    if (auto s = data::writeTrajectoryNetcdf(table, o.nc); !s) {
      written.remove();
      return s;
    }
  }
  for (const auto& path : {o.csv, o.nc})
    if (!path.empty()) std::printf("%s\n", path.c_str());
  return Ok{};
}

Status runTrace(const TraceCommand& cmd) {
  auto outputs = traceOutputs(cmd.out);
  if (!outputs) return outputs.error();
  auto seeds = seedsOf(cmd);
  if (!seeds) return seeds.error();
  std::vector<std::string> inputs;
  if (cmd.source.data.rfind("synthetic:", 0) != 0) inputs.push_back(cmd.source.data);
  if (auto s = checkOutputs({{"--out", outputs->csv, ".csv"}, {"--out", outputs->nc, ".nc"}}, inputs); !s)
    return asUsage(s.error());
  auto open = parseOpenOptions(cmd.source.grid, cmd.source.resample);
  if (!open) return asUsage(open.error());
  auto opened = openLogged(cmd.source.data, open.value());
  if (!opened) return opened.error();
  const std::shared_ptr<const data::Dataset> d = std::move(opened.value());
  auto windNames = flow::findWind(*d, cmd.wind);
  if (!windNames) return windNames.error();
  if (!windNames->leftOut.empty()) spdlog::warn("{}: no upward wind, the lines keep their height", windNames->leftOut);
  for (const std::string& v : splitList(cmd.sample, ','))
    if (auto found = d->variable(v); !v.empty() && !found)
      return makeUsageError("--sample: " + found.error().message);
  auto step = releaseStep(cmd, *d);
  if (!step) return step.error();
  const double start = flow::timeOfStep(*d, step.value());
  flow::DataWind wind(d, windNames.value());
  if (auto s = flow::checkSeeds(wind, seeds.value(), start, *d); !s) return s;
  spdlog::info("trace: {} seeds, wind {},{}{}{}{}", seeds->size(), windNames->u, windNames->v,
               windNames->w.empty() ? "" : ",", windNames->w,
               windNames->gridRelative ? " (turned from the grid's axes to east and north)" : "");
  flow::FrozenWind frozen(wind, start);
  flow::WindField& field = cmd.pathlines ? static_cast<flow::WindField&>(wind) : frozen;
  const auto bar = progressBar("trace", 20, "twentieths of the time", "integrated");
  auto lines = flow::trace(field, flow::toCartesian(seeds.value()), start, settingsOf(cmd),
                           [&](double done, double total) {
                             bar(std::size_t(1000.0 * done / total), 1000);
                           });
  if (!lines) return lines.error();
  std::vector<std::string> columns{windNames->u, windNames->v};
  if (!windNames->w.empty()) columns.push_back(windNames->w);
  for (const std::string& v : splitList(cmd.sample, ','))
    if (!v.empty()) columns.push_back(v);
  auto sampled = flow::sampleAlong(d, std::move(lines.value()), columns, start, !cmd.pathlines);
  if (!sampled) return sampled.error();
  data::TrajectoryTable table = flow::tableOf(sampled.value());
  table.source = cmd.source.data;
  const auto i = std::size_t(step.value());
  table.releaseTime = i < d->timeLabels().size() ? d->timeLabels()[i] : "";
  if (step.value() != double(i)) table.releaseTime += fmt::format(" (+{} of a step)", step.value() - double(i));
  table.kind = cmd.pathlines ? "pathlines" : "streamlines";
  table.method = methodOf(cmd);
  std::size_t points = 0;
  for (const auto& l : sampled->lines) points += l.points.size();
  spdlog::info("trace: {} lines, {} points ({})", sampled->lines.size(), points, table.method);
  return writeOutputs(outputs.value(), table);
}

CLI::App* addTrace(CLI::App& app, TraceCommand& cmd) {
  CLI::App* c = app.add_subcommand(
      "trace", "Streamlines or trajectories through the data's wind, as CSV and CF trajectory NetCDF");
  addDataArgument(*c, cmd.source.data, true);
  addTimeOption(*c, cmd.source.time, cmd.source.date);
  addGridOption(*c, cmd.source.grid);
  addResampleOption(*c, cmd.source.resample);
  c->add_option("--wind", cmd.wind, "The wind's variables U,V[,W] (default: by standard name, then U,V,W / ua,va,wa / u,v,w)");
  c->add_option("--seeds", cmd.seeds, "Seeds \"LON,LAT,ALT_M;...\" (degrees, metres above sea level)");
  c->add_option("--seed-line", cmd.seedLine, "Seeds along the great circle \"LON,LAT,ALT_M;LON,LAT,ALT_M\" (--seed-count of them)");
  c->add_option("--seed-count", cmd.seedCount, "Seeds along --seed-line")
      ->check(within(flow::kSeedCountLimits))->capture_default_str();
  c->add_option("--seed-box", cmd.seedBox, "Seeds over the box between corners \"LON,LAT,ALT_M;LON,LAT,ALT_M\" (--seed-grid of them)");
  c->add_option("--seed-grid", cmd.seedGrid, "NXxNYxNZ seeds over --seed-box")->capture_default_str();
  c->add_flag("--pathlines", cmd.pathlines, "Trajectories through the steps (default: streamlines of the flow at --time)");
  c->add_flag("--backward", cmd.backward, "Backward in time (where the air came from)");
  c->add_option("--hours", cmd.hours, "How long each line runs, hours")
      ->check(within(flow::kHoursLimits))->capture_default_str();
  c->add_option("--tolerance", cmd.tolerance, "The local error one step may make, metres (Dormand-Prince 5(4))")
      ->check(within(flow::kToleranceLimits))->capture_default_str();
  c->add_option("--step", cmd.step, "Classic RK4 at this fixed step instead, seconds")
      ->check(within(flow::kFixedStepLimits));
  c->add_option("--max-points", cmd.maxPoints, "A line stops at this many points")
      ->check(within(flow::kMaxPointsLimits))->capture_default_str();
  c->add_option("--sample", cmd.sample, "Variables sampled at every point, VAR,... (the wind's always are)");
  c->add_option("--out", cmd.out, "FILE.csv (line,t_s,lon,lat,alt_m, the variables, end) or FILE.nc (CF trajectories); one of each")
      ->required();
  return c;
}

}  // namespace

std::unique_ptr<Command> makeTraceCommand() { return commandOf<TraceCommand>(addTrace, runTrace); }

}  // namespace atmo::app
