#include "atmoglobe/geo/map_projection.hpp"

#include <fmt/format.h>

#include <cmath>

#include "atmoglobe/geo/earth.hpp"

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
  MapProjection p;
  p.kind_ = Kind::LambertConformal;
  p.truelat1_ = truelat1;
  p.truelat2_ = truelat2;
  p.standLon_ = standLon;
  p.radius_ = radius;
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
  MapProjection p;
  p.kind_ = Kind::PolarStereographic;
  p.truelat1_ = truelat1;
  p.standLon_ = standLon;
  p.radius_ = radius;
  p.hemi_ = truelat1 < 0.0 ? -1.0 : 1.0;
  p.scale_ = radius * (1.0 + p.hemi_ * std::sin(truelat1));
  return p;
}

Result<MapProjection> MapProjection::mercator(double truelat1, double standLon, double radius) {
  if (std::abs(truelat1) > radians(89.999))
    return makeError(
        fmt::format("Mercator true latitude {}: expected within 89.999° of the equator",
                    deg(truelat1)));
  MapProjection p;
  p.kind_ = Kind::Mercator;
  p.truelat1_ = truelat1;
  p.standLon_ = standLon;
  p.radius_ = radius;
  p.scale_ = radius * std::cos(truelat1);
  return p;
}

MapProjection MapProjection::latLon(double standLon, double radius) {
  MapProjection p;
  p.kind_ = Kind::LatLon;
  p.standLon_ = standLon;
  p.radius_ = radius;
  p.scale_ = radius;
  return p;
}

const char* MapProjection::name() const {
  switch (kind_) {
    case Kind::LambertConformal:
      return "Lambert conformal";
    case Kind::PolarStereographic:
      return "polar stereographic";
    case Kind::Mercator:
      return "Mercator";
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
    case Kind::LatLon:
      break;
  }
  return 1.0;
}

}  // namespace atmo::geo
