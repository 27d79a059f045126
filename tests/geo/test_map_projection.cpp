#include <catch2/catch.hpp>
#include <cmath>

#include "atmoglobe/geo/earth.hpp"
#include "atmoglobe/geo/map_projection.hpp"

using namespace atmo::geo;

namespace {

// The projections WRF grids use, with parameters like real domains' (both hemispheres).
std::vector<MapProjection> projections() {
  return {MapProjection::lambert(radians(30), radians(60), radians(-98)).value(),
          MapProjection::lambert(radians(30), radians(35), radians(87)).value(),
          MapProjection::lambert(radians(-25), radians(-45), radians(135)).value(),
          MapProjection::lambert(radians(45), radians(45), radians(10)).value(),  // tangent
          MapProjection::polarStereographic(radians(60), radians(-150)).value(),
          MapProjection::polarStereographic(radians(-71), radians(0)).value(),
          MapProjection::mercator(radians(0), radians(-89)).value(),
          MapProjection::mercator(radians(22.5), radians(120)).value(),
          MapProjection::latLon(radians(5))};
}

}  // namespace

TEST_CASE("every map projection's inverse undoes its forward", "[geo][projection]") {
  // Points up to 60° from the standard longitude in the projection's own hemisphere (and a
  // band across the equator for the cylinders): where regional grids lie.
  for (const MapProjection& p : projections()) {
    double worst = 0.0;
    for (double dlon = -60; dlon <= 60; dlon += 7.5)
      for (double lat = -80; lat <= 80; lat += 5) {
        const bool cylinder = p.separable();
        // Cones: only their own hemisphere, away from the opposite pole.
        if (!cylinder && p.scaleFactor(radians(lat)) > 50.0) continue;
        const MapProjection::LonLat q{p.standardLongitude() + radians(dlon), radians(lat)};
        const auto back = p.inverse(p.forward(q));
        worst = std::max(worst, std::abs(wrapAngle(back.lon - q.lon)));
        worst = std::max(worst, std::abs(back.lat - q.lat));
      }
    INFO(p.name() << ": " << p.describe());
    // Double precision through tan/log/pow: 1e-12 rad is 6 µm on the ground.
    REQUIRE(worst < 1e-12);
  }
}

TEST_CASE("conformal projections scale equally along both axes, by scaleFactor", "[geo][projection]") {
  // Central differences of the forward map: the scale along the meridian (|dP/dlat| / R) and
  // along the parallel (|dP/dlon| / (R cos lat)) are equal for a conformal map and equal to
  // scaleFactor(lat); the difference step h = 1e-6 rad gives O(h²) ≈ 1e-12 relative error,
  // so 1e-7 is far above rounding (R·h = 6 m over metres-scale coordinates of 1e7 m).
  const double h = 1e-6;
  for (const MapProjection& p : projections()) {
    if (p.kind() == MapProjection::Kind::LatLon) continue;  // equidistant, not conformal
    for (double lat : {-60.0, -30.0, -10.0, 10.0, 30.0, 45.0, 60.0, 75.0}) {
      const double phi = radians(lat);
      if (p.scaleFactor(phi) > 10.0) continue;  // the opposite hemisphere of a cone
      const double lon = radians(17.0);
      const auto a = p.forward({lon, phi + h}), b = p.forward({lon, phi - h});
      const auto c = p.forward({lon + h, phi}), d = p.forward({lon - h, phi});
      const double meridian = std::hypot(a.x - b.x, a.y - b.y) / (2 * h * p.radius());
      const double parallel = std::hypot(c.x - d.x, c.y - d.y) / (2 * h * p.radius() * std::cos(phi));
      INFO(p.name() << " " << p.describe() << " at " << lat);
      REQUIRE(meridian == Approx(p.scaleFactor(phi)).epsilon(1e-7));
      REQUIRE(parallel == Approx(p.scaleFactor(phi)).epsilon(1e-7));
    }
  }
}

TEST_CASE("a projection is true to scale on its true latitudes", "[geo][projection]") {
  const auto secant = MapProjection::lambert(radians(30), radians(60), radians(-98)).value();
  REQUIRE(secant.scaleFactor(radians(30)) == Approx(1.0).epsilon(1e-12));
  REQUIRE(secant.scaleFactor(radians(60)) == Approx(1.0).epsilon(1e-12));
  REQUIRE(secant.scaleFactor(radians(45)) < 1.0);  // between the secant latitudes: shrunk
  // The textbook cone constant of true latitudes 30° and 60° (Snyder, "Map Projections – A
  // Working Manual", eq. 15-3): 0.7155668.
  REQUIRE(secant.cone() == Approx(0.7155668).epsilon(1e-6));
  const auto tangent = MapProjection::lambert(radians(45), radians(45), radians(0)).value();
  REQUIRE(tangent.cone() == Approx(std::sin(radians(45))).epsilon(1e-12));
  REQUIRE(tangent.scaleFactor(radians(45)) == Approx(1.0).epsilon(1e-12));
  const auto polar = MapProjection::polarStereographic(radians(60), radians(0)).value();
  REQUIRE(polar.scaleFactor(radians(60)) == Approx(1.0).epsilon(1e-12));
  REQUIRE(polar.forward({radians(33), radians(90)}).x == Approx(0.0).margin(1e-6));
  const auto south = MapProjection::polarStereographic(radians(-71), radians(0)).value();
  REQUIRE(south.forward({radians(33), radians(-90)}).y == Approx(0.0).margin(1e-6));
  const auto merc = MapProjection::mercator(radians(22.5), radians(0)).value();
  REQUIRE(merc.scaleFactor(radians(22.5)) == Approx(1.0).epsilon(1e-12));
  REQUIRE(merc.scaleFactor(radians(-22.5)) == Approx(1.0).epsilon(1e-12));
  REQUIRE(merc.forward({0, 0}).y == Approx(0.0).margin(1e-6));  // log(tan(π/4)) rounds to −1e-16
}

TEST_CASE("north is up and east is right at the standard longitude", "[geo][projection]") {
  for (const MapProjection& p : projections()) {
    // A latitude of the projection's own hemisphere (a cone's other side is far from scale 1).
    const double lat = p.scaleFactor(radians(40)) < 10 ? radians(40) : radians(-40);
    const double lon = p.standardLongitude();
    const auto here = p.forward({lon, lat});
    const auto north = p.forward({lon, lat + 1e-4});
    const auto east = p.forward({lon + 1e-4, lat});
    INFO(p.name() << " " << p.describe());
    REQUIRE(north.y > here.y);
    REQUIRE(std::abs(north.x - here.x) < 1e-6);  // the central meridian is the y axis
    REQUIRE(east.x > here.x);
  }
}

TEST_CASE("projection parameters out of range are refused with the values", "[geo][projection]") {
  auto mixed = MapProjection::lambert(radians(30), radians(-30), 0);
  REQUIRE_FALSE(mixed.ok());
  REQUIRE(mixed.error().message.find("one hemisphere") != std::string::npos);
  REQUIRE_FALSE(MapProjection::lambert(0.0, 0.0, 0).ok());
  REQUIRE_FALSE(MapProjection::lambert(radians(90), radians(60), 0).ok());
  REQUIRE_FALSE(MapProjection::polarStereographic(0.0, 0).ok());
  REQUIRE_FALSE(MapProjection::mercator(radians(90), 0).ok());
}
