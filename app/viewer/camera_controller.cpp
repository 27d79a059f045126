#include "viewer/camera_controller.hpp"

#include <algorithm>
#include <cmath>
#include <glm/geometric.hpp>

#include "atmoglobe/geo/earth.hpp"
#include "cli/options.hpp"

namespace atmo::app {

namespace {
constexpr double kFlyRange = 10.0;  // metres from the eye to the fly-mode look-at point
}

void CameraController::pan(double dxPx, double dyPx, int heightPx) {
  const double metresPerPx =
      lookAt.rangeMeters * 2.0 * std::tan(0.5 * geo::radians(kFovYDegrees)) / heightPx;
  const double h = lookAt.headingRadians;
  // Screen right and up as east/north components on the ground.
  const double east = -dxPx * std::cos(h) + dyPx * std::sin(h);
  const double north = dxPx * std::sin(h) + dyPx * std::cos(h);
  const double cosLat = std::max(std::cos(lookAt.latitudeRadians), 1e-3);
  lookAt.longitudeRadians = geo::wrapLongitude(
      lookAt.longitudeRadians + east * metresPerPx / (geo::kEarthRadiusMeters * cosLat));
  lookAt.latitudeRadians =
      std::clamp(lookAt.latitudeRadians + north * metresPerPx / geo::kEarthRadiusMeters,
                 geo::radians(-89.9), geo::radians(89.9));
  moving_ = true;
}

void CameraController::turn(double dxPx, double dyPx) {
  lookAt.headingRadians = geo::wrapLongitude(lookAt.headingRadians + dxPx * 0.005);
  const double lo = fly ? geo::radians(-89.0) : -0.5 * geo::kPi;
  const double hi = fly ? geo::radians(89.0) : 0.0;
  lookAt.pitchRadians = std::clamp(lookAt.pitchRadians - dyPx * 0.005, lo, hi);
  moving_ = true;
}

void CameraController::zoom(double steps) {
  lookAt.rangeMeters =
      std::clamp(lookAt.rangeMeters * std::pow(0.85, steps), 10.0, geo::kMaxRangeMeters);
  moving_ = true;
}

void CameraController::mouse(bool left, bool right, double x, double y, double wheel,
                             const geo::Camera& camera) {
  const double dx = x - lastX_, dy = y - lastY_;
  if (left && dragging_[0] && !fly) {
    pan(dx, dy, camera.heightPx());
    panVelocity_[0] = dx * 60.0;
    panVelocity_[1] = dy * 60.0;
  }
  if (right && dragging_[1]) {
    turn(dx, dy);
    turnVelocity_[0] = dx * 60.0;
    turnVelocity_[1] = dy * 60.0;
  }
  if (fly && left && dragging_[0]) turn(dx, dy);  // fly: either button looks around
  dragging_[0] = left;
  dragging_[1] = right;
  lastX_ = x;
  lastY_ = y;
  if (wheel != 0.0 && !fly) {
    // Toward the cursor: the target moves toward the ground point under it by the same
    // fraction the range shrinks, so that point stays under the cursor (to first order).
    const auto ground = camera.groundAt(x, y);
    const double before = lookAt.rangeMeters;
    zoom(wheel);
    if (ground) {
      const geo::Cartographic hit = geo::toCartographic(*ground);
      const double f = 1.0 - lookAt.rangeMeters / before;
      double dLon = geo::wrapLongitude(hit.longitudeRadians - lookAt.longitudeRadians);
      lookAt.longitudeRadians = geo::wrapLongitude(lookAt.longitudeRadians + f * dLon);
      lookAt.latitudeRadians += f * (hit.latitudeRadians - lookAt.latitudeRadians);
    }
  }
}

void CameraController::releaseMouse() { dragging_[0] = dragging_[1] = false; }

void CameraController::coast(double seconds, int heightPx) {
  const double decay = std::exp(-seconds * 8.0);
  for (int i = 0; i < 2; ++i) {
    if (!dragging_[0]) panVelocity_[i] *= decay;
    if (!dragging_[1]) turnVelocity_[i] *= decay;
  }
  if (!dragging_[0] && std::hypot(panVelocity_[0], panVelocity_[1]) > 5.0 && !fly)
    pan(panVelocity_[0] * seconds, panVelocity_[1] * seconds, heightPx);
  if (!dragging_[1] && std::hypot(turnVelocity_[0], turnVelocity_[1]) > 5.0)
    turn(turnVelocity_[0] * seconds, turnVelocity_[1] * seconds);
}

void CameraController::keys(bool fwd, bool back, bool leftKey, bool rightKey, bool up, bool down,
                            bool zoomIn, bool zoomOut, double seconds, const geo::Camera& camera,
                            double k) {
  if (!fly) {
    const double step = 480.0 * seconds;  // pixels per second
    if (leftKey) pan(step, 0.0, camera.heightPx());
    if (rightKey) pan(-step, 0.0, camera.heightPx());
    if (fwd) pan(0.0, step, camera.heightPx());
    if (back) pan(0.0, -step, camera.heightPx());
    if (zoomIn) zoom(6.0 * seconds);
    if (zoomOut) zoom(-6.0 * seconds);
    return;
  }
  // Fly: move the eye; speed grows with height above the sphere (at least 200 m/s).
  const double speed = std::max(camera.heightAboveSphereMeters(), 200.0) * seconds;
  glm::dvec3 move(0.0);
  const glm::dvec3 upDir = glm::normalize(camera.positionMeters());
  if (fwd) move += camera.forward();
  if (back) move -= camera.forward();
  if (rightKey) move += camera.right();
  if (leftKey) move -= camera.right();
  if (up) move += upDir;
  if (down) move -= upDir;
  if (zoomIn) move += camera.forward() * 3.0;
  if (zoomOut) move -= camera.forward() * 3.0;
  if (glm::length(move) == 0.0) return;
  const glm::dvec3 eye = camera.positionMeters() + speed * move;
  const geo::Cartographic target = geo::toCartographic(eye + kFlyRange * camera.forward(), k);
  lookAt.longitudeRadians = target.longitudeRadians;
  lookAt.latitudeRadians = target.latitudeRadians;
  lookAt.targetHeightMeters = target.heightMeters;
  moving_ = true;
}

void CameraController::setFly(bool on, const geo::Camera& camera, double k) {
  if (on == fly) return;
  fly = on;
  if (on) {
    const geo::Cartographic target =
        geo::toCartographic(camera.positionMeters() + kFlyRange * camera.forward(), k);
    lookAt.longitudeRadians = target.longitudeRadians;
    lookAt.latitudeRadians = target.latitudeRadians;
    lookAt.targetHeightMeters = target.heightMeters;
    lookAt.rangeMeters = kFlyRange;
    lookAt.pitchRadians = std::clamp(lookAt.pitchRadians, geo::radians(-89.0), geo::radians(89.0));
  } else {
    // Back to orbiting the ground point ahead (or below, when looking up).
    const glm::dvec3 d = camera.forward();
    double t = geo::intersectSphere(camera.positionMeters(), d, geo::kEarthRadiusMeters);
    if (t <= 0.0) t = std::max(camera.heightAboveSphereMeters(), 1000.0);
    const geo::Cartographic ground = geo::toCartographic(camera.positionMeters() + t * d);
    lookAt.longitudeRadians = ground.longitudeRadians;
    lookAt.latitudeRadians = ground.latitudeRadians;
    lookAt.targetHeightMeters = 0.0;
    lookAt.rangeMeters = std::clamp(t, 10.0, geo::kMaxRangeMeters);
    lookAt.pitchRadians = std::min(lookAt.pitchRadians, geo::radians(-5.0));
  }
  moving_ = true;
}

}  // namespace atmo::app
