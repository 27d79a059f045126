#pragma once
// The viewer's camera: an orbit around a ground point (drag pans, right drag turns and tilts,
// the wheel zooms toward the cursor, with inertia), or fly mode (WASD + mouse look, Q/E down
// and up) that can enter the storm. Both are a geo::LookAt; fly mode keeps it 10 m ahead of
// the eye.
#include <string>
#include <vector>

#include "atmoglobe/geo/camera.hpp"

namespace atmo::app {

struct Bookmark {
  std::string name;
  geo::LookAt lookAt;
  bool fly = false;
};

class CameraController {
 public:
  geo::LookAt home;
  geo::LookAt lookAt;
  bool fly = false;
  std::vector<Bookmark> bookmarks;

  /** Mouse: button states, cursor, wheel; all in window pixels. */
  void mouse(bool left, bool right, double x, double y, double wheel, const geo::Camera& camera);
  /** Keys held this frame (arrows/WASD, +/−, Q/E) for @p seconds. */
  void keys(bool fwd, bool back, bool leftKey, bool rightKey, bool up, bool down, bool zoomIn,
            bool zoomOut, double seconds, const geo::Camera& camera, double exaggeration);
  /** Inertia: what the last drag left moving, decaying over about a third of a second. */
  void coast(double seconds, int heightPx);
  void releaseMouse();
  /** Switches between orbit and fly, keeping the current eye and view direction. */
  void setFly(bool on, const geo::Camera& camera, double exaggeration);
  /** True while the view changes (drag, keys, inertia): pictures may be drawn coarser. */
  bool moving() const { return moving_; }
  void endFrame() { moving_ = false; }

  void pan(double dxPx, double dyPx, int heightPx);
  void turn(double dxPx, double dyPx);
  void zoom(double steps);

 private:
  bool dragging_[2] = {false, false};
  double lastX_ = 0.0, lastY_ = 0.0;
  double panVelocity_[2] = {0.0, 0.0};   // pixels per second
  double turnVelocity_[2] = {0.0, 0.0};
  bool moving_ = false;
};

}  // namespace atmo::app
