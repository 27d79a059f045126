#include "atmoglobe/geo/lattice.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <vector>

namespace atmo::geo {

glm::dvec2 Lattice::coordinatesOf(double lon, double lat) const {
  const MapProjection::Point p = projection.forward({lon, lat});
  return {(p.x - x0) / (x1 - x0), (p.y - y0) / (y1 - y0)};
}

MapProjection::LonLat Lattice::lonLatAt(double u, double v) const {
  return projection.inverse({x0 + u * (x1 - x0), y0 + v * (y1 - y0)});
}

Cartographic Lattice::at(double u, double v, double h) const {
  const MapProjection::LonLat q = lonLatAt(u, v);
  return Cartographic{q.lon, q.lat, h};
}

double Lattice::planePerMetre(double lat, double rho) const {
  return projection.scaleFactor(lat) * projection.radius() / rho;
}

namespace {
double convergence(const MapProjection& p, double lon) {
  return p.cone() * wrapAngle(lon - p.standardLongitude());
}
}  // namespace

glm::dvec2 Lattice::xDirection(double lon) const {
  const double a = convergence(projection, lon), h = projection.hemisphere();
  return {std::cos(a), -h * std::sin(a)};
}

glm::dvec2 Lattice::yDirection(double lon) const {
  const double a = convergence(projection, lon), h = projection.hemisphere();
  return {h * std::sin(a), std::cos(a)};
}

GeoExtent Lattice::geographicBounds() const {
  // The hemisphere's pole is the plane's origin: held when (0, 0) lies on the lattice.
  const bool pole = x0 <= 0.0 && x1 >= 0.0 && y0 <= 0.0 && y1 >= 0.0;
  const bool northern = projection.hemisphere() > 0.0;
  const double span = std::max(x1 - x0, y1 - y0) / projection.radius();  // radians, about
  return outlineBounds(
      [&](double u, double v) {
        const MapProjection::LonLat q = lonLatAt(u, v);
        return glm::dvec2(q.lon, q.lat);
      },
      1e-3 * span, pole && northern, pole && !northern);
}

std::pair<double, double> Lattice::planePerMetreRange(double rho) const {
  // The scale depends on the latitude alone, and along a meridian falls to its least at
  // sin φ = h·n (Lambert's; a polar stereographic plane's at its pole) and rises either side:
  // its extremes over the lattice are at the outline's southmost and northmost latitudes, or
  // that least one where it lies between them.
  const GeoExtent box = geographicBounds();
  const double least = projection.hemisphere() * std::asin(std::min(projection.cone(), 1.0));
  double lo = std::min(planePerMetre(box.southRadians(), rho), planePerMetre(box.northRadians(), rho));
  double hi = std::max(planePerMetre(box.southRadians(), rho), planePerMetre(box.northRadians(), rho));
  if (least > box.southRadians() && least < box.northRadians()) lo = std::min(lo, planePerMetre(least, rho));
  return {lo, hi};
}

std::string Lattice::describe(std::size_t nx, std::size_t ny) const {
  const double dx = (x1 - x0) / double(std::max<std::size_t>(nx - 1, 1));
  const double dy = (y1 - y0) / double(std::max<std::size_t>(ny - 1, 1));
  return fmt::format("{} ({}) lattice of {}x{} columns, {:g} x {:g} km apart", projection.name(),
                     projection.describe(), nx, ny, dx / 1000.0, dy / 1000.0);
}

}  // namespace atmo::geo
