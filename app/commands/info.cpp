// atmoglobe info and make-isabel: what a dataset holds, and writing the synthetic storm to disk.
#include <fmt/format.h>
#include <spdlog/spdlog.h>
#include <unistd.h>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <tuple>
#include <nlohmann/json.hpp>

#include "atmoglobe/core/parse.hpp"
#include "atmoglobe/data/isabel.hpp"
#include "commands/commands.hpp"

namespace atmo::app {

namespace {

nlohmann::ordered_json numberOrNull(double v) {
  return std::isfinite(v) ? nlohmann::ordered_json(v) : nlohmann::ordered_json(nullptr);
}

double minOf(const std::vector<double>& v) { return *std::min_element(v.begin(), v.end()); }
double maxOf(const std::vector<double>& v) { return *std::max_element(v.begin(), v.end()); }

// --steps A-B (or A), 1-based hours within the 48 of Isabel.
Result<std::pair<std::size_t, std::size_t>> parseSteps(const std::string& text) {
  const auto parts = splitList(text, '-');
  std::optional<long long> a = parts.size() <= 2 ? parseInteger(parts[0]) : std::nullopt;
  std::optional<long long> b = parts.size() == 2 ? parseInteger(parts[1]) : a;
  const long long last = static_cast<long long>(data::isabel::kSteps);
  if (!a || !b || *a < 1 || *b < *a || *b > last)
    return makeError(fmt::format("--steps '{}': expected A-B (or A) within 1-{}", text, last));
  return std::pair{std::size_t(*a), std::size_t(*b)};
}

}  // namespace

namespace {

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
    std::printf("  grid      %zu x %zu mass points, DX %g m, DY %g m; XLAT/XLONG within %.3g m "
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

}  // namespace

int runInfo(const InfoCommand& cmd) {
  auto options = parseOpenOptions(cmd.grid);
  if (!options) {
    printError("info", options.error().message);
    return kExitUsage;
  }
  auto opened = data::openDataset(cmd.data, options.value());
  if (!opened) {
    printError("info", opened.error().message);
    return exitCodeOf(opened.error());
  }
  const data::Dataset& d = *opened.value();
  for (const auto& w : d.warnings()) spdlog::warn("{}", w);
  std::vector<const data::Variable*> vars;
  if (!cmd.variable.empty()) {
    auto v = d.variable(cmd.variable);
    if (!v) {
      printError("info", v.error().message);
      return kExitFailure;
    }
    vars.push_back(v.value());
  } else {
    for (const auto& v : d.variables()) vars.push_back(&v);
  }
  auto variables = variablesJson(d, vars);
  if (!variables) {
    printError("info", variables.error().message);
    return kExitFailure;
  }
  const nlohmann::ordered_json j = describe(d, std::move(variables.value()));
  if (cmd.json)
    std::printf("%s\n", j.dump(2).c_str());
  else
    printDescription(d, j);
  return kExitOk;
}

int runMakeIsabel(const MakeIsabelCommand& cmd) {
  auto options = parseOpenOptions(cmd.grid);
  if (!options) {
    printError("make-isabel", options.error().message);
    return kExitUsage;
  }
  std::size_t first = 1, last = data::isabel::kSteps;
  if (!cmd.steps.empty()) {
    auto steps = parseSteps(cmd.steps);
    if (!steps) {
      printError("make-isabel", steps.error().message);
      return kExitUsage;
    }
    std::tie(first, last) = steps.value();
  }
  auto dataset = data::openDataset("synthetic:isabel", options.value());
  if (!dataset) {
    printError("make-isabel", dataset.error().message);
    return exitCodeOf(dataset.error());
  }
  const data::Dataset& d = *dataset.value();
  std::vector<std::string> vars;
  if (!cmd.varsGiven) {
    for (const auto& v : d.variables()) vars.push_back(v.name);
  } else {
    std::size_t start = 0;
    while (start <= cmd.vars.size()) {
      const std::size_t comma = std::min(cmd.vars.find(',', start), cmd.vars.size());
      const std::string name = cmd.vars.substr(start, comma - start);
      if (name.empty()) {
        printError("make-isabel", fmt::format("--vars '{}': an empty name; expected a "
                                              "comma-separated list of variables",
                                              cmd.vars));
        return kExitUsage;
      }
      if (auto v = d.variable(name); !v) {
        printError("make-isabel", "--vars: " + v.error().message);
        return kExitUsage;
      }
      vars.push_back(name);
      start = comma + 1;
    }
  }
  std::error_code ec;
  const bool existed = std::filesystem::exists(cmd.out, ec);
  std::filesystem::create_directories(cmd.out, ec);
  if (ec || !std::filesystem::is_directory(cmd.out)) {
    printError("make-isabel", fmt::format("--out {}: cannot create folder: {}", cmd.out,
                                          ec ? ec.message() : "not a folder"));
    return kExitFailure;
  }
  // A failure takes back the folder it made, when nothing else is in it.
  const auto failed = [&](const std::string& message) {
    printError("make-isabel", message);
    std::error_code e;
    if (!existed && std::filesystem::is_empty(cmd.out, e)) std::filesystem::remove(cmd.out, e);
    return kExitFailure;
  };
  // Progress is information: shown at the default log level, not under --log-level warn.
  const bool show = spdlog::default_logger()->should_log(spdlog::level::info);
  const bool tty = ::isatty(STDERR_FILENO) != 0;
  auto progress = [&](std::size_t done, std::size_t total) {
    if (!show) return;
    const int width = 30;
    const int filled = int(double(width) * double(done) / double(total));
    std::fprintf(stderr, "%smake-isabel [%s%s] %zu/%zu steps written%s", tty ? "\r" : "",
                 std::string(std::size_t(filled), '#').c_str(),
                 std::string(std::size_t(width - filled), '.').c_str(), done, total,
                 tty && done < total ? "" : "\n");
  };
  if (cmd.format == "nc") {
    const std::string file = (std::filesystem::path(cmd.out) / "isabel.nc").string();
    if (auto s = data::isabel::writeNetcdf(d, file, vars, first - 1, last - 1, progress); !s)
      return failed(s.error().message);
    std::printf("%s\n", file.c_str());
    return kExitOk;
  }
  if (auto s = data::isabel::writeRaw(d, cmd.out, vars, first - 1, last - 1, progress); !s)
    return failed(s.error().message);
  std::printf("%s\n", cmd.out.c_str());
  return kExitOk;
}

}  // namespace atmo::app
