// Georeferenced rasters through GDAL (io::Raster) and DEMs made of them
// (globe::Heightfield::fromRaster), on GeoTIFFs made here with known georeferencing: values come
// back where the geotransform puts them, exactly at the file's own grid; a raster in UTM is
// reprojected to where its coordinates say; no data, the edges and 0..360 longitudes; every bad
// file is one clear error.
#include <catch2/catch.hpp>

#include <cmath>
#include <fstream>
#include <limits>

#include "atmoglobe/geo/earth.hpp"
#include "atmoglobe/globe/heightfield.hpp"
#include "atmoglobe/globe/imagery_tiles.hpp"
#include "atmoglobe/globe/terrain.hpp"
#include "atmoglobe/io/raster.hpp"
#include "geotiff.hpp"

using namespace atmo;

namespace {

std::filesystem::path scratch(const std::string& name) {
  const auto dir = std::filesystem::temp_directory_path() / "atmoglobe_test_raster";
  std::filesystem::create_directories(dir);
  return dir / name;
}

// A 40 × 20 lon/lat raster over 10..30°E, 40..50°N (0.5° pixels): value = column + 100 · row.
test::GeoTiff indexRaster() {
  test::GeoTiff t;
  t.width = 40;
  t.height = 20;
  t.transform = test::lonLatTransform(10.0, 50.0, 0.5, 0.5);
  for (int j = 0; j < t.height; ++j)
    for (int i = 0; i < t.width; ++i) t.values.push_back(float(i + 100 * j));
  return t;
}

}  // namespace

TEST_CASE("a lon/lat GeoTIFF reads back exactly at its own grid", "[globe][raster]") {
  const auto path = scratch("index.tif");
  test::writeGeoTiff(path, indexRaster());
  auto opened = io::Raster::open(path);
  REQUIRE(opened.ok());
  const io::Raster& r = **opened;
  CHECK_FALSE(r.reprojected());
  CHECK(r.width() == 40);
  CHECK(r.height() == 20);
  CHECK(r.bounds() == io::LonLatBox{10.0, 40.0, 30.0, 50.0});
  auto v = r.readValues(1, r.bounds(), 40, 20);
  REQUIRE(v.ok());
  for (int j = 0; j < 20; ++j)
    for (int i = 0; i < 40; ++i) REQUIRE((*v)[std::size_t(i + 40 * j)] == float(i + 100 * j));
}

TEST_CASE("a window half outside the raster is missing outside and exact inside", "[globe][raster]") {
  const auto path = scratch("index.tif");
  test::writeGeoTiff(path, indexRaster());
  const auto opened = io::Raster::open(path);
  REQUIRE(opened.ok());
  const io::Raster& r = **opened;
  // 0..20°E, 45..50°N at the raster's own 0.5°: columns 0..19 lie west of the raster.
  auto v = r.readValues(1, {0.0, 45.0, 20.0, 50.0}, 40, 10);
  REQUIRE(v.ok());
  for (int j = 0; j < 10; ++j)
    for (int i = 0; i < 40; ++i) {
      const float x = (*v)[std::size_t(i + 40 * j)];
      if (i < 20)
        REQUIRE(std::isnan(x));
      else
        REQUIRE(x == float(i - 20 + 100 * j));
    }
}

TEST_CASE("a 0..360 raster is read over -180..180, and its nodata is missing", "[globe][raster]") {
  test::GeoTiff t;
  t.width = 36;
  t.height = 18;
  t.transform = test::lonLatTransform(0.0, 90.0, 10.0, 10.0);
  t.noData = -9999.0;
  for (int j = 0; j < 18; ++j)
    for (int i = 0; i < 36; ++i) t.values.push_back(i == 5 ? -9999.0f : float(i));
  const auto path = scratch("east.tif");
  test::writeGeoTiff(path, t);
  const auto opened = io::Raster::open(path);
  REQUIRE(opened.ok());
  const io::Raster& r = **opened;
  auto v = r.readValues(1, {-180.0, -90.0, 180.0, 90.0}, 36, 18);
  REQUIRE(v.ok());
  // Output column k covers -180 + 10k: the raster's column (k + 18) mod 36.
  for (int k = 0; k < 36; ++k) {
    const int source = (k + 18) % 36;
    const float x = (*v)[std::size_t(k + 36 * 9)];
    if (source == 5)
      CHECK(std::isnan(x));
    else
      CHECK(x == float(source));
  }
}

