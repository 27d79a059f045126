#include "viewer/path_editor.hpp"

#include <fmt/format.h>
#include <imgui.h>

#include <algorithm>
#include <cmath>

#include "atmoglobe/geo/earth.hpp"
#include "atmoglobe/io/atomic_file.hpp"
#include "cli/globe_options.hpp"
#include "viewer/ui_map.hpp"

namespace atmo::app {

std::vector<glm::dvec3> PathEditor::way(double dataTime, double exaggeration) {
  std::vector<glm::dvec3> out;
  if (path_.keys.size() < 2) return out;
  const film::PathInterpolator& interp = interpolator(dataTime, exaggeration);
  const double t0 = path_.keys.front().timeSeconds, d = path_.durationSeconds();
  const int n = std::max(2, int(std::ceil(d * 10.0)) + 1);
  for (int i = 0; i < n; ++i) {
    const film::Pose p = interp.at(t0 + d * i / (n - 1));
    out.push_back({geo::degrees(p.longitudeRadians), geo::degrees(p.latitudeRadians), p.heightMeters});
  }
  return out;
}

std::vector<glm::dvec3> PathEditor::keyEyes(double dataTime, double exaggeration) {
  std::vector<glm::dvec3> out;
  if (path_.keys.size() < 2) return out;
  const film::PathInterpolator& interp = interpolator(dataTime, exaggeration);
  for (const auto& k : path_.keys) {
    const film::Pose p = interp.at(k.timeSeconds);
    out.push_back({geo::degrees(p.longitudeRadians), geo::degrees(p.latitudeRadians), p.heightMeters});
  }
  return out;
}

Status PathEditor::load(const std::string& file) {
  auto p = film::loadCameraPath(file);
  if (!p) return p.error();
  auto tracked = loadTrackModels(p.value(), file);
  if (!tracked) return tracked.error();
  path_ = std::move(p.value());
  tracked_ = std::move(tracked.value());
  file_ = file;
  selected_ = -1;
  filmTime_ = 0.0;
  changed();
  return Ok{};
}

std::optional<film::Pose> PathEditor::pose(double seconds, bool scripted, double dataTime,
                                           double exaggeration) {
  if (path_.keys.size() < 2 || (!playing_ && !scrubbed_)) return std::nullopt;
  scrubbed_ = false;
  const film::PathInterpolator& interp = interpolator(dataTime, exaggeration);
  if (playing_) {
    // Scripted: frame 1 at film time 0, then one film frame per window frame.
    if (!(scripted && firstScripted_)) filmTime_ += scripted ? 1.0 / path_.film.fps : seconds;
    firstScripted_ = false;
    if (filmTime_ >= path_.durationSeconds()) {
      filmTime_ = path_.durationSeconds();
      playing_ = false;
    }
  }
  return interp.at(path_.keys.front().timeSeconds + filmTime_);
}

std::optional<geo::LookAt> PathEditor::draw(const geo::LookAt& view, double dataTime,
                                            double exaggeration) {
  auto& keys = path_.keys;
  if (uimap::button("Add key at this view")) {
    film::Keyframe k;
    k.timeSeconds = keys.empty() ? 0.0 : keys.back().timeSeconds + 3.0;
    k.camera = view;
    k.fovRadians = geo::radians(45.0);
    k.dataTime = dataTime;
    k.exaggeration = exaggeration;
    keys.push_back(k);
    selected_ = int(keys.size()) - 1;
    changed();
  }
  for (int i = 0; i < int(keys.size()); ++i) {
    const auto& k = keys[std::size_t(i)];
    const std::string label =
        fmt::format("K{} {:5.1f} s  {:.2f}, {:.2f}  {:.0f} km  {}##key{}", i + 1, k.timeSeconds,
                    geo::degrees(k.camera.longitudeRadians), geo::degrees(k.camera.latitudeRadians),
                    k.camera.rangeMeters / 1000.0, film::toString(k.easing), i);
    if (ImGui::Selectable(label.c_str(), i == selected_)) selected_ = i;
    if (uimap::enabled()) uimap::mark(fmt::format("key:{}", i + 1));
  }
  std::optional<geo::LookAt> goTo;
  if (selected_ >= 0 && selected_ < int(keys.size())) goTo = drawSelectedKey(view, dataTime, exaggeration);
  if (keys.size() >= 2) drawPlayback();
  drawFile();
  return goTo;
}

// The selected key's settings and the buttons that change it; a camera to go to, when asked.
std::optional<geo::LookAt> PathEditor::drawSelectedKey(const geo::LookAt& view, double dataTime,
                                                       double exaggeration) {
  auto& keys = path_.keys;
  std::optional<geo::LookAt> goTo;
  film::Keyframe& k = keys[std::size_t(selected_)];
  // A key's time stays between its neighbours'.
  double t = k.timeSeconds;
  const double lo = selected_ > 0 ? keys[std::size_t(selected_ - 1)].timeSeconds + 0.1 : 0.0;
  const double hi = selected_ + 1 < int(keys.size()) ? keys[std::size_t(selected_ + 1)].timeSeconds - 0.1 : 1e6;
  if (ImGui::InputDouble("Film time (s)", &t, 0.5, 2.0, "%.2f")) {
    k.timeSeconds = std::clamp(t, lo, std::max(lo, hi));
    changed();
  }
  if (ImGui::BeginCombo("Easing", film::toString(k.easing))) {
    for (auto e : {film::Easing::Linear, film::Easing::EaseIn, film::Easing::EaseOut, film::Easing::EaseInOut})
      if (ImGui::Selectable(film::toString(e), e == k.easing)) {
        k.easing = e;
        changed();
      }
    ImGui::EndCombo();
  }
  if (ImGui::Checkbox("Constant speed", &k.constantSpeed)) changed();
  int turns = k.turns;
  if (ImGui::InputInt("Turns", &turns)) {
    k.turns = std::clamp(turns, film::kTurnLimits.min, film::kTurnLimits.max);
    changed();
  }
  if (uimap::button("Update to this view")) {
    k.camera = view;
    k.dataTime = dataTime;
    k.exaggeration = exaggeration;
    changed();
  }
  ImGui::SameLine();
  if (uimap::button("Go to")) goTo = k.camera;
  ImGui::SameLine();
  // Moving a key swaps its view with its neighbour's; the film times stay in order.
  if (uimap::button("Up") && selected_ > 0) {
    std::swap(k.camera, keys[std::size_t(selected_ - 1)].camera);
    --selected_;
    changed();
  }
  ImGui::SameLine();
  if (uimap::button("Down") && selected_ + 1 < int(keys.size())) {
    std::swap(k.camera, keys[std::size_t(selected_ + 1)].camera);
    ++selected_;
    changed();
  }
  ImGui::SameLine();
  if (uimap::button("Delete")) {
    keys.erase(keys.begin() + selected_);
    selected_ = std::min(selected_, int(keys.size()) - 1);
    changed();
  }
  return goTo;
}

// Play or pause the path, and the film time's slider.
void PathEditor::drawPlayback() {
  // (Marked under one name whatever it says: the test clicks it to play and to pause.)
  const bool play = ImGui::Button(playing_ ? "Pause path" : "Play path");
  uimap::mark("Play path");
  if (play) {
    if (!playing_ && filmTime_ >= path_.durationSeconds()) filmTime_ = 0.0;
    playing_ = !playing_;
  }
  ImGui::SameLine();
  float t = float(filmTime_);
  if (ImGui::SliderFloat("Film", &t, 0.0f, float(path_.durationSeconds()), "%.1f s")) {
    filmTime_ = double(t);
    scrubbed_ = true;
  }
}

// The path file's name, and saving and loading it.
void PathEditor::drawFile() {
  auto& keys = path_.keys;
  char name[256];
  std::snprintf(name, sizeof(name), "%s", file_.c_str());
  if (ImGui::InputText("Path file", name, sizeof(name))) file_ = name;
  uimap::mark("Path file");
  if (uimap::button("Save path")) {
    if (keys.size() < 2) {
      message_ = "a path needs at least 2 keys";
    } else {
      // Round-tripped through the parser, so what is saved is what loads.
      const std::string text = film::toJson(path_);
      auto check = film::parseCameraPath(text, file_);
      auto s = check ? io::writeFileAtomic(file_, text) : Status(check.error());
      message_ = s ? "saved " + file_ : s.error().message;
    }
  }
  ImGui::SameLine();
  if (uimap::button("Load path")) {
    auto s = load(file_);
    message_ = s ? "loaded " + file_ : s.error().message;
  }
  if (!message_.empty()) ImGui::TextWrapped("%s", message_.c_str());
  if (uimap::enabled())
    uimap::state("path", {{"keys", keys.size()}, {"selected", selected_ + 1}, {"playing", playing_},
                          {"film_time", filmTime_}, {"file", file_}, {"message", message_}});
}

}  // namespace atmo::app
