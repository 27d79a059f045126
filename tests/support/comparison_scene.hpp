#pragma once
// The comparison scene (the volume over a plain sphere, black sky) drawn by the GPU and by the
// CPU reference, compared over the pixels the reference covers: the volume with the slice and
// the section a loaded volume carries, drawn with @p tf.
#include <catch2/catch.hpp>
#include <cstdlib>
#include <filesystem>
#include <string>
#include <vector>

#include "atmoglobe/reference/reference_renderer.hpp"
#include "atmoglobe/scene/renderer.hpp"
#include "atmoglobe/volume/volume_source.hpp"
#include "scene_renderer.hpp"

namespace atmo::test {

// The reference's picture of @p v (and of its sphere and sky alone: what it covers).
struct ReferencePicture {
  io::Image image, background;
};
inline ReferencePicture referencePicture(const volume::LoadedVolume& v, double k,
                                         const geo::Camera& camera,
                                         const volume::TransferFunction& tf,
                                         double referenceStep, double globeOpacity = 1.0,
                                         const std::vector<globe::PlacedModel>& models = {}) {
  reference::ReferenceScene scene = reference::sceneOf(v, &tf);
  scene.sphereLinear = glm::dvec3(scene::kComparisonSphereLinear[0]);
  scene.globeOpacity = globeOpacity;
  scene.models = models;
  reference::ReferenceOptions options;
  options.stepVoxels = referenceStep;
  return {reference::render(camera, scene, k, options), reference::renderBackground(camera, scene)};
}

// The GPU's picture of the comparison scene of @p v drawn with @p tf (and @p layers
// translucent layers, frame::TranslucentLayers; the sphere at @p globeOpacity; @p models on it,
// unlit as the comparison scene draws them).
inline io::Image gpuPicture(const volume::LoadedVolume& v, double k, const geo::Camera& camera,
                            const volume::TransferFunction& tf,
                            int layers = frame::TranslucentLayers::kDefaultLayers,
                            double globeOpacity = 1.0,
                            const std::vector<globe::PlacedModel>& models = {}) {
  scene::Renderer* renderer = &test::renderer();
  renderer->setModels(models);  // the shared renderer: none left from another test
  renderer->setVolume(v.steps, v.format, v.placement.extent.isGlobal());
  renderer->setTransferFunction(tf);
  scene::FrameSettings frame;
  frame.layers = scene::Layers::parse("volume").value();
  frame.exaggeration = k;
  frame.placement = v.placement;
  frame.rayCast = v.rayCast;
  frame.slice = v.slice;
  frame.section = v.section;
  frame.translucentLayers = layers;
  frame.globeOpacity = globeOpacity;
  REQUIRE(renderer->render(camera, frame).ok());
  return renderer->readOutput();
}

// For a person looking into a failure, as the hard cases do: ATMOGLOBE_DEBUG_IMAGES=DIR (each
// comparison writes gpu_N.png and ref_N.png there, N counting them in the run).
inline void writeDebugImages(const io::Image& gpu, const io::Image& ref) {
  if (const char* folder = std::getenv("ATMOGLOBE_DEBUG_IMAGES")) {
    static int count = 0;
    const std::string n = std::to_string(count++);
    (void)io::writePng(std::filesystem::path(folder) / ("gpu_" + n + ".png"), gpu);
    (void)io::writePng(std::filesystem::path(folder) / ("ref_" + n + ".png"), ref);
  }
}

// The GPU's picture of @p v against @p ref (another's: the same data served another way, a
// resampled grid against the file's own).
inline reference::ImageError compareWith(const volume::LoadedVolume& v, double k,
                                         const geo::Camera& camera,
                                         const volume::TransferFunction& tf,
                                         const ReferencePicture& ref) {
  const io::Image gpu = gpuPicture(v, k, camera, tf);
  writeDebugImages(gpu, ref.image);
  return reference::compare(gpu, ref.image, &ref.background).value();
}

inline geo::Camera comparisonCamera(const geo::LookAt& look, int width, int height, double k) {
  return geo::Camera::fromLookAt(look, width, height, geo::radians(45.0), k);
}

inline reference::ImageError compareWithReference(const volume::LoadedVolume& v, double k,
                                                  const geo::LookAt& look,
                                                  const volume::TransferFunction& tf,
                                                  int width = 128, int height = 96,
                                                  double referenceStep = 0.125) {
  const geo::Camera camera = comparisonCamera(look, width, height, k);
  return compareWith(v, k, camera, tf, referencePicture(v, k, camera, tf, referenceStep));
}

/**
 * The hard cases' transfer function (tests/volume/test_hard_cases.cpp): viridis, clear below
 * @p clearBelow of [@p lo, @p hi], opacity rising to 0.12 at its middle and 0.25 per voxel
 * length at its top, so that geometry and sampling errors show instead of fading into haze.
 */
inline volume::TransferFunction hardCaseTransfer(double lo, double hi, double clearBelow = 0.08) {
  return volume::TransferFunction::fromStops(
      {{0.0, 0.267, 0.005, 0.329}, {0.5, 0.164, 0.471, 0.558}, {1.0, 0.993, 0.906, 0.144}},
      {{0.0, 0.0}, {clearBelow, 0.0}, {0.5, 0.12}, {1.0, 0.25}}, lo, hi);
}

/**
 * @p v at @p k from @p look, 160 × 120, against the reference at the hard cases' bar: over the
 * pixels the data covers (at least 1500), 8-bit RMSE ≤ 0.5 and no pixel off by more than 8. The
 * numbers go to the log as a warning, labelled @p label.
 */
inline void checkHardCase(const std::string& label, const volume::LoadedVolume& v, double k,
                          const geo::LookAt& look, const volume::TransferFunction& tf,
                          double referenceStep = 0.125) {
  const reference::ImageError e = compareWithReference(v, k, look, tf, 160, 120, referenceStep);
  INFO(label << ": covered " << e.coveredPixels << " px, rmse " << e.rmseCovered << " p99 "
             << e.p99Covered << " max " << e.maxCovered);
  REQUIRE(e.enoughCoverage());
  CHECK(e.coveredPixels >= 1500);
  CHECK(e.rmseCovered <= 0.5);
  CHECK(e.maxCovered <= 8.0);
  WARN(label << ": covered " << e.coveredPixels << " px, rmse " << e.rmseCovered << " p99 "
             << e.p99Covered << " max " << e.maxCovered);
}

}  // namespace atmo::test
