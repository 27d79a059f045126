#include "atmoglobe/film/interpolation.hpp"

#include <algorithm>
#include <cmath>
#include <glm/geometric.hpp>
#include <glm/gtc/quaternion.hpp>
#include <glm/mat3x3.hpp>

#include "atmoglobe/geo/earth.hpp"

namespace atmo::film {

namespace {

using glm::dvec3;

constexpr int kArcSamples = 512;     // per constant-speed segment
constexpr double kMinHeight = 1.0;   // metres: ln(height) needs a positive height
constexpr double kHopApex = 0.25;    // a long hop's apex height as a share of its length

// The camera's basis (right, up, back) in the east-north-up frame @p f, as a rotation.
glm::dquat toLocal(const geo::LocalFrame& f, const dvec3& right, const dvec3& up, const dvec3& back) {
  auto local = [&](const dvec3& v) { return dvec3(glm::dot(v, f.east), glm::dot(v, f.north), glm::dot(v, f.up)); };
  return glm::normalize(glm::quat_cast(glm::dmat3(local(right), local(up), local(back))));
}

dvec3 fromLocal(const geo::LocalFrame& f, const dvec3& v) { return v.x * f.east + v.y * f.north + v.z * f.up; }

}  // namespace

PathInterpolator::PathInterpolator(const CameraPath& path, double defaultDataTime,
                                   double defaultExaggeration)
    : fps_(path.film.fps) {
  const double R = geo::kEarthRadiusMeters;
  double dataTime = defaultDataTime, k = defaultExaggeration;
  for (std::size_t i = 0; i < path.keys.size(); ++i) {
    const Keyframe& key = path.keys[i];
    if (key.dataTime) dataTime = *key.dataTime;
    if (key.exaggeration) k = *key.exaggeration;
    const geo::Camera cam = geo::Camera::fromLookAt(key.camera, 2, 2, key.fovRadians, 1.0);
    const dvec3 eye = cam.positionMeters();
    const geo::Cartographic c = geo::toCartographic(eye);
    const geo::LocalFrame f = geo::localFrame(c.longitudeRadians, c.latitudeRadians);
    // Roll turns the camera about its view axis, its up towards its right for a positive roll.
    const dvec3 up = std::cos(key.rollRadians) * cam.up() + std::sin(key.rollRadians) * cam.right();
    const dvec3 right = glm::normalize(glm::cross(cam.forward(), up));
    Key out;
    out.time = key.timeSeconds;
    double lon = c.longitudeRadians;
    if (i > 0) lon = keys_.back().coords.x + geo::wrapLongitude(lon - keys_.back().coords.x);
    out.coords = dvec3(lon, c.latitudeRadians, std::log(std::max(c.heightMeters, kMinHeight)));
    out.orientation = toLocal(f, right, up, -cam.forward());
    if (i > 0 && glm::dot(out.orientation, keys_.back().orientation) < 0.0)
      out.orientation = -out.orientation;  // the same rotation, on the near side for slerp
    out.fov = key.fovRadians;
    out.dataTime = dataTime;
    out.exaggeration = k;
    out.easing = key.easing;
    out.constantSpeed = key.constantSpeed;
    out.turns = key.turns;
    out.hopLift = 0.0;
    keys_.push_back(out);
  }
  // A long hop rises: its apex at a quarter of its ground length, when that is higher than
  // both ends.
  for (std::size_t i = 0; i + 1 < keys_.size(); ++i) {
    const Key &a = keys_[i], &b = keys_[i + 1];
    const dvec3 ua = geo::surfaceNormal(a.coords.x, a.coords.y), ub = geo::surfaceNormal(b.coords.x, b.coords.y);
    const double ground = std::atan2(glm::length(glm::cross(ua, ub)), glm::dot(ua, ub)) * R;
    const double higher = std::exp(std::max(a.coords.z, b.coords.z));
    keys_[i].hopLift = std::max(0.0, std::log(kHopApex * ground / higher));
  }
  // Constant-speed segments: their arc length (in the scene, metres) as a table to invert.
  arcLength_.resize(keys_.size());
  for (std::size_t i = 0; i + 1 < keys_.size(); ++i) {
    if (!keys_[i].constantSpeed) continue;
    std::vector<double>& table = arcLength_[i];
    table.assign(kArcSamples + 1, 0.0);
    auto point = [&](double s) {
      const dvec3 c = coordsAt(i, s);
      return geo::toCartesian({c.x, c.y, std::exp(c.z)});
    };
    dvec3 previous = point(0.0);
    for (int n = 1; n <= kArcSamples; ++n) {
      const dvec3 p = point(double(n) / kArcSamples);
      table[std::size_t(n)] = table[std::size_t(n - 1)] + glm::length(p - previous);
      previous = p;
    }
    const double total = table.back();
    for (double& v : table) v = total > 0.0 ? v / total : 0.0;
    if (!(total > 0.0))
      for (int n = 0; n <= kArcSamples; ++n) table[std::size_t(n)] = double(n) / kArcSamples;
  }
}

dvec3 PathInterpolator::tangent(std::size_t i) const {
  const std::size_t n = keys_.size();
  const std::size_t a = i == 0 ? 0 : i - 1, b = i + 1 == n ? n - 1 : i + 1;
  return (keys_[b].coords - keys_[a].coords) / (keys_[b].time - keys_[a].time);
}

dvec3 PathInterpolator::coordsAt(std::size_t i, double s) const {
  const Key &a = keys_[i], &b = keys_[i + 1];
  const double T = b.time - a.time;
  const double s2 = s * s, s3 = s2 * s;
  const double h00 = 2 * s3 - 3 * s2 + 1, h10 = s3 - 2 * s2 + s, h01 = -2 * s3 + 3 * s2,
               h11 = s3 - s2;
  dvec3 c = h00 * a.coords + h10 * T * tangent(i) + h01 * b.coords + h11 * T * tangent(i + 1);
  const double lift = std::sin(geo::kPi * s);
  c.z += a.hopLift * lift * lift;  // zero slope at both ends: C1 kept
  c.y = std::clamp(c.y, geo::radians(-89.999), geo::radians(89.999));
  return c;
}

double PathInterpolator::wayFraction(std::size_t i, double u) const {
  const double w = ease(keys_[i].easing, u);
  if (!keys_[i].constantSpeed) return w;
  const std::vector<double>& table = arcLength_[i];
  const auto it = std::lower_bound(table.begin(), table.end(), w);
  if (it == table.begin()) return 0.0;
  if (it == table.end()) return 1.0;
  const std::size_t n = std::size_t(it - table.begin());
  const double lo = table[n - 1], hi = table[n];
  const double f = hi > lo ? (w - lo) / (hi - lo) : 0.0;
  return (double(n - 1) + f) / kArcSamples;
}

Pose PathInterpolator::at(double seconds) const {
  seconds = std::clamp(seconds, keys_.front().time, keys_.back().time);
  std::size_t i = 0;
  while (i + 2 < keys_.size() && seconds > keys_[i + 1].time) ++i;
  const Key &a = keys_[i], &b = keys_[i + 1];
  const double u = (seconds - a.time) / (b.time - a.time);
  const double s = wayFraction(i, u);
  const dvec3 c = coordsAt(i, s);
  Pose p;
  p.longitudeRadians = geo::wrapLongitude(c.x);
  p.latitudeRadians = c.y;
  p.heightMeters = std::exp(c.z);
  p.positionMeters = geo::toCartesian({p.longitudeRadians, p.latitudeRadians, p.heightMeters});
  // The orientation: slerp the short way, then the segment's full turns about the local up
  // (clockwise seen from above, as heading grows).
  glm::dquat q = glm::slerp(a.orientation, b.orientation, s);
  q = glm::angleAxis(-geo::kTwoPi * double(a.turns) * s, dvec3(0.0, 0.0, 1.0)) * q;
  const glm::dmat3 m = glm::mat3_cast(q);
  const geo::LocalFrame f = geo::localFrame(p.longitudeRadians, p.latitudeRadians);
  p.forward = glm::normalize(-fromLocal(f, m[2]));
  p.up = glm::normalize(fromLocal(f, m[1]));
  p.fovRadians = a.fov + s * (b.fov - a.fov);
  p.dataTime = a.dataTime + s * (b.dataTime - a.dataTime);
  p.exaggeration = a.exaggeration + s * (b.exaggeration - a.exaggeration);
  // In the view state's words: heading clockwise from north, pitch from the horizon, roll of
  // the up vector from the unrolled one about the view axis.
  const dvec3 fl(glm::dot(p.forward, f.east), glm::dot(p.forward, f.north), glm::dot(p.forward, f.up));
  // Looking (almost) straight down the heading is where the top of the picture points.
  const dvec3 ul(glm::dot(p.up, f.east), glm::dot(p.up, f.north), 0.0);
  p.headingRadians = std::hypot(fl.x, fl.y) > 1e-6 ? std::atan2(fl.x, fl.y) : std::atan2(ul.x, ul.y);
  p.pitchRadians = std::asin(std::clamp(fl.z, -1.0, 1.0));
  const dvec3 horizontal = std::sin(p.headingRadians) * f.east + std::cos(p.headingRadians) * f.north;
  const dvec3 unrolled = glm::normalize(-std::sin(p.pitchRadians) * horizontal + std::cos(p.pitchRadians) * f.up);
  p.rollRadians = std::atan2(glm::dot(glm::cross(unrolled, p.up), p.forward), glm::dot(unrolled, p.up));
  return p;
}

}  // namespace atmo::film
