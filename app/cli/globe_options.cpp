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

#include <glm/geometric.hpp>

namespace atmo::app {

std::string systemDataPath(const std::string& underShare) {
  const char* root = std::getenv("ATMOGLOBE_SYSTEM_DATA");
  return std::string(root != nullptr && *root != '\0' ? root : "/usr/share") + "/" + underShare;
}

void addGlobeOptions(CLI::App& c, GlobeOptionsText& t) {
  c.add_option("--terrain", t.terrain,
               "Elevation: etopo20, etopo5 (finer, 37 MB), none, a CF NetCDF file with a 2D "
               "lon/lat variable in metres, or a georeferenced DEM GDAL reads (GeoTIFF, COG, a "
               "VRT of SRTM tiles; metres), drawn over etopo20 where it has data")
      ->capture_default_str();
  c.add_option("--imagery", t.imagery,
               "Image draped on the terrain: default (xplanet's earth.jpg), none (hypsometric "
               "colours), an equirectangular JPEG/PNG covering -180..180 (north row first), or "
               "a georeferenced 8-bit raster GDAL reads (GeoTIFF, COG, VRT; any size, any "
               "coordinate system), drawn where it lies, over the default image")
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
  c.add_option("--translucent-layers", t.translucentLayers,
               fmt::format("How many translucent surfaces (a slice or curtain with opacity below "
                           "1) a pixel blends with the volume in depth order (1..{}); past that, "
                           "the nearest ones",
                           frame::TranslucentLayers::kMaxLayers))
      ->capture_default_str();
  c.add_option("--model", t.models,
               "A glTF 2.0 model (.gltf, .glb) standing on the globe: "
               "FILE@LON,LAT,ALT_M[,HEADING,PITCH,ROLL[,SCALE]] in degrees and metres, its +Y up "
               "and its front (+Z) towards the heading; ALT_M above sea level, or ground (on "
               "the terrain drawn) or ground+M (M above it); the altitude is exaggerated with "
               "the scene; repeatable")
      ->expected(1)
      ->take_all();
  c.add_option("--model-min-px", t.modelMinPixels,
               "The fewest pixels a model spans on screen (0..1000): farther away it is drawn "
               "larger, so a small model stays visible; 0 keeps it true to scale")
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
  if (!(t.translucentLayers >= 1 && t.translucentLayers <= frame::TranslucentLayers::kMaxLayers))
    return makeError(fmt::format("--translucent-layers {}: expected 1..{}", t.translucentLayers,
                                 frame::TranslucentLayers::kMaxLayers));
  frame.translucentLayers = t.translucentLayers;
  if (!(t.modelMinPixels >= 0.0 && t.modelMinPixels <= 1000.0))
    return makeError(fmt::format("--model-min-px {}: expected pixels from 0 to 1000", t.modelMinPixels));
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

std::string lowerExtension(const std::string& path) {
  std::string ext = std::filesystem::path(path).extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(),
                 [](unsigned char c) { return char(std::tolower(c)); });
  return ext;
}

// A plain picture (stb reads it whole, as a global equirectangular image), not a raster for GDAL.
bool isPlainImage(const std::string& path) {
  const std::string ext = lowerExtension(path);
  return ext == ".jpg" || ext == ".jpeg" || ext == ".png";
}

bool isNetcdf(const std::string& path) {
  const std::string ext = lowerExtension(path);
  return ext == ".nc" || ext == ".cdf" || ext == ".nc4" || ext == ".netcdf";
}

Result<globe::Heightfield> loadHeights(const std::string& path, bool named) {
  if (named && !exists(path)) {
    spdlog::warn("terrain: {} is missing; install the Debian package ferret-datasets "
                 "(drawing the sea-level sphere)",
                 path);
    return globe::Heightfield{};
  }
  auto loaded = globe::Heightfield::load(path);
  if (!loaded) return makeError("--terrain " + loaded.error().message);
  return loaded;
}

Result<globe::Heightfield> loadTerrain(const GlobeOptionsText& t, const scene::Layers& layers) {
  if (!layers.has(scene::Layer::Terrain) || t.terrain == "none") return globe::Heightfield{};
  if (t.terrain == "etopo20" || t.terrain == "etopo5")
    return loadHeights(systemDataPath(t.terrain == "etopo20" ? kEtopo20 : kEtopo5), true);
  if (isNetcdf(t.terrain)) return loadHeights(t.terrain, false);
  // A DEM through GDAL, over etopo20 where it has no data.
  auto raster = io::Raster::open(t.terrain);
  if (!raster) return makeError("--terrain " + raster.error().message);
  if ((*raster)->byteData())
    spdlog::warn("--terrain {}: 8-bit bands; an elevation in metres was expected (is it "
                 "imagery? --imagery draws it)",
                 t.terrain);
  auto outside = loadHeights(systemDataPath(kEtopo20), true);
  if (!outside) return outside.error();
  auto dem = globe::Heightfield::fromRaster(*raster, std::move(outside.value()));
  if (!dem) return makeError("--terrain " + dem.error().message);
  spdlog::info("terrain: {} ({}, {}), {}×{} samples of {:.5f}° over {:.3f}..{:.3f}°E, "
               "{:.3f}..{:.3f}°N; etopo20 outside",
               t.terrain, (*raster)->driver(), (*raster)->crsName(), dem->columns(), dem->rows(),
               geo::degrees(dem->cellRadians()), (*raster)->bounds().west,
               (*raster)->bounds().east, (*raster)->bounds().south, (*raster)->bounds().north);
  return dem;
}

Result<io::Image> readPlainImage(const std::string& path) {
  auto image = io::readImage(path);
  if (!image) return makeError("--imagery " + image.error().message);
  if (image->width < 2 || image->height < 2)
    return makeError(
        fmt::format("--imagery {}: {}x{} pixels is too small", path, image->width, image->height));
  return image;
}

// Plain pictures up to this size are one texture (every GL 4.5 driver holds 16384); larger ones
// are cut into tiles like a georeferenced raster.
constexpr int kLargestPlainImage = 8192;

// The global texture a georeferenced raster's tiles lie over: its own reduced copy when it
// covers the globe, else the default image (or none). @p plain: an equirectangular picture.
Status loadImageryRaster(const std::string& path, bool plain, LoadedGlobe& g) {
  auto raster = plain ? io::Raster::openEquirectangular(path) : io::Raster::open(path);
  if (!raster) return makeError("--imagery " + raster.error().message);
  const io::Raster& r = **raster;
  if (!r.byteData())
    return makeError(fmt::format("--imagery {}: bands are not 8-bit; imagery must be grey, "
                                 "paletted, RGB or RGBA bytes (an elevation goes to --terrain)",
                                 path));
  const io::LonLatBox& b = r.bounds();
  const bool global = b.east - b.west >= 359.0 && b.south <= -89.0 && b.north >= 89.0;
  if (global) {
    // The default image's size at most (2048 × 1024, 20 km a pixel): tiles add the detail
    // where a view needs it, so a far view costs what the default's does.
    auto copy = r.readRgba({-180.0, -90.0, 180.0, 90.0}, std::min(r.width(), 2048),
                           std::min(r.height(), 1024));
    if (!copy) return makeError("--imagery " + copy.error().message);
    g.imagery = std::move(copy.value());
    g.imageryIsRaster = true;
  } else if (const std::string base = systemDataPath(kEarthImage); exists(base)) {
    auto image = readPlainImage(base);
    if (!image) return image.error();
    g.imagery = std::move(image.value());
  }
  spdlog::info("imagery: {} ({}, {}{}), {}×{} pixels of {:.5f}° over {:.3f}..{:.3f}°E, "
               "{:.3f}..{:.3f}°N",
               path, r.driver(), r.crsName(), r.reprojected() ? ", reprojected" : "", r.width(),
               r.height(), r.pixelLon(), b.west, b.east, b.south, b.north);
  g.imageryRaster = std::move(raster.value());
  return Ok{};
}

Status loadImagery(const GlobeOptionsText& t, LoadedGlobe& g) {
  const bool byDefault = t.imagery == "default";
  const std::string path = byDefault ? systemDataPath(kEarthImage) : t.imagery;
  if (byDefault && !exists(path)) {
    spdlog::warn("imagery: {} is missing; install the Debian package xplanet-images "
                 "(drawing elevation colours)",
                 path);
    return Ok{};
  }
  if (!byDefault && !isPlainImage(path)) return loadImageryRaster(path, false, g);
  if (const auto size = io::imageSize(path);
      size && std::max(size->first, size->second) > kLargestPlainImage)
    return loadImageryRaster(path, true, g);
  auto image = readPlainImage(path);
  if (!image) return image.error();
  g.imagery = std::move(image.value());
  return Ok{};
}

}  // namespace

