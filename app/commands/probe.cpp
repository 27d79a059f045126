// atmoglobe probe: a variable's value at points, sampled exactly as the renderers sample it
// (engine/reference's Probe: the same axes, missing rule and time blend), for scripts, for
// checking a picture, and for tests against values computed elsewhere.
#include <fmt/format.h>
#include <spdlog/spdlog.h>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <nlohmann/json.hpp>

#include "atmoglobe/core/parse.hpp"
#include "atmoglobe/geo/earth.hpp"
#include "atmoglobe/reference/reference_renderer.hpp"
#include "cli/command_line.hpp"
#include "cli/options.hpp"
#include "cli/points.hpp"
#include "cli/report.hpp"
#include "commands/commands.hpp"
#include "cli/volume_options.hpp"

namespace atmo::app {

namespace {

struct ProbeCommand {
  DataText source;  // DATA, --var, --time, --grid
  std::vector<std::string> at;  // "LON,LAT,ALT_M" each
  std::string points;           // a CSV file of them
  bool json = false;
};

using Point = GeoPoint;

// The points of a CSV file: one LON,LAT,ALT_M per line; a first line that is not numbers is a
// header; blank lines and lines starting with '#' are skipped.
Result<std::vector<Point>> readPoints(const std::string& path) {
  std::ifstream in(path);
  if (!in) return makeError(fmt::format("--points {}: cannot open", path));
  std::vector<Point> out;
  std::string line;
  for (std::size_t n = 1; std::getline(in, line); ++n) {
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (line.empty() || line.front() == '#') continue;
    const bool header = n == 1 && !parseNumber(splitList(line, ',').front());
    if (header) continue;
    auto p = parseGeoPoint(fmt::format("--points {} line {}", path, n), line);
    if (!p) return makeError(p.error().message);  // the file's content: exit 1
    out.push_back(p.value());
  }
  if (out.empty()) return makeError(fmt::format("--points {}: no points in it", path));
  return out;
}

const char* statusName(reference::ProbeValue::Status s) {
  switch (s) {
    case reference::ProbeValue::Status::Value:
      return "value";
    case reference::ProbeValue::Status::Missing:
      return "missing";
    case reference::ProbeValue::Status::Outside:
      break;
  }
  return "outside";
}

Status runProbe(const ProbeCommand& cmd) {
  if (cmd.at.empty() == cmd.points.empty()) {
    return makeUsageError("expected --at LON,LAT,ALT_M (one or more) or --points FILE.csv, one of them");
  }
  std::vector<Point> points;
  for (const std::string& text : cmd.at) {
    auto p = parseGeoPoint("--at", text);
    if (!p) return asUsage(p.error());
    points.push_back(p.value());
  }
  VolumeOptionsText text;
  text.variable = cmd.source.variable;
  text.time = cmd.source.time;
  text.date = cmd.source.date;
  text.grid = cmd.source.grid;
  auto request = parseVolumeOptions(text);
  if (!request) return asUsage(request.error());
  auto open = parseOpenOptions(cmd.source.grid, cmd.source.resample);
  if (!open) return asUsage(open.error());
  if (!cmd.points.empty()) {
    auto read = readPoints(cmd.points);
    if (!read) return read.error();
    points = std::move(read.value());
  }
  auto loaded = openAndLoad(cmd.source.data, open.value(), request.value());
  if (!loaded) return loaded.error();
  const reference::Probe probe(reference::sceneOf(loaded.value()));
  nlohmann::ordered_json list = nlohmann::ordered_json::array();
  for (const Point& p : points) {
    const auto v = probe.at(geo::radians(p.lonDeg), geo::radians(p.latDeg), p.altMeters);
    const bool has = v.status == reference::ProbeValue::Status::Value;
    if (cmd.json)
      list.push_back({{"lon_deg", p.lonDeg},
                      {"lat_deg", p.latDeg},
                      {"alt_m", p.altMeters},
                      {"status", statusName(v.status)},
                      {"value", has ? nlohmann::ordered_json(v.value) : nlohmann::ordered_json()}});
    else
      std::printf("%.10g,%.10g,%.10g,%s\n", p.lonDeg, p.latDeg, p.altMeters,
                  has ? fmt::format("{:.9g}", v.value).c_str() : statusName(v.status));
  }
  if (cmd.json) {
    nlohmann::ordered_json j = {{"data", cmd.source.data},
                                {"variable", loaded->variable},
                                {"units", loaded->units},
                                {"time", loaded->time},
                                {"time_label", loaded->timeLabel},
                                {"points", list}};
    std::printf("%s\n", j.dump(2).c_str());
  }
  return Ok{};
}

CLI::App* addProbe(CLI::App& app, ProbeCommand& cmd) {
  CLI::App* probeCmd = app.add_subcommand(
      "probe", "A variable's value at points, sampled exactly as the renderers sample it");
  addDataOptions(*probeCmd, cmd.source);
  probeCmd->add_option("--at", cmd.at, "A point LON,LAT,ALT_M (degrees, metres above sea level); repeatable");
  probeCmd->add_option("--points", cmd.points, "A CSV file of points, one LON,LAT,ALT_M per line");
  probeCmd->add_flag("--json", cmd.json, "One JSON object on stdout");
  return probeCmd;
}

}  // namespace

std::unique_ptr<Command> makeProbeCommand() { return commandOf<ProbeCommand>(addProbe, runProbe); }

}  // namespace atmo::app
