// Translucent surfaces composited with the volume in depth order (issue 38, part 2;
// frame::TranslucentLayers, docs/RENDERING.md "Translucent surfaces in depth order"): a slice
// or curtain with opacity below 1 is peeled into layers, nearest first, and the ray caster
// composites each where its ray crosses it. Against the CPU reference, which sorts every
// crossing of every surface on the ray in double and marches the volume between them, at the
// hard cases' bar (tests/support/comparison_scene.hpp: covered RMSE ≤ 0.5, no pixel off by
// more than 8; the isosurfaces' case has its own, stated there), 160 × 120.
#include <catch2/catch.hpp>
#include <algorithm>
#include <cstddef>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "atmoglobe/data/isabel.hpp"
#include "atmoglobe/gl/debug.hpp"
#include "atmoglobe/volume/volume_source.hpp"
#include "atmoglobe/globe/model.hpp"
#include "comparison_scene.hpp"
#include "gltf.hpp"
#include "headless.hpp"

using namespace atmo;

namespace {

volume::LoadedVolume storm(const std::optional<volume::SliceRequest>& slice,
                           const std::optional<volume::SectionRequest>& section) {
  data::OpenOptions small;
  small.syntheticGrid = data::GridSize{100, 100, 40};
  std::shared_ptr<const data::Dataset> d = data::openDataset("synthetic:isabel", small).value();
  volume::VolumeRequest r;
  r.variable = "QCLOUD";
  r.time = 24.0;
  r.transfer.defaultRange = volume::TransferRequest::Default::WholeRange;
  r.slice = slice;
  r.section = section;
  auto v = volume::loadVolume(d, r);
  INFO((v ? std::string() : v.error().message));
  REQUIRE(v.ok());
  return std::move(v.value());
}

volume::SliceRequest sliceAt(double heightMeters, double opacity) {
  volume::SliceRequest s;
  s.heightMeters = heightMeters;
  s.opacity = opacity;
  s.transfer.defaultRange = volume::TransferRequest::Default::WholeRange;
  return s;
}

// A curtain across the storm's centre, west to east.
volume::SectionRequest curtainAcross(double opacity) {
  volume::SectionRequest s;
  s.points = volume::parseSectionPoints("--section", "-80,30.5;-69,30.5").value();
  s.transfer.defaultRange = volume::TransferRequest::Default::WholeRange;
  s.opacity = opacity;
  return s;
}

// The GPU's picture of the comparison scene with @p layers translucent layers.
io::Image gpuPicture(const volume::LoadedVolume& v, double k, const geo::Camera& camera,
                     int layers = frame::TranslucentLayers::kDefaultLayers) {
  return test::gpuPicture(v, k, camera, v.transfer, layers);
}

const geo::LookAt kOblique = geo::LookAt::fromDegrees(-74.5, 30.5, 1200, -20, -50).value();

// Pixel (x, y) left out of a comparison: set to the background in both pictures (so it is not
// covered), for what a single-precision renderer cannot decide (the cases say which).
void leaveOut(io::Image& gpu, test::ReferencePicture& ref, int x, int y) {
  std::copy_n(ref.background.at(x, y), 4, gpu.at(x, y));
  std::copy_n(ref.background.at(x, y), 4, ref.image.at(x, y));
}

}  // namespace

