#include "atmoglobe/geo/map_projection.hpp"

#include <fmt/format.h>

#include <cmath>
#include <glm/geometric.hpp>

#include "atmoglobe/geo/earth.hpp"
#include "atmoglobe/geo/grid_rotation.hpp"

namespace atmo::geo {

double wrapAngle(double a) {
  const double w = std::fmod(a + kPi, kTwoPi);
  return (w < 0.0 ? w + kTwoPi : w) - kPi;
}

namespace {
constexpr double kQuarter = kPi / 4.0;
// The colatitude from the pole of hemisphere @p hemi (+1 north, −1 south).
double colatitude(double lat, double hemi) { return kPi / 2.0 - hemi * lat; }
std::string deg(double r) { return fmt::format("{:g}°", degrees(r)); }
}  // namespace

MapProjection MapProjection::made(Kind kind, double truelat1, double standLon, double radius) {
  MapProjection p;
  p.kind_ = kind;
  p.truelat1_ = truelat1;
  p.standLon_ = standLon;
  p.radius_ = radius;
  return p;
}

Result<MapProjection> MapProjection::lambert(double truelat1, double truelat2, double standLon,
                                             double radius) {
  const double limit = radians(89.999);
  if (std::abs(truelat1) < radians(0.001) || std::abs(truelat1) > limit ||
      std::abs(truelat2) > limit)
    return makeError(fmt::format("Lambert conformal true latitudes {} and {}: expected each "
                                 "within 0.001° and 89.999° of the equator",
                                 deg(truelat1), deg(truelat2)));
  if (truelat1 * truelat2 < 0.0)
    return makeError(fmt::format("Lambert conformal true latitudes {} and {}: expected both in "
                                 "one hemisphere",
                                 deg(truelat1), deg(truelat2)));
  MapProjection p = made(Kind::LambertConformal, truelat1, standLon, radius);
  p.truelat2_ = truelat2;
  p.hemi_ = truelat1 < 0.0 ? -1.0 : 1.0;
  const double t1 = std::abs(truelat1), t2 = std::abs(truelat2);
  // WRF's map_utils (set_lc): the secant cone when the true latitudes differ by more than 0.1°.
  if (std::abs(t1 - t2) > radians(0.1))
    p.cone_ = (std::log(std::cos(t1)) - std::log(std::cos(t2))) /
              (std::log(std::tan(kQuarter - t1 / 2.0)) - std::log(std::tan(kQuarter - t2 / 2.0)));
  else
    p.cone_ = std::sin(t1);
  const double c1 = colatitude(truelat1, p.hemi_);
  p.lambertK_ = radius * std::cos(truelat1) / (p.cone_ * std::pow(std::tan(c1 / 2.0), p.cone_));
  return p;
}

Result<MapProjection> MapProjection::polarStereographic(double truelat1, double standLon,
                                                        double radius) {
  if (std::abs(truelat1) < radians(0.001) || std::abs(truelat1) > kPi / 2.0 + 1e-12)
    return makeError(fmt::format("polar stereographic true latitude {}: expected 0.001° to 90° "
                                 "from the equator (its sign picks the pole)",
                                 deg(truelat1)));
  MapProjection p = made(Kind::PolarStereographic, truelat1, standLon, radius);
  p.hemi_ = truelat1 < 0.0 ? -1.0 : 1.0;
  p.scale_ = radius * (1.0 + p.hemi_ * std::sin(truelat1));
  return p;
}

Result<MapProjection> MapProjection::mercator(double truelat1, double standLon, double radius) {
  if (std::abs(truelat1) > radians(89.999))
    return makeError(
        fmt::format("Mercator true latitude {}: expected within 89.999° of the equator",
                    deg(truelat1)));
  MapProjection p = made(Kind::Mercator, truelat1, standLon, radius);
  p.scale_ = radius * std::cos(truelat1);
  return p;
}

MapProjection MapProjection::latLon(double standLon, double radius) {
  MapProjection p = made(Kind::LatLon, 0.0, standLon, radius);
  p.scale_ = radius;
  return p;
}

namespace {
glm::dvec3 unitOf(MapProjection::LonLat q) {
  return {std::cos(q.lat) * std::cos(q.lon), std::cos(q.lat) * std::sin(q.lon), std::sin(q.lat)};
}
// atan2 for the latitude too: asin near ±1 would lose half the digits near the grid's poles.
MapProjection::LonLat lonLatOf(const glm::dvec3& v) {
  return {std::atan2(v.y, v.x), std::atan2(v.z, std::hypot(v.x, v.y))};
}
// Node (i, j) of a lattice given in float degrees, row-major: its unit vector.
glm::dvec3 nodeOf(const std::vector<float>& lonDeg, const std::vector<float>& latDeg,
                  std::size_t nx, std::size_t i, std::size_t j) {
  const std::size_t p = i + nx * j;
  return unitOf({radians(double(lonDeg[p])), radians(double(latDeg[p]))});
}
}  // namespace

Result<MapProjection> MapProjection::rotatedLatLon(const glm::dvec3& gridPole,
                                                   double northPoleGridLon, LonLat centre,
                                                   double radius) {
  auto rotation = GridRotation::aboutPole(gridPole, northPoleGridLon);
  if (!rotation) return rotation.error();
  MapProjection p = made(Kind::RotatedLatLon, 0.0, centre.lon, radius);
  p.scale_ = radius;
  p.rotation_ = rotation.value();
  p.centreGridLon_ = p.toGrid(centre).lon;
  return p;
}

MapProjection::LonLat MapProjection::toGrid(LonLat q) const {
  if (kind_ != Kind::RotatedLatLon) return q;
  return lonLatOf(rotation_.gridOf(unitOf(q)));
}

MapProjection::LonLat MapProjection::fromGrid(LonLat q) const {
  if (kind_ != Kind::RotatedLatLon) return q;
  return lonLatOf(rotation_.earthOf(unitOf(q)));
}

Result<glm::dvec3> fitGridPole(const std::vector<float>& lonDeg, const std::vector<float>& latDeg,
                               std::size_t nx, std::size_t ny) {
  if (nx < 2 || ny < 2 || lonDeg.size() != nx * ny || latDeg.size() != nx * ny)
    return makeError(fmt::format("a rotated lat-lon grid of {}x{} nodes; expected at least 2x2", nx, ny));
  const auto node = [&](std::size_t i, std::size_t j) { return nodeOf(lonDeg, latDeg, nx, i, j); };
  // Each column is a meridian of the grid: its great circle's normal is perpendicular to the
  // pole, so the pole is perpendicular to the first and the last column's normals.
  const glm::dvec3 first = glm::cross(node(0, 0), node(0, ny - 1));
  const glm::dvec3 last = glm::cross(node(nx - 1, 0), node(nx - 1, ny - 1));
  glm::dvec3 pole = glm::cross(first, last);
  const double sine = glm::length(pole) / (glm::length(first) * glm::length(last));
  if (!(sine > 1e-9))
    return makeError("a rotated lat-lon grid whose first and last columns lie on one great "
                     "circle; expected columns that are meridians of one pole");
  pole = glm::normalize(pole);
  if (glm::dot(pole, node(0, ny - 1) - node(0, 0)) < 0.0) pole = -pole;  // latitude grows north
  return pole;
}

Result<glm::dvec3> fitGridPole(const std::vector<float>& lonDeg, const std::vector<float>& latDeg,
                               std::size_t nx, std::size_t ny, double poleLat) {
  auto free = fitGridPole(lonDeg, latDeg, nx, ny);
  if (!free) return free;
  // Each column's great circle, by its unit normal; f(λ) = Σ (n_i · P(λ))² on the parallel.
  std::vector<glm::dvec3> normals;
  for (std::size_t i = 0; i < nx; ++i) {
    const glm::dvec3 n = glm::cross(nodeOf(lonDeg, latDeg, nx, i, 0), nodeOf(lonDeg, latDeg, nx, i, ny - 1));
    if (glm::length(n) > 0.0) normals.push_back(glm::normalize(n));
  }
  const double c = std::cos(poleLat), s = std::sin(poleLat);
  double lambda = std::atan2(free->y, free->x);
  for (int iteration = 0; iteration < 20; ++iteration) {
    const glm::dvec3 p(c * std::cos(lambda), c * std::sin(lambda), s);
    const glm::dvec3 d1(-c * std::sin(lambda), c * std::cos(lambda), 0.0);
    const glm::dvec3 d2(-c * std::cos(lambda), -c * std::sin(lambda), 0.0);
    double g = 0.0, h = 0.0;
    for (const glm::dvec3& n : normals) {
      g += glm::dot(n, p) * glm::dot(n, d1);
      h += glm::dot(n, d1) * glm::dot(n, d1) + glm::dot(n, p) * glm::dot(n, d2);
    }
    if (!(h > 0.0)) break;  // no minimum here: keep the free fit's longitude
    const double step = g / h;
    lambda -= step;
    if (std::abs(step) < 1e-15) break;
  }
  return glm::dvec3(c * std::cos(lambda), c * std::sin(lambda), s);
}

const char* MapProjection::name() const {
  switch (kind_) {
    case Kind::LambertConformal:
      return "Lambert conformal";
    case Kind::PolarStereographic:
      return "polar stereographic";
    case Kind::Mercator:
      return "Mercator";
    case Kind::RotatedLatLon:
      return "rotated lat-lon";
    case Kind::LatLon:
      break;
  }
  return "lat-lon";
}

std::string MapProjection::describe() const {
  const std::string lon = "standard longitude " + deg(standLon_);
  switch (kind_) {
    case Kind::LambertConformal:
      return fmt::format("true latitudes {} and {}, {}, cone {:.6f}", deg(truelat1_),
                         deg(truelat2_), lon, cone_);
    case Kind::PolarStereographic:
    case Kind::Mercator:
      return fmt::format("true latitude {}, {}", deg(truelat1_), lon);
    case Kind::RotatedLatLon: {
      const LonLat pole = lonLatOf(gridPole());
      const LonLat north = toGrid({0.0, kPi / 2.0});
      return fmt::format("grid pole at {:.4f}°, {:.4f}° (lon, lat); the North Pole at grid "
                         "longitude {:.4f}°, latitude {:.4f}°",
                         degrees(pole.lon), degrees(pole.lat), degrees(north.lon), degrees(north.lat));
    }
    case Kind::LatLon:
      break;
  }
  return lon;
}

MapProjection::Point MapProjection::forward(LonLat q) const {
  const double d = wrapAngle(q.lon - standLon_);
  switch (kind_) {
    case Kind::LambertConformal: {
      const double rm = lambertK_ * std::pow(std::tan(colatitude(q.lat, hemi_) / 2.0), cone_);
      return {rm * std::sin(cone_ * d), -hemi_ * rm * std::cos(cone_ * d)};
    }
    case Kind::PolarStereographic: {
      const double rm = scale_ * std::cos(q.lat) / (1.0 + hemi_ * std::sin(q.lat));
      return {rm * std::sin(d), -hemi_ * rm * std::cos(d)};
    }
    case Kind::Mercator:
      return {scale_ * d, scale_ * std::log(std::tan(kQuarter + q.lat / 2.0))};
    case Kind::RotatedLatLon: {
      const LonLat g = toGrid(q);
      return {radius_ * (centreGridLon_ + wrapAngle(g.lon - centreGridLon_)), radius_ * g.lat};
    }
    case Kind::LatLon:
      break;
  }
  return {scale_ * d, scale_ * q.lat};
}

MapProjection::LonLat MapProjection::inverse(Point p) const {
  switch (kind_) {
    case Kind::LambertConformal: {
      const double rm = std::hypot(p.x, p.y);
      const double angle = std::atan2(p.x, -hemi_ * p.y);
      const double c = 2.0 * std::atan(std::pow(rm / lambertK_, 1.0 / cone_));
      return {standLon_ + angle / cone_, hemi_ * (kPi / 2.0 - c)};
    }
    case Kind::PolarStereographic: {
      const double rm = std::hypot(p.x, p.y);
      const double angle = rm > 0.0 ? std::atan2(p.x, -hemi_ * p.y) : 0.0;
      return {standLon_ + angle, hemi_ * (kPi / 2.0 - 2.0 * std::atan(rm / scale_))};
    }
    case Kind::Mercator:
      return {standLon_ + p.x / scale_, 2.0 * std::atan(std::exp(p.y / scale_)) - kPi / 2.0};
    case Kind::RotatedLatLon: {
      const LonLat g = fromGrid({p.x / radius_, p.y / radius_});
      return {standLon_ + wrapAngle(g.lon - standLon_), g.lat};
    }
    case Kind::LatLon:
      break;
  }
  return {standLon_ + p.x / scale_, p.y / scale_};
}

double MapProjection::scaleFactor(double lat) const {
  switch (kind_) {
    case Kind::LambertConformal: {
      const double rm = lambertK_ * std::pow(std::tan(colatitude(lat, hemi_) / 2.0), cone_);
      return cone_ * rm / (radius_ * std::cos(lat));
    }
    case Kind::PolarStereographic:
      return (1.0 + hemi_ * std::sin(truelat1_)) / (1.0 + hemi_ * std::sin(lat));
    case Kind::Mercator:
      return std::cos(truelat1_) / std::cos(lat);
    case Kind::RotatedLatLon:
    case Kind::LatLon:
      break;
  }
  return 1.0;
}

}  // namespace atmo::geo
