#include "atmoglobe/geo/grid_rotation.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <glm/geometric.hpp>
#include <vector>

namespace atmo::geo {

Result<GridRotation> GridRotation::aboutPole(const glm::dvec3& gridPole, double northPoleGridLon) {
  const double norm = glm::length(gridPole);
  if (!(std::abs(norm - 1.0) < 1e-9))
    return makeError(
        fmt::format("rotated lat-lon: a grid pole of length {}; expected a unit vector", norm));
  // The geographic North Pole's direction in the grid's equatorial plane lies at grid longitude
  // northPoleGridLon: u = cos λN·e1 + sin λN·e2, with e2 = pole × e1.
  const glm::dvec3 pole = gridPole / norm, z(0.0, 0.0, 1.0);
  const glm::dvec3 h = z - glm::dot(z, pole) * pole;
  if (glm::length(h) < 1e-9)
    return makeError(
        "rotated lat-lon: the grid's pole is a geographic pole; expected one off the Earth's "
        "axis (a grid about the North Pole is a plain lat-lon grid)");
  const glm::dvec3 u = glm::normalize(h), v = glm::cross(pole, u);
  const double c = std::cos(northPoleGridLon), s = std::sin(northPoleGridLon);
  const glm::dvec3 e1 = c * u - s * v, e2 = s * u + c * v;
  GridRotation r;
  r.toGrid = glm::transpose(glm::dmat3(e1, e2, pole));  // rows e1, e2, pole
  return r;
}

Result<GridRotation> GridRotation::fromCf(double poleLon, double poleLat, double northPoleGridLon) {
  if (!std::isfinite(poleLon) || !std::isfinite(poleLat) || !std::isfinite(northPoleGridLon) ||
      std::abs(poleLat) > kPi / 2.0 + 1e-12)
    return makeError(
        fmt::format("rotated pole at longitude {}°, latitude {}° (north pole grid "
                    "longitude {}°): expected finite angles, latitude within ±90°",
                    degrees(poleLon), degrees(poleLat), degrees(northPoleGridLon)));
  if (std::abs(poleLat - kPi / 2.0) < 1e-12) {
    // The grid's pole on the North Pole: a turn about the axis only, λ = λ′ + poleLon + 180°
    // (CF's formulas at that pole; north_pole_grid_longitude names no direction there). Files
    // say so to mean no rotation (grid_north_pole_longitude 180: CORDEX's 2D fields).
    const double shift = wrapLongitude(poleLon + kPi);
    GridRotation r;
    if (std::abs(shift) < 1e-12) return r;
    const double c = std::cos(shift), s = std::sin(shift);
    r.toGrid = glm::transpose(glm::dmat3(glm::dvec3(c, s, 0.0), glm::dvec3(-s, c, 0.0),
                                         glm::dvec3(0.0, 0.0, 1.0)));  // rows e1, e2, pole
    return r;
  }
  return aboutPole(surfaceNormal(poleLon, poleLat), northPoleGridLon);
}

namespace {
Cartographic turned(const glm::dmat3& m, const Cartographic& c) {
  const glm::dvec3 v = m * surfaceNormal(c.longitudeRadians, c.latitudeRadians);
  // atan2 for the latitude too: asin near ±1 would lose half the digits near the poles.
  return {std::atan2(v.y, v.x), std::atan2(v.z, std::hypot(v.x, v.y)), c.heightMeters};
}
}  // namespace

Cartographic GridRotation::gridOf(const Cartographic& geographic) const {
  return isIdentity() ? geographic : turned(toGrid, geographic);
}

Cartographic GridRotation::earthOf(const Cartographic& grid) const {
  return isIdentity() ? grid : turned(glm::transpose(toGrid), grid);
}

double GridRotation::poleLongitude() const {
  const glm::dvec3 p = pole();
  return std::atan2(p.y, p.x);
}

double GridRotation::poleLatitude() const {
  const glm::dvec3 p = pole();
  return std::atan2(p.z, std::hypot(p.x, p.y));
}

double GridRotation::northPoleGridLongitude() const {
  const double lon = gridOf(Cartographic{0.0, kPi / 2.0, 0.0}).longitudeRadians;
  return std::abs(lon) < 1e-12 ? 0.0 : lon;
}

std::string GridRotation::describe() const {
  if (isIdentity()) return "no rotation";
  const double lon = degrees(poleLongitude()), lat = degrees(poleLatitude());
  return fmt::format("grid pole at {:.6g}° {}, {:.6g}° {}; North Pole at grid longitude {:.6g}°",
                     std::abs(lon), lon < 0.0 ? "W" : "E", std::abs(lat), lat < 0.0 ? "S" : "N",
                     degrees(northPoleGridLongitude()));
}

GeoExtent geographicBounds(const GeoExtent& gridExtent, const GridRotation& rotation) {
  if (rotation.isIdentity()) return gridExtent;
  const double w = gridExtent.westRadians(), s = gridExtent.southRadians();
  const double width = gridExtent.widthRadians(), height = gridExtent.heightRadians();
  const auto holds = [&](double lat) {
    const Cartographic g = rotation.gridOf(Cartographic{0.0, lat, 0.0});
    return gridExtent.contains(g.longitudeRadians, g.latitudeRadians);
  };
  return outlineBounds(
      [&](double u, double v) {
        const Cartographic g = rotation.earthOf(Cartographic{w + u * width, s + v * height, 0.0});
        return glm::dvec2(g.longitudeRadians, g.latitudeRadians);
      },
      1e-3 * std::max(width, height), holds(kPi / 2.0), holds(-kPi / 2.0), gridExtent.isGlobal());
}

}  // namespace atmo::geo
