// A grid on a cone's lattice (geo/lattice.hpp): its coordinates, axes and scale against the
// projection's formulas written out here (Snyder's Lambert conformal conic and polar
// stereographic on a sphere), and the single-precision form the GPU evaluates
// (shaders/common_volume.glsl, latticeLocate) against the double one at the corners of a
// large domain.
#include <catch2/catch.hpp>

#include <cmath>

#include "atmoglobe/geo/earth.hpp"
#include "atmoglobe/geo/lattice.hpp"

using namespace atmo;
using geo::radians;

namespace {

// Snyder (1987) eq. 15-1..15-4 on a sphere of radius R, northern hemisphere.
struct Snyder {
  double n, F, rho0, lon0, R;
  Snyder(double p1, double p2, double lat0, double lon0_, double R_) : lon0(lon0_), R(R_) {
    n = std::log(std::cos(p1) / std::cos(p2)) /
        std::log(std::tan(geo::kPi / 4 + p2 / 2) / std::tan(geo::kPi / 4 + p1 / 2));
    F = std::cos(p1) * std::pow(std::tan(geo::kPi / 4 + p1 / 2), n) / n;
    rho0 = R * F / std::pow(std::tan(geo::kPi / 4 + lat0 / 2), n);
  }
  glm::dvec2 xy(double lon, double lat) const {
    const double rho = R * F / std::pow(std::tan(geo::kPi / 4 + lat / 2), n);
    const double th = n * (lon - lon0);
    return {rho * std::sin(th), -rho * std::cos(th)};  // origin at the apex, as the code's
  }
};

geo::Lattice lambertLattice(double widthKm, double heightKm) {
  const auto p = geo::MapProjection::lambert(radians(30.0), radians(60.0), radians(-98.0)).value();
  const auto c = p.forward({radians(-95.0), radians(50.0)});
  return {p, c.x - 500.0 * widthKm, c.y - 500.0 * heightKm, c.x + 500.0 * widthKm,
          c.y + 500.0 * heightKm};
}

// A geographic point moved @p east and @p north metres on a sphere of radius rho.
std::pair<double, double> moved(double lon, double lat, double east, double north, double rho) {
  return {lon + east / (rho * std::cos(lat)), lat + north / rho};
}

// latticeLocate's arithmetic in float, from the point's Earth-centred position: what the GPU
// computes (its transcendentals are llvmpipe's, near correctly rounded; a GPU's may add
// a few ulp).
glm::dvec2 floatCoordinates(const geo::Lattice& l, double lon, double lat, double h) {
  const double r = geo::kEarthRadiusMeters + h;
  const float wx = float(r * std::cos(lat) * std::cos(lon)), wy = float(r * std::cos(lat) * std::sin(lon));
  const float wz = float(r * std::sin(lat));
  const float rho = std::sqrt(wx * wx + wy * wy + wz * wz), horizontal = std::sqrt(wx * wx + wy * wy);
  const float c = float(std::cos(l.projection.standardLongitude()));
  const float s = float(std::sin(l.projection.standardLongitude()));
  const float tx = c * wx + s * wy, ty = c * wy - s * wx;
  const float hemi = float(l.projection.hemisphere()), n = float(l.projection.cone());
  if (l.projection.kind() == geo::MapProjection::Kind::PolarStereographic) {  // rational in w
    const float k = float(l.projection.coneScale()) / (rho + hemi * wz);
    return {(k * ty - float(l.x0)) * float(1.0 / (l.x1 - l.x0)),
            (-hemi * k * tx - float(l.y0)) * float(1.0 / (l.y1 - l.y0))};
  }
  const float rm = float(l.projection.coneScale()) *
                   std::exp2(n * std::log2(horizontal / (rho + hemi * wz)));
  const float a = n * std::atan2(ty, tx);
  const float px = rm * std::sin(a), py = -hemi * rm * std::cos(a);
  return {(px - float(l.x0)) * float(1.0 / (l.x1 - l.x0)), (py - float(l.y0)) * float(1.0 / (l.y1 - l.y0))};
}

}  // namespace

