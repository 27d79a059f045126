#pragma once
// The comparison scene (the volume over a plain sphere, black sky) drawn by the GPU and by the
// CPU reference, compared over the pixels the reference covers: the volume with the slice and
// the section a loaded volume carries, drawn with @p tf.
#include <cstdlib>
#include <filesystem>
#include <string>

#include "atmoglobe/reference/reference_renderer.hpp"
#include "atmoglobe/scene/renderer.hpp"
#include "atmoglobe/volume/volume_source.hpp"
#include "scene_renderer.hpp"

namespace atmo::test {

inline reference::ImageError compareWithReference(const volume::LoadedVolume& v, double k,
                                                  const geo::LookAt& look,
                                                  const volume::TransferFunction& tf,
                                                  int width = 128, int height = 96) {
  scene::Renderer* renderer = &test::renderer();
  renderer->setVolume(v.steps, v.format, v.placement.extent.isGlobal());
  renderer->setTransferFunction(tf);
  const geo::Camera camera = geo::Camera::fromLookAt(look, width, height, geo::radians(45.0), k);
  scene::FrameSettings frame;
  frame.layers = scene::Layers::parse("volume").value();
  frame.exaggeration = k;
  frame.placement = v.placement;
  frame.rayCast = v.rayCast;
  frame.slice = v.slice;
  frame.section = v.section;
  REQUIRE(renderer->render(camera, frame).ok());
  const io::Image gpu = renderer->readOutput();
  reference::ReferenceScene scene = reference::sceneOf(v, &tf);
  scene.sphereLinear = glm::dvec3(scene::kComparisonSphereLinear[0]);
  const io::Image ref = reference::render(camera, scene, k);
  // Covered: where the reference differs from the sphere and sky alone.
  const io::Image background = reference::renderBackground(camera, scene);
  // To look at both pictures: ATMO_TEST_PICTURES=folder (each call writes gpu_N.png, ref_N.png).
  if (const char* folder = std::getenv("ATMO_TEST_PICTURES")) {
    static int count = 0;
    const std::string n = std::to_string(count++);
    (void)io::writePng(std::filesystem::path(folder) / ("gpu_" + n + ".png"), gpu);
    (void)io::writePng(std::filesystem::path(folder) / ("ref_" + n + ".png"), ref);
  }
  return reference::compare(gpu, ref, &background).value();
}

}  // namespace atmo::test