TEST_CASE("a UTM GeoTIFF is reprojected to where its coordinates lie", "[globe][raster]") {
  // 200 × 200 km of zone 18N (EPSG:32618) at 1 km pixels around 75°W 35°N; value = easting, km.
  test::GeoTiff t;
  t.width = t.height = 200;
  t.epsg = 32618;
  t.transform = {400000.0, 1000.0, 0.0, 4000000.0, 0.0, -1000.0};
  for (int j = 0; j < 200; ++j)
    for (int i = 0; i < 200; ++i) t.values.push_back(float(400.5 + i));
  const auto path = scratch("utm.tif");
  test::writeGeoTiff(path, t);
  auto opened = io::Raster::open(path);
  REQUIRE(opened.ok());
  const io::Raster& r = **opened;
  CHECK(r.reprojected());
  CHECK(r.crsName().find("UTM zone 18N") != std::string::npos);
  CHECK(r.bounds().west == Approx(-76.1).margin(0.1));
  CHECK(r.bounds().east == Approx(-73.9).margin(0.1));

  OGRSpatialReferenceH wgs = OSRNewSpatialReference(nullptr), utm = OSRNewSpatialReference(nullptr);
  OSRImportFromEPSG(wgs, 4326);
  OSRImportFromEPSG(utm, 32618);
  OSRSetAxisMappingStrategy(wgs, OAMS_TRADITIONAL_GIS_ORDER);
  OSRSetAxisMappingStrategy(utm, OAMS_TRADITIONAL_GIS_ORDER);
  OGRCoordinateTransformationH toUtm = OCTNewCoordinateTransformation(wgs, utm);
  // 0.2° cells over the middle: the value is the cell centre's easting. Tolerance 0.2 km: the
  // warp's approximated transform (0.125 pixel) plus rounding; bilinear is exact on a plane.
  const io::LonLatBox box{-75.5, 34.6, -74.5, 35.4};
  auto v = r.readValues(1, box, 5, 4);
  REQUIRE(v.ok());
  for (int j = 0; j < 4; ++j)
    for (int i = 0; i < 5; ++i) {
      double x = box.west + 0.2 * (i + 0.5), y = box.north - 0.2 * (j + 0.5);
      REQUIRE(OCTTransform(toUtm, 1, &x, &y, nullptr));
      INFO("cell " << i << "," << j);
      CHECK(double((*v)[std::size_t(i + 5 * j)]) == Approx(x / 1000.0).margin(0.2));
    }
  OCTDestroyCoordinateTransformation(toUtm);
  OSRDestroySpatialReference(wgs);
  OSRDestroySpatialReference(utm);
}

TEST_CASE("bad rasters are one clear error each", "[globe][raster]") {
  auto missing = io::Raster::open(scratch("nothing_here.tif"));
  REQUIRE_FALSE(missing.ok());
  CHECK(missing.error().message.find("no such file") != std::string::npos);

  const auto text = scratch("words.tif");
  std::ofstream(text) << "not a raster\n";
  auto bad = io::Raster::open(text);
  REQUIRE_FALSE(bad.ok());
  CHECK(bad.error().message.find("not a raster GDAL can read") != std::string::npos);

  // A GeoTIFF with pixels but no coordinate system.
  GDALAllRegister();
  const auto bare = scratch("bare.tif");
  GDALDatasetH ds = GDALCreate(GDALGetDriverByName("GTiff"), bare.string().c_str(), 4, 4, 1,
                               GDT_Byte, nullptr);
  REQUIRE(ds != nullptr);
  GDALClose(ds);
  auto plain = io::Raster::open(bare);
  REQUIRE_FALSE(plain.ok());
  CHECK(plain.error().message.find("not georeferenced") != std::string::npos);

  // Float bands are refused as imagery, naming --terrain.
  const auto floats = scratch("index.tif");
  test::writeGeoTiff(floats, indexRaster());
  const auto floatRaster = io::Raster::open(floats);
  REQUIRE(floatRaster.ok());
  auto asImage = (*floatRaster)->readRgba({10, 40, 30, 50}, 8, 8);
  REQUIRE_FALSE(asImage.ok());
  CHECK(asImage.error().message.find("8-bit") != std::string::npos);
}

