#include "cli/lines_options.hpp"

#include <fmt/format.h>
#include <spdlog/spdlog.h>

#include "cli/command_line.hpp"
#include "cli/options.hpp"
#include "cli/points.hpp"

namespace atmo::app {

void addLinesOptions(CLI::App& c, LinesOptionsText& t) {
  c.add_option("--streamlines", t.streamlines,
               "Streamlines of the wind at the picture's time from seeds: \"LON,LAT,ALT_M;...\", "
               "\"line:A;B:N\" or \"box:A;B:NXxNYxNZ\" (A, B: LON,LAT,ALT_M)");
  c.add_option("--trajectories", t.trajectories,
               "Trajectories (pathlines through the steps) from the picture's time, seeds as --streamlines");
  c.add_option("--line-hours", t.hours, "How long each streamline or trajectory runs, hours")
      ->check(within(flow::kHoursLimits))->capture_default_str();
  c.add_option("--line-wind", t.wind, "The wind's variables U,V[,W] (default: the data's, found by name)");
  c.add_option("--line-colour", t.colour, "The variable the lines are coloured by (default: the wind's speed)");
  c.add_option("--tube-km", t.tubeKm, "The tubes' radius, km (default: the data's diagonal / 400)")
      ->check(within(flow::kTubeKmLimits));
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