TEST_CASE("a translucent slice above the storm: the storm shows through it, as the reference draws it",
          "[volume][reference][slice][translucent]") {
  // The case: a slice at 16 km with opacity 0.05 over the storm, seen obliquely at
  // k = 20. Before the layers the slice was a surface of the G-buffer and the volume stopped
  // there: the whole storm below vanished (RMSE 42 against the same view without the slice).
  // Now 0.05 of the slice's colour over the storm changes the picture by a few levels.
  const volume::LoadedVolume withSlice = storm(sliceAt(16000.0, 0.05), {});
  test::checkHardCase("translucent slice at 16 km, 0.05", withSlice, 20.0, kOblique, withSlice.transfer);
  const geo::Camera camera = test::comparisonCamera(kOblique, 160, 120, 20.0);
  const io::Image with = gpuPicture(withSlice, 20.0, camera);
  const io::Image without = gpuPicture(storm({}, {}), 20.0, camera);
  const reference::ImageError change = reference::compare(with, without).value();
  INFO("with the slice against without: rmse " << change.rmse << " max " << change.maxError);
  // 0.05 of a viridis colour (≤ 255 a channel, sRGB-encoded over dark cloud) moves a pixel by
  // at most ~0.05·255 = 13 levels before encoding, a few after; the storm is all still there.
  CHECK(change.rmse <= 6.0);
  CHECK(change.rmse > 0.0);
  // A half-opaque slice through the storm at 5 km: cloud above and below it.
  const volume::LoadedVolume through = storm(sliceAt(5000.0, 0.5), {});
  test::checkHardCase("translucent slice at 5 km, 0.5", through, 20.0, kOblique, through.transfer);
  CHECK(gl::debugErrorCount() == 0);
}

TEST_CASE("a translucent curtain crossing a translucent slice: each pixel's order, as the reference's",
          "[volume][reference][section][translucent]") {
  // A half-opaque curtain across the eye alone: the cloud in front of it and behind it.
  const volume::LoadedVolume curtain = storm({}, curtainAcross(0.5));
  test::checkHardCase("translucent curtain across the eye, 0.5", curtain, 20.0, kOblique, curtain.transfer);
  // The curtain stands across the storm's centre, the slice cuts it at 8 km: above the slice
  // the curtain lies behind it on some rays and in front on others, with cloud between.
  const volume::LoadedVolume both = storm(sliceAt(8000.0, 0.4), curtainAcross(0.5));
  test::checkHardCase("translucent curtain and slice", both, 20.0, kOblique, both.transfer);
  // An opaque curtain behind a translucent slice: the curtain is the G-buffer's surface.
  const volume::LoadedVolume opaqueCurtain = storm(sliceAt(8000.0, 0.4), curtainAcross(1.0));
  test::checkHardCase("opaque curtain, translucent slice", opaqueCurtain, 20.0, kOblique,
                      opaqueCurtain.transfer);
  CHECK(gl::debugErrorCount() == 0);
}

TEST_CASE("two translucent isosurfaces and a translucent slice in one view", "[volume][reference][iso][translucent]") {
  // The isosurfaces are found in the march (shaders/raycast/iso.glsl), the slice is a layer:
  // on each ray the cloud's edge and the eyewall (each half opaque) and the slice at 5 km
  // (0.4) take their places in depth order with the cloud between them. The hard cases' bar
  // (covered RMSE ≤ 0.5, max ≤ 8) over every pixel but those whose ray grazes an isosurface
  // within 4 m (reference::IsoHit::grazeMeters; five float ulps of a position on the Earth,
  // 2⁻²³·R ≈ 0.8 m): there the GPU's float position decides whether the ray touches the
  // surface. One pixel here, 127 off before it was left out (the ray passes 5e-5 of the value
  // below the cloud's edge); it alone made the RMSE 0.85 over the ~19 000 covered pixels.
  volume::LoadedVolume v = storm(sliceAt(5000.0, 0.4), {});
  v.rayCast.iso.surfaces = {{1e-4, volume::isoPaletteColor(0), 0.5},
                            {1.2e-3, volume::isoPaletteColor(1), 0.5}};
  const double k = 20.0;
  const geo::Camera camera = test::comparisonCamera(kOblique, 160, 120, k);
  test::ReferencePicture ref = test::referencePicture(v, k, camera, v.transfer, 0.125);
  io::Image gpu = gpuPicture(v, k, camera);
  const reference::ImageError all = reference::compare(gpu, ref.image, &ref.background).value();
  const std::vector<reference::IsoHit> hits =
      reference::firstIsoHits(camera, reference::sceneOf(v, &v.transfer), k);
  std::size_t grazing = 0;
  for (int y = 0; y < camera.heightPx(); ++y)
    for (int x = 0; x < camera.widthPx(); ++x)
      if (hits[std::size_t(y * camera.widthPx() + x)].grazeMeters < 4.0) {
        leaveOut(gpu, ref, x, y);
        ++grazing;
      }
  const reference::ImageError e = reference::compare(gpu, ref.image, &ref.background).value();
  INFO("covered " << all.coveredPixels << " px, rmse " << all.rmseCovered << " p99 " << all.p99Covered
                  << " max " << all.maxCovered << "; " << grazing << " grazing px left out: rmse "
                  << e.rmseCovered << " max " << e.maxCovered);
  REQUIRE(e.enoughCoverage());
  CHECK(grazing <= 5);
  CHECK(e.rmseCovered <= 0.5);
  CHECK(e.maxCovered <= 8.0);
  WARN("two translucent isosurfaces and a slice: covered rmse " << all.rmseCovered << " p99 "
       << all.p99Covered << " max " << all.maxCovered << "; " << grazing
       << " grazing px left out: rmse " << e.rmseCovered << " max " << e.maxCovered);
  CHECK(gl::debugErrorCount() == 0);
}