Result<LoadedGlobe> loadGlobe(const GlobeOptionsText& t, const scene::Layers& layers) {
  LoadedGlobe g;
  for (const std::string& text : t.models) {
    auto parsed = globe::parseModelOption(text);
    if (!parsed) return parsed.error();
    auto model = globe::loadGltf(parsed->first);
    if (!model) return makeError("--model " + model.error().message);
    spdlog::info("model: {}, {} triangles, {:.1f} m across, at {:.5f}°E {:.5f}°N {:.0f} m",
                 parsed->first, (*model)->triangles,
                 glm::length((*model)->boundsMax - (*model)->boundsMin) * parsed->second.scale,
                 parsed->second.longitudeDeg, parsed->second.latitudeDeg,
                 parsed->second.altitudeMeters);
    parsed->second.minimumPixels = t.modelMinPixels;
    g.models.push_back({std::move(model.value()), parsed->second, true});
  }
  if (!t.overlay.empty()) {
    auto overlay = globe::readGeoJson(t.overlay);
    if (!overlay) return makeError("--overlay " + overlay.error().message);
    g.overlay = std::move(overlay.value());
  }
  for (const auto& [layer, kind, out] :
       {std::tuple{scene::Layer::Coastlines, globe::GshhgKind::Shorelines, &g.coastlines},
        std::tuple{scene::Layer::Borders, globe::GshhgKind::Borders, &g.borders},
        std::tuple{scene::Layer::Rivers, globe::GshhgKind::Rivers, &g.rivers}}) {
    if (!layers.has(layer) && !t.everyOverlay) continue;
    auto levels = globe::readGshhgLevels(systemDataPath(kGshhgFolder), kind);
    if (!levels) return levels.error();
    // Finest first: the renderer takes the first level whose height bound holds the camera.
    for (auto& level : levels.value()) {
      scene::OverlayLevel l{level.toleranceMeters, std::move(level.lines), {}};
      if (level.bins)  // the high and full resolutions: read by cell as views need them
        l.cells = [bins = level.bins](int cell) { return bins->near(cell); };
      out->push_back(std::move(l));
    }
    if (out->empty() && layers.has(layer))
      spdlog::warn("{}: no {}*.nc in {}; install the Debian package gmt-gshhg-low (and "
                   "gmt-gshhg-high and -full for close views)",
                   kind == globe::GshhgKind::Shorelines ? "coastlines"
                   : kind == globe::GshhgKind::Rivers   ? "rivers"
                                                        : "borders",
                   kind == globe::GshhgKind::Shorelines ? "binned_GSHHS_"
                   : kind == globe::GshhgKind::Rivers   ? "binned_river_"
                                                        : "binned_border_",
                   systemDataPath(kGshhgFolder));
  }
  const bool wantsTiles =
      layers.has(scene::Layer::Terrain) || layers.has(scene::Layer::Imagery);
  if (!wantsTiles) return g;

  auto heights = loadTerrain(t, layers);
  if (!heights) return heights.error();
  g.terrain = globe::TerrainModel::build(std::move(heights.value()), t.seaFloor);
  if (layers.has(scene::Layer::Imagery) && t.imagery != "none")
    if (auto s = loadImagery(t, g); !s) return s.error();
  return g;
}

