// The march's numerical stability (issue 21): rays that graze a level sphere, a parallel's cone
// or a meridian's plane at any exaggeration up to 1000 must stay finite and ordered. The GPU's
// adaptive march (default settings) against the CPU double-precision reference, errors over
// the pixels the volume covers (reference::compare with the reference's own background).
// docs/RENDERING.md, "Numerical stability", explains the cause of the sparkles this guards.
#include <catch2/catch.hpp>
#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include "atmoglobe/bench/protocol.hpp"
#include "atmoglobe/bench/runner.hpp"
#include "atmoglobe/data/isabel.hpp"
#include "atmoglobe/gl/debug.hpp"
#include "atmoglobe/reference/reference_renderer.hpp"
#include "atmoglobe/scene/renderer.hpp"
#include "atmoglobe/volume/volume_source.hpp"
#include "headless.hpp"
#include "scene_renderer.hpp"

using namespace atmo;

namespace {

// The real ECHAM5 file (Debian's libncarg-data, installed by scripts/deps.sh): a global
// Gaussian grid, 192 x 96 x 17, latitudes ±88.57°, pressure levels 111 m .. 31 km.
constexpr const char* kEcham = bench::kEchamFile;

struct Field {
  std::string name;
  volume::VolumeSteps steps;
  volume::VolumePlacement placement;
  volume::TransferFunction transfer;
};

using test::renderer;

struct Outcome {
  io::Image gpu, reference;
  reference::ImageError error;
  double maxSamples = 0.0;
};

// The reference's step, voxels. The sweep takes 1/32: on the coarse global field's long
// grazing paths (inside, k = 5, 80x60) the default 1/8 picture is itself RMSE 0.30 (whole
// picture, max 2) from the 1/32 one, as large as what is measured (the GPU's covered RMSE was
// 0.55 against 1/8, 0.32 against 1/32).
Outcome run(const Field& f, double k, const geo::LookAt& look, int width, int height,
            double referenceStep = 0.125) {
  scene::Renderer& r = renderer();
  r.setVolume(f.steps, volume::TextureFormat::R32F, f.placement.extent.isGlobal());
  r.setTransferFunction(f.transfer);
  const geo::Camera camera = geo::Camera::fromLookAt(look, width, height, geo::radians(45.0), k);
  scene::FrameSettings frame;
  frame.layers = scene::Layers::parse("volume").value();
  frame.exaggeration = k;
  frame.placement = f.placement;
  REQUIRE(r.render(camera, frame).ok());
  Outcome o;
  o.gpu = r.readOutput();
  o.maxSamples = r.volumeSampleStats().maxSamples;
  reference::ReferenceScene scene;
  scene.placement = f.placement;
  scene.steps = f.steps;
  scene.transfer = &f.transfer;
  scene.sphereLinear = glm::dvec3(scene::kComparisonSphereLinear[0]);
  reference::ReferenceOptions options;
  options.stepVoxels = referenceStep;
  o.reference = reference::render(camera, scene, k, options);
  const io::Image background = reference::renderBackground(camera, scene);
  o.error = reference::compare(o.gpu, o.reference, &background).value();
  return o;
}

// Closed to the poles (the default) or with the polar gap as the file has it.
Field echam(bool closePoles = true) {
  auto load = [](bool close) {
    std::shared_ptr<const data::Dataset> d = data::openDataset(kEcham).value();
    volume::VolumeRequest request;
    request.variable = "t";
    request.closePoles = close;
    const volume::LoadedVolume v = volume::loadVolume(d, request).value();
    return Field{"ECHAM5 t", v.steps, v.placement, v.transfer};
  };
  static const Field closed = load(true), gap = load(false);
  return closePoles ? closed : gap;
}

Field synthetic(const std::string& name, const std::string& var, data::GridSize grid,
                geo::GeoExtent extent) {
  const auto d = data::isabel::openSynthetic(grid);
  auto v = std::make_shared<const volume::PreparedVolume>(
      volume::PreparedVolume::prepare(d->readStep(var, 23).value(), var).value());
  volume::VolumePlacement p;
  p.extent = extent;
  p.bottomMeters = data::isabel::kBottomMeters;
  p.topMeters = data::isabel::kTopMeters;
  p.nx = v->nx();
  p.ny = v->ny();
  p.nz = v->nz();
  volume::TransferFunction like =
      volume::TransferFunction::preset("viridis", v->validMin(), v->validMax()).value();
  return Field{name, {v, nullptr, 0.0}, p, bench::workloadTransfer("strong", like).value()};
}

// The benchmark's stability suite's synthetic fields (bench::stabilityFields: a global field
// whose edge rows lie on the poles, and the storm's cloud placed as a cap over the north pole,
// its columns wrapping around the pole, its last row the pole itself), drawn here with the
// same strong transfer function and views (bench::stabilityViews).
Field stabilityField(const std::string& tag, const std::string& name) {
  const auto fields = bench::stabilityFields(false);
  const auto f = std::find_if(fields.begin(), fields.end(),
                              [&](const bench::StabilityField& x) { return x.tag == tag; });
  REQUIRE(f != fields.end());
  REQUIRE(f->transfer == "strong");
  REQUIRE(f->time == 23.0);  // the step synthetic() draws
  return synthetic(name, f->variable, data::GridSize::parse(f->grid).value(), f->extent.value());
}
Field globalField() {
  static const Field f = stabilityField("global", "synthetic global");
  return f;
}
Field stormOverPole() {
  static const Field f = stabilityField("storm-over-pole", "storm over the pole");
  return f;
}

}  // namespace

