// Georeferenced imagery and DEMs (GeoTIFFs made here) rendered headless: each draws where its
// georeferencing says, judged pixel by pixel from the ground point under each pixel; a raster
// in UTM lands on its footprint; tiles resolve a raster far finer than the global texture.
#include <catch2/catch.hpp>

#include <cmath>
#include <optional>

#include <glm/geometric.hpp>

#include "atmoglobe/geo/earth.hpp"
#include "atmoglobe/gl/debug.hpp"
#include "atmoglobe/globe/heightfield.hpp"
#include "atmoglobe/io/raster.hpp"
#include "atmoglobe/scene/renderer.hpp"
#include "geotiff.hpp"
#include "headless.hpp"
#include "scene_renderer.hpp"

using namespace atmo;

namespace {

constexpr int kW = 200, kH = 150;

using test::renderer;

std::filesystem::path scratch(const std::string& name) {
  const auto dir = std::filesystem::temp_directory_path() / "atmoglobe_test_raster_render";
  std::filesystem::create_directories(dir);
  return dir / name;
}

// A uniform green global image under the raster: what shows where the raster has no data.
io::Image greenWorld() {
  io::Image img(64, 32);
  for (int y = 0; y < 32; ++y)
    for (int x = 0; x < 64; ++x) {
      std::uint8_t* p = img.at(x, y);
      p[0] = 20, p[1] = 160, p[2] = 40, p[3] = 255;
    }
  return img;
}

// An 8-bit RGB GeoTIFF, magenta where @p magenta(x, y) of its pixel grid, green elsewhere.
template <typename F>
void writeImagery(const std::filesystem::path& path, int w, int h, std::array<double, 6> gt,
                  int epsg, F magenta) {
  test::GeoTiff t;
  t.width = w;
  t.height = h;
  t.bands = 3;
  t.type = GDT_Byte;
  t.transform = gt;
  t.epsg = epsg;
  t.values.resize(std::size_t(3 * w * h));
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      const bool m = magenta(x, y);
      const std::size_t i = std::size_t(x + w * y), plane = std::size_t(w * h);
      t.values[i] = m ? 255.0f : 20.0f;
      t.values[i + plane] = m ? 0.0f : 160.0f;
      t.values[i + 2 * plane] = m ? 255.0f : 40.0f;
    }
  test::writeGeoTiff(path, t, true);
}

bool isMagenta(const std::uint8_t* p) { return p[0] > 2 * p[1] + 20 && p[2] > 2 * p[1] + 20; }
bool isGreen(const std::uint8_t* p) { return p[1] > p[0] + 20 && p[1] > p[2] + 20; }

// The sea-level ground under pixel (x, y) (image rows from the top), degrees.
std::optional<geo::Cartographic> groundAt(const geo::Camera& c, int x, int y) {
  const glm::dvec3 d = c.rayDirection(x + 0.5, y + 0.5);
  const double t = geo::intersectSphere(c.positionMeters(), d, geo::kEarthRadiusMeters);
  if (t <= 0.0) return std::nullopt;
  return geo::toCartographic(c.positionMeters() + t * d);
}

io::Image render(const geo::Camera& camera, const char* layers) {
  scene::FrameSettings settings;
  settings.layers = scene::Layers::parse(layers).value();
  settings.sunDirection = glm::normalize(camera.positionMeters());  // overhead: flat ground lit alike
  REQUIRE(renderer().render(camera, settings).ok());
  REQUIRE(gl::debugErrorCount() == 0);
  return renderer().readOutput();
}

geo::Camera downAt(double lon, double lat, double rangeMeters) {
  geo::LookAt look;
  look.longitudeRadians = geo::radians(lon);
  look.latitudeRadians = geo::radians(lat);
  look.rangeMeters = rangeMeters;
  return geo::Camera::fromLookAt(look, kW, kH);
}

struct Tally {
  int inside = 0, outside = 0, wrong = 0;
};

}  // namespace

