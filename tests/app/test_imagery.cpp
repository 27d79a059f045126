// The imagery magnified (issue 41: "a mosaic of overlapping translucent discs" at 50 km): one
// bright texel on a grey image, seen from 50 km straight down, must spread as bilinear
// interpolation spreads it, with no edge inside.
#include <catch2/catch.hpp>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <string>

#include "atmoglobe/io/image.hpp"
#include <fmt/format.h>

#include "cli.hpp"
#include "geotiff.hpp"

namespace fs = std::filesystem;
using atmo::test::run;
using atmo::test::Run;
using atmo::test::scratch;

TEST_CASE("magnified imagery is interpolated bilinearly, without discs", "[cli][render][imagery]") {
  // A 2048×1024 grey image (the default imagery's size) with one white texel under the view.
  atmo::io::Image image(2048, 1024);
  for (std::size_t i = 0; i < image.rgba.size(); i += 4)
    image.rgba[i] = image.rgba[i + 1] = image.rgba[i + 2] = 128, image.rgba[i + 3] = 255;
  const int tx = int((180.0 - 75.6) / 360.0 * 2048.0), ty = int((90.0 - 35.3) / 180.0 * 1024.0);
  std::fill_n(image.at(tx, ty), 3, std::uint8_t(255));
  const fs::path imagery = scratch() / "one_texel.png", png = scratch() / "magnified.png";
  REQUIRE(atmo::io::writePng(imagery, image).ok());
  const Run r = run("render --camera=-75.6,35.3,50,0,-90 --size 320x180 --layers globe,terrain,imagery "
                    "--terrain none --imagery '" + imagery.string() + "' --log-level warn --out '" +
                    png.string() + "'");
  INFO(r.err);
  REQUIRE(r.code == 0);
  const auto shot = atmo::io::readImage(png).value();
  // The texel is drawn: somewhere well above the grey (lit, the grey itself reads 60..130).
  int brightest = 0, largestStep = 0;
  for (int y = 0; y < shot.height; ++y)
    for (int x = 0; x < shot.width; ++x) {
      brightest = std::max(brightest, int(shot.at(x, y)[0]));
      if (x + 1 < shot.width)
        largestStep = std::max(largestStep, std::abs(int(shot.at(x + 1, y)[0]) - int(shot.at(x, y)[0])));
      if (y + 1 < shot.height)
        largestStep = std::max(largestStep, std::abs(int(shot.at(x, y + 1)[0]) - int(shot.at(x, y)[0])));
    }
  INFO("brightest " << brightest << ", largest step between neighbours " << largestStep);
  CHECK(brightest > 180);
  // A texel is about 70 px wide here (19.5 km of longitude at 35°N over 41 km of view height
  // in 180 px); the CPU's bilinear magnification of the same image, sRGB-encoded, steps at most
  // about 3 levels a pixel (steepest near the grey). 8 allows for the lighting and rounding;
  // with the sampler's own filter (the discs) this view stepped by 20.
  CHECK(largestStep <= 8);
}

TEST_CASE("terrain relief reads under the default light (hill shading)", "[cli][render][imagery]") {
  // Straight down from 200 km over the Blue Ridge at k = 20, with and without the terrain: the
  // hill shading (globe_terrain.frag) changes the picture by 1.9 levels on average (measured
  // in session 22); lit only from above the camera it was 0.7. 1.3 sits between the two.
  const fs::path relief = scratch() / "relief.png", flat = scratch() / "relief_flat.png";
  const std::string view = "render --camera=-79.5,37.5,200,0,-90 --vscale 20 --size 320x180 "
                           "--layers globe,terrain,imagery --log-level error ";
  REQUIRE(run(view + "--out '" + relief.string() + "'").code == 0);
  REQUIRE(run(view + "--terrain none --out '" + flat.string() + "'").code == 0);
  const auto a = atmo::io::readImage(relief).value(), b = atmo::io::readImage(flat).value();
  double sum = 0.0;
  for (std::size_t i = 0; i < a.rgba.size(); ++i)
    if (i % 4 != 3) sum += std::abs(int(a.rgba[i]) - int(b.rgba[i]));
  const double mean = sum / (double(a.rgba.size()) * 0.75);
  INFO("mean difference " << mean << " levels");
  CHECK(mean > 1.3);
}

