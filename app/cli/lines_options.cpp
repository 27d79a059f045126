#include "cli/lines_options.hpp"

#include <fmt/format.h>
#include <spdlog/spdlog.h>

#include "cli/command_line.hpp"
#include "cli/options.hpp"
#include "cli/points.hpp"
#include "atmoglobe/core/parse.hpp"

namespace atmo::app {

void addLinesOptions(CLI::App& c, LinesOptionsText& t) {
  c.add_option("--streamlines", t.streamlines,
               "Streamlines of the wind at the picture's time from seeds: \"LON,LAT,ALT_M;...\", "
               "\"line:A;B:N\" or \"box:A;B:NXxNYxNZ\" (A, B: LON,LAT,ALT_M)");
  c.add_option("--trajectories", t.trajectories,
               "Trajectories (pathlines through the steps) from the picture's time, seeds as --streamlines");
  c.add_option("--line-hours", t.hours, "How long each streamline or trajectory runs, hours")
      ->check(within(flow::kHoursLimits))->capture_default_str();
  c.add_option("--wind", t.wind, "The wind's variables U,V[,W] for lines and barbs (default: the data's, by standard name or name)");
  c.add_option("--line-colour", t.colour, "The variable the lines are coloured by (default: the wind's speed)");
  c.add_option("--tube-km", t.tubeKm, "The tubes' radius, km (default: the data's diagonal / 400)")
      ->check(within(flow::kTubeKmLimits));
  c.add_option("--barbs", t.barbs,
               "Wind barbs on a level: metres above sea level, ground (the data's lowest level) or NNNhPa");
  c.add_option("--barb-style", t.barbStyle, "barbs (WMO, knots) or arrows (length by speed)")
      ->capture_default_str();
  c.add_option("--barb-spacing", t.barbSpacing, "The barbs' spacing on screen, pixels")
      ->check(within(flow::kBarbSpacingLimits))->capture_default_str();
}

Result<std::optional<BarbsRequest>> parseBarbsOptions(const LinesOptionsText& t) {
  if (t.barbs.empty()) return std::optional<BarbsRequest>();
  BarbsRequest r;
  r.level = t.barbs;
  r.wind = t.wind;
  r.layout.spacingPx = t.barbSpacing;
  if (t.barbStyle == "barbs")
    r.layout.style = flow::GlyphStyle::Barbs;
  else if (t.barbStyle == "arrows")
    r.layout.style = flow::GlyphStyle::Arrows;
  else
    return makeUsageError(fmt::format("--barb-style '{}': expected barbs or arrows", t.barbStyle));
  const bool named = r.level == "ground" || (r.level.size() > 3 && r.level.substr(r.level.size() - 3) == "hPa");
  if (!named && !parseNumber(r.level))
    return makeUsageError(fmt::format(
        "--barbs '{}': expected a height in metres above sea level, ground or NNNhPa", r.level));
  return std::optional<BarbsRequest>(std::move(r));
}

namespace {

// The level's height, metres above sea level, on @p d.
Result<double> barbLevel(const std::string& level, const data::Dataset& d) {
  const auto [bottom, top] = d.levelBounds();
  double h = 0.0;
  if (level == "ground") {
    h = bottom;
  } else if (level.size() > 3 && level.substr(level.size() - 3) == "hPa") {
    const auto p = parseNumber(level.substr(0, level.size() - 3));
    if (!p || !(*p > 0.0 && *p <= 1100.0))
      return makeUsageError(fmt::format("--barbs '{}': expected a pressure in (0, 1100] hPa", level));
    h = data::pressureToAltitude(*p * 100.0);
  } else {
    h = *parseNumber(level);
  }
  if (h < bottom || h > top)
    return makeUsageError(fmt::format("--barbs '{}': {:.0f} m lies outside the data's heights {:.0f}..{:.0f} m",
                                      level, h, bottom, top));
  return h;
}

}  // namespace

Result<std::shared_ptr<WindGlyphs>> WindGlyphs::make(std::shared_ptr<const data::Dataset> d,
                                                     const BarbsRequest& r, const geo::GeoExtent& extent) {
  auto names = flow::findWind(*d, r.wind, "--wind");
  if (!names) return names.error();
  auto h = barbLevel(r.level, *d);
  if (!h) return h.error();
  flow::GlyphLayout layout = r.layout;
  layout.heightMeters = h.value();
  return std::shared_ptr<WindGlyphs>(new WindGlyphs(std::move(d), std::move(names.value()), layout, extent));
}

Result<flow::ViewGlyphs> WindGlyphs::at(const geo::Camera& camera, double k, double step) {
  const double t = flow::timeOfStep(*dataset_, step);
  if (t != prepared_) {
    if (auto s = wind_.prepare(t, t); !s) return s.error();
    prepared_ = t;
  }
  return flow::glyphsForView(camera, k, extent_, layout_, flow::groundWindOf(wind_, t));
}

Status loadBarbs(ViewOptions& o) {
  if (!o.barbs) return Ok{};
  const auto& data = o.file ? o.file : o.dataset;
  if (!data) return makeUsageError("--barbs: no data with a wind (the data opened as 2D fields only)");
  auto glyphs = WindGlyphs::make(data, *o.barbs, o.dataExtent);
  if (!glyphs) return glyphs.error();
  o.glyphs = std::move(glyphs.value());
  spdlog::info("barbs: {} at {:.0f} m", o.barbs->layout.style == flow::GlyphStyle::Barbs ? "barbs" : "arrows",
               o.glyphs->layout().heightMeters);
  return Ok{};
}

Status applyGlyphs(WindGlyphs* glyphs, scene::Renderer& renderer, const geo::Camera& camera, double k,
                   double step) {
  if (!glyphs) return Ok{};
  auto g = glyphs->at(camera, k, step);
  if (!g) return g.error();
  renderer.setOverlay(scene::Overlay::Wind, {{0.0, std::move(g->lines)}});
  return Ok{};
}

Result<std::optional<flow::SceneLinesRequest>> parseLinesOptions(const LinesOptionsText& t) {
  if (t.streamlines.empty() && t.trajectories.empty()) return std::optional<flow::SceneLinesRequest>();
  if (!t.streamlines.empty() && !t.trajectories.empty())
    return makeUsageError("--streamlines and --trajectories: expected one of them");
  const bool paths = !t.trajectories.empty();
  auto seeds = parseSeedSpec(paths ? "--trajectories" : "--streamlines", paths ? t.trajectories : t.streamlines);
  if (!seeds) return seeds.error();
  flow::SceneLinesRequest r;
  r.seeds = std::move(seeds.value());
  r.pathlines = paths;
  r.trace.durationSeconds = t.hours * 3600.0;
  r.wind = t.wind;
  r.colourBy = t.colour;
  r.tubeKm = t.tubeKm;
  return std::optional<flow::SceneLinesRequest>(std::move(r));
}

Result<std::shared_ptr<LineTubes>> LineTubes::make(flow::SceneLines lines, double k) {
  auto model = flow::tubeModel(lines.sampled.lines, lines.colourValues, lines.style, k);
  if (!model) return model.error();
  return std::shared_ptr<LineTubes>(new LineTubes(std::move(lines), std::move(model.value()), k));
}

const globe::PlacedModel& LineTubes::at(double k) {
  if (k != k_) {
    // The same lines at another k cannot fail where they did not at the first.
    if (auto model = flow::tubeModel(lines_.sampled.lines, lines_.colourValues, lines_.style, k)) {
      model_ = std::move(model.value());
      k_ = k;
    }
  }
  return model_;
}

std::vector<globe::PlacedModel> withTubes(std::vector<globe::PlacedModel> models, LineTubes* tubes,
                                          double k) {
  if (tubes) models.push_back(tubes->at(k));
  return models;
}

Status loadLines(ViewOptions& o) {
  if (!o.lines) return Ok{};
  const auto& data = o.file ? o.file : o.dataset;
  if (!data) return makeUsageError("--streamlines: no data to trace (the data opened as 2D fields only)");
  const double step = o.loaded ? o.loaded->time : o.volume.time;
  auto traced = flow::traceSceneLines(data, *o.lines, step);
  if (!traced) return traced.error();
  if (!traced->windLeftOut.empty())
    spdlog::warn("{}: no upward wind, the lines keep their height", traced->windLeftOut);
  std::size_t points = 0;
  for (const auto& l : traced->sampled.lines) points += l.points.size();
  spdlog::info("{}: {} lines, {} points, coloured by {} ({:.3g}..{:.3g} {}), tubes {:.1f} km",
               o.lines->pathlines ? "trajectories" : "streamlines", traced->sampled.lines.size(), points,
               traced->colourName, traced->style.minValue, traced->style.maxValue, traced->colourUnits,
               traced->style.radiusMeters / 1000.0);
  auto tubes = LineTubes::make(std::move(traced.value()), o.frame.exaggeration);
  if (!tubes) return makeError((o.lines->pathlines ? "--trajectories: " : "--streamlines: ") + tubes.error().message);
  o.tubes = std::move(tubes.value());
  spdlog::info("tubes: {} triangles", o.tubes->at(o.frame.exaggeration).model->triangles);
  return Ok{};
}

}  // namespace atmo::app
