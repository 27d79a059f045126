#include "atmoglobe/geo/camera.hpp"

#include <fmt/format.h>
#include <algorithm>
#include <cassert>
#include <cmath>
#include <glm/geometric.hpp>
#include <glm/matrix.hpp>

namespace atmo::geo {

Result<LookAt> LookAt::fromDegrees(double lonDeg, double latDeg, double rangeKm, double headingDeg,
                                   double pitchDeg) {
  for (double v : {lonDeg, latDeg, rangeKm, headingDeg, pitchDeg}) {
    if (!std::isfinite(v)) return makeError("camera: every value must be a finite number");
  }
  if (latDeg < -90.0 || latDeg > 90.0)
    return makeError(fmt::format("camera: latitude {} is outside -90..90 degrees", latDeg));
  if (!(rangeKm > 0.0) || rangeKm * 1000.0 > kMaxRangeMeters)
    return makeError(fmt::format("camera: range {} km is outside (0, {}] km", rangeKm,
                                 kMaxRangeMeters / 1000.0));
  if (pitchDeg < -90.0 || pitchDeg > 0.0)
    return makeError(fmt::format("camera: pitch {} is outside -90..0 degrees", pitchDeg));
  // Ten turns either way is any heading anyone types; beyond, the angle loses its precision.
  for (auto [what, v] : {std::pair{"longitude", lonDeg}, std::pair{"heading", headingDeg}})
    if (std::abs(v) > kMaxTurnDegrees)
      return makeError(fmt::format("camera: {} {} is outside -{}..{} degrees", what, v,
                                   kMaxTurnDegrees, kMaxTurnDegrees));
  LookAt l;
  l.longitudeRadians = wrapLongitude(radians(lonDeg));
  l.latitudeRadians = radians(latDeg);
  l.rangeMeters = rangeKm * 1000.0;
  l.headingRadians = radians(headingDeg);
  l.pitchRadians = radians(pitchDeg);
  return l;
}

Camera Camera::fromLookAt(const LookAt& l, int widthPx, int heightPx, double verticalFovRadians,
                          double exaggeration) {
  assert(widthPx > 0 && heightPx > 0);
  assert(verticalFovRadians > 0.0 && verticalFovRadians < kPi);
  assert(l.rangeMeters > 0.0);
  Camera c;
  c.widthPx_ = widthPx;
  c.heightPx_ = heightPx;
  c.fovY_ = verticalFovRadians;
  const LocalFrame f = localFrame(l.longitudeRadians, l.latitudeRadians);
  const glm::dvec3 horizontal =
      std::sin(l.headingRadians) * f.east + std::cos(l.headingRadians) * f.north;
  const double sp = std::sin(l.pitchRadians), cp = std::cos(l.pitchRadians);
  c.forward_ = glm::normalize(cp * horizontal + sp * f.up);
  // Up is the heading direction tilted back by the pitch: north-up when looking straight down.
  c.up_ = glm::normalize(-sp * horizontal + cp * f.up);
  c.right_ = glm::normalize(glm::cross(c.forward_, c.up_));
  c.target_ =
      toCartesian({l.longitudeRadians, l.latitudeRadians, l.targetHeightMeters}, exaggeration);
  c.position_ = c.target_ - l.rangeMeters * c.forward_;
  // With reversed-Z float depth the near plane costs no precision elsewhere, so it can sit close:
  // half the camera's clearance above the sphere, kept within [1 mm, 1 m].
  c.near_ = std::clamp(0.5 * c.heightAboveSphereMeters(), 1e-3, 1.0);
  return c;
}

Camera Camera::fromPose(const glm::dvec3& position, const glm::dvec3& forward,
                        const glm::dvec3& up, int widthPx, int heightPx,
                        double verticalFovRadians) {
  assert(widthPx > 0 && heightPx > 0);
  assert(verticalFovRadians > 0.0 && verticalFovRadians < kPi);
  Camera c;
  c.widthPx_ = widthPx;
  c.heightPx_ = heightPx;
  c.fovY_ = verticalFovRadians;
  c.position_ = position;
  c.forward_ = glm::normalize(forward);
  c.right_ = glm::normalize(glm::cross(c.forward_, up));
  c.up_ = glm::cross(c.right_, c.forward_);
  const double t = intersectSphere(position, c.forward_, kEarthRadiusMeters);
  c.target_ = position + (t > 0.0 ? t : 1.0e6) * c.forward_;
  c.near_ = std::clamp(0.5 * c.heightAboveSphereMeters(), 1e-3, 1.0);
  return c;
}

Camera Camera::resized(int widthPx, int heightPx) const {
  assert(widthPx > 0 && heightPx > 0);
  Camera c = *this;
  c.widthPx_ = widthPx;
  c.heightPx_ = heightPx;
  return c;
}

double Camera::heightAboveSphereMeters() const {
  return glm::length(position_) - kEarthRadiusMeters;
}

glm::dmat4 Camera::viewRotation() const {
  glm::dmat4 v(1.0);
  // Rows: right, up, −forward (glm is column-major: v[column][row]).
  for (int i = 0; i < 3; ++i) {
    v[i][0] = right_[i];
    v[i][1] = up_[i];
    v[i][2] = -forward_[i];
  }
  return v;
}

glm::dmat4 Camera::projection() const {
  const double f = 1.0 / std::tan(0.5 * fovY_);
  glm::dmat4 p(0.0);
  p[0][0] = f / aspect();
  p[1][1] = f;
  p[3][2] = near_;  // clip.z = near
  p[2][3] = -1.0;   // clip.w = −z_eye, so depth = near / distance along the view axis
  return p;
}

glm::mat4 Camera::viewProjectionRelative() const {
  return glm::mat4(projection() * viewRotation());
}

glm::mat4 Camera::inverseViewProjectionRelative() const {
  return glm::mat4(glm::inverse(projection() * viewRotation()));
}

glm::dvec3 Camera::projectToPixel(const glm::dvec3& pointMeters) const {
  const glm::dvec4 clip = projection() * viewRotation() * glm::dvec4(pointMeters - position_, 1.0);
  if (clip.w <= 0.0) return {0.0, 0.0, -1.0};
  const glm::dvec3 ndc = glm::dvec3(clip) / clip.w;
  return {(ndc.x * 0.5 + 0.5) * widthPx_, (0.5 - ndc.y * 0.5) * heightPx_, ndc.z};
}

glm::dvec3 Camera::rayDirection(double xPx, double yPx) const {
  const double t = std::tan(0.5 * fovY_);
  const double ndcX = 2.0 * xPx / widthPx_ - 1.0;
  const double ndcY = 1.0 - 2.0 * yPx / heightPx_;
  return glm::normalize(forward_ + (ndcX * t * aspect()) * right_ + (ndcY * t) * up_);
}

std::optional<glm::dvec3> Camera::groundAt(double xPx, double yPx) const {
  const glm::dvec3 d = rayDirection(xPx, yPx);
  const double t = intersectSphere(position_, d, kEarthRadiusMeters);
  if (t <= 0.0) return std::nullopt;
  return position_ + t * d;
}

LookAt frameExtent(const GeoExtent& extent, double verticalFovRadians, double aspect,
                   double fillFraction) {
  assert(fillFraction > 0.0 && fillFraction <= 1.0);
  LookAt l;
  l.longitudeRadians = extent.centerLongitudeRadians();
  l.latitudeRadians = extent.centerLatitudeRadians();
  l.pitchRadians = -0.5 * kPi;
  const double widthM = extent.widthRadians() * std::cos(l.latitudeRadians) * kEarthRadiusMeters;
  const double heightM = extent.heightRadians() * kEarthRadiusMeters;
  const double tanHalf = std::tan(0.5 * verticalFovRadians);
  // The range at which each dimension fills the requested fraction of its screen dimension.
  const double rangeForHeight = heightM / (fillFraction * 2.0 * tanHalf);
  const double rangeForWidth = widthM / (fillFraction * 2.0 * tanHalf * aspect);
  // Beyond ~3 R the whole disc is in view; more range only shrinks it.
  l.rangeMeters =
      std::clamp(std::max(rangeForHeight, rangeForWidth), 1000.0, 3.0 * kEarthRadiusMeters);
  return l;
}

LookAt frameExtentIn(const GeoExtent& extent, double verticalFovRadians, int widthPx,
                     int heightPx, double x0Px, double x1Px, double fillFraction) {
  assert(widthPx > 0 && heightPx > 0 && x1Px > x0Px);
  LookAt l = frameExtent(extent, verticalFovRadians, (x1Px - x0Px) / double(heightPx), fillFraction);
  const glm::dvec3 centre =
      toCartesian({extent.centerLongitudeRadians(), extent.centerLatitudeRadians(), 0.0});
  const double wanted = 0.5 * (x0Px + x1Px);
  for (int i = 0; i < 8; ++i) {
    const Camera c = Camera::fromLookAt(l, widthPx, heightPx, verticalFovRadians, 1.0);
    const double error = wanted - c.projectToPixel(centre).x;
    if (std::abs(error) < 0.5) break;
    // The target becomes the ground point now drawn that far the other way from the middle
    // (or, where that is off the globe's disc, the farthest of half as far, a quarter...).
    std::optional<glm::dvec3> ground;
    for (double f = 1.0; f > 0.01 && !ground; f *= 0.5)
      ground = c.groundAt(0.5 * widthPx - f * error, 0.5 * heightPx);
    if (!ground) break;
    const Cartographic g = toCartographic(*ground);
    l.longitudeRadians = g.longitudeRadians;
    l.latitudeRadians = g.latitudeRadians;
  }
  return l;
}

double intersectSphere(const glm::dvec3& o, const glm::dvec3& d, double r) {
  const double len = glm::length(o);
  const double b = glm::dot(o, d);
  const double c = (len - r) * (len + r);
  const double disc = b * b - c;
  if (disc < 0.0) return -1.0;
  const double s = std::sqrt(disc);
  // Roots are c/q and q with q = −b − sign(b)·s; the pair never subtracts nearly equal numbers.
  const double q = b > 0.0 ? -b - s : -b + s;
  double t0 = c / q, t1 = q;
  if (q == 0.0) t0 = t1 = 0.0;
  if (t0 > t1) std::swap(t0, t1);
  if (t0 >= 0.0) return t0;
  return t1 >= 0.0 ? t1 : -1.0;
}

}  // namespace atmo::geo