void applyGlobe(const LoadedGlobe& g, scene::Renderer& renderer) {
  renderer.setOverlay(scene::Overlay::Coastlines, g.coastlines);
  renderer.setOverlay(scene::Overlay::Borders, g.borders);
  renderer.setOverlay(scene::Overlay::Rivers, g.rivers);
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
  renderer.setImageryRaster(g.imageryRaster, g.imageryIsRaster);
  renderer.setModels(g.models);
}

Result<std::vector<std::shared_ptr<const globe::Model>>> loadTrackModels(
    const film::CameraPath& path, const std::string& pathFile) {
  std::vector<std::shared_ptr<const globe::Model>> models;
  for (std::size_t i = 0; i < path.models.size(); ++i) {
    std::filesystem::path file = path.models[i].file;
    if (file.is_relative()) file = std::filesystem::path(pathFile).parent_path() / file;
    auto model = globe::loadGltf(file.string());
    if (!model) return makeError(fmt::format("{}: models[{}]: {}", pathFile, i, model.error().message));
    models.push_back(std::move(model.value()));
  }
  return models;
}

std::vector<globe::PlacedModel> modelsOnFilm(
    std::vector<globe::PlacedModel> fixed, const film::CameraPath& path,
    const std::vector<std::shared_ptr<const globe::Model>>& tracked, double seconds,
    double minimumPixels) {
  for (std::size_t i = 0; i < tracked.size() && i < path.models.size(); ++i) {
    const film::ModelPose p = film::modelPoseAt(path.models[i], seconds);
    const globe::ModelPlacement place{p.longitudeDeg, p.latitudeDeg, p.altitudeMeters,
                                      p.headingDeg,   p.pitchDeg,    p.rollDeg,
                                      path.models[i].scale, minimumPixels};
    fixed.push_back({tracked[i], place, true});
  }
  return fixed;
}

}  // namespace atmo::app
