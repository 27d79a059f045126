// The panel's Data section: a file to open, its grid and steps, the variable.
// A part of ViewerSession (app/viewer/session.hpp): each panel section is its own file.
#include <fmt/format.h>
#include <imgui.h>

#include <algorithm>
#include <cmath>

#include "atmoglobe/geo/earth.hpp"
#include "viewer/session.hpp"
#include "viewer/ui_map.hpp"

namespace atmo::app {

void ViewerSession::panelData() {
  char path[512];
  std::snprintf(path, sizeof(path), "%s", openPath_.c_str());
  // ("##open": the Path section's header has the label "Path", and two items of one ID made
  // ImGui assert on the first click here.)
  if (ImGui::InputText("Path##open", path, sizeof(path))) openPath_ = path;
  uimap::mark("Data path");
  if (uimap::enabled()) uimap::state("data_path", openPath_);
  // (Drawn from bricks, the file and variable are the ones opened: --level bricks.)
  ImGui::BeginDisabled(paged());
  if (ImGui::Button(opening_.valid() ? "Opening…" : "Open") && !opening_.valid())
    startOpen(openPath_);
  ImGui::EndDisabled();
  uimap::mark("Open file");
  ImGui::SameLine();
  if (ImGui::BeginCombo("##recent", "Recent", ImGuiComboFlags_NoPreview)) {
    for (const auto& r : recent_)
      if (ImGui::Selectable(r.c_str())) openPath_ = r;
    ImGui::EndCombo();
  }
  if (dataset_) {
    if (stream_)
      ImGui::TextWrapped("%s: %zu×%zu×%zu, %zu steps", dataset_->source().c_str(),
                         dataset_->longitude().size(), dataset_->latitude().size(),
                         dataset_->vertical().size(), dataset_->time().size());
    else  // a file of 2D fields only (the 2D field section draws them)
      ImGui::TextWrapped("%s: %zu×%zu 2D fields, %zu steps", dataset_->source().c_str(),
                         dataset_->longitude().size(), dataset_->latitude().size(),
                         dataset_->time().size());
    if (!dataset_->gridRotation().isIdentity())
      ImGui::TextWrapped("about a rotated pole (%s), sampled natively",
                         dataset_->gridRotation().describe().c_str());
    if (paged())
      ImGui::TextWrapped("drawn from bricks (--level bricks): %zu in the pages, at %.2g px",
                         pageChoice_.bricks.size(), pageChoice_.pixelError);
    else if (level_ && level_->level > 0)
      ImGui::TextWrapped("level of detail %d: the finest whole level within the memory budget",
                         level_->level);
    if (stream_ && !paged() && ImGui::BeginCombo("Variable", variable_.c_str())) {
      for (const auto& v : dataset_->variables()) {
        const std::string label = fmt::format("{} ({}) {}", v.name, v.units, v.longName);
        if (ImGui::Selectable(label.c_str(), v.name == variable_) && v.name != variable_ && stream_) {
          variable_ = v.name;
          units_ = v.units;
          stream_->setVariable(variable_);
          resetTfOnNext_ = true;
          replan_ = true;
        }
      }
      ImGui::EndCombo();
    }
  }
  if (!message_.empty()) ImGui::TextWrapped("%s", message_.c_str());
  if (uimap::enabled()) uimap::state("data_message", message_);

}

}  // namespace atmo::app