TEST_CASE("a regional GeoTIFF image draws over its box and nowhere else", "[scene][raster]") {
  // Magenta over 80..70°W, 30..40°N at 0.02° pixels; the green world under it.
  const auto path = scratch("box.tif");
  writeImagery(path, 500, 500, test::lonLatTransform(-80.0, 40.0, 0.02, 0.02), 4326,
               [](int, int) { return true; });
  auto raster = io::Raster::open(path);
  REQUIRE(raster.ok());
  renderer().setTerrain(globe::TerrainModel::build(globe::Heightfield{}, false));
  renderer().setImagery(greenWorld());
  renderer().setImageryRaster(*raster, false);
  const geo::Camera camera = downAt(-75.0, 35.0, 3.0e6);
  const io::Image img = render(camera, "imagery");
  // Margin 0.35°: a pixel spans 0.15° here (16.6 km) and a texel of the coarsest tile 0.09°.
  Tally t;
  for (int y = 0; y < kH; ++y)
    for (int x = 0; x < kW; ++x) {
      const auto g = groundAt(camera, x, y);
      if (!g) continue;
      const double lon = geo::degrees(g->longitudeRadians), lat = geo::degrees(g->latitudeRadians);
      const double m = 0.35;
      const bool in = lon > -80 + m && lon < -70 - m && lat > 30 + m && lat < 40 - m;
      const bool out = lon < -80 - m || lon > -70 + m || lat < 30 - m || lat > 40 + m;
      const std::uint8_t* p = img.at(x, y);
      if (in) ++t.inside, t.wrong += isMagenta(p) ? 0 : 1;
      if (out) ++t.outside, t.wrong += isGreen(p) ? 0 : 1;
    }
  CHECK(t.inside > 2000);
  CHECK(t.outside > 2000);
  CHECK(t.wrong == 0);
  renderer().setImageryRaster(nullptr, false);
}

TEST_CASE("a UTM GeoTIFF image lands on its footprint", "[scene][raster]") {
  // 200 × 200 km of UTM zone 18N, magenta, at 500 m pixels.
  const auto path = scratch("utm.tif");
  writeImagery(path, 400, 400, {400000.0, 500.0, 0.0, 4000000.0, 0.0, -500.0}, 32618,
               [](int, int) { return true; });
  auto raster = io::Raster::open(path);
  REQUIRE(raster.ok());
  REQUIRE((*raster)->reprojected());
  renderer().setTerrain(globe::TerrainModel::build(globe::Heightfield{}, false));
  renderer().setImagery(greenWorld());
  renderer().setImageryRaster(*raster, false);
  const geo::Camera camera = downAt(-75.0, 35.2, 8.0e5);
  const io::Image img = render(camera, "imagery");

  OGRSpatialReferenceH wgs = OSRNewSpatialReference(nullptr), utm = OSRNewSpatialReference(nullptr);
  OSRImportFromEPSG(wgs, 4326);
  OSRImportFromEPSG(utm, 32618);
  OSRSetAxisMappingStrategy(wgs, OAMS_TRADITIONAL_GIS_ORDER);
  OSRSetAxisMappingStrategy(utm, OAMS_TRADITIONAL_GIS_ORDER);
  OGRCoordinateTransformationH toUtm = OCTNewCoordinateTransformation(wgs, utm);
  // Margin 6 km: a pixel spans 4.4 km here, a texel of the coarsest tile 1.6 km, the warp
  // 0.125 of a 500 m pixel.
  Tally t;
  for (int y = 0; y < kH; ++y)
    for (int x = 0; x < kW; ++x) {
      const auto g = groundAt(camera, x, y);
      if (!g) continue;
      double e = geo::degrees(g->longitudeRadians), n = geo::degrees(g->latitudeRadians);
      REQUIRE(OCTTransform(toUtm, 1, &e, &n, nullptr));
      const double m = 6000.0;
      const bool in = e > 400000 + m && e < 600000 - m && n > 3800000 + m && n < 4000000 - m;
      const bool out = e < 400000 - m || e > 600000 + m || n < 3800000 - m || n > 4000000 + m;
      const std::uint8_t* p = img.at(x, y);
      if (in) ++t.inside, t.wrong += isMagenta(p) ? 0 : 1;
      if (out) ++t.outside, t.wrong += isGreen(p) ? 0 : 1;
    }
  OCTDestroyCoordinateTransformation(toUtm);
  OSRDestroySpatialReference(wgs);
  OSRDestroySpatialReference(utm);
  CHECK(t.inside > 1000);
  CHECK(t.outside > 3000);
  CHECK(t.wrong == 0);
  renderer().setImageryRaster(nullptr, false);
}

