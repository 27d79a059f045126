#include <catch2/catch.hpp>
#include <cmath>

#include "atmoglobe/geo/earth.hpp"
#include "atmoglobe/geo/map_projection.hpp"

using namespace atmo::geo;

namespace {

// The unit vector at (lon, lat), degrees.
glm::dvec3 poleAt(double lonDeg, double latDeg) {
  const double lon = radians(lonDeg), lat = radians(latDeg);
  return {std::cos(lat) * std::cos(lon), std::cos(lat) * std::sin(lon), std::sin(lat)};
}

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
          MapProjection::latLon(radians(5)),
          // Rotated: the grid's pole at 40°N 170°W, the North Pole at grid longitude 180°
          // (a European domain, WRF's recipe); and one in the south.
          MapProjection::rotatedLatLon(poleAt(-170, 40), radians(180), {radians(10), radians(50)}).value(),
          MapProjection::rotatedLatLon(poleAt(35, -60), radians(30), {radians(-120), radians(-10)}).value()};
}

}  // namespace

TEST_CASE("every map projection's inverse undoes its forward", "[geo][projection]") {
  // Points up to 60° from the standard longitude in the projection's own hemisphere (and a
  // band across the equator for the cylinders): where regional grids lie.
  for (const MapProjection& p : projections()) {
    double worst = 0.0;
    for (double dlon = -60; dlon <= 60; dlon += 7.5)
      for (double lat = -80; lat <= 80; lat += 5) {
        const bool cylinder = p.separable() || p.kind() == MapProjection::Kind::RotatedLatLon;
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
    // Equidistant, not conformal.
    if (p.kind() == MapProjection::Kind::LatLon || p.kind() == MapProjection::Kind::RotatedLatLon)
      continue;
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
    // A rotated grid's north is its own pole's (the test above places that).
    if (p.kind() == MapProjection::Kind::RotatedLatLon) continue;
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

TEST_CASE("a rotated lat-lon grid: its pole, its longitudes from POLE_LON, fitted back from nodes",
          "[geo][projection]") {
  // The grid's pole at 40°N 170°W with the North Pole at grid longitude 180°: as WRF's recipe
  // for a domain centred at 50°N 10°E (POLE_LAT = 90 − 50, POLE_LON = 180). The grid's point
  // (180°, 0°) is then that centre, worked out by hand: the pole's colatitude is 50°, and the
  // point opposite the North Pole along the grid's meridian lies 90° from the grid's pole.
  const auto p = MapProjection::rotatedLatLon(poleAt(-170, 40), radians(180), {radians(10), radians(50)}).value();
  const auto centre = p.fromGrid({radians(180), 0.0});
  CHECK(degrees(centre.lon) == Approx(10.0).margin(1e-9));
  CHECK(degrees(centre.lat) == Approx(50.0).margin(1e-9));
  const auto north = p.toGrid({0.0, radians(90)});
  CHECK(std::abs(degrees(wrapAngle(north.lon - radians(180)))) < 1e-9);
  CHECK(degrees(north.lat) == Approx(40.0).margin(1e-9));
  // The map plane is continuous across the grid's ±180°: the domain straddles it.
  const auto west = p.forward(p.fromGrid({radians(179.5), 0.0}));
  const auto east = p.forward(p.fromGrid({radians(-179.5), 0.0}));
  CHECK((east.x - west.x) / kWrfEarthRadiusMeters == Approx(radians(1.0)).epsilon(1e-9));

  // Its nodes alone give the pole's longitude back: a 9 × 7 lattice of 0.2° cells across the
  // seam, its positions rounded to float as XLAT/XLONG store them (~1e-6°). The columns'
  // great circles meet at the pole at the domain's width apart (1.6°), so the pole is well
  // placed across them (its longitude here, to 1e-6 rad) and poorly along them (its latitude,
  // 1e-6° / 1.6° · 1/1.2° ≈ 4e-5 rad): the reader takes the latitude from POLE_LAT.
  std::vector<float> lon, lat;
  for (int j = 0; j < 7; ++j)
    for (int i = 0; i < 9; ++i) {
      const auto q = p.fromGrid({radians(180 + 0.2 * (i - 4)), radians(0.2 * (j - 3))});
      lon.push_back(float(degrees(q.lon)));
      lat.push_back(float(degrees(q.lat)));
    }
  const auto fitted = fitGridPole(lon, lat, 9, 7);
  REQUIRE(fitted.ok());
  const glm::dvec3 f = fitted.value();
  INFO("fitted pole " << degrees(std::atan2(f.y, f.x)) << ", " << degrees(std::asin(f.z)));
  CHECK(std::abs(wrapAngle(std::atan2(f.y, f.x) - radians(-170))) < 1e-6);
  CHECK(std::abs(std::asin(f.z) - radians(40)) < 1e-4);
  // On POLE_LAT's parallel the fit is sharp: the pole to 1e-6 rad.
  const auto onParallel = fitGridPole(lon, lat, 9, 7, radians(40));
  REQUIRE(onParallel.ok());
  CHECK(glm::length(onParallel.value() - poleAt(-170, 40)) < 1e-6);
  // Upside down (rows running south) the pole is the other one; too small a grid is refused.
  std::vector<float> flippedLon, flippedLat;
  for (int j = 6; j >= 0; --j)
    for (int i = 0; i < 9; ++i) {
      flippedLon.push_back(lon[std::size_t(i + 9 * j)]);
      flippedLat.push_back(lat[std::size_t(i + 9 * j)]);
    }
  CHECK(glm::length(fitGridPole(flippedLon, flippedLat, 9, 7).value() + f) < 1e-12);
  CHECK_FALSE(fitGridPole({1.0f}, {2.0f}, 1, 1).ok());
  // A pole at a geographic pole is the plain grid, not a rotated one.
  CHECK_FALSE(MapProjection::rotatedLatLon(glm::dvec3(0, 0, 1), 0.0, {0.0, 0.0}).ok());
}
