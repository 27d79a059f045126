#include "atmoglobe/geo/earth.hpp"

#include <cassert>
#include <cmath>
#include <glm/geometric.hpp>

namespace atmo::geo {

double wrapLongitude(double longitudeRadians) {
  double wrapped = std::fmod(longitudeRadians + kPi, kTwoPi);
  if (wrapped < 0.0) wrapped += kTwoPi;
  return wrapped - kPi;
}

glm::dvec3 surfaceNormal(double longitudeRadians, double latitudeRadians) {
  const double cosLat = std::cos(latitudeRadians);
  return {cosLat * std::cos(longitudeRadians), cosLat * std::sin(longitudeRadians),
          std::sin(latitudeRadians)};
}

glm::dvec3 toCartesian(const Cartographic& position, double exaggeration) {
  assert(exaggeration > 0.0);
  const double radius = kEarthRadiusMeters + position.heightMeters * exaggeration;
  return radius * surfaceNormal(position.longitudeRadians, position.latitudeRadians);
}

Cartographic toCartographic(const glm::dvec3& p, double exaggeration) {
  assert(exaggeration > 0.0);
  const double horizontal = std::hypot(p.x, p.y);
  Cartographic out;
  out.longitudeRadians = (p.x == 0.0 && p.y == 0.0) ? 0.0 : std::atan2(p.y, p.x);
  out.latitudeRadians = std::atan2(p.z, horizontal);
  // hypot avoids overflow/underflow of the squared terms; the subtraction of R is exact to
  // ~1e-9 m in double at Earth scale.
  const double radius = std::hypot(horizontal, p.z);
  out.heightMeters = (radius - kEarthRadiusMeters) / exaggeration;
  return out;
}

LocalFrame localFrame(double longitudeRadians, double latitudeRadians) {
  const double sinLon = std::sin(longitudeRadians), cosLon = std::cos(longitudeRadians);
  const double sinLat = std::sin(latitudeRadians), cosLat = std::cos(latitudeRadians);
  LocalFrame f;
  f.east = {-sinLon, cosLon, 0.0};
  f.north = {-sinLat * cosLon, -sinLat * sinLon, cosLat};
  f.up = {cosLat * cosLon, cosLat * sinLon, sinLat};
  return f;
}

}  // namespace atmo::geo