TEST_CASE("imagery tiles resolve a raster far finer than the global texture", "[scene][raster]") {
  // A checkerboard of 0.01° squares (2 pixels of 0.005°) over 1° × 1°: the 64 × 32 global
  // texture's pixels are 5.6° wide, so only the tiles can show it.
  const auto path = scratch("checker.tif");
  writeImagery(path, 200, 200, test::lonLatTransform(-75.5, 35.5, 0.005, 0.005), 4326,
               [](int x, int y) { return ((x / 2) + (y / 2)) % 2 == 0; });
  auto raster = io::Raster::open(path);
  REQUIRE(raster.ok());
  renderer().setTerrain(globe::TerrainModel::build(globe::Heightfield{}, false));
  renderer().setImagery(greenWorld());
  renderer().setImageryRaster(*raster, false);
  // 20 km up: the view spans ~0.18°, a square ~11 pixels; each square must show its colour.
  const geo::Camera camera = downAt(-75.0, 35.0, 2.0e4);
  const io::Image img = render(camera, "imagery");
  int checked = 0, wrong = 0, magenta = 0;
  for (int y = 0; y < kH; ++y)
    for (int x = 0; x < kW; ++x) {
      const auto g = groundAt(camera, x, y);
      REQUIRE(g);
      // The square under the pixel, and how far the pixel's centre is from its edges (0..1).
      const double u = (geo::degrees(g->longitudeRadians) + 75.5) / 0.01;
      const double v = (35.5 - geo::degrees(g->latitudeRadians)) / 0.01;
      const double fu = u - std::floor(u), fv = v - std::floor(v);
      if (fu < 0.25 || fu > 0.75 || fv < 0.25 || fv > 0.75) continue;  // near an edge
      const bool m = (int(std::floor(u)) + int(std::floor(v))) % 2 == 0;
      const std::uint8_t* p = img.at(x, y);
      ++checked;
      magenta += m ? 1 : 0;
      wrong += (m ? isMagenta(p) : isGreen(p)) ? 0 : 1;
    }
  CHECK(checked > 3000);
  CHECK(magenta > checked / 4);
  CHECK(wrong == 0);
  CHECK(renderer().terrainStats().imageryTiles > 0);
  renderer().setImageryRaster(nullptr, false);
}

TEST_CASE("a GeoTIFF DEM raises the ground where it lies", "[scene][raster]") {
  // A 4000 m plateau over 76..74°W, 34..36°N (0.01° pixels); sea level around it. Hypsometric
  // colours: green at sea level, near white at 4000 m.
  test::GeoTiff t;
  t.width = t.height = 200;
  t.transform = test::lonLatTransform(-76.0, 36.0, 0.01, 0.01);
  t.values.assign(200 * 200, 4000.0f);
  const auto path = scratch("plateau.tif");
  test::writeGeoTiff(path, t);
  auto raster = io::Raster::open(path);
  REQUIRE(raster.ok());
  auto dem = globe::Heightfield::fromRaster(*raster, globe::Heightfield{});
  REQUIRE(dem.ok());
  renderer().setImageryRaster(nullptr, false);
  renderer().setTerrain(globe::TerrainModel::build(std::move(dem.value()), false));
  const geo::Camera camera = downAt(-75.0, 35.0, 1.0e6);
  const io::Image img = render(camera, "terrain");
  // Margin 0.2°: a pixel spans 0.05° here, and the plateau's 4 km walls may lean across a
  // mesh cell (0.09° at level 6): the terrain's 2-pixel screen error allows that much, as 4 km
  // from 1000 km away is under a pixel.
  Tally tally;
  for (int y = 0; y < kH; ++y)
    for (int x = 0; x < kW; ++x) {
      const auto g = groundAt(camera, x, y);
      if (!g) continue;
      const double lon = geo::degrees(g->longitudeRadians), lat = geo::degrees(g->latitudeRadians);
      const double m = 0.2;
      const bool in = lon > -76 + m && lon < -74 - m && lat > 34 + m && lat < 36 - m;
      const bool out = lon < -76 - m || lon > -74 + m || lat < 34 - m || lat > 36 + m;
      const std::uint8_t* p = img.at(x, y);
      const bool high = p[0] > 120 && std::abs(int(p[0]) - int(p[1])) < 30;
      if (in) ++tally.inside, tally.wrong += high ? 0 : 1;
      if (out) ++tally.outside, tally.wrong += isGreen(p) ? 0 : 1;
    }
  CHECK(tally.inside > 600);
  CHECK(tally.outside > 2000);
  CHECK(tally.wrong == 0);
}