TEST_CASE("a DEM reads where its georeferencing says, over another heightfield", "[globe][raster]") {
  // 3000 m over 10..20°E, 40..50°N at 0.1°, a void (nodata) over 14..16°E, 44..46°N.
  test::GeoTiff t;
  t.width = t.height = 100;
  t.transform = test::lonLatTransform(10.0, 50.0, 0.1, 0.1);
  t.noData = -32768.0;
  for (int j = 0; j < 100; ++j)
    for (int i = 0; i < 100; ++i) {
      const bool hole = i >= 40 && i < 60 && j >= 40 && j < 60;
      // A fill value the file does not declare (row 0's east half) is missing too.
      const bool fill = j == 0 && i >= 50;
      t.values.push_back(hole ? -32768.0f : fill ? -1.0e34f : 3000.0f);
    }
  const auto path = scratch("dem.tif");
  test::writeGeoTiff(path, t);
  auto raster = io::Raster::open(path);
  REQUIRE(raster.ok());
  const auto outside = globe::Heightfield::fromFunction(360, 180, [](double, double) { return 100.0; });
  auto dem = globe::Heightfield::fromRaster(*raster, outside);
  REQUIRE(dem.ok());
  auto at = [&](double lon, double lat) { return dem->sample(geo::radians(lon), geo::radians(lat)); };
  CHECK(at(12.0, 42.0) == Approx(3000.0));
  CHECK(at(25.0, 45.0) == Approx(100.0));   // east of the DEM
  CHECK(at(15.0, 55.0) == Approx(100.0));   // north of it
  CHECK(at(15.0, 45.0) == Approx(100.0));   // in the void
  CHECK(at(18.0, 49.97) == Approx(100.0));  // the undeclared fill
  // The DEM ends at its pixels' outer edges (10°E): half a pixel beyond the first centre.
  CHECK(at(10.02, 42.0) == Approx(3000.0));
  CHECK(at(9.98, 42.0) == Approx(100.0));
  CHECK(dem->maxMeters() == Approx(3000.0));
  CHECK(dem->minMeters() == Approx(100.0));
  CHECK(geo::degrees(dem->cellRadians()) == Approx(0.1));

  // A budget of samples reads a coarser copy of the same place.
  auto coarse = globe::Heightfield::fromRaster(*raster, outside, 2500);
  REQUIRE(coarse.ok());
  CHECK(coarse->columns() == 50);
  CHECK(coarse->sample(geo::radians(12.0), geo::radians(42.0)) == Approx(3000.0));

  const auto model = globe::TerrainModel::build(std::move(dem.value()), false);
  CHECK(model->elevation(geo::radians(12.0), geo::radians(42.0)) == Approx(3000.0));
}

TEST_CASE("tiles finer than a DEM's copy in memory read the DEM again", "[globe][raster]") {
  // 1000 m over 10..20°E, 40..50°N at 0.1°, with a one-pixel ridge of 3000 m at 15.0..15.1°E.
  test::GeoTiff t;
  t.width = t.height = 100;
  t.transform = test::lonLatTransform(10.0, 50.0, 0.1, 0.1);
  for (int j = 0; j < 100; ++j)
    for (int i = 0; i < 100; ++i) t.values.push_back(i == 50 ? 3000.0f : 1000.0f);
  const auto path = scratch("ridge.tif");
  test::writeGeoTiff(path, t);
  auto raster = io::Raster::open(path);
  REQUIRE(raster.ok());
  // A 50 × 50 copy in memory (0.2°): the ridge averages with its neighbour to 2000 m there.
  auto dem = globe::Heightfield::fromRaster(*raster, globe::Heightfield{}, 2500);
  REQUIRE(dem.ok());
  REQUIRE(dem->columns() == 50);
  CHECK(dem->maxMeters() == Approx(2000.0));
  const auto fine = dem->detail(geo::radians(14.0), geo::radians(44.0), geo::radians(16.0),
                                geo::radians(46.0), geo::radians(0.01));
  REQUIRE(fine);
  // At the DEM's own 0.1°, not the 0.01° asked: no finer than the file.
  CHECK(geo::degrees(fine->cellRadians()) == Approx(0.1));
  CHECK(fine->sampleCovered(geo::radians(15.05), geo::radians(45.0)) == Approx(3000.0));
  // Coarse enough already, or off the DEM: none.
  CHECK_FALSE(dem->detail(geo::radians(14.0), geo::radians(44.0), geo::radians(16.0),
                          geo::radians(46.0), geo::radians(0.5)));
  CHECK_FALSE(dem->detail(geo::radians(30.0), geo::radians(44.0), geo::radians(32.0),
                          geo::radians(46.0), geo::radians(0.01)));

  // A level-8 tile's mesh (0.022° between vertices) over the ridge reaches its 3000 m (a
  // vertex lies within 0.011° of the ridge's centre line: bilinear gives at least 2780 m); from
  // the copy alone it could not pass 2000 m.
  const auto model = globe::TerrainModel::build(std::move(dem.value()), false);
  const globe::TileKey key{8, int((180.0 + 15.05) / (180.0 / 256.0)), int((90.0 + 45.0) / (180.0 / 256.0))};
  const globe::TileMesh mesh = globe::buildTileMesh(*model, key);
  float highest = 0.0f;
  for (const auto& v : mesh.vertices) highest = std::max(highest, v.height);
  CHECK(highest > 2780.0f);
  CHECK(highest <= 3000.0f);
}

