// atmoglobe info: what a dataset holds (axes, extent, variables, time), as text or JSON.
#include <fmt/format.h>
#include <spdlog/spdlog.h>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <nlohmann/json.hpp>

#include "atmoglobe/core/parse.hpp"
#include "atmoglobe/data/levels.hpp"
#include "atmoglobe/volume/level_choice.hpp"
#include "atmoglobe/volume/memory_plan.hpp"
#include "cli/command_line.hpp"
#include "cli/options.hpp"
#include "cli/report.hpp"
#include "commands/commands.hpp"

namespace atmo::app {

namespace {

struct InfoCommand {
  std::string data;
  std::string variable;
  std::string grid;
  bool json = false;
};

nlohmann::ordered_json numberOrNull(double v) {
  return std::isfinite(v) ? nlohmann::ordered_json(v) : nlohmann::ordered_json(nullptr);
}

double minOf(const std::vector<double>& v) { return *std::min_element(v.begin(), v.end()); }
double maxOf(const std::vector<double>& v) { return *std::max_element(v.begin(), v.end()); }

// Each variable's name, units, dimensions and its first step's range and missing fraction.
Result<nlohmann::ordered_json> variablesJson(const data::Dataset& d,
                                             const std::vector<const data::Variable*>& vars) {
  nlohmann::ordered_json variables = nlohmann::ordered_json::array();
  for (const auto* v : vars) {
    auto field = d.readStep(v->name, 0);
    if (!field) return field.error();
    const data::FieldStats s = data::computeStats(field.value());
    variables.push_back({{"name", v->name},
                         {"units", v->units},
                         {"long_name", v->longName},
                         {"dims", v->dims},
                         {"min", numberOrNull(s.min)},
                         {"max", numberOrNull(s.max)},
                         {"missing_fraction", s.missingFraction}});
  }
  return variables;
}

// The dataset as `info --json` prints it.
nlohmann::ordered_json describe(const data::Dataset& d, nlohmann::ordered_json variables) {
  const auto& e = d.extent();
  const auto& lon = d.longitude().values;
  const auto& lat = d.latitude().values;
  const auto& z = d.vertical().values;
  nlohmann::ordered_json j = {
      {"source", d.source()},
      {"extent",
       {{"west_deg", geo::degrees(e.westRadians())},
        {"south_deg", geo::degrees(e.southRadians())},
        {"east_deg", geo::degrees(e.eastRadians())},
        {"north_deg", geo::degrees(e.northRadians())},
        {"crosses_antimeridian", e.crossesAntimeridian()},
        {"global", e.isGlobal()}}},
      {"axes",
       {{"lon",
         {{"count", lon.size()},
          {"min_deg", geo::degrees(minOf(lon))},
          {"max_deg", geo::degrees(maxOf(lon))},
          {"uniform", d.longitude().uniform},
          {"wraps", d.longitude().wraps}}},
        {"lat",
         {{"count", lat.size()},
          {"min_deg", geo::degrees(minOf(lat))},
          {"max_deg", geo::degrees(maxOf(lat))},
          {"uniform", d.latitude().uniform},
          {"ascending", d.latitude().ascending}}},
        {"vertical",
         {{"kind", data::toString(d.verticalKind())},
          {"count", z.size()},
          {"min_m", minOf(z)},
          {"max_m", maxOf(z)},
          {"uniform", d.vertical().uniform}}},
        {"time",
         {{"count", d.time().size()},
          {"first", d.timeLabels().empty() ? "" : d.timeLabels().front()},
          {"last", d.timeLabels().empty() ? "" : d.timeLabels().back()}}}}},
      {"variables", variables},
  };
  if (const auto& r = d.verticalResampling()) {
    // The error of putting column-dependent levels on one vertical axis (docs/DATA.md).
    j["axes"]["vertical"]["resampling"] = {{"method", r->method},
                                           {"variable", r->variable},
                                           {"rms", r->rms},
                                           {"max", r->max},
                                           {"range", r->range}};
  }
  if (const auto& r = d.horizontalResampling())
    j["axes"]["horizontal_resampling"] = {{"method", r->method},
                                          {"variable", r->variable},
                                          {"rms", r->rms},
                                          {"max", r->max},
                                          {"range", r->range}};
  // The levels of detail it is drawn at (docs/RENDERING.md, "Levels of detail"): the finest
  // whole level within the default budget, for the viewer and for a picture.
  const auto finest = [&](std::size_t bytesPerPoint) {
    auto c = volume::chooseLevel(d, levelLimits(volume::defaultViewerBudget(), bytesPerPoint));
    return c ? nlohmann::ordered_json(c->finestFitting) : nlohmann::ordered_json(nullptr);
  };
  j["levels"] = {{"coarsest", data::coarsestLevel(d)},
                 {"viewer", finest(volume::kViewerBytesPerPoint)},
                 {"picture", finest(volume::kPictureBytesPerPoint)},
                 {"budget_bytes", volume::defaultViewerBudget()}};
  if (const auto& g = d.mapGrid())
    // A model grid on a map projection (WRF): how it was placed and how well (docs/DATA.md).
    j["map_grid"] = {{"projection", g->projection},
                     {"dx_m", g->dxMeters},
                     {"dy_m", g->dyMeters},
                     {"nx", g->nx},
                     {"ny", g->ny},
                     {"worst_xlat_xlong_m", g->worstMeters},
                     {"worst_xlat_xlong_cells", g->worstCells},
                     {"placements", g->placements},
                     {"served_exactly", g->exact}};
  return j;
}

// The same, as a few lines for a person.
void printDescription(const data::Dataset& d, const nlohmann::ordered_json& j) {
  const auto& e = d.extent();
  const auto& lon = d.longitude().values;
  const auto& lat = d.latitude().values;
  const auto& z = d.vertical().values;
  std::printf("%s\n", d.source().c_str());
  std::printf("  extent    %s%s%s\n", e.toString().c_str(),
              e.crossesAntimeridian() ? " (crosses the antimeridian)" : "",
              e.isGlobal() ? " (global)" : "");
  std::printf("  grid      %zu lon x %zu lat x %zu levels, %zu time steps\n", lon.size(),
              lat.size(), z.size(), d.time().size());
  std::printf("  vertical  %s, %.1f .. %.1f m%s\n", data::toString(d.verticalKind()), minOf(z),
              maxOf(z), d.vertical().uniform ? "" : " (non-uniform)");
  if (const auto& g = d.mapGrid()) {
    std::printf("  map       %s\n", g->projection.c_str());
    std::printf(
        "  grid      %zu x %zu mass points, DX %g m, DY %g m; XLAT/XLONG within %.3g m "
        "(%.2g cells) of the projection%s\n",
        g->nx, g->ny, g->dxMeters, g->dyMeters, g->worstMeters, g->worstCells,
        g->placements > 1 ? fmt::format("; moving nest, {} placements", g->placements).c_str()
                          : "");
  }
  if (const auto& r = d.horizontalResampling())
    std::printf("  lon/lat   %s; on '%s' step 0: RMS %.3g, max %.3g\n", r->method.c_str(),
                r->variable.c_str(), r->rms, r->max);
  if (const auto& r = d.verticalResampling())
    std::printf("  levels    %s; on '%s' step 0: RMS %.3g, max %.3g\n", r->method.c_str(),
                r->variable.c_str(), r->rms, r->max);
  if (!d.timeLabels().empty())
    std::printf("  time      %s .. %s\n", d.timeLabels().front().c_str(),
                d.timeLabels().back().c_str());
  const auto& levels = j["levels"];
  const auto level = [&](const char* who) {
    const auto& l = levels[who];
    if (l.is_null()) return std::string("none fits");
    const data::LevelGrid g = data::LevelGrid::of(d, l.get<int>());
    return l.get<int>() == 0 ? std::string("level 0, whole")
                             : fmt::format("level {} ({}x{}x{})", l.get<int>(), g.x.points,
                                           g.y.points, g.z.points);
  };
  const double gb = levels["budget_bytes"].get<double>() / 1e9;
  if (levels["viewer"] == 0 && levels["picture"] == 0)
    std::printf("  detail    drawn whole (level 0) within %.2f GB\n", gb);
  else
    std::printf("  detail    within %.2f GB: the viewer draws %s, a picture %s%s\n", gb,
                level("viewer").c_str(), level("picture").c_str(),
                levels["picture"] == 0
                    ? ""
                    : " or coarser as its view needs; up close, finer over the part in view");
  std::printf("  %-8s %-8s %12s %12s %8s  %s\n", "variable", "units", "min", "max", "missing",
              "long name");
  for (const auto& v : j["variables"]) {
    auto num = [](const nlohmann::ordered_json& x) {
      return x.is_null() ? std::string("-") : fmt::format("{:.6g}", x.get<double>());
    };
    std::printf("  %-8s %-8s %12s %12s %7.2f%%  %s\n", v["name"].get<std::string>().c_str(),
                v["units"].get<std::string>().c_str(), num(v["min"]).c_str(), num(v["max"]).c_str(),
                100.0 * v["missing_fraction"].get<double>(),
                v["long_name"].get<std::string>().c_str());
  }
  std::printf("  (min, max and missing over the first time step)\n");
}

Status runInfo(const InfoCommand& cmd) {
  auto options = parseOpenOptions(cmd.grid);
  if (!options) return asUsage(options.error());
  auto opened = data::openDataset(cmd.data, options.value());
  if (!opened) return opened.error();
  const data::Dataset& d = *opened.value();
  for (const auto& w : d.warnings()) spdlog::warn("{}", w);
  std::vector<const data::Variable*> vars;
  if (!cmd.variable.empty()) {
    auto v = d.variable(cmd.variable);
    if (!v) return asFailure(v.error());
    vars.push_back(v.value());
  } else {
    for (const auto& v : d.variables()) vars.push_back(&v);
  }
  auto variables = variablesJson(d, vars);
  if (!variables) return asFailure(variables.error());
  const nlohmann::ordered_json j = describe(d, std::move(variables.value()));
  if (cmd.json)
    std::printf("%s\n", j.dump(2).c_str());
  else
    printDescription(d, j);
  return Ok{};
}

CLI::App* addInfo(CLI::App& app, InfoCommand& cmd) {
  CLI::App* infoCmd = app.add_subcommand("info", "Summarise a dataset (axes, extent, variables)");
  addDataArgument(*infoCmd, cmd.data, true);
  infoCmd->add_option("--var", cmd.variable, "Only this variable");
  addGridOption(*infoCmd, cmd.grid);
  infoCmd->add_flag("--json", cmd.json, "One JSON object on stdout");

  return infoCmd;
}

}  // namespace

std::unique_ptr<Command> makeInfoCommand() { return commandOf<InfoCommand>(addInfo, runInfo); }

}  // namespace atmo::app
