// The terrain without GL: the heightfield reader on etopo20, the error pyramid's honesty, tile
// selection bounded from 20 000 km down to 5 km, selections that never overlap, skirts.
#include <catch2/catch.hpp>
#include <cmath>
#include <set>

#include "atmoglobe/geo/earth.hpp"
#include "atmoglobe/globe/heightfield.hpp"
#include "atmoglobe/globe/terrain.hpp"
#include "atmoglobe/globe/tile_cache.hpp"

using namespace atmo;
using globe::TileKey;

namespace {

const char* kEtopo20 = "/usr/share/ferret-vis/data/etopo20.cdf";

const globe::Heightfield& etopo20() {
  static const globe::Heightfield h = [] {
    auto loaded = globe::Heightfield::load(kEtopo20);
    if (!loaded) FAIL(loaded.error().message);
    return std::move(loaded.value());
  }();
  return h;
}

double deg(double d) { return geo::radians(d); }

}  // namespace

TEST_CASE("etopo20 reads as metres with its seam and poles handled", "[globe][terrain]") {
  const auto& h = etopo20();
  // Facts about the Earth, with margins for etopo20's 1/3° smoothing.
  CHECK(h.sample(deg(86.9), deg(28.0)) > 3500.0);    // the Himalaya
  CHECK(h.sample(deg(142.5), deg(11.3)) < -5000.0);  // the Mariana trench
  CHECK(h.sample(deg(-40.0), deg(30.0)) < -2000.0);  // mid-Atlantic
  CHECK(h.sample(deg(-100.0), deg(40.0)) > 300.0);   // the Great Plains
  CHECK(h.minMeters() < -8000.0);
  CHECK(h.maxMeters() > 5000.0);
  // The file's longitudes start at 20°E and repeat a column past 380°: across that seam and
  // across ±180° the surface is continuous (neighbouring samples differ by what the relief
  // does over 1/1000 of a degree: nothing).
  for (double seam : {20.0, 180.0, -180.0}) {
    for (double lat : {-60.0, 0.0, 45.0}) {
      const double a = h.sample(deg(seam - 1e-3), deg(lat)), b = h.sample(deg(seam + 1e-3), deg(lat));
      CHECK(std::abs(a - b) < 5.0);
    }
  }
  CHECK(std::abs(h.sample(deg(10.0), deg(50.0)) - h.sample(deg(370.0), deg(50.0))) < 1e-9);
  // Beyond the outer cell-centre rows the poles clamp to them.
  CHECK(std::isfinite(h.sample(0.0, deg(90.0))));
  CHECK(std::isfinite(h.sample(0.0, deg(-90.0))));
}

TEST_CASE("heightfields reject files that are not elevation", "[globe][terrain]") {
  auto missing = globe::Heightfield::load("/nonexistent/etopo.cdf");
  REQUIRE_FALSE(missing.ok());
  CHECK(missing.error().message.find("/nonexistent/etopo.cdf") != std::string::npos);
  // A 3D atmospheric file has no 2D variable.
  auto atmosphere = globe::Heightfield::load("/usr/share/ncarg/data/nug/rectilinear_grid_3D.nc");
  REQUIRE_FALSE(atmosphere.ok());
  CHECK(atmosphere.error().message.find("rectilinear_grid_3D.nc") != std::string::npos);
}

TEST_CASE("bilinear sampling reproduces a plane exactly", "[globe][terrain]") {
  // Within one hemisphere and away from the poles a function linear in lon and lat is
  // reproduced to rounding by bilinear interpolation on any grid.
  const auto h = globe::Heightfield::fromFunction(360, 180, [](double lon, double lat) {
    return 1000.0 * lon + 500.0 * lat;
  });
  for (double lon = -2.0; lon < 2.0; lon += 0.173)
    for (double lat = -1.2; lat < 1.2; lat += 0.117)
      REQUIRE(h.sample(lon, lat) == Approx(1000.0 * lon + 500.0 * lat).margin(1e-6));
}

TEST_CASE("the error pyramid bounds what the tile meshes miss", "[globe][terrain]") {
  const auto model = globe::TerrainModel::build(etopo20(), /*seaFloor=*/false);
  REQUIRE(model->pyramidLevels() >= 4);
  // Measured here at 8× the mesh resolution on tiles over the Andes, the Himalaya and the
  // Alps; the pyramid measured at 2× and propagated upward. The bound must hold with 10% to
  // spare for what 2× sampling cannot see between its samples.
  const std::pair<double, double> places[] = {{-70.0, -25.0}, {87.0, 28.0}, {10.0, 46.0}};
  for (int level = 1; level < model->pyramidLevels(); ++level) {
    for (const auto& [lonDeg, latDeg] : places) {
      const int n = 1 << level;
      const TileKey key{level, int((lonDeg + 180.0) / 180.0 * n), int((latDeg + 90.0) / 180.0 * n)};
      const auto mesh = globe::buildTileMesh(*model, key);
      const globe::TileBounds b = globe::tileBounds(key);
      const int N = globe::kTileSegments;
      double worst = 0.0;
      for (int j = 0; j < 8 * N; ++j) {
        for (int i = 0; i < 8 * N; ++i) {
          const double u = (i + 0.5) / 8.0, v = (j + 0.5) / 8.0;
          const int ci = int(u), cj = int(v);
          const double tu = u - ci, tv = v - cj;
          auto hv = [&](int a, int c) { return double(mesh.vertices[std::size_t(a + (N + 1) * c)].height); };
          const double meshH = (1 - tv) * ((1 - tu) * hv(ci, cj) + tu * hv(ci + 1, cj)) +
                               tv * ((1 - tu) * hv(ci, cj + 1) + tu * hv(ci + 1, cj + 1));
          const double lon = b.west + (b.east - b.west) * u / N, lat = b.south + (b.north - b.south) * v / N;
          worst = std::max(worst, std::abs(model->elevation(lon, lat) - meshH));
        }
      }
      INFO("level " << level << " at " << lonDeg << "," << latDeg);
      CHECK(worst <= 1.1 * double(model->info(key).errorMeters) + 1.0);
      CHECK(double(model->info(key).errorMeters) > 0.0);
    }
  }
}

