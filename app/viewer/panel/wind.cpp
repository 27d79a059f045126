// The panel's Wind section: streamlines or trajectories traced from a box of seeds around the
// view's target (on a worker: the wind's steps are read there), and barbs or arrows on a level
// (docs/USER_GUIDE.md, "Streamlines and trajectories").
// A part of ViewerSession (app/viewer/session.hpp): each panel section is its own file.
#include <fmt/format.h>
#include <imgui.h>

#include <chrono>
#include <cmath>

#include "atmoglobe/flow/seeds.hpp"
#include "atmoglobe/geo/earth.hpp"
#include "viewer/session.hpp"
#include "viewer/ui_map.hpp"

namespace atmo::app {

namespace {

// The seeds of a box of half-side @p halfKm around (@p lon, @p lat), @p n a side, @p levels
// heights from @p bottom to @p top.
std::vector<geo::Cartographic> boxSeeds(double lon, double lat, double halfKm, int n, int levels,
                                        double bottom, double top) {
  const double dLat = halfKm * 1000.0 / geo::kEarthRadiusMeters;
  const double dLon = dLat / std::max(std::cos(lat), 0.05);
  return flow::seedsInBox({lon - dLon, lat - dLat, bottom}, {lon + dLon, lat + dLat, top}, std::size_t(n),
                          std::size_t(n), std::size_t(levels));
}

}  // namespace

void ViewerSession::panelWind(scene::Renderer& renderer, const geo::LookAt& lookAt) {
  WindPanel& w = wind_;
  ImGui::SliderInt("Seeds a side", &w.seeds, 1, 30);
  ImGui::SliderInt("Heights", &w.levels, 1, 4);
  ImGui::SliderFloat("Box half-side", &w.boxKm, 20.0f, 3000.0f, "%.0f km", ImGuiSliderFlags_Logarithmic);
  ImGui::DragFloatRange2("Seed heights", &w.bottomM, &w.topM, 50.0f, 0.0f, 30000.0f, "%.0f m");
  ImGui::SliderFloat("Hours", &w.hours, 0.25f, 48.0f, "%.2f h", ImGuiSliderFlags_Logarithmic);
  ImGui::Checkbox("Trajectories (through the steps)", &w.pathlines);
  const bool busy = tracing_.valid();
  ImGui::BeginDisabled(busy);
  const bool trace = uimap::button("Trace at the target");
  ImGui::EndDisabled();
  if (trace && !busy) {
    flow::SceneLinesRequest r;
    r.seeds = boxSeeds(lookAt.longitudeRadians, lookAt.latitudeRadians, double(w.boxKm), w.seeds,
                       w.levels, double(w.bottomM), double(std::max(w.topM, w.bottomM)));
    r.pathlines = w.pathlines;
    r.trace.durationSeconds = double(w.hours) * 3600.0;
    const auto& a = r.seeds.front(), &b = r.seeds.back();
    w.seedsText = fmt::format("box:{:.6f},{:.6f},{:.1f};{:.6f},{:.6f},{:.1f}:{}x{}x{}", geo::degrees(a.longitudeRadians),
                              geo::degrees(a.latitudeRadians), double(w.bottomM), geo::degrees(b.longitudeRadians),
                              geo::degrees(b.latitudeRadians), double(std::max(w.topM, w.bottomM)), w.seeds, w.seeds, w.levels);
    w.drawnPathlines = w.pathlines;
    w.drawnHours = double(w.hours);
    if (tubes_) r.tubeKm = tubes_->lines().style.radiusMeters / 1000.0;  // the radius kept
    tracing_ = std::async(std::launch::async, [file = file_, r, t = time_] {
      return flow::traceSceneLines(file, r, t);
    });
    w.status = "tracing...";
  }
  ImGui::SameLine();
  if (ImGui::Button("Clear lines") && tubes_) {
    tubes_.reset();
    showModels(renderer, models_);
    w.status.clear();
  }
  if (!w.status.empty()) ImGui::TextWrapped("%s", w.status.c_str());
  ImGui::Separator();
  bool changed = ImGui::Checkbox("Barbs", &w.barbs);
  changed |= ImGui::Combo("Glyph", &w.barbStyle, "barbs (kt)\0arrows\0");
  changed |= ImGui::SliderFloat("Level", &w.barbLevelM, 0.0f, 20000.0f, "%.0f m");
  changed |= ImGui::SliderFloat("Spacing", &w.barbSpacing, float(flow::kBarbSpacingLimits.min), 120.0f, "%.0f px");
  if (changed) showBarbs(renderer);
  if (uimap::enabled()) {
    uimap::state("wind_status", w.status);
    uimap::state("lines", tubes_ ? tubes_->lines().sampled.lines.size() : 0);
  }
}

void ViewerSession::showBarbs(scene::Renderer& renderer) {
  glyphsView_.reset();
  if (!wind_.barbs) {
    glyphs_.reset();
    renderer.setOverlay(scene::Overlay::Wind, {});
    return;
  }
  BarbsRequest r;
  r.level = fmt::format("{}", wind_.barbLevelM);
  r.layout.spacingPx = double(wind_.barbSpacing);
  r.layout.style = wind_.barbStyle == 1 ? flow::GlyphStyle::Arrows : flow::GlyphStyle::Barbs;
  auto made = WindGlyphs::make(file_, r, dataExtent_);
  if (!made) {
    wind_.status = made.error().message;
    glyphs_.reset();
    renderer.setOverlay(scene::Overlay::Wind, {});
    return;
  }
  glyphs_ = std::move(made.value());
}

void ViewerSession::finishTracing(scene::Renderer& renderer, double k) {
  if (!tracing_.valid() || tracing_.wait_for(std::chrono::seconds(0)) != std::future_status::ready) return;
  auto traced = tracing_.get();
  if (!traced) {
    wind_.status = traced.error().message;
    return;
  }
  std::size_t points = 0;
  for (const auto& l : traced->sampled.lines) points += l.points.size();
  const std::size_t lines = traced->sampled.lines.size();
  auto tubes = LineTubes::make(std::move(traced.value()), k);
  if (!tubes) {
    wind_.status = tubes.error().message;
    return;
  }
  tubes_ = std::move(tubes.value());
  tubesK_ = k;
  showModels(renderer, models_);
  wind_.status = fmt::format("{} lines, {} points", lines, points);
}

}  // namespace atmo::app
