// The panel's 2D field section: which of the file's 2D fields is draped over the ground, its
// colours, range and opacity, and (a file of 2D fields only) the time.
// A part of ViewerSession (app/viewer/session.hpp): each panel section is its own file.
#include <fmt/format.h>
#include <imgui.h>

#include <algorithm>
#include <cmath>

#include "atmoglobe/volume/transfer_defaults.hpp"
#include "viewer/session.hpp"
#include "viewer/ui_map.hpp"

namespace atmo::app {

void ViewerSession::updateField(scene::Renderer& renderer, scene::FrameSettings& frame) {
  if (!field_ || !frame.field) return;
  const double last = double(field_->dataset->time().size() - 1);
  auto moved = volume::moveField(*field_, std::clamp(time_, 0.0, last));
  if (!moved) {
    message_ = moved.error().message;
    return;
  }
  if (moved.value())
    if (auto s = renderer.setField(field_->grid, field_->step, field_->next); !s)
      message_ = s.error().message;
  frame.field->blend = interpolate_ ? field_->blend : 0.0;
}

void ViewerSession::chooseField(const std::string& variable, scene::Renderer& renderer,
                                scene::FrameSettings& frame) {
  if (variable.empty() || !surface_) {
    field_.reset();
    frame.field.reset();
    renderer.clearField();
    return;
  }
  volume::FieldRequest request;
  request.variable = variable;
  request.opacity = fieldOpacity_;
  const double last = double(surface_->time().size() - 1);
  auto loaded = volume::loadField(surface_, request, std::clamp(time_, 0.0, last));
  if (!loaded) {
    message_ = loaded.error().message;
    return;
  }
  field_ = std::move(loaded.value());
  if (auto s = applyField(*field_, renderer, frame); !s) {
    message_ = s.error().message;
    field_.reset();
    frame.field.reset();
  }
}

void ViewerSession::panelField(scene::Renderer& renderer, scene::FrameSettings& frame) {
  const std::string shown = field_ && frame.field ? field_->variable : std::string("none");
  if (uimap::enabled()) uimap::state("field", shown);
  if (ImGui::BeginCombo("Field", shown.c_str())) {
    if (ImGui::Selectable("none", !field_)) chooseField("", renderer, frame);
    for (const auto& v : surface_->variables()) {
      const std::string label = fmt::format("{} ({}) {}", v.name, v.units, v.longName);
      if (ImGui::Selectable(label.c_str(), v.name == shown) && v.name != shown)
        chooseField(v.name, renderer, frame);
    }
    ImGui::EndCombo();
  }
  if (!field_ || !frame.field) return;
  if (ImGui::SliderFloat("Field opacity", &fieldOpacity_, 0.0f, 1.0f, "%.2f"))
    frame.field->opacity = field_->opacity = double(fieldOpacity_);
  volume::TransferFunction& tf = field_->transfer;
  bool changed = false;
  if (ImGui::BeginCombo("Field colours", tf.colormapName().c_str())) {
    for (const auto& name : volume::TransferFunction::presetNames())
      if (ImGui::Selectable(name.c_str(), name == tf.colormapName())) changed = tf.setColormap(name);
    ImGui::EndCombo();
  }
  double range[2] = {tf.minValue(), tf.maxValue()};
  if (ImGui::InputScalarN("Field range", ImGuiDataType_Double, range, 2, nullptr, nullptr, "%.4g",
                          ImGuiInputTextFlags_EnterReturnsTrue) &&
      range[0] < range[1]) {
    tf.setRange(range[0], range[1]);
    changed = true;
  }
  ImGui::SameLine();
  if (ImGui::Button("Auto##field")) {  // the step's 1st-99th percentile, as at the start
    if (auto automatic = volume::defaultFieldRange(*field_)) {
      tf.setRange(automatic->min, automatic->max);
      changed = true;
    }
  }
  if (changed) renderer.setFieldColours(tf);
  if (!stream_) {  // a file of 2D fields only: the time is here
    const auto& labels = field_->dataset->timeLabels();
    int step = int(std::floor(time_));
    const int steps = int(labels.size());
    if (steps > 1 &&
        ImGui::SliderInt("Step", &step, 0, steps - 1,
                         fmt::format("%d  {}", labels[std::size_t(std::clamp(step, 0, steps - 1))]).c_str()))
      time_ = double(step);
    if (steps > 1 && ImGui::Button(playing ? "Pause (space)" : "Play (space)")) playing = !playing;
  }
}

}  // namespace atmo::app
