// A rotated pole's turn (geo/grid_rotation.hpp) against the rotated-pole formulas of the CF
// conventions (Appendix F, rotated_latitude_longitude) written out here in their trigonometric
// form, independent of the matrix the code builds: both must place every grid point alike.
#include <catch2/catch.hpp>
#include <cmath>

#include "atmoglobe/geo/grid_rotation.hpp"

using namespace atmo::geo;

namespace {

// Geographic (lon, lat) of grid (rlon, rlat), degrees, about the pole (poleLon, poleLat) with the
// North Pole at grid longitude 0: the inverse rotation in the form the COSMO and CORDEX
// documents give.
void gridToEarth(double rlon, double rlat, double poleLon, double poleLat, double& lon,
                 double& lat) {
  const double sp = std::sin(radians(poleLat)), cp = std::cos(radians(poleLat));
  const double x = radians(rlon), y = radians(rlat);
  lat = degrees(std::asin(sp * std::sin(y) + cp * std::cos(y) * std::cos(x)));
  lon = degrees(wrapLongitude(radians(poleLon) + kPi +
                              std::atan2(std::cos(y) * std::sin(x),
                                         sp * std::cos(y) * std::cos(x) - cp * std::sin(y))));
}

}  // namespace

TEST_CASE("a rotated pole places grid points where the CF formulas do", "[geo][rotation]") {
  // CORDEX EUR-11: the grid's pole at 162° W, 39.25° N; grid (0, 0) at 18° E, 50.75° N.
  const GridRotation r = GridRotation::fromCf(radians(-162.0), radians(39.25)).value();
  REQUIRE_FALSE(r.isIdentity());
  // 1e-9° is 0.1 mm on the ground: double rounding through a 3×3 product and atan2.
  constexpr double kDeg = 1e-9;
  for (double rlon : {-28.0, -10.0, 0.0, 7.5, 18.0})
    for (double rlat : {-23.0, -8.0, 0.0, 4.0, 21.0}) {
      double lon = 0.0, lat = 0.0;
      gridToEarth(rlon, rlat, -162.0, 39.25, lon, lat);
      const Cartographic g = r.earthOf(Cartographic::fromDegrees(rlon, rlat, 123.0));
      INFO(rlon << ", " << rlat);
      CHECK(degrees(g.longitudeRadians) == Approx(lon).margin(kDeg));
      CHECK(degrees(g.latitudeRadians) == Approx(lat).margin(kDeg));
      CHECK(g.heightMeters == 123.0);  // a turn about the centre keeps heights
      const Cartographic back = r.gridOf(g);
      CHECK(degrees(back.longitudeRadians) == Approx(rlon).margin(kDeg));
      CHECK(degrees(back.latitudeRadians) == Approx(rlat).margin(kDeg));
    }
  const Cartographic centre = r.earthOf(Cartographic{0.0, 0.0, 0.0});
  CHECK(degrees(centre.longitudeRadians) == Approx(18.0).margin(kDeg));
  CHECK(degrees(centre.latitudeRadians) == Approx(50.75).margin(kDeg));
  // The North Pole lies at grid longitude 0 and grid latitude 39.25° (the poles' angle).
  const Cartographic north = r.gridOf(Cartographic{0.0, kPi / 2.0, 0.0});
  CHECK(degrees(north.longitudeRadians) == Approx(0.0).margin(kDeg));
  CHECK(degrees(north.latitudeRadians) == Approx(39.25).margin(kDeg));
  CHECK(r.describe().find("162° W, 39.25° N") != std::string::npos);
}

