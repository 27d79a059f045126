// atmoglobe info: what a dataset holds (axes, extent, variables, time), as text or JSON.
#include <fmt/format.h>
#include <spdlog/spdlog.h>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <nlohmann/json.hpp>

#include "atmoglobe/core/parse.hpp"
#include "atmoglobe/data/levels.hpp"
#include "atmoglobe/data/wrf.hpp"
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
  bool resample = false;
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
// The levels of detail it is drawn at (docs/RENDERING.md, "Levels of detail"): the finest
// whole level within the default budget, for the viewer and for a picture.
nlohmann::ordered_json levelsJson(const data::Dataset& d) {
  const auto finest = [&](std::size_t bytesPerPoint) {
    auto c = volume::chooseLevel(d, levelLimits(volume::defaultViewerBudget(), bytesPerPoint));
    return c ? nlohmann::ordered_json(c->finestFitting) : nlohmann::ordered_json(nullptr);
  };
  return {{"coarsest", data::coarsestLevel(d)},
          {"viewer", finest(volume::kViewerBytesPerPoint)},
          {"picture", finest(volume::kPictureBytesPerPoint)},
          {"budget_bytes", volume::defaultViewerBudget()}};
}

// What one step of a variable costs: the points served (float32 bytes) against the file's own
// points, which differ where the grid is resampled (WRF's cones onto lon/lat, terrain-following
// levels onto fixed heights; a rotated grid is served as the file has it).
nlohmann::ordered_json stepJson(const data::Dataset& d, bool fieldsOnly) {
  const std::size_t levels = fieldsOnly ? 1 : d.vertical().size();
  const std::size_t served = d.longitude().size() * d.latitude().size() * levels;
  std::size_t file = served;
  if (const auto* w = dynamic_cast<const data::WrfDataset*>(&d))
    file = w->nativeNx() * w->nativeNy() * (fieldsOnly ? 1 : w->nativeNz());
  // Column levels add each node's height, once a step for all its variables.
  const std::size_t heights = d.columnLevels() ? served : 0;
  return {{"points", served},
          {"bytes_float32", served * sizeof(float)},
          {"column_heights_bytes_float32", heights * sizeof(float)},
          {"file_points", file},
          {"served_as_the_file", served == file && !d.horizontalResampling() &&
                                     !d.verticalResampling()}};
}

// A grid about a rotated pole: its pole, the grid's own extent (the lon/lat axes are counted
// about the pole); null for a geographic grid.
nlohmann::ordered_json rotationJson(const data::Dataset& d) {
  const geo::GridRotation& r = d.gridRotation();
  if (r.isIdentity()) return nullptr;
  const geo::GeoExtent& g = d.extent();
  return {{"pole_lon_deg", geo::degrees(r.poleLongitude())},
          {"pole_lat_deg", geo::degrees(r.poleLatitude())},
          {"north_pole_grid_lon_deg", geo::degrees(r.northPoleGridLongitude())},
          {"grid_extent",
           {{"west_deg", geo::degrees(g.westRadians())},
            {"south_deg", geo::degrees(g.southRadians())},
            {"east_deg", geo::degrees(g.eastRadians())},
            {"north_deg", geo::degrees(g.northRadians())}}},
          {"sampled", "natively: each point taken into the grid's axes, nothing resampled"}};
}

// A grid on a cone's lattice: its projection and nodes, sampled natively; null otherwise.
nlohmann::ordered_json latticeJson(const data::Dataset& d) {
  const auto l = d.lattice();
  if (!l) return nullptr;
  const std::size_t nx = d.longitude().size(), ny = d.latitude().size();
  return {{"projection", l->projection.name()},
          {"parameters", l->projection.describe()},
          {"nx", nx},
          {"ny", ny},
          {"dx_m", (l->x1 - l->x0) / double(std::max<std::size_t>(nx - 1, 1))},
          {"dy_m", (l->y1 - l->y0) / double(std::max<std::size_t>(ny - 1, 1))},
          {"sampled", "natively: each point taken to the lattice through the projection, nothing "
                      "resampled"}};
}

// A horizontal axis: degrees, or a lattice's metres on the plane.
nlohmann::ordered_json horizontalAxisJson(const data::Axis& a, bool lattice, const char* flag,
                                          bool flagValue) {
  if (lattice)
    return {{"count", a.size()}, {"name", a.name}, {"min_m", minOf(a.values)},
            {"max_m", maxOf(a.values)}, {"uniform", a.uniform}};
  return {{"count", a.size()}, {"min_deg", geo::degrees(minOf(a.values))},
          {"max_deg", geo::degrees(maxOf(a.values))}, {"uniform", a.uniform}, {flag, flagValue}};
}

