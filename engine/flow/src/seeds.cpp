#include "atmoglobe/flow/seeds.hpp"

#include <cassert>
#include <cmath>
#include <glm/geometric.hpp>

namespace atmo::flow {

namespace {
// Position @p i of @p n evenly spaced from 0 to 1 (the middle where there is one).
double share(std::size_t i, std::size_t n) { return n == 1 ? 0.5 : double(i) / double(n - 1); }
}  // namespace

std::vector<geo::Cartographic> seedsAlong(const geo::Cartographic& a, const geo::Cartographic& b,
                                          std::size_t count) {
  assert(count >= 1);
  const glm::dvec3 p = geo::surfaceNormal(a.longitudeRadians, a.latitudeRadians);
  const glm::dvec3 q = geo::surfaceNormal(b.longitudeRadians, b.latitudeRadians);
  const double angle = std::atan2(glm::length(glm::cross(p, q)), glm::dot(p, q));
  std::vector<geo::Cartographic> out;
  for (std::size_t i = 0; i < count; ++i) {
    const double f = share(i, count);
    // Spherical linear interpolation; a zero angle (one point twice) stays at it.
    const glm::dvec3 d = angle < 1e-12 ? p
                                       : (std::sin((1.0 - f) * angle) * p + std::sin(f * angle) * q) /
                                             std::sin(angle);
    geo::Cartographic c = geo::toCartographic(d * geo::kEarthRadiusMeters);
    c.heightMeters = a.heightMeters + f * (b.heightMeters - a.heightMeters);
    out.push_back(c);
  }
  return out;
}

std::vector<geo::Cartographic> seedsInBox(const geo::Cartographic& a, const geo::Cartographic& b,
                                          std::size_t nx, std::size_t ny, std::size_t nz) {
  assert(nx >= 1 && ny >= 1 && nz >= 1);
  std::vector<geo::Cartographic> out;
  for (std::size_t k = 0; k < nz; ++k)
    for (std::size_t j = 0; j < ny; ++j)
      for (std::size_t i = 0; i < nx; ++i) {
        const double fx = share(i, nx), fy = share(j, ny), fz = share(k, nz);
        out.push_back({a.longitudeRadians + fx * (b.longitudeRadians - a.longitudeRadians),
                       a.latitudeRadians + fy * (b.latitudeRadians - a.latitudeRadians),
                       a.heightMeters + fz * (b.heightMeters - a.heightMeters)});
      }
  return out;
}

std::vector<glm::dvec3> toCartesian(const std::vector<geo::Cartographic>& seeds) {
  std::vector<glm::dvec3> out;
  out.reserve(seeds.size());
  for (const auto& s : seeds) out.push_back(geo::toCartesian(s));
  return out;
}

}  // namespace atmo::flow
