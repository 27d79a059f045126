// The panel's Transfer function and Time sections: the editor, and the time slider with playback.
// A part of ViewerSession (app/viewer/session.hpp): each panel section is its own file.
#include <fmt/format.h>
#include <imgui.h>

#include <algorithm>
#include <cmath>

#include "atmoglobe/geo/earth.hpp"
#include "viewer/session.hpp"
#include "viewer/ui_map.hpp"

namespace atmo::app {

void ViewerSession::panelTransfer() {
  if (drawTransferEditor(tf_, histogram_, tfEditor_, shown_.current.get())) tfDirty_ = tfEdited_ = true;

}

void ViewerSession::panelTime() {
  const data::Dataset& d = stream_->dataset();
  const int steps = int(std::max<std::size_t>(d.time().size(), 1));
  int step = int(std::floor(time_));
  const std::string label =
      std::size_t(step) < d.timeLabels().size() ? d.timeLabels()[std::size_t(step)] : "";
  if (ImGui::SliderInt("Step", &step, 0, steps - 1, fmt::format("%d  {}", label).c_str()))
    time_ = double(step);
  if (ImGui::Button(playing ? "Pause (space)" : "Play (space)")) playing = !playing;
  ImGui::SameLine();
  ImGui::Checkbox("Loop", &loop_);
  ImGui::SameLine();
  ImGui::Checkbox("Interpolate", &interpolate_);
  ImGui::SliderFloat("Speed", &speed_, float(kPlaySpeedLimits.min), float(kPlaySpeedLimits.max), "%.1f steps/s", ImGuiSliderFlags_Logarithmic);
  if (waiting_)
    ImGui::TextColored(ImVec4(1.0f, 0.7f, 0.2f, 1.0f), "waiting for step %d (reading, preparing)",
                       int(std::floor(time_)));
  else
    ImGui::TextWrapped("steps ready: %zu hits, %zu misses; playback waited %zu frames",
                stream_->stats().hits, stream_->stats().misses, waits_);
  if (const std::string error = stream_->lastError(); !error.empty())
    ImGui::TextWrapped("%s", error.c_str());

}

}  // namespace atmo::app