TEST_CASE("tile selection stays bounded from 20 000 km to 5 km", "[globe][terrain]") {
  const auto model = globe::TerrainModel::build(etopo20(), false);
  globe::TerrainOptions options;
  for (double pitch : {-90.0, -35.0, -5.0}) {
    std::size_t most = 0;
    int deepest = 0;
    for (double range = 20000.0; range >= 5.0; range /= 1.5) {
      const auto lookAt = geo::LookAt::fromDegrees(-79.5, 36.0, range, 300.0, pitch).value();
      const auto camera = geo::Camera::fromLookAt(lookAt, 1280, 720, geo::radians(45.0), 10.0);
      const auto sel = globe::selectTiles(*model, camera, 10.0, options);
      INFO("pitch " << pitch << " range " << range << " km: " << sel.tiles.size() << " tiles");
      CHECK_FALSE(sel.hitTileLimit);
      CHECK(sel.tiles.size() > 0);
      most = std::max(most, sel.tiles.size());
      deepest = std::max(deepest, sel.deepestLevel);
      // Never two tiles where one holds the other.
      std::set<TileKey> keys(sel.tiles.begin(), sel.tiles.end());
      REQUIRE(keys.size() == sel.tiles.size());
      for (const auto& k : sel.tiles)
        for (TileKey a = k; a.level > 0;) {
          a = a.parent();
          REQUIRE(keys.count(a) == 0);
        }
    }
    // The bound: a few hundred tiles at 1280×720 whatever the range (measured: see
    // docs/RENDERING.md); the deepest level reached at 5 km shows refinement happened.
    CHECK(most <= 700);
    CHECK(deepest >= 10);
  }
}

TEST_CASE("a coarser error budget selects fewer, coarser tiles", "[globe][terrain]") {
  const auto model = globe::TerrainModel::build(etopo20(), false);
  const auto camera = geo::Camera::fromLookAt(
      geo::LookAt::fromDegrees(-79.5, 36.0, 800.0, 300.0, -20.0).value(), 1280, 720,
      geo::radians(45.0), 5.0);
  globe::TerrainOptions fine, coarse;
  fine.maxScreenErrorPx = 1.0;
  coarse.maxScreenErrorPx = 8.0;
  const auto a = globe::selectTiles(*model, camera, 5.0, fine);
  const auto b = globe::selectTiles(*model, camera, 5.0, coarse);
  CHECK(a.tiles.size() > b.tiles.size());
  CHECK(a.deepestLevel >= b.deepestLevel);
  // Far side of the globe culled by the horizon, the rest by the frustum.
  CHECK(a.culledHorizon + a.culledFrustum > 0);
}

TEST_CASE("tile meshes: shared indices in range, skirts hang below the surface", "[globe][terrain]") {
  const auto model = globe::TerrainModel::build(etopo20(), false);
  const auto mesh = globe::buildTileMesh(*model, {5, 47, 20});  // the Himalaya
  const auto& idx = globe::tileIndices();
  REQUIRE(idx.size() % 3 == 0);
  for (auto i : idx) REQUIRE(i < mesh.vertices.size());
  std::size_t skirts = 0;
  for (const auto& v : mesh.vertices) skirts += v.skirt > 0.5f ? 1 : 0;
  CHECK(skirts == std::size_t(4 * (globe::kTileSegments + 1)));
  CHECK(mesh.skirtMeters(1.0) > 0.0);
  CHECK(mesh.skirtMeters(20.0) > mesh.skirtMeters(1.0));
  // Offsets are relative to the tile centre: small against the Earth's radius.
  for (const auto& v : mesh.vertices) REQUIRE(glm::length(glm::dvec3(v.offset)) < 2.0e6);
  // The sea is flat unless asked.
  for (const auto& v : mesh.vertices) REQUIRE(v.height >= 0.0f);
  const auto deep = globe::TerrainModel::build(etopo20(), true);
  const auto ocean = globe::buildTileMesh(*deep, {4, 9, 9});  // the Atlantic
  double lowest = 0.0;
  for (const auto& v : ocean.vertices) lowest = std::min(lowest, double(v.height));
  CHECK(lowest < -3000.0);
}

TEST_CASE("the tile cache builds on its worker and stands ancestors in", "[globe][terrain]") {
  const auto model = globe::TerrainModel::build(etopo20(), false);
  globe::TileCache cache(model, 256);
  const std::vector<TileKey> wanted = {{6, 30, 40}, {6, 31, 40}, {3, 2, 2}};
  // Not waiting: what is not built yet is drawn as its level-0 ancestor, once.
  const auto quick = cache.resolve(wanted, false);
  REQUIRE_FALSE(quick.empty());
  std::set<TileKey> drawn;
  for (const auto& m : quick) drawn.insert(m->key);
  REQUIRE(drawn.size() == quick.size());
  // Waiting: exactly the wanted tiles.
  const auto full = cache.resolve(wanted, true);
  REQUIRE(full.size() == wanted.size());
  for (const auto& m : full) REQUIRE(std::find(wanted.begin(), wanted.end(), m->key) != wanted.end());
  CHECK(cache.pending() == 0);
}