TEST_CASE("a Lambert lattice's coordinates follow Snyder's formulas, and come back",
          "[geo][lattice]") {
  const geo::Lattice l = lambertLattice(3000.0, 2400.0);
  const Snyder s(radians(30.0), radians(60.0), radians(40.0), radians(-98.0),
                 geo::kWrfEarthRadiusMeters);
  for (const auto& [lonDeg, latDeg] : {std::pair{-95.0, 50.0}, {-110.0, 40.0}, {-80.0, 62.0}}) {
    const glm::dvec2 uv = l.coordinatesOf(radians(lonDeg), radians(latDeg));
    const glm::dvec2 p = s.xy(radians(lonDeg), radians(latDeg));
    // Plane metres: the code's and Snyder's agree to rounding (1e-6 m on 10⁷ m).
    CHECK(l.x0 + uv.x * (l.x1 - l.x0) == Approx(p.x).margin(1e-6));
    CHECK(l.y0 + uv.y * (l.y1 - l.y0) == Approx(p.y).margin(1e-6));
    const auto back = l.lonLatAt(uv.x, uv.y);
    CHECK(back.lon == Approx(radians(lonDeg)).margin(1e-12));
    CHECK(back.lat == Approx(radians(latDeg)).margin(1e-12));
  }
}

TEST_CASE("a lattice's ground axes and scale are the projection's derivatives", "[geo][lattice]") {
  const auto polar = geo::MapProjection::polarStereographic(radians(60.0), radians(-45.0)).value();
  const auto south = geo::MapProjection::lambert(radians(-30.0), radians(-60.0), radians(140.0)).value();
  for (const geo::MapProjection& p : {lambertLattice(3000.0, 2400.0).projection, polar, south}) {
    INFO(p.name() << " " << p.describe());
    const geo::Lattice l{p, -1e6, -1e6, 1e6, 1e6};
    const double lat = p.hemisphere() * radians(55.0), lon = p.standardLongitude() + radians(23.0);
    const double rho = geo::kEarthRadiusMeters, step = 10.0;  // metres on the ground
    const auto at = [&](double e, double n) {
      const auto [lo, la] = moved(lon, lat, e, n, rho);
      const auto q = p.forward({lo, la});
      return glm::dvec2(q.x, q.y);
    };
    const glm::dvec2 dEast = (at(step, 0) - at(-step, 0)) / (2 * step);
    const glm::dvec2 dNorth = (at(0, step) - at(0, -step)) / (2 * step);
    const double scale = l.planePerMetre(lat, rho);
    // Conformal: both derivatives have the map scale's length, at right angles.
    CHECK(glm::length(dEast) == Approx(scale).epsilon(1e-6));
    CHECK(glm::length(dNorth) == Approx(scale).epsilon(1e-6));
    // The lattice's +x on the ground is (east, north) = xDirection: the plane's x grows along it.
    const glm::dvec2 ex = l.xDirection(lon), ey = l.yDirection(lon);
    const glm::dvec2 alongX = ex.x * dEast + ex.y * dNorth, alongY = ey.x * dEast + ey.y * dNorth;
    CHECK(alongX.x == Approx(scale).epsilon(1e-6));
    CHECK(alongX.y == Approx(0.0).margin(1e-6 * scale));
    CHECK(alongY.x == Approx(0.0).margin(1e-6 * scale));
    CHECK(alongY.y == Approx(scale).epsilon(1e-6));
  }
}

TEST_CASE("the GPU's single-precision lattice coordinates stay within 0.01 cell at the corners "
          "of a large domain", "[geo][lattice]") {
  // 6000 × 4800 km at 3 km (2001 × 1601 columns), a continent's regional run; and a polar
  // stereographic domain over the pole. The corners are where the plane's coordinates and the
  // angles are largest.
  const auto polarP = geo::MapProjection::polarStereographic(radians(60.0), radians(-45.0)).value();
  const auto pole = polarP.forward({0.0, radians(90.0)});
  const geo::Lattice polar{polarP, pole.x - 3e6, pole.y - 3e6, pole.x + 3e6, pole.y + 3e6};
  for (const geo::Lattice& l : {lambertLattice(6000.0, 4800.0), polar}) {
    const double cellsX = (l.x1 - l.x0) / 3000.0, cellsY = (l.y1 - l.y0) / 3000.0;
    double worst = 0.0;
    for (const double u : {0.0, 0.5, 1.0})
      for (const double v : {0.0, 0.5, 1.0})
        for (const double h : {0.0, 20000.0}) {
          const auto q = l.lonLatAt(u, v);
          const glm::dvec2 f = floatCoordinates(l, q.lon, q.lat, h);
          worst = std::max({worst, std::abs(f.x - u) * cellsX, std::abs(f.y - v) * cellsY});
        }
    INFO(l.projection.name() << ": worst " << worst << " cell");
    CHECK(worst <= 0.01);
    WARN(l.projection.name() << " 3 km cells, float coordinates at the corners: worst " << worst << " cell");
  }
}