namespace {

// Magenta 8-bit RGB over 200 × 200 km of UTM zone 18N (500 m pixels) around 75°W 35.2°N.
fs::path writeUtmImagery() {
  atmo::test::GeoTiff t;
  t.width = t.height = 400;
  t.bands = 3;
  t.type = GDT_Byte;
  t.epsg = 32618;
  t.transform = {400000.0, 500.0, 0.0, 4000000.0, 0.0, -500.0};
  const std::size_t plane = 400 * 400;
  t.values.assign(3 * plane, 0.0f);
  std::fill_n(t.values.begin(), plane, 255.0f);
  std::fill_n(t.values.begin() + std::ptrdiff_t(2 * plane), plane, 255.0f);
  const fs::path path = scratch() / "utm_magenta.tif";
  atmo::test::writeGeoTiff(path, t);
  return path;
}

bool magenta(const std::uint8_t* p) { return p[0] > 2 * p[1] + 20 && p[2] > 2 * p[1] + 20; }

}  // namespace

TEST_CASE("a GeoTIFF image and DEM on the command line draw where they lie", "[cli][render][imagery]") {
  const fs::path imagery = writeUtmImagery();
  // A 3000 m plateau over 76..74°W, 34..36°N, in metres, as a DEM.
  atmo::test::GeoTiff dem;
  dem.width = dem.height = 100;
  dem.transform = atmo::test::lonLatTransform(-76.0, 36.0, 0.02, 0.02);
  dem.values.assign(100 * 100, 3000.0f);
  const fs::path demPath = scratch() / "plateau.tif", png = scratch() / "georeferenced.png";
  atmo::test::writeGeoTiff(demPath, dem);
  const Run r = run("render --camera=-75,35.2,800,0,-90 --size 320x180 --layers globe,terrain,imagery "
                    "--imagery '" + imagery.string() + "' --terrain '" + demPath.string() +
                    "' --log-level info --out '" + png.string() + "'");
  INFO(r.err);
  REQUIRE(r.code == 0);
  CHECK(r.err.find("UTM zone 18N, reprojected") != std::string::npos);
  CHECK(r.err.find("etopo20 outside") != std::string::npos);
  const auto shot = atmo::io::readImage(png).value();
  // The footprint is ~45 px square at the middle: its middle is magenta, the corners are not.
  CHECK(magenta(shot.at(160, 90)));
  CHECK(magenta(shot.at(150, 80)));
  for (auto [x, y] : {std::pair{5, 5}, std::pair{314, 5}, std::pair{5, 174}, std::pair{314, 174}})
    CHECK_FALSE(magenta(shot.at(x, y)));

  // The DEM raises the ground: the same view with etopo20 alone differs over the plateau.
  const fs::path low = scratch() / "georeferenced_etopo.png";
  REQUIRE(run("render --camera=-75,35.2,800,0,-90 --size 320x180 --layers globe,terrain "
              "--imagery none --log-level warn --out '" + low.string() + "'").code == 0);
  const fs::path high = scratch() / "georeferenced_dem.png";
  REQUIRE(run("render --camera=-75,35.2,800,0,-90 --size 320x180 --layers globe,terrain "
              "--imagery none --terrain '" + demPath.string() + "' --log-level warn --out '" +
              high.string() + "'").code == 0);
  const auto a = atmo::io::readImage(low).value(), b = atmo::io::readImage(high).value();
  // 3000 m is light brown-grey in the hypsometric ramp, sea level green: the plateau's middle
  // changes by far more than a few levels.
  const auto* pa = a.at(160, 95);
  const auto* pb = b.at(160, 95);
  CHECK(std::abs(int(pa[0]) - int(pb[0])) + std::abs(int(pa[2]) - int(pb[2])) > 60);
}

