#include <catch2/catch.hpp>
#include <cmath>
#include <glm/geometric.hpp>

#include "atmoglobe/geo/extent.hpp"

using namespace atmo::geo;

TEST_CASE("extent validation rejects bad edges with a message", "[geo][extent]") {
  REQUIRE_FALSE(GeoExtent::fromDegrees(0, 10, 10, 5).ok());   // south > north
  REQUIRE_FALSE(GeoExtent::fromDegrees(0, -95, 10, 5).ok());  // below the pole
  REQUIRE_FALSE(GeoExtent::fromDegrees(10, 0, 10, 5).ok());   // zero width
  REQUIRE_FALSE(GeoExtent::fromDegrees(0, 0, 400, 5).ok());   // > 360° span
  REQUIRE_FALSE(GeoExtent::fromDegrees(NAN, 0, 10, 5).ok());
  auto e = GeoExtent::fromDegrees(0, 10, 10, 5);
  REQUIRE(e.error().message.find("south") != std::string::npos);
}

TEST_CASE("Isabel's extent is ordinary", "[geo][extent]") {
  const GeoExtent e = GeoExtent::fromDegrees(-83, 23.7, -62, 41.7).value();
  REQUIRE_FALSE(e.crossesAntimeridian());
  REQUIRE_FALSE(e.isGlobal());
  REQUIRE(degrees(e.widthRadians()) == Approx(21.0));
  REQUIRE(degrees(e.centerLongitudeRadians()) == Approx(-72.5));
  REQUIRE(e.contains(radians(-70), radians(30)));
  REQUIRE_FALSE(e.contains(radians(-60), radians(30)));
}

TEST_CASE("an extent across the antimeridian has continuous u", "[geo][extent]") {
  // 170°E → 170°W: west > east.
  const GeoExtent e = GeoExtent::fromDegrees(170, -10, -170, 10).value();
  REQUIRE(e.crossesAntimeridian());
  REQUIRE(degrees(e.widthRadians()) == Approx(20.0));
  REQUIRE(degrees(e.centerLongitudeRadians()) == Approx(-180.0));
  REQUIRE(e.contains(radians(180), 0));
  REQUIRE(e.contains(radians(-175), 0));
  REQUIRE_FALSE(e.contains(radians(0), 0));
  // u walks through 180° without a jump: step 1e-6° and compare consecutive offsets.
  double previous = e.longitudeOffsetRadians(radians(179.9999));
  for (double lon = 179.9999 + 1e-5; lon < 180.0001; lon += 1e-5) {
    const double offset = e.longitudeOffsetRadians(radians(lon > 180.0 ? lon - 360.0 : lon));
    REQUIRE(offset - previous == Approx(radians(1e-5)).epsilon(1e-6));
    previous = offset;
  }
  // Same extent given as 170..190 (past 180) is identical.
  const GeoExtent e2 = GeoExtent::fromDegrees(170, -10, 190, 10).value();
  REQUIRE(e2.westRadians() == Approx(e.westRadians()));
  REQUIRE(e2.widthRadians() == Approx(e.widthRadians()));
}

TEST_CASE("outside points continue the nearer edge", "[geo][extent]") {
  const GeoExtent e = GeoExtent::fromDegrees(-83, 23.7, -62, 41.7).value();
  REQUIRE(e.longitudeOffsetRadians(radians(-84)) == Approx(radians(-1)));
  REQUIRE(e.longitudeOffsetRadians(radians(-61)) == Approx(radians(22)));
}

TEST_CASE("a global extent wraps without a seam", "[geo][extent]") {
  for (auto [w, ea] : {std::pair{-180.0, 180.0}, std::pair{0.0, 360.0}}) {
    const GeoExtent e = GeoExtent::fromDegrees(w, -90, ea, 90).value();
    REQUIRE(e.isGlobal());
    REQUIRE_FALSE(e.crossesAntimeridian());
    REQUIRE(e.widthRadians() == Approx(kTwoPi));
    // u is periodic: just before the wrap it is ~1, just after ~0, and 1 ≡ 0 on a
    // repeating texture; the fractional distance between neighbours stays tiny.
    const double justBefore = e.longitudeOffsetRadians(e.westRadians() - 1e-9) / e.widthRadians();
    const double justAfter = e.longitudeOffsetRadians(e.westRadians() + 1e-9) / e.widthRadians();
    const double seam = std::abs(justBefore - justAfter);
    REQUIRE(std::min(seam, 1.0 - seam) < 1e-9);
    REQUIRE(e.contains(radians(123.0), radians(-89.0)));
  }
}

TEST_CASE("volume mapping is the inverse of its position map (Eq. 3)", "[geo][extent]") {
  for (double k : {1.0, 25.0}) {
    VolumeMapping m{GeoExtent::fromDegrees(170, 23.7, -170, 41.7).value(), 35.0, 19835.0};
    for (double u : {0.0, 0.25, 0.999}) {
      for (double v : {0.0, 0.5, 1.0}) {
        for (double s : {0.0, 0.5, 1.0}) {
          const glm::dvec3 uvs(u, v, s);
          const glm::dvec3 back = m.normalizedCoordinates(m.positionMeters(uvs, k), k);
          REQUIRE(glm::length(back - uvs) < 1e-9);
        }
      }
    }
  }
}
