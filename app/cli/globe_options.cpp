#include "cli/globe_options.hpp"

#include <fmt/format.h>
#include <spdlog/spdlog.h>

#include <cmath>
#include <cstdlib>
#include <algorithm>
#include <filesystem>
#include <limits>
#include <tuple>

#include "atmoglobe/core/parse.hpp"
#include "atmoglobe/geo/earth.hpp"
#include "atmoglobe/globe/vectors.hpp"

namespace atmo::app {

std::string systemDataPath(const std::string& underShare) {
  const char* root = std::getenv("ATMOGLOBE_SYSTEM_DATA");
  return std::string(root != nullptr && *root != '\0' ? root : "/usr/share") + "/" + underShare;
}

void addGlobeOptions(CLI::App& c, GlobeOptionsText& t) {
  c.add_option("--terrain", t.terrain,
               "Elevation: etopo20, etopo5 (finer, 37 MB), none, or a CF NetCDF file with a 2D "
               "lon/lat variable in metres")
      ->capture_default_str();
  c.add_option("--imagery", t.imagery,
               "Image draped on the terrain: default (xplanet's earth.jpg), none (hypsometric "
               "colours), or any equirectangular JPEG/PNG covering -180..180, north row first")
      ->capture_default_str();
  c.add_flag("--sea-floor", t.seaFloor, "Draw ocean depths (default: the sea is flat at 0 m)");
  c.add_option("--max-sse", t.maxScreenError,
               "Largest terrain error on screen, pixels (0.25..64); tiles refine until below")
      ->capture_default_str();
  c.add_option("--overlay", t.overlay,
               "GeoJSON file of points and lines to draw (names from properties.name; a third "
               "coordinate is an altitude in metres, otherwise on the terrain)");
  c.add_option("--globe-opacity", t.globeOpacity,
               "Opacity of the ground (0.05..1); below 1 data under the surface shows through")
      ->capture_default_str();
  c.add_option("--sun", t.sun,
               "LON,LAT of the sub-solar point in degrees; default lights from above the camera");
}

Status validateGlobeOptions(const GlobeOptionsText& t, scene::FrameSettings& frame) {
  if (!(t.maxScreenError >= 0.25 && t.maxScreenError <= 64.0))
    return makeError(fmt::format("--max-sse {}: expected pixels from 0.25 to 64", t.maxScreenError));
  frame.terrain.maxScreenErrorPx = t.maxScreenError;
  if (!(t.globeOpacity >= 0.05 && t.globeOpacity <= 1.0))
    return makeError(fmt::format("--globe-opacity {}: expected 0.05..1", t.globeOpacity));
  frame.globeOpacity = t.globeOpacity;
  if (!t.sun.empty()) {
    const char* expected = "LON,LAT in degrees with latitude in -90..90";
    auto v = parseNumberList("--sun", t.sun, 2, expected);
    if (!v) return v.error();
    const double lon = (*v)[0], lat = (*v)[1];
    if (std::abs(lat) > 90.0) return makeError(fmt::format("--sun '{}': expected {}", t.sun, expected));
    frame.sunDirection = geo::surfaceNormal(geo::radians(lon), geo::radians(lat));
  }
  return Ok{};
}

namespace {

bool exists(const std::string& path) {
  std::error_code ec;
  return std::filesystem::is_regular_file(path, ec);
}

}  // namespace

Result<LoadedGlobe> loadGlobe(const GlobeOptionsText& t, const scene::Layers& layers) {
  LoadedGlobe g;
  if (!t.overlay.empty()) {
    auto overlay = globe::readGeoJson(t.overlay);
    if (!overlay) return makeError("--overlay " + overlay.error().message);
    g.overlay = std::move(overlay.value());
  }
  for (const auto& [layer, kind, out] :
       {std::tuple{scene::Layer::Coastlines, globe::GshhgKind::Shorelines, &g.coastlines},
        std::tuple{scene::Layer::Borders, globe::GshhgKind::Borders, &g.borders}}) {
    if (!layers.has(layer)) continue;
    auto levels = globe::readGshhgLevels(systemDataPath(kGshhgFolder), kind);
    if (!levels) return levels.error();
    // Finest first: the renderer takes the first level whose height bound holds the camera.
    for (auto& level : levels.value()) {
      scene::OverlayLevel l{level.toleranceMeters, std::move(level.lines), {}};
      if (level.bins)  // the high and full resolutions: read by cell as views need them
        l.cells = [bins = level.bins](int cell) { return bins->near(cell); };
      out->push_back(std::move(l));
    }
    if (out->empty())
      spdlog::warn("{}: no {}*.nc in {}; install the Debian package gmt-gshhg-low (and "
                   "gmt-gshhg-high and -full for close views)",
                   layer == scene::Layer::Coastlines ? "coastlines" : "borders",
                   kind == globe::GshhgKind::Shorelines ? "binned_GSHHS_" : "binned_border_",
                   systemDataPath(kGshhgFolder));
  }
  const bool wantsTiles =
      layers.has(scene::Layer::Terrain) || layers.has(scene::Layer::Imagery);
  if (!wantsTiles) return g;

  globe::Heightfield heights;
  if (layers.has(scene::Layer::Terrain) && t.terrain != "none") {
    const bool named = t.terrain == "etopo20" || t.terrain == "etopo5";
    const std::string path = t.terrain == "etopo20"  ? systemDataPath(kEtopo20)
                             : t.terrain == "etopo5" ? systemDataPath(kEtopo5)
                                                     : t.terrain;
    if (named && !exists(path)) {
      spdlog::warn("terrain: {} is missing; install the Debian package ferret-datasets "
                   "(drawing the sea-level sphere)",
                   path);
    } else {
      auto loaded = globe::Heightfield::load(path);
      if (!loaded) return makeError("--terrain " + loaded.error().message);
      heights = std::move(loaded.value());
    }
  }
  g.terrain = globe::TerrainModel::build(std::move(heights), t.seaFloor);

  if (layers.has(scene::Layer::Imagery) && t.imagery != "none") {
    const bool byDefault = t.imagery == "default";
    const std::string path = byDefault ? systemDataPath(kEarthImage) : t.imagery;
    if (byDefault && !exists(path)) {
      spdlog::warn("imagery: {} is missing; install the Debian package xplanet-images "
                   "(drawing elevation colours)",
                   path);
    } else {
      auto image = io::readImage(path);
      if (!image) return makeError("--imagery " + image.error().message);
      if (image->width < 2 || image->height < 2)
        return makeError(fmt::format("--imagery {}: {}x{} pixels is too small", path,
                                     image->width, image->height));
      g.imagery = std::move(image.value());
    }
  }
  return g;
}

void applyGlobe(const LoadedGlobe& g, scene::Renderer& renderer) {
  renderer.setOverlay(scene::Overlay::Coastlines, g.coastlines);
  renderer.setOverlay(scene::Overlay::Borders, g.borders);
  renderer.setTerrain(g.terrain);
  if (!renderer.loadLabelFont(systemDataPath(kLabelFont)))
    spdlog::warn("labels: {} is missing; install the Debian package fonts-dejavu-core (marks "
                 "are drawn without text)",
                 systemDataPath(kLabelFont));
  if (g.overlay) {
    renderer.setOverlay(scene::Overlay::User,
                        {{0.0, g.overlay->lines}});
    std::vector<scene::OverlayMark> marks;
    for (const auto& p : g.overlay->points)
      marks.push_back({p.position.x, p.position.y, p.position.z, p.name, true, 2});
    // A named line is labelled at its middle point.
    for (const auto& line : g.overlay->lines) {
      if (line.name.empty()) continue;
      const glm::dvec3& mid = line.points[line.points.size() / 2];
      marks.push_back({mid.x, mid.y, mid.z, line.name, false, 2});
    }
    renderer.setMarks(scene::Overlay::User, std::move(marks));
  }
  if (g.imagery) renderer.setImagery(*g.imagery);
}

}  // namespace atmo::app