TEST_CASE("a plain picture larger than a texture is cut into tiles", "[cli][render][imagery]") {
  // 8200 × 4100 (over the 8192 one texture takes): grey, with a magenta square of 2 × 2 pixels
  // (0.09°, 10 km) near 75°W 35°N. The 2048-wide copy under the tiles averages it into a pink
  // grey under a pixel; only the tiles show it magenta, about 7 pixels across from 300 km.
  atmo::io::Image image(8200, 4100);
  for (std::size_t i = 0; i < image.rgba.size(); i += 4)
    image.rgba[i] = image.rgba[i + 1] = image.rgba[i + 2] = 120, image.rgba[i + 3] = 255;
  const int x0 = 2392, y0 = 1298;  // 74.985..74.897°W, 35.02..34.94°N
  for (int y = y0; y < y0 + 2; ++y)
    for (int x = x0; x < x0 + 2; ++x) {
      std::uint8_t* p = image.at(x, y);
      p[0] = 255, p[1] = 0, p[2] = 255;
    }
  const double lon = -180.0 + (x0 + 1) * 360.0 / 8200.0, lat = 90.0 - (y0 + 1) * 180.0 / 4100.0;
  const fs::path big = scratch() / "big_plain.png", png = scratch() / "big_plain_view.png";
  REQUIRE(atmo::io::writePng(big, image).ok());
  const Run r = run(fmt::format("render --camera={},{},300,0,-90 --size 320x180 --layers globe,imagery "
                                "--imagery '{}' --log-level info --out '{}'",
                                lon, lat, big.string(), png.string()));
  INFO(r.err);
  REQUIRE(r.code == 0);
  CHECK(r.err.find("8200×4100 pixels") != std::string::npos);
  const auto shot = atmo::io::readImage(png).value();
  INFO(int(shot.at(160, 90)[0]) << "," << int(shot.at(160, 90)[1]) << "," << int(shot.at(160, 90)[2]));
  CHECK(magenta(shot.at(160, 90)));
  CHECK_FALSE(magenta(shot.at(170, 100)));  // 10 pixels off: the grey
}

TEST_CASE("bad rasters for --imagery and --terrain are one clear error each", "[cli][imagery]") {
  const fs::path words = scratch() / "words.tif";
  std::ofstream(words) << "not a raster\n";
  atmo::test::GeoTiff floats;
  floats.width = floats.height = 8;
  floats.transform = atmo::test::lonLatTransform(0.0, 8.0, 1.0, 1.0);
  floats.values.assign(64, 10.0f);
  const fs::path demPath = scratch() / "floats.tif";
  atmo::test::writeGeoTiff(demPath, floats);
  const std::string base = "render --size 64x36 --log-level warn --out '" +
                           (scratch() / "bad_raster.png").string() + "' ";
  struct Case {
    std::string options, expected;
  };
  for (const Case& c : {Case{"--imagery '" + words.string() + "'", "not a raster GDAL can read"},
                        Case{"--imagery '" + demPath.string() + "'", "bands are not 8-bit"},
                        Case{"--terrain '" + words.string() + "'", "not a raster GDAL can read"},
                        Case{"--terrain '" + (scratch() / "absent.tif").string() + "'", "no such file"}}) {
    const Run r = run(base + c.options);
    INFO(c.options << ": " << r.err);
    CHECK(r.code == 1);
    CHECK(r.err.find(c.expected) != std::string::npos);
    CHECK(atmo::test::lineCount(r.err) == 1);
    CHECK_FALSE(fs::exists(scratch() / "bad_raster.png"));
  }
}

TEST_CASE("rivers are drawn where GSHHG has them, when asked", "[cli][render][imagery]") {
  // Straight down on the Mississippi at Vicksburg from 300 km: the river (a permanent major
  // one, north to south through the picture) and its tributaries are blue lines over the image.
  const std::string view = "render --camera=-90.9,32.35,300,0,-90 --size 320x180 --terrain none "
                           "--log-level warn ";
  const fs::path with = scratch() / "rivers.png", without = scratch() / "no_rivers.png";
  REQUIRE(run(view + "--layers globe,terrain,imagery,rivers --out '" + with.string() + "'").code == 0);
  REQUIRE(run(view + "--layers globe,terrain,imagery --out '" + without.string() + "'").code == 0);
  const auto a = atmo::io::readImage(with).value(), b = atmo::io::readImage(without).value();
  int bluer = 0, middleRows = 0;
  for (int y = 0; y < a.height; ++y) {
    bool rowHasRiver = false;
    for (int x = 0; x < a.width; ++x) {
      const std::uint8_t *p = a.at(x, y), *q = b.at(x, y);
      const bool changed = std::abs(int(p[2]) - int(q[2])) > 20;
      if (changed && p[2] > p[0] + 20) {
        ++bluer;
        rowHasRiver = rowHasRiver || std::abs(x - 160) < 40;
      }
    }
    middleRows += rowHasRiver ? 1 : 0;
  }
  INFO(bluer << " bluer pixels; " << middleRows << " rows with one near the middle");
  // The main stem crosses every row near the middle (it meanders within ±20 km, ±14 px here).
  CHECK(middleRows > 150);
  CHECK(bluer > 200);
}