// @p fieldsOnly: a file of 2D fields only (no vertical axis, no levels of detail).
nlohmann::ordered_json describe(const data::Dataset& d, nlohmann::ordered_json variables,
                                bool fieldsOnly) {
  // Where the data lies: a rotated grid's outline's geographic box (its axes are the grid's).
  const geo::GeoExtent e = geo::geographicBounds(d.extent(), d.gridRotation());
  const bool onLattice = d.lattice().has_value();
  const auto& z = d.vertical().values;
  nlohmann::ordered_json j = {
      {"source", d.source()},
      {"extent",
       {{"west_deg", geo::degrees(e.westRadians())},
        {"south_deg", geo::degrees(e.southRadians())},
        {"east_deg", geo::degrees(e.eastRadians())},
        {"north_deg", geo::degrees(e.northRadians())},
        {"crosses_antimeridian", e.crossesAntimeridian()},
        {"global", e.isGlobal() && !d.lattice()}}},
      {"grid_rotation", rotationJson(d)},
      {"lattice", latticeJson(d)},
      {"axes",
       {{"lon", horizontalAxisJson(d.longitude(), onLattice, "wraps", d.longitude().wraps)},
        {"lat", horizontalAxisJson(d.latitude(), onLattice, "ascending", d.latitude().ascending)},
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
      {"fields_only", fieldsOnly},
  };
  if (fieldsOnly) {
    j["axes"].erase("vertical");
    return j;
  }
  const auto [lowest, highest] = d.levelBounds();
  j["axes"]["vertical"]["sampled"] =
      d.columnLevels() ? "in each column" : (d.verticalResampling() ? "resampled" : "as the axis");
  if (d.columnLevels())
    // Each column's own levels (docs/DATA.md): the axis holds their mean heights, the bounds
    // are where any column's levels reach (step 0's, widened for the later steps).
    j["axes"]["vertical"]["columns"] = {{"lowest_m", lowest},
                                        {"highest_m", highest},
                                        {"margin", data::Dataset::kColumnLevelMargin}};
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
  j["levels"] = levelsJson(d);
  j["step"] = stepJson(d, fieldsOnly);
  if (const auto& g = d.mapGrid())
    // A model grid on a map projection (WRF): how it was placed and how well (docs/DATA.md).
    j["map_grid"] = {{"projection", g->projection},
                     {"dx_m", g->dxMeters},
                     {"dy_m", g->dyMeters},
                     {"nx", g->nx},
                     {"ny", g->ny},
                     {"checked_against", g->checked ? nlohmann::ordered_json(g->coordinates)
                                                    : nlohmann::ordered_json()},
                     {"worst_node_m", g->worstMeters},
                     {"worst_node_cells", g->worstCells},
                     {"placements", g->placements},
                     {"served_exactly", g->exact}};
  return j;
}

// The variables' table.
void printVariables(const nlohmann::ordered_json& j) {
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

// The same, as a few lines for a person.
void printDescription(const data::Dataset& d, const nlohmann::ordered_json& j, bool fieldsOnly) {
  const geo::GeoExtent e = geo::geographicBounds(d.extent(), d.gridRotation());
  const auto& lon = d.longitude().values;
  const auto& lat = d.latitude().values;
  const auto& z = d.vertical().values;
  std::printf("%s\n", d.source().c_str());
  std::printf("  extent    %s%s%s\n", e.toString().c_str(),
              e.crossesAntimeridian() ? " (crosses the antimeridian)" : "",
              e.isGlobal() && !d.lattice() ? " (global)" : "");
  if (!d.gridRotation().isIdentity())
    std::printf("  rotated   %s; the grid's own extent %s (sampled natively)\n",
                d.gridRotation().describe().c_str(), d.extent().toString().c_str());
  if (const auto l = d.lattice())
    std::printf("  lattice   %s (sampled natively)\n",
                l->describe(lon.size(), lat.size()).c_str());
  if (fieldsOnly) {
    std::printf("  grid      %zu lon x %zu lat (2D fields), %zu time steps\n", lon.size(),
                lat.size(), d.time().size());
    std::printf("  vertical  none: 2D fields, drawn over the ground (no volume)\n");
    printVariables(j);
    return;
  }
  const bool onLattice = d.lattice().has_value();  // its axes are the plane's x and y
  std::printf("  grid      %zu %s x %zu %s x %zu levels, %zu time steps\n", lon.size(),
              onLattice ? "lattice x" : "lon", lat.size(), onLattice ? "y" : "lat", z.size(),
              d.time().size());
  if (d.columnLevels()) {
    const auto [lowest, highest] = d.levelBounds();
    std::printf("  vertical  %s, each column's own levels (sampled natively): %zu levels within "
                "%.1f .. %.1f m, their mean heights %.1f .. %.1f m\n",
                data::toString(d.verticalKind()), z.size(), lowest, highest, minOf(z), maxOf(z));
  } else {
    std::printf("  vertical  %s, %.1f .. %.1f m%s\n", data::toString(d.verticalKind()), minOf(z),
                maxOf(z), d.vertical().uniform ? "" : " (non-uniform)");
  }
  if (const auto& g = d.mapGrid()) {
    std::printf("  map       %s\n", g->projection.c_str());
    const std::string fit =
        g->checked ? fmt::format("{} within {:.3g} m ({:.2g} cells) of the projection",
                                 g->coordinates, g->worstMeters, g->worstCells)
                   : std::string("no 2D latitude/longitude in the file to check it against");
    std::printf("  grid      %zu x %zu points, DX %g m, DY %g m; %s%s\n", g->nx, g->ny,
                g->dxMeters, g->dyMeters, fit.c_str(),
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
  printVariables(j);
}

// The file's 2D fields (data::openSurfaceNetcdf), where DATA is a file that has them.
std::unique_ptr<data::Dataset> surfaceOf(const std::string& path) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec)) return nullptr;
  auto surface = data::openSurfaceNetcdf(path);
  return surface ? std::move(surface.value()) : nullptr;
}

// The 2D fields beside a volume, as a line for a person.
void printFields(const nlohmann::ordered_json& fields) {
  if (fields.empty()) return;
  std::string names;
  for (const auto& v : fields) {
    const std::string units = v["units"].get<std::string>();
    names += " " + v["name"].get<std::string>() + (units.empty() ? "" : " (" + units + ")");
  }
  std::printf("  2D fields, drawn over the ground with --field:%s\n", names.c_str());
}

// --var's variable of @p d, or every one where none is named; none where it names one that
// @p d lacks and @p elsewhere (the 2D fields beside a volume) has.
Result<std::vector<const data::Variable*>> chosen(const data::Dataset& d, const std::string& name,
                                                  bool elsewhere) {
  std::vector<const data::Variable*> vars;
  if (name.empty()) {
    for (const auto& v : d.variables()) vars.push_back(&v);
  } else if (auto v = d.variable(name)) {
    vars.push_back(v.value());
  } else if (!elsewhere) {
    return asFailure(v.error());
  }
  return vars;
}

Status runInfo(const InfoCommand& cmd) {
  auto options = parseOpenOptions(cmd.grid, cmd.resample);
  if (!options) return asUsage(options.error());
  // A file of 2D fields only is described as those (it opens as a layer over the ground).
  auto opened = data::openDataOrFields(cmd.data, options.value());
  if (!opened) return opened.error();
  const bool fieldsOnly = opened->fieldsOnly;
  const data::Dataset& d = *opened->dataset;
  std::unique_ptr<data::Dataset> surface = fieldsOnly ? nullptr : surfaceOf(cmd.data);
  for (const auto& w : d.warnings()) spdlog::warn("{}", w);
  const bool beside = bool(surface);  // 2D fields beside the volume
  const bool inSurface = beside && !cmd.variable.empty() && surface->variable(cmd.variable);
  auto vars = chosen(d, cmd.variable, inSurface);
  if (!vars) return vars.error();
  auto variables = variablesJson(d, vars.value());
  if (!variables) return asFailure(variables.error());
  nlohmann::ordered_json j = describe(d, std::move(variables.value()), fieldsOnly);
  nlohmann::ordered_json fields = nlohmann::ordered_json::array();
  if (beside && (cmd.variable.empty() || inSurface)) {
    auto fieldVars = chosen(*surface, cmd.variable, false);
    if (!fieldVars) return fieldVars.error();
    auto described = variablesJson(*surface, fieldVars.value());
    if (!described) return asFailure(described.error());
    fields = std::move(described.value());
  }
  j["fields_2d"] = fields;
  if (cmd.json) {
    std::printf("%s\n", j.dump(2).c_str());
  } else {
    printDescription(d, j, fieldsOnly);
    printFields(fields);
  }
  return Ok{};
}

CLI::App* addInfo(CLI::App& app, InfoCommand& cmd) {
  CLI::App* infoCmd = app.add_subcommand("info", "Summarise a dataset (axes, extent, variables)");
  addDataArgument(*infoCmd, cmd.data, true);
  infoCmd->add_option("--var", cmd.variable, "Only this variable");
  addGridOption(*infoCmd, cmd.grid);
  addResampleOption(*infoCmd, cmd.resample);
  infoCmd->add_flag("--json", cmd.json, "One JSON object on stdout");

  return infoCmd;
}

}  // namespace

std::unique_ptr<Command> makeInfoCommand() { return commandOf<InfoCommand>(addInfo, runInfo); }

}  // namespace atmo::app
