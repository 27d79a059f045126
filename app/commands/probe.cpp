// atmoglobe probe: variables' values at points (every one of --var A,B,... at once), sampled exactly as the renderers sample it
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

// One variable's probe and what it is.
struct Probed {
  std::string variable, units;
  std::unique_ptr<reference::Probe> probe;
};

// Each variable of --var ("A,B,..."; empty: the data's default) loaded at the time asked, from
// one opening of DATA; the time label is the first's.
Result<std::vector<Probed>> loadProbes(const ProbeCommand& cmd, std::string& timeLabel, double& time) {
  auto open = parseOpenOptions(cmd.source.grid, cmd.source.resample);
  if (!open) return asUsage(open.error());
  auto opened = openLogged(cmd.source.data, open.value());
  if (!opened) return opened.error();
  const std::shared_ptr<const data::Dataset> d = std::move(opened.value());
  std::vector<std::string> names = splitList(cmd.source.variable, ',');
  if (cmd.source.variable.empty()) names = {""};
  std::vector<Probed> out;
  for (const std::string& name : names) {
    VolumeOptionsText text;
    text.variable = name;
    text.time = cmd.source.time;
    text.date = cmd.source.date;
    text.grid = cmd.source.grid;
    auto request = parseVolumeOptions(text);
    if (!request) return asUsage(request.error());
    auto loaded = loadFrom(d, std::move(request.value()));
    if (!loaded) return loaded.error();
    if (out.empty()) {
      timeLabel = loaded->timeLabel;
      time = loaded->time;
    }
    out.push_back({loaded->variable, loaded->units,
                   std::make_unique<reference::Probe>(reference::sceneOf(loaded.value()))});
  }
  return out;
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
  if (!cmd.points.empty()) {
    auto read = readPoints(cmd.points);
    if (!read) return read.error();
    points = std::move(read.value());
  }
  std::string timeLabel;
  double time = 0.0;
  auto probes = loadProbes(cmd, timeLabel, time);
  if (!probes) return probes.error();
  const bool one = probes->size() == 1;
  nlohmann::ordered_json list = nlohmann::ordered_json::array();
  for (const Point& p : points) {
    nlohmann::ordered_json values = nlohmann::ordered_json::object(), statuses = values;
    std::string line = fmt::format("{:.10g},{:.10g},{:.10g}", p.lonDeg, p.latDeg, p.altMeters);
    for (const Probed& pr : probes.value()) {
      const auto v = pr.probe->at(geo::radians(p.lonDeg), geo::radians(p.latDeg), p.altMeters);
      const bool has = v.status == reference::ProbeValue::Status::Value;
      values[pr.variable] = has ? nlohmann::ordered_json(v.value) : nlohmann::ordered_json();
      statuses[pr.variable] = statusName(v.status);
      line += "," + (has ? fmt::format("{:.9g}", v.value) : std::string(statusName(v.status)));
    }
    nlohmann::ordered_json point = {{"lon_deg", p.lonDeg}, {"lat_deg", p.latDeg}, {"alt_m", p.altMeters}};
    if (one) {
      point["status"] = statuses.front();
      point["value"] = values.front();
    } else {
      point["status"] = statuses;
      point["values"] = values;
    }
    if (cmd.json)
      list.push_back(std::move(point));
    else
      std::printf("%s\n", line.c_str());
  }
  if (cmd.json) {
    nlohmann::ordered_json j = {{"data", cmd.source.data}};
    if (one) {
      j["variable"] = probes->front().variable;
      j["units"] = probes->front().units;
    } else {
      j["variables"] = nlohmann::ordered_json::array();
      j["units"] = nlohmann::ordered_json::array();
      for (const Probed& pr : probes.value()) {
        j["variables"].push_back(pr.variable);
        j["units"].push_back(pr.units);
      }
    }
    j["time"] = time;
    j["time_label"] = timeLabel;
    j["points"] = std::move(list);
    std::printf("%s\n", j.dump(2).c_str());
  }
  return Ok{};
}

CLI::App* addProbe(CLI::App& app, ProbeCommand& cmd) {
  CLI::App* probeCmd = app.add_subcommand(
      "probe", "Variables' values at points (--var A,B,...), sampled exactly as the renderers sample them");
  addDataOptions(*probeCmd, cmd.source);
  probeCmd->add_option("--at", cmd.at, "A point LON,LAT,ALT_M (degrees, metres above sea level); repeatable");
  probeCmd->add_option("--points", cmd.points, "A CSV file of points, one LON,LAT,ALT_M per line");
  probeCmd->add_flag("--json", cmd.json, "One JSON object on stdout");
  return probeCmd;
}

}  // namespace

std::unique_ptr<Command> makeProbeCommand() { return commandOf<ProbeCommand>(addProbe, runProbe); }

}  // namespace atmo::app
