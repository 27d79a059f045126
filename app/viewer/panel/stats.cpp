// The panel's Stats section: the GL, frame times, memory.
// A part of ViewerSession (app/viewer/session.hpp): each panel section is its own file.
#include <fmt/format.h>
#include <imgui.h>

#include <algorithm>
#include <cmath>

#include "atmoglobe/geo/earth.hpp"
#include "viewer/session.hpp"
#include "viewer/ui_map.hpp"

namespace atmo::app {

void ViewerSession::panelStats(scene::Renderer& renderer, const gl::GlInfo& gl) {
  for (const auto& t : renderer.passTimes(false))
    ImGui::Text("GPU %-10s %7.2f ms", t.pass.c_str(), t.milliseconds);
  const auto& terrain = renderer.terrainStats();
  if (terrain.tilesWanted > 0)
    ImGui::TextWrapped("tiles %zu drawn / %zu wanted, %zu building, level ≤ %d", terrain.tilesDrawn,
                terrain.tilesWanted, terrain.tilesPending, terrain.deepestLevel);
  if (terrain.imageryTiles > 0 || terrain.imageryTilesPending > 0)
    ImGui::TextWrapped("imagery tiles %zu drawn, %zu reading", terrain.imageryTiles,
                       terrain.imageryTilesPending);
  ImGui::Text("GPU memory held: %.1f MB", double(renderer.gpuBytes()) / 1.0e6);
  // The budget and what holds it (volume/memory_plan.hpp; docs/USER_GUIDE.md, "Memory").
  ImGui::TextWrapped("Memory: %.2f GB resident of a %.2f GB budget", double(residentBytes()) / 1e9,
              double(budgetBytes_) / 1e9);
  if (plan_) {
    const auto& n = plan_->needs;
    ImGui::TextWrapped("  steps %.0f of %.0f MB (%zu of %.0f MB, %zu ahead)", double(streamBytes()) / 1e6,
                double(plan_->stepsBytes) / 1e6, plan_->heldSteps, double(n.stepBytes) / 1e6,
                plan_->readAhead);
    ImGui::TextWrapped("  textures %.0f of %.0f MB (%s)", double(renderer.volumeTextureBytes()) / 1e6,
                double(plan_->textureReserveBytes) / 1e6,
                n.texturesInCpuMemory ? "CPU memory: software GL" : "GPU memory");
    ImGui::Text("  the rest %.0f MB (measured)", double(n.baseBytes) / 1e6);
  }
  if (ImGui::Button("Measure samples/pixel")) measureSamples_ = true;
  if (samplesPerPixel_ >= 0.0) {
    ImGui::SameLine();
    ImGui::Text("%.1f", samplesPerPixel_);
  }
  ImGui::TextWrapped("%s", gl.renderer.c_str());

}

}  // namespace atmo::app
