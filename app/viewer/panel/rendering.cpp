// The panel's Rendering and Layers sections: method, quality, format, and the layers drawn.
// A part of ViewerSession (app/viewer/session.hpp): each panel section is its own file.
#include <fmt/format.h>
#include <imgui.h>

#include <algorithm>
#include <cmath>

#include "atmoglobe/geo/earth.hpp"
#include "viewer/session.hpp"
#include "viewer/ui_map.hpp"

namespace atmo::app {

void ViewerSession::panelRendering(scene::FrameSettings& frame) {
  int method = frame.rayCast.method == volume::Method::Paper ? 1 : 0;
  if (ImGui::Combo("Method", &method, "adaptive\0paper\0"))
    frame.rayCast.method = method == 1 ? volume::Method::Paper : volume::Method::Adaptive;
  if (frame.rayCast.method == volume::Method::Adaptive) {
    float step = float(frame.rayCast.stepVoxels);
    if (ImGui::SliderFloat("Step", &step, float(volume::kStepVoxelLimits.min),
                           float(volume::kStepVoxelLimits.max), "%.3f voxel",
                           ImGuiSliderFlags_Logarithmic | ImGuiSliderFlags_AlwaysClamp))
      frame.rayCast.stepVoxels = double(step);
    ImGui::Checkbox("Empty-space skipping", &frame.rayCast.emptySpaceSkipping);
    ImGui::Checkbox("Pre-integrated segments", &frame.rayCast.preintegrated);
  } else {
    ImGui::SliderInt("Samples", &frame.rayCast.samples, volume::kSampleLimits.min,
                     volume::kSampleLimits.max, "%d", ImGuiSliderFlags_Logarithmic | ImGuiSliderFlags_AlwaysClamp);
  }
  int format = format_ == volume::TextureFormat::R32F ? 0 : format_ == volume::TextureFormat::R16F ? 1 : 2;
  if (ImGui::Combo("Texture", &format, "r32f\0r16f\0r8\0")) {
    format_ = format == 0 ? volume::TextureFormat::R32F
              : format == 1 ? volume::TextureFormat::R16F
                            : volume::TextureFormat::R8;
    formatDirty_ = true;
    replan_ = true;
  }
  // Lighting: from above the camera (every view lit), or a sun at a sub-solar point.
  bool sun = frame.sunDirection.has_value();
  if (ImGui::Checkbox("Sun", &sun)) {
    if (sun)
      frame.sunDirection = geo::surfaceNormal(geo::radians(sunLonLat_[0]), geo::radians(sunLonLat_[1]));
    else
      frame.sunDirection.reset();
  }
  if (sun) {
    ImGui::SameLine();
    if (ImGui::SliderFloat2("sub-solar lon/lat", sunLonLat_, -180.0f, 180.0f, "%.0f°")) {
      sunLonLat_[1] = std::clamp(sunLonLat_[1], -90.0f, 90.0f);
      frame.sunDirection =
          geo::surfaceNormal(geo::radians(double(sunLonLat_[0])), geo::radians(double(sunLonLat_[1])));
    }
  }
  ImGui::Checkbox("Fast while moving", &fastWhileMoving);
  if (ImGui::IsItemHovered())
    ImGui::SetTooltip("While the camera moves or time plays, the volume is drawn at reduced\nresolution against the sharp globe; the full picture follows when it stops.");
  float sse = float(frame.terrain.maxScreenErrorPx);
  if (ImGui::SliderFloat("Terrain error", &sse, 0.5f, 16.0f, "%.1f px", ImGuiSliderFlags_Logarithmic))
    frame.terrain.maxScreenErrorPx = double(sse);

}

void ViewerSession::panelLayers(scene::FrameSettings& frame) {
  for (const std::string& name : scene::Layers::names()) {
    const scene::Layer layer = scene::Layers::parse(name).value().only();
    bool on = frame.layers.has(layer);
    if (ImGui::Checkbox(name.c_str(), &on)) frame.layers.set(layer, on);
  }

}

}  // namespace atmo::app