TEST_CASE("imagery tiles: levels from the raster's pixels, only where it lies", "[globe][raster]") {
  // 0.005° pixels: level 8 tiles (180/256° across, 256 texels) first resolve them.
  CHECK(globe::imageryLevelFor(0.005) == 8);
  CHECK(globe::imageryLevelFor(180.0 / 256.0) == 0);
  CHECK(globe::imageryLevelFor(1e-9) == 19);

  test::GeoTiff t;
  t.width = t.height = 200;
  t.type = GDT_Byte;
  t.bands = 3;
  t.transform = test::lonLatTransform(-75.5, 35.5, 0.005, 0.005);
  t.values.assign(3 * 200 * 200, 200.0f);
  const auto path = scratch("rgb.tif");
  test::writeGeoTiff(path, t);
  auto raster = io::Raster::open(path);
  REQUIRE(raster.ok());
  globe::ImageryTiles tiles(*raster, 2);
  CHECK(tiles.finestLevel() == 8);
  // A deep terrain tile over the raster wants its level-8 ancestor; one elsewhere wants none.
  const globe::TileKey over{12, int((180.0 - 75.0) / 180.0 * 4096), int((90.0 + 35.0) / 180.0 * 4096)};
  const auto want = tiles.want(over);
  REQUIRE(want);
  CHECK(want->level == 8);
  CHECK(over.within(*want));
  CHECK_FALSE(tiles.want({12, 0, 2048}));
  CHECK_FALSE(tiles.want({1, 1, 1}));  // coarser than the coarsest level asked for
  const auto got = tiles.resolve({*want}, true);
  REQUIRE(got.size() == 1);
  REQUIRE(got[0]);
  CHECK(got[0]->key == *want);
  REQUIRE(got[0]->image.width == globe::kImageryTileImage);
  // Texels inside the raster are its colour, opaque; those outside, transparent.
  const io::LonLatBox box = globe::imageryTileBox(*want);
  int inside = 0, outsideClear = 0;
  for (int y = 0; y < got[0]->image.height; ++y)
    for (int x = 0; x < got[0]->image.width; ++x) {
      const double lon = box.west + (box.east - box.west) * (x + 0.5) / got[0]->image.width;
      const double lat = box.north - (box.north - box.south) * (y + 0.5) / got[0]->image.height;
      const std::uint8_t* p = got[0]->image.at(x, y);
      const double margin = 0.006;  // a texel of the tile (0.0027°) and a pixel of the raster
      if (lon > -75.5 + margin && lon < -74.5 - margin && lat > 34.5 + margin && lat < 35.5 - margin) {
        REQUIRE(int(p[0]) == 200);
        REQUIRE(int(p[3]) == 255);
        ++inside;
      } else if (lon < -75.5 - margin || lon > -74.5 + margin || lat < 34.5 - margin ||
                 lat > 35.5 + margin) {
        REQUIRE(int(p[3]) == 0);
        ++outsideClear;
      }
    }
  CHECK(inside > 1000);
  CHECK(outsideClear > 1000);
}