TEST_CASE("a translucent globe over data below sea level with a slice in it", "[volume][reference][slice][translucent]") {
  // The storm's cloud put 20 km down (from −19.97 to −0.17 km: an ocean's depths, as far as
  // the renderers know) under a globe of opacity 0.4, a slice at 10 km below sea level at
  // 0.5 in it, k = 5: on each ray the globe, the cloud above the slice, the slice and the cloud
  // below it, in that order. The reference takes the globe as one more crossing. (This case
  // found the present pass compositing the layers over the globe where no ray was cast: the
  // slice beyond the visible part's footprint drawn in front of the ground, 13 levels off.)
  volume::LoadedVolume v = storm(sliceAt(10000.0, 0.5), {});
  v.placement.bottomMeters -= 20000.0;
  v.placement.topMeters -= 20000.0;
  v.slice->heightMeters -= 20000.0;
  const double k = 5.0, globe = 0.4;
  const geo::Camera camera = test::comparisonCamera(kOblique, 160, 120, k);
  const test::ReferencePicture ref = test::referencePicture(v, k, camera, v.transfer, 0.125, globe);
  const reference::ImageError e =
      reference::compare(test::gpuPicture(v, k, camera, v.transfer,
                                          frame::TranslucentLayers::kDefaultLayers, globe),
                         ref.image, &ref.background)
          .value();
  INFO("covered " << e.coveredPixels << " px, rmse " << e.rmseCovered << " p99 " << e.p99Covered
                  << " max " << e.maxCovered);
  REQUIRE(e.enoughCoverage());
  CHECK(e.coveredPixels >= 1500);
  CHECK(e.rmseCovered <= 0.5);
  CHECK(e.maxCovered <= 8.0);
  WARN("translucent globe over a slice below sea level: covered rmse " << e.rmseCovered << " p99 "
                                                                       << e.p99Covered << " max " << e.maxCovered);
  CHECK(gl::debugErrorCount() == 0);
}

