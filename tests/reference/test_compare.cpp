// The reference's image comparison: errors over the whole picture and over the pixels the
// volume covers (where the reference differs from the same view without the volume).
#include <catch2/catch.hpp>

#include <cmath>

#include "atmoglobe/reference/reference_renderer.hpp"

using namespace atmo;

namespace {

void fill(io::Image& image, int x, int y, std::uint8_t v) {
  for (int c = 0; c < 3; ++c) image.at(x, y)[c] = v;
  image.at(x, y)[3] = 255;
}

}  // namespace

TEST_CASE("covered errors are taken where the reference differs from its background",
          "[reference][compare]") {
  // 40×20 = 800 pixels of background 10; the reference's volume covers the first 200 (value
  // 100). The compared image is off by 2 on 199 covered pixels, by 50 on one, and by 60 on
  // one pixel outside the coverage (a stray the covered errors must not see, and max must).
  io::Image background(40, 20), ref(40, 20), image(40, 20);
  int n = 0;
  for (int y = 0; y < 20; ++y)
    for (int x = 0; x < 40; ++x, ++n) {
      fill(background, x, y, 10);
      fill(ref, x, y, n < 200 ? 100 : 10);
      fill(image, x, y, n < 199 ? 102 : n == 199 ? 150 : n == 500 ? 70 : 10);
    }
  const auto e = reference::compare(image, ref, &background).value();
  CHECK(e.coverageMeasured);
  CHECK(e.coveredPixels == 200);
  CHECK(e.coveredFraction == Approx(0.25));
  // Each covered pixel's three channels carry the same error.
  CHECK(e.rmseCovered == Approx(std::sqrt((199.0 * 4.0 + 2500.0) / 200.0)).epsilon(1e-12));
  // Nearest rank: 198 of 200 pixels are at or below 2.
  CHECK(e.p99Covered == 2.0);
  CHECK(e.maxCovered == 50.0);
  CHECK(e.maxError == 60.0);
  CHECK(e.rmse == Approx(std::sqrt((199.0 * 4.0 + 2500.0 + 3600.0) / 800.0)).epsilon(1e-12));
  CHECK(e.enoughCoverage());

  // Without a background there are no covered errors; with too few covered pixels there are
  // errors, but they are marked as meaning little.
  const auto plain = reference::compare(image, ref).value();
  CHECK_FALSE(plain.coverageMeasured);
  CHECK_FALSE(plain.enoughCoverage());
  CHECK(plain.rmse == e.rmse);
  io::Image sparse = background;
  for (int x = 0; x < int(reference::kMinCoveredPixels) - 1; ++x) fill(sparse, x % 40, x / 40, 90);
  const auto thin = reference::compare(image, sparse, &background).value();
  CHECK(thin.coveredPixels == reference::kMinCoveredPixels - 1);
  CHECK_FALSE(thin.enoughCoverage());

  // Sizes must agree, the background's too.
  CHECK_FALSE(reference::compare(image, io::Image(40, 21)).ok());
  const io::Image small(4, 4);
  const auto mismatch = reference::compare(image, ref, &small);
  REQUIRE_FALSE(mismatch.ok());
  CHECK(mismatch.error().message.find("background") != std::string::npos);
}

TEST_CASE("the background is the sphere under the sky, nothing else", "[reference][compare]") {
  // Straight down from 20 000 km: the Earth fills the middle, the corners are sky.
  geo::LookAt look;
  look.rangeMeters = 2.0e7;
  const geo::Camera camera = geo::Camera::fromLookAt(look, 64, 48);
  reference::ReferenceScene scene;
  scene.sphereLinear = glm::dvec3(0.25);
  scene.skyLinear = glm::dvec3(0.0);
  const io::Image bg = reference::renderBackground(camera, scene);
  const std::uint8_t* centre = bg.at(32, 24);
  const std::uint8_t* corner = bg.at(0, 0);
  CHECK(int(centre[0]) == 137);  // sRGB of linear 0.25
  CHECK(int(corner[0]) == 0);
}
