// The panel's Models section: glTF models added from a file at the view's target, moved,
// turned, scaled, stood on the ground or at an altitude, shown or hidden, removed
// (docs/GLOBE.md, "3D models").
// A part of ViewerSession (app/viewer/session.hpp): each panel section is its own file.
#include <imgui.h>

#include <filesystem>

#include "atmoglobe/geo/earth.hpp"
#include "viewer/session.hpp"
#include "viewer/ui_map.hpp"

namespace atmo::app {

void ViewerSession::panelModels(scene::Renderer& renderer, const geo::LookAt& lookAt) {
  bool changed = modelsMoved_;  // a click on the globe placed one (pick)
  modelsMoved_ = false;
  ImGui::InputText("File##model", modelPath_, sizeof(modelPath_));
  if (ImGui::Button("Add at the target")) {
    auto model = globe::loadGltf(modelPath_);
    if (!model) {
      message_ = model.error().message;
    } else {
      globe::ModelPlacement p;
      p.longitudeDeg = geo::degrees(lookAt.longitudeRadians);
      p.latitudeDeg = geo::degrees(lookAt.latitudeRadians);
      p.altitudeMeters = lookAt.targetHeightMeters;
      p.minimumPixels = modelMinPixels_;
      models_.push_back({std::move(model.value()), p, true});
      message_.clear();
      changed = true;
    }
  }
  if (!message_.empty()) ImGui::TextWrapped("%s", message_.c_str());
  if (uimap::enabled()) {
    nlohmann::json where = nlohmann::json::array();
    for (const auto& m : models_) where.push_back({m.placement.longitudeDeg, m.placement.latitudeDeg});
    uimap::state("models", where);
    uimap::state("placing_model", placingModel_);
  }
  for (std::size_t i = 0; i < models_.size(); ++i) {
    globe::PlacedModel& m = models_[i];
    ImGui::PushID(int(i));
    const std::string name = std::filesystem::path(m.model->path).filename().string();
    changed |= ImGui::Checkbox(name.c_str(), &m.visible);
    globe::ModelPlacement& p = m.placement;
    changed |= ImGui::InputDouble("Longitude", &p.longitudeDeg, 0.01, 0.1, "%.4f°");
    changed |= ImGui::InputDouble("Latitude", &p.latitudeDeg, 0.01, 0.1, "%.4f°");
    // Cesium's height references: above sea level, on the ground, above the ground.
    int reference = int(p.height);
    if (ImGui::Combo("Height from", &reference, "sea level\0the ground (on it)\0the ground\0")) {
      p.height = globe::HeightReference(reference);
      changed = true;
    }
    if (p.height != globe::HeightReference::Ground)
      changed |= ImGui::InputDouble("Altitude", &p.altitudeMeters, 100.0, 1000.0, "%.0f m");
    float turn[3] = {float(p.headingDeg), float(p.pitchDeg), float(p.rollDeg)};
    if (ImGui::DragFloat3("Heading, pitch, roll", turn, 0.5f, -360.0f, 360.0f, "%.1f°")) {
      p.headingDeg = turn[0], p.pitchDeg = turn[1], p.rollDeg = turn[2];
      changed = true;
    }
    changed |= ImGui::InputDouble("Scale", &p.scale, 0.1, 1.0, "%.3g");
    p.latitudeDeg = std::clamp(p.latitudeDeg, -90.0, 90.0);
    p.scale = std::max(p.scale, 1e-6);
    if (ImGui::Button("To the target")) {
      p.longitudeDeg = geo::degrees(lookAt.longitudeRadians);
      p.latitudeDeg = geo::degrees(lookAt.latitudeRadians);
      changed = true;
    }
    ImGui::SameLine();
    // The next click on the globe puts it there (ViewerSession::pick); again to cancel.
    const bool placing = placingModel_ == int(i);
    if (uimap::button(placing ? "Click the globe..." : "Place with a click"))
      placingModel_ = placing ? -1 : int(i);
    ImGui::SameLine();
    const bool remove = ImGui::Button("Remove");
    ImGui::Separator();
    ImGui::PopID();
    if (remove) {
      models_.erase(models_.begin() + std::ptrdiff_t(i));
      changed = true;
      break;
    }
  }
  if (changed) showModels(renderer, models_);
}

}  // namespace atmo::app