namespace {

// A box 300 km square and 100 km tall (scene metres: not exaggerated, as a model is not) in the
// storm south-west of the eye, its base at 4 km·k, of colour (0.9, 0.45, 0.1) at @p alpha in
// @p mode; k = 20 puts it across 4–9 km of the data's heights, cloud above, below and inside.
globe::PlacedModel boxInStorm(const std::string& mode, double alpha) {
  test::BoxGltf box;
  box.halfX = box.halfZ = 150e3;
  box.height = 100e3;
  box.colour = {0.9, 0.45, 0.1, alpha};
  const auto dir = std::filesystem::temp_directory_path() / "atmoglobe_test_translucent_models";
  const auto file = test::writeBox(dir, "box_" + mode, box, [&](nlohmann::json& j) {
    j["materials"][0]["alphaMode"] = mode;
  });
  auto model = globe::loadGltf(file.string());
  INFO((model ? std::string() : model.error().message));
  REQUIRE(model.ok());
  globe::ModelPlacement place;
  place.longitudeDeg = -76.0;
  place.latitudeDeg = 29.5;
  place.altitudeMeters = 4000.0;
  place.headingDeg = 30.0;
  return {model.value(), place, true};
}

// GL rasterises a triangle from its corners snapped to a sub-pixel grid (at least 4 bits, the
// GL 4.5 spec's SUBPIXEL_BITS minimum; llvmpipe 8): a pixel whose centre lies within 1/16 px of
// a model's projected edge may fall either side of it, where the reference's exact test puts
// it on one. Those pixels are left out (set equal in both pictures and their background) and
// counted: some 75 of the 6000 covered pixels on the boxes here.
std::size_t leaveOutModelEdges(io::Image& gpu, test::ReferencePicture& ref, const geo::Camera& camera,
                               const std::vector<globe::PlacedModel>& models, double k) {
  std::vector<std::pair<glm::dvec2, glm::dvec2>> edges;
  for (const globe::PlacedModel& pm : models) {
    const glm::dmat4 m = globe::modelToView(pm, camera, k);
    for (const globe::ModelPrimitive& p : pm.model->primitives)
      for (std::size_t i = 0; i + 2 < p.indices.size(); i += 3)
        for (std::size_t e = 0; e < 3; ++e) {
          const auto corner = [&](std::size_t c) {
            const glm::dvec3 q = glm::dvec3(m * glm::dvec4(glm::dvec3(p.vertices[p.indices[i + c]].position), 1.0));
            const glm::dvec3 px = camera.projectToPixel(q);
            REQUIRE(px.z > 0.0);  // in front of the camera: its projection is the edge's
            return glm::dvec2(px);
          };
          edges.push_back({corner(e), corner((e + 1) % 3)});
        }
  }
  std::size_t left = 0;
  for (int y = 0; y < camera.heightPx(); ++y)
    for (int x = 0; x < camera.widthPx(); ++x) {
      const glm::dvec2 c(x + 0.5, y + 0.5);
      bool near = false;
      for (const auto& [a, b] : edges) {
        const glm::dvec2 ab = b - a;
        const double len2 = glm::dot(ab, ab);
        const double u = len2 > 0.0 ? std::clamp(glm::dot(c - a, ab) / len2, 0.0, 1.0) : 0.0;
        near = near || glm::length(c - (a + u * ab)) < 1.0 / 16.0;
      }
      if (!near) continue;
      ++left;
      leaveOut(gpu, ref, x, y);
    }
  return left;
}

// The comparison scene with @p models against the reference's, at the hard cases' bar (less
// the pixels on a model's edges, leaveOutModelEdges).
reference::ImageError compareWithModels(const std::string& label, const volume::LoadedVolume& v,
                                        double k, const std::vector<globe::PlacedModel>& models) {
  const geo::Camera camera = test::comparisonCamera(kOblique, 160, 120, k);
  test::ReferencePicture ref = test::referencePicture(v, k, camera, v.transfer, 0.125, 1.0, models);
  io::Image gpu = test::gpuPicture(v, k, camera, v.transfer,
                                   frame::TranslucentLayers::kDefaultLayers, 1.0, models);
  test::writeDebugImages(gpu, ref.image);
  const std::size_t left = leaveOutModelEdges(gpu, ref, camera, models, k);
  const reference::ImageError e = reference::compare(gpu, ref.image, &ref.background).value();
  INFO(label << ": covered " << e.coveredPixels << " px, rmse " << e.rmseCovered << " p99 "
             << e.p99Covered << " max " << e.maxCovered << "; " << left << " px on edges left out");
  CHECK(left <= e.coveredPixels / 20);
  REQUIRE(e.enoughCoverage());
  CHECK(e.coveredPixels >= 1500);
  CHECK(e.rmseCovered <= 0.5);
  CHECK(e.maxCovered <= 8.0);
  WARN(label << ": covered rmse " << e.rmseCovered << " p99 " << e.p99Covered << " max "
             << e.maxCovered << "; " << left << " px on edges left out");
  return e;
}

}  // namespace