TEST_CASE("north_pole_grid_longitude turns the grid about its own pole", "[geo][rotation]") {
  const GridRotation a = GridRotation::fromCf(radians(-162.0), radians(39.25)).value();
  const GridRotation b =
      GridRotation::fromCf(radians(-162.0), radians(39.25), radians(30.0)).value();
  // Grid longitudes of one geographic point differ by the 30°, latitudes not at all.
  const Cartographic p = Cartographic::fromDegrees(10.0, 48.0);
  const Cartographic ga = a.gridOf(p), gb = b.gridOf(p);
  CHECK(degrees(gb.longitudeRadians - ga.longitudeRadians) == Approx(30.0).margin(1e-9));
  CHECK(gb.latitudeRadians == Approx(ga.latitudeRadians).margin(1e-12));
  const Cartographic north = b.gridOf(Cartographic{0.0, kPi / 2.0, 0.0});
  CHECK(degrees(north.longitudeRadians) == Approx(30.0).margin(1e-9));
}

TEST_CASE("a rotated grid's geographic bounds hold its outline, and refusals", "[geo][rotation]") {
  const GridRotation r = GridRotation::fromCf(radians(-162.0), radians(39.25)).value();
  const GeoExtent grid = GeoExtent::fromDegrees(-10.0, -8.0, 10.0, 8.0).value();
  const GeoExtent b = geographicBounds(grid, r);
  // The outline's extremes by the CF formulas: its corners' longitudes (rows bow poleward, so
  // the north edge's middle is the northernmost point and the south corners the southernmost).
  double lonSW, latSW, lonNW, latNW, lonNE, latNE, lonN, latN;
  gridToEarth(-10.0, -8.0, -162.0, 39.25, lonSW, latSW);
  gridToEarth(-10.0, 8.0, -162.0, 39.25, lonNW, latNW);
  gridToEarth(10.0, 8.0, -162.0, 39.25, lonNE, latNE);
  gridToEarth(0.0, 8.0, -162.0, 39.25, lonN, latN);
  // Within the thousandth of the box (0.02°) the bounds are widened by, and never inside.
  CHECK(degrees(b.westRadians()) <= lonNW);
  CHECK(degrees(b.westRadians()) >= lonNW - 0.03);
  CHECK(degrees(b.eastRadians()) >= lonNE);
  CHECK(degrees(b.eastRadians()) <= lonNE + 0.03);
  CHECK(degrees(b.southRadians()) <= latSW);
  CHECK(degrees(b.southRadians()) >= latSW - 0.03);
  CHECK(degrees(b.northRadians()) >= latN);
  CHECK(degrees(b.northRadians()) <= latN + 0.03);
  // A plain grid is its own bounds; one holding the North Pole reaches it, every longitude.
  CHECK(geographicBounds(grid, GridRotation{}) == grid);
  const GeoExtent polar = GeoExtent::fromDegrees(-10.0, 30.0, 10.0, 45.0).value();
  const GeoExtent pb = geographicBounds(polar, r);
  CHECK(pb.northRadians() == Approx(kPi / 2.0));
  CHECK(degrees(pb.widthRadians()) == Approx(360.0));
  // A grid pole on the North Pole turns longitudes only: at 180° it is no rotation (CORDEX's
  // files of geographic fields say so), at 0° a half turn about the axis.
  CHECK(GridRotation::fromCf(kPi, kPi / 2.0).value().isIdentity());
  const GridRotation half = GridRotation::fromCf(0.0, kPi / 2.0).value();
  const Cartographic moved = half.earthOf(Cartographic::fromDegrees(10.0, 40.0));
  CHECK(degrees(moved.longitudeRadians) == Approx(-170.0).margin(1e-9));
  CHECK(degrees(moved.latitudeRadians) == Approx(40.0).margin(1e-9));
  // Refusals: a grid pole on the South Pole; angles must be numbers.
  const auto south = GridRotation::fromCf(0.0, -kPi / 2.0);
  REQUIRE_FALSE(south.ok());
  CHECK(south.error().message.find("geographic pole") != std::string::npos);
  const auto nan = GridRotation::fromCf(std::nan(""), 0.5);
  REQUIRE_FALSE(nan.ok());
  CHECK(nan.error().message.find("finite") != std::string::npos);
  CHECK_FALSE(GridRotation::fromCf(0.0, radians(91.0)).ok());
}
