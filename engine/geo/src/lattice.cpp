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
  constexpr int kPerEdge = 256;
  std::vector<double> lons;
  double south = kPi, north = -kPi;
  const auto add = [&](double u, double v) {
    const MapProjection::LonLat q = lonLatAt(u, v);
    lons.push_back(wrapAngle(q.lon));
    south = std::min(south, q.lat);
    north = std::max(north, q.lat);
  };
  for (int i = 0; i <= kPerEdge; ++i) {
    const double t = double(i) / kPerEdge;
    add(t, 0.0);
    add(t, 1.0);
    add(0.0, t);
    add(1.0, t);
  }
  // The hemisphere's pole is the plane's origin: inside the lattice when (0, 0) is.
  const bool pole = x0 <= 0.0 && x1 >= 0.0 && y0 <= 0.0 && y1 >= 0.0;
  const double margin = 1e-3 * std::max(north - south, 1e-6);
  if (pole) {
    const bool northern = projection.hemisphere() > 0.0;
    const double s = northern ? south - margin : -kPi / 2.0;
    const double n = northern ? kPi / 2.0 : north + margin;
    return GeoExtent::fromDegrees(-180.0, degrees(std::max(s, -kPi / 2.0)), 180.0,
                                  degrees(std::min(n, kPi / 2.0)))
        .value();
  }
  std::sort(lons.begin(), lons.end());
  auto [west, east] = shortestArc(lons, kTwoPi);
  const double lonMargin = 1e-3 * std::max(east - west, 1e-6);
  west -= lonMargin;
  east += lonMargin;
  south = std::max(south - margin, -kPi / 2.0);
  north = std::min(north + margin, kPi / 2.0);
  if (east - west >= kTwoPi)
    return GeoExtent::fromDegrees(-180.0, degrees(south), 180.0, degrees(north)).value();
  return GeoExtent::fromDegrees(degrees(west), degrees(south), degrees(east), degrees(north))
      .value();
}

std::string Lattice::describe(std::size_t nx, std::size_t ny) const {
  const double dx = (x1 - x0) / double(std::max<std::size_t>(nx - 1, 1));
  const double dy = (y1 - y0) / double(std::max<std::size_t>(ny - 1, 1));
  return fmt::format("{} ({}) lattice of {}x{} columns, {:g} x {:g} km apart", projection.name(),
                     projection.describe(), nx, ny, dx / 1000.0, dy / 1000.0);
}

}  // namespace atmo::geo