TEST_CASE("a BLEND model inside the volume: its faces in depth order with the cloud, as the reference's",
          "[volume][reference][model][translucent]") {
  // Each ray through the box crosses two faces (front and back, two layers): cloud in front of
  // the box, inside it and behind it. The reference meets the box's triangles exactly in double
  // (engine/reference/src/model_hits.cpp) and composites each face at its distance.
  const volume::LoadedVolume v = storm({}, {});
  const globe::PlacedModel blend = boxInStorm("BLEND", 0.4);
  compareWithModels("BLEND box in the storm, 0.4", v, 20.0, {blend});
  // Its pixels change by its alpha: not drawn at all, or drawn opaque, would fail the bar; and
  // seen from above without the volume the box's own colour is there at 0.4 over the sphere.
  const geo::Camera camera = test::comparisonCamera(kOblique, 160, 120, 20.0);
  const io::Image with = test::gpuPicture(v, 20.0, camera, v.transfer,
                                          frame::TranslucentLayers::kDefaultLayers, 1.0, {blend});
  const io::Image without = test::gpuPicture(v, 20.0, camera, v.transfer);
  CHECK(reference::compare(with, without).value().rmse > 2.0);
  // A translucent slice through the box as well: box faces and slice sorted together per pixel.
  const volume::LoadedVolume sliced = storm(sliceAt(6000.0, 0.4), {});
  compareWithModels("BLEND box and a slice at 6 km, 0.4", sliced, 20.0, {blend});
  CHECK(gl::debugErrorCount() == 0);
}

TEST_CASE("an opaque model inside the volume: the march stops at it, as the reference's",
          "[volume][reference][model]") {
  const volume::LoadedVolume v = storm({}, {});
  compareWithModels("opaque box in the storm", v, 20.0, {boxInStorm("OPAQUE", 1.0)});
  compareWithModels("opaque box in the storm, k = 1", v, 1.0, {boxInStorm("OPAQUE", 1.0)});
  CHECK(gl::debugErrorCount() == 0);
}

TEST_CASE("past the layers' limit a pixel keeps its nearest surfaces, in order",
          "[volume][translucent]") {
  // The curtain and the slice: where a ray crosses both, two layers. Read back: with one
  // layer each pixel keeps the nearest (the same distance, bit for bit, as the first of four);
  // with four the distances rise with the layer and stop at the first empty one; and the one
  // layer's picture differs from the four's only where a second surface was dropped.
  const volume::LoadedVolume both = storm(sliceAt(8000.0, 0.4), curtainAcross(0.5));
  const geo::Camera camera = test::comparisonCamera(kOblique, 160, 120, 20.0);
  const scene::Renderer& renderer = test::renderer();
  const io::Image one = gpuPicture(both, 20.0, camera, 1);
  REQUIRE(renderer.translucentLayersDrawn() == 1);
  const std::vector<float> nearest = renderer.translucentLayers().distances().readRgbaFloat();
  const io::Image four = gpuPicture(both, 20.0, camera, 4);
  REQUIRE(renderer.translucentLayersDrawn() == 4);
  const std::vector<float> all = renderer.translucentLayers().distances().readRgbaFloat();
  const std::size_t n = std::size_t(camera.widthPx()) * std::size_t(camera.heightPx());
  REQUIRE(nearest.size() == n * 4);
  REQUIRE(all.size() == n * 16);
  std::size_t twoOrMore = 0, three = 0, differing = 0, differingWithOne = 0;
  for (std::size_t p = 0; p < n; ++p) {
    const float d0 = all[4 * p];  // layer k of pixel p at 4 (k n + p)
    CHECK(d0 == nearest[4 * p]);
    int count = 0;
    float last = 0.0f;
    for (std::size_t k = 0; k < 4; ++k) {
      const float d = all[4 * (k * n + p)];
      if (d > 0.0f) {
        CHECK(count == int(k));  // no gap before it
        CHECK(d > last);
        last = d;
        ++count;
      }
    }
    twoOrMore += count >= 2 ? 1 : 0;
    three += count >= 3 ? 1 : 0;
    // Pixel p of the pictures: row-major from the top; the layers' rows run from the bottom.
    const std::size_t x = p % std::size_t(camera.widthPx()), y = p / std::size_t(camera.widthPx());
    const std::size_t q = (std::size_t(camera.heightPx()) - 1 - y) * std::size_t(camera.widthPx()) + x;
    bool same = true;
    for (std::size_t c = 0; c < 3; ++c) same = same && one.rgba[4 * q + c] == four.rgba[4 * q + c];
    if (!same) {
      ++differing;
      differingWithOne += count <= 1 ? 1 : 0;
    }
  }
  INFO("pixels with two layers or more " << twoOrMore << ", three " << three << "; differing "
                                         << differing << ", of them with one layer " << differingWithOne);
  CHECK(twoOrMore >= 500);
  CHECK(three == 0);  // a curtain and a slice seen from above cross a ray at most twice here
  CHECK(differing >= 100);
  CHECK(differingWithOne == 0);
  CHECK(gl::debugErrorCount() == 0);
}

