// The panel's View section: the camera, the exaggeration, going to the data.
// A part of ViewerSession (app/viewer/session.hpp): each panel section is its own file.
#include <fmt/format.h>
#include <imgui.h>

#include <algorithm>
#include <cmath>

#include "atmoglobe/geo/earth.hpp"
#include "viewer/session.hpp"
#include "viewer/ui_map.hpp"

namespace atmo::app {

void ViewerSession::panelView(scene::FrameSettings& frame, CameraController& control,
                            const geo::Camera& camera) {
  geo::LookAt& lookAt = control.lookAt;
  float k = float(frame.exaggeration);
  // k has one writer at a time: a playing path's keys (the window takes its pose) or this
  // slider, which shows the path's k meanwhile and cannot be dragged against it.
  const bool pathDrives = pathEditor_.playing();
  ImGui::BeginDisabled(pathDrives);
  // From 1 (below it the atmosphere is flattened; --vscale reaches that) to the limit every front
  // end shares.
  if (ImGui::SliderFloat("Exaggeration", &k, 1.0f,
                         float(geo::kMaxExaggeration), "%.1f x",
                         ImGuiSliderFlags_Logarithmic | ImGuiSliderFlags_AlwaysClamp))
    frame.exaggeration = double(k);
  ImGui::EndDisabled();
  ImGui::TextWrapped("Target %.3f°, %.3f°  range %.1f km", geo::degrees(lookAt.longitudeRadians),
              geo::degrees(lookAt.latitudeRadians), lookAt.rangeMeters / 1000.0);
  ImGui::TextWrapped("Heading %.1f°  pitch %.1f°  height %.2f km", geo::degrees(lookAt.headingRadians),
              geo::degrees(lookAt.pitchRadians), camera.heightAboveSphereMeters() / 1000.0);
  if (ImGui::Button("Reset (R)")) {
    control.fly = false;
    lookAt = control.home;
  }
  ImGui::SameLine();
  if (ImGui::Button("Frame data (F)")) {
    control.fly = false;
    lookAt =
        framing(volume::geographicExtent(frame.placement), camera.widthPx(), camera.heightPx());
  }
  ImGui::SameLine();
  bool fly = control.fly;
  if (ImGui::Checkbox("Fly (G)", &fly)) control.setFly(fly, camera, frame.exaggeration);
  // Bookmarks: views to come back to.
  ImGui::InputText("##bookmark", bookmarkName_, sizeof(bookmarkName_));
  ImGui::SameLine();
  if (ImGui::Button("Bookmark"))
    control.bookmarks.push_back({bookmarkName_, control.lookAt, control.fly});
  for (std::size_t i = 0; i < control.bookmarks.size(); ++i) {
    ImGui::PushID(int(i));
    if (ImGui::Button(control.bookmarks[i].name.c_str())) {
      control.lookAt = control.bookmarks[i].lookAt;
      control.fly = control.bookmarks[i].fly;
    }
    ImGui::SameLine();
    if (ImGui::SmallButton("x")) {
      control.bookmarks.erase(control.bookmarks.begin() + std::ptrdiff_t(i));
      ImGui::PopID();
      break;
    }
    if (i + 1 < control.bookmarks.size()) ImGui::SameLine();
    ImGui::PopID();
  }
  ImGui::InputInt2("Shot size", shotSize_);
  ImGui::SameLine();
  if (ImGui::Button("Screenshot")) screenshotRequested_ = true;
  ImGui::SameLine();
  if (ImGui::Button("Save view")) {
    const std::string name = uniqueFileName("atmoglobe-view", "json");
    auto s = saveState(name, state(lookAt, frame));
    message_ = s ? "saved " + name : s.error().message;
  }
  ImGui::TextDisabled(control.fly ? "Fly: WASD move, Q/E down/up, drag to look"
                                  : "Drag: pan  Right drag: turn/tilt  Wheel: zoom to cursor");

}

}  // namespace atmo::app
