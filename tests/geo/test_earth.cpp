#include <catch2/catch.hpp>
#include <cmath>
#include <glm/geometric.hpp>

#include "atmoglobe/geo/earth.hpp"

using namespace atmo::geo;

namespace {
// Double at Earth scale resolves ~1e-9 m (ulp of 6.4e6 is 9.3e-10). Each conversion costs a few
// ulps, so a round trip within 1e-8 m · k⁻¹ is what a correct implementation achieves and what
// an asin/acos form misses near the poles by orders of magnitude.
constexpr double kRoundTripMeters = 1e-8;
}  // namespace

TEST_CASE("cartographic round trip is exact to a few ulps everywhere", "[geo][earth]") {
  const double lats[] = {-90.0, -(90.0 - 1e-9), -89.0, -45.0,       0.0,
                         23.7,  45.0,           89.0,  90.0 - 1e-9, 90.0};
  const double lons[] = {-180.0, -179.999999, -90.0, 0.0, 1e-12, 90.0, 179.999999, 180.0};
  const double heights[] = {-11000.0, -1.0, 0.0, 0.035, 19835.0, 100000.0};
  for (double k : {1.0, 25.0}) {
    for (double lat : lats) {
      for (double lon : lons) {
        for (double h : heights) {
          const Cartographic c = Cartographic::fromDegrees(lon, lat, h);
          const glm::dvec3 p = toCartesian(c, k);
          const Cartographic back = toCartographic(p, k);
          const glm::dvec3 p2 = toCartesian(back, k);
          INFO("lon " << lon << " lat " << lat << " h " << h << " k " << k);
          REQUIRE(glm::length(p2 - p) < kRoundTripMeters * k);
          REQUIRE(std::abs(back.heightMeters - h) < kRoundTripMeters);
          REQUIRE(std::abs(back.latitudeRadians - c.latitudeRadians) < 1e-15);
          if (std::abs(lat) < 90.0) {
            // Longitude is defined off the poles; ±180 are the same meridian.
            const double dLon = std::abs(wrapLongitude(back.longitudeRadians - c.longitudeRadians));
            // 1e-9° from the pole the horizontal radius is only ~0.1 mm, but x and y share the
            // rounding of cos(lat), so atan2(y, x) still recovers longitude to ~1e-14 rad.
            const double tol = 1e-13;
            REQUIRE(dLon < tol);
          }
        }
      }
    }
  }
}

TEST_CASE("latitude keeps full precision next to the pole", "[geo][earth]") {
  // asin(z/r) near lat 90° has condition number ~1/cos(lat); atan2(z, hypot(x, y)) does not.
  const double lat = radians(90.0 - 1e-9);
  const Cartographic back = toCartographic(toCartesian({0.3, lat, 500.0}));
  REQUIRE(std::abs(back.latitudeRadians - lat) < 1e-15);
  REQUIRE(std::abs(back.longitudeRadians - 0.3) < 1e-6);
}

TEST_CASE("exaggeration scales height only", "[geo][earth]") {
  const Cartographic c = Cartographic::fromDegrees(-72.5, 32.7, 10000.0);
  const double r1 = glm::length(toCartesian(c, 1.0));
  const double r20 = glm::length(toCartesian(c, 20.0));
  REQUIRE(r1 == Approx(kEarthRadiusMeters + 10000.0).epsilon(1e-15));
  REQUIRE(r20 == Approx(kEarthRadiusMeters + 200000.0).epsilon(1e-15));
  REQUIRE(toCartographic(toCartesian(c, 20.0), 20.0).heightMeters == Approx(10000.0).margin(1e-8));
}

TEST_CASE("wrapLongitude maps into -pi..pi (pi excluded)", "[geo][earth]") {
  REQUIRE(wrapLongitude(kPi) == Approx(-kPi));
  REQUIRE(wrapLongitude(-kPi) == Approx(-kPi));
  REQUIRE(wrapLongitude(3.0 * kPi + 0.1) == Approx(-kPi + 0.1));
  REQUIRE(wrapLongitude(radians(359.0)) == Approx(radians(-1.0)));
}

TEST_CASE("local frame is orthonormal and points east, north, up", "[geo][earth]") {
  for (double lat : {-89.0, 0.0, 45.0, 89.0}) {
    const LocalFrame f = localFrame(radians(30.0), radians(lat));
    REQUIRE(glm::dot(f.east, f.north) == Approx(0.0).margin(1e-15));
    REQUIRE(glm::dot(f.east, f.up) == Approx(0.0).margin(1e-15));
    REQUIRE(glm::length(glm::cross(f.east, f.north) - f.up) < 1e-15);
    // Stepping north raises latitude, stepping east raises longitude.
    const glm::dvec3 p = toCartesian(Cartographic::fromDegrees(30.0, lat));
    REQUIRE(toCartographic(p + 10.0 * f.north).latitudeRadians > radians(lat));
    REQUIRE(toCartographic(p + 10.0 * f.east).longitudeRadians > radians(30.0));
  }
}