TEST_CASE("a moving frame peels the layers at the march's resolution, its picture the still one's upsampled",
          "[volume][translucent]") {
  // While the camera moves the march runs at reduced resolution r and reads one layer pixel a
  // ray; the layers are peeled at that resolution (1/r² of the peel's pixels). The moving
  // frame with a translucent slice must differ from its still frame no more than the moving
  // frame of the volume alone differs from its own (the upsampling's softness), give or take a
  // level; peeled at full resolution and read at the wrong pixels, or cut at the wrong
  // G-buffer pixel, the slice's edges and the cloud behind it would shift.
  const geo::Camera camera = test::comparisonCamera(kOblique, 160, 120, 20.0);
  auto picture = [&](const volume::LoadedVolume& v, int reduction) {
    scene::Renderer& r = test::renderer();
    r.setModels({});
    r.setVolume(v.steps, v.format, v.placement.extent.isGlobal());
    r.setTransferFunction(v.transfer);
    scene::FrameSettings frame;
    frame.layers = scene::Layers::parse("volume").value();
    frame.exaggeration = 20.0;
    frame.placement = v.placement;
    frame.rayCast = v.rayCast;
    frame.slice = v.slice;
    frame.volumeReduction = reduction;
    REQUIRE(r.render(camera, frame).ok());
    return r.readOutput();
  };
  const volume::LoadedVolume alone = storm({}, {});
  const volume::LoadedVolume sliced = storm(sliceAt(5000.0, 0.5), {});
  for (int reduction : {2, 3}) {
    const reference::ImageError volumeOnly =
        reference::compare(picture(alone, reduction), picture(alone, 1)).value();
    const io::Image moving = picture(sliced, reduction);
    REQUIRE(test::renderer().translucentLayers().reduction() == reduction);
    const reference::ImageError withSlice = reference::compare(moving, picture(sliced, 1)).value();
    INFO("r = " << reduction << ": the volume alone moving against still rmse " << volumeOnly.rmse
                << " max " << volumeOnly.maxError << "; with the translucent slice rmse "
                << withSlice.rmse << " max " << withSlice.maxError);
    CHECK(withSlice.rmse <= volumeOnly.rmse + 1.0);
    WARN("moving against still at r = " << reduction << ": volume alone rmse " << volumeOnly.rmse
         << ", with a translucent slice " << withSlice.rmse);
  }
  CHECK(test::renderer().translucentLayers().reduction() == 1);  // the still frame's, last
  CHECK(gl::debugErrorCount() == 0);
}