TEST_CASE("a ray crossing a level and a parallel at one point does not cycle",
          "[volume][reference][stability]") {
  // The minimal case of the sparkles (docs/RENDERING.md, "Numerical stability"): at k = 200
  // over the equator, the ray of pixel (332, 45) of the ECHAM5 grid crosses a level sphere
  // and a parallel's cone at nearly one point. The march used to put its front back below
  // the level after the face (the located height and the level's root are two float
  // computations), find the level's root behind it, and cycle between the two to MAX_STEPS (8192),
  // adding voxels each time: a pixel up to 47 levels too bright. A ray crosses each meridian plane
  // once, each parallel's cone and each level sphere at most twice, and takes at most one
  // sideways-capped step per uStepVoxels (0.5) cells of its index path (at most nx + 2·ny
  // cells): the bound below, plus one wall round per pass through the walls (16). The grid
  // as the file has it (--polar-gap), where the case was found.
  const Field f = echam(false);
  const Outcome o = run(f, 200.0, geo::LookAt::fromDegrees(180, 0, 20000).value(), 400, 300);
  const double nx = double(f.placement.nx), ny = double(f.placement.ny),
               nz = double(f.placement.nz);
  const double bound = (nx + 1) + 2 * (ny + 1) + 2 * (nz + 1) + (nx + 2 * ny) / 0.5 + 16;
  INFO("most samples a ray took " << o.maxSamples << ", bound " << bound << "; covered rmse "
                                  << o.error.rmseCovered << " max " << o.error.maxCovered);
  CHECK(o.maxSamples <= bound);
  // The pixel itself, and every other: within the sweep's bound below.
  const std::size_t i = 4 * (std::size_t(45) * 400 + 332);
  int worst = 0;
  for (int c = 0; c < 3; ++c)
    worst = std::max(worst, std::abs(int(o.gpu.rgba[i + c]) - int(o.reference.rgba[i + c])));
  CHECK(worst <= 8);
  CHECK(o.error.maxCovered <= 8);
  CHECK(gl::debugErrorCount() == 0);
}

TEST_CASE("stability sweep: every exaggeration, at the equator, the poles, grazing, inside",
          "[volume][reference][stability]") {
  // Issue 21's target in 8-bit units over the covered pixels: RMSE ≤ 0.5 (half a level: the
  // march and the reference agree but for rounding spread over the data) and no pixel off by
  // more than 8 (a sparkle, the failure this sweep looks for, was 16..47). The CI size is
  // small; the benchmark's stability suite runs the same sweep at full size. CI draws the
  // least and the most exaggeration (k = 1 and 1000: 55 of the full sweep's 190 s on the
  // 2-core machine; k = 20 is every hard case's); scripts/test_heavy.sh sets
  // ATMOGLOBE_STABILITY_FULL for every one (docs/RELIABILITY.md, "Heavier checks").
  const std::vector<double> every = bench::stabilityExaggerations();
  std::vector<double> exaggerations = every;
  if (!std::getenv("ATMOGLOBE_STABILITY_FULL")) exaggerations = {1.0, 1000.0};
  for (double k : exaggerations)  // each one the bench sweeps, so the two stay one sweep
    REQUIRE(std::count(every.begin(), every.end(), k) == 1);
  int width = 80, height = 60;
  if (const char* size = std::getenv("ATMOGLOBE_STABILITY_SIZE"))
    std::sscanf(size, "%dx%d", &width, &height);
  const bool table = std::getenv("ATMOGLOBE_STABILITY_TABLE") != nullptr;
  int measured = 0, cases = 0;
  for (const Field& f : {echam(), globalField(), stormOverPole()}) {
    for (double k : exaggerations) {
      for (const bench::View& v : bench::stabilityViews(f.placement, {k})) {
        const std::string label = f.name + ", k = " + std::to_string(int(k)) + ", " + v.name;
        if (const char* only = std::getenv("ATMOGLOBE_STABILITY_ONLY"))
          if (label.find(only) == std::string::npos) continue;
        const Outcome o = run(f, k, v.look, width, height, bench::kStabilityReferenceStepVoxels);
        ++cases;
        // For a person looking into a failure: the two pictures, written where this says.
        if (const char* dir = std::getenv("ATMOGLOBE_DEBUG_IMAGES")) {
          std::string n = f.name + "_k" + std::to_string(int(k)) + "_" + v.name;
          for (char& ch : n)
            if (!std::isalnum(static_cast<unsigned char>(ch))) ch = '_';
          (void)io::writePng(std::string(dir) + "/" + n + "_gpu.png", o.gpu);
          (void)io::writePng(std::string(dir) + "/" + n + "_ref.png", o.reference);
        }
        const reference::ImageError& e = o.error;
        if (table)
          std::printf("| %s | %g | %s | %.3f | %.0f | %.1f %% | %.0f |\n", f.name.c_str(), k,
                      v.name.c_str(), e.enoughCoverage() ? e.rmseCovered : e.rmse,
                      e.enoughCoverage() ? e.maxCovered : e.maxError, 100.0 * e.coveredFraction,
                      o.maxSamples);
        INFO(f.name << ", k = " << k << ", " << v.name << ": covered " << e.coveredPixels
                    << " px, rmse " << e.rmseCovered << " max " << e.maxCovered
                    << " (whole picture " << e.rmse << ", " << e.maxError << "), most samples "
                    << o.maxSamples);
        CHECK(std::isfinite(e.rmse));
        CHECK(e.maxError <= 8);
        if (e.enoughCoverage()) {
          ++measured;
          CHECK(e.rmseCovered <= 0.5);
        }
      }
    }
  }
  // Not vacuous: most views see enough of the data for the covered errors to mean something.
  INFO(measured << " of " << cases << " views covered at least " << reference::kMinCoveredPixels
                << " pixels");
  CHECK(measured >= cases * 3 / 4);
  CHECK(gl::debugErrorCount() == 0);
}
