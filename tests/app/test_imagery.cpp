// The imagery magnified (issue 41: "a mosaic of overlapping translucent discs" at 50 km): one
// bright texel on a grey image, seen from 50 km straight down, must spread as bilinear
// interpolation spreads it, with no edge inside.
#include <catch2/catch.hpp>

#include <algorithm>
#include <filesystem>
#include <string>

#include "atmoglobe/io/image.hpp"
#include "cli.hpp"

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
