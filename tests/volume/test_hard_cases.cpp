// The ray caster against the CPU double-precision reference on the hard cases of issue 4: thin
// and exaggerated shells, stretched extents, the pole, the antimeridian, the global seam, the
// camera inside, grazing rays, tiny and far views, missing values. Tolerance: RMSE ≤ 1.0 in
// 8-bit units at default quality (adaptive, 0.5 voxel steps, r32f), the bar issue 4 sets, and
// no pixel off by more than 8, issue 21's.
#include <array>
#include <chrono>
#include <catch2/catch.hpp>
#include <cmath>
#include <cstdlib>
#include <cctype>

#include "atmoglobe/data/isabel.hpp"
#include "atmoglobe/gl/debug.hpp"
#include "atmoglobe/reference/reference_renderer.hpp"
#include "atmoglobe/scene/renderer.hpp"
#include "comparison_scene.hpp"
#include "headless.hpp"

using namespace atmo;

namespace {

constexpr int kWidth = 96, kHeight = 72;

// A clearly visible transfer function (tests/support/comparison_scene.hpp).
volume::TransferFunction strongTransfer(double lo, double hi) {
  return test::hardCaseTransfer(lo, hi);
}

std::shared_ptr<const volume::PreparedVolume> synthetic(const std::string& var, std::size_t step,
                                                        data::GridSize grid) {
  const auto d = data::isabel::openSynthetic(grid);
  return std::make_shared<const volume::PreparedVolume>(
      volume::PreparedVolume::prepare(d->readStep(var, step).value(), var).value());
}

struct Case {
  std::string name;
  std::shared_ptr<const volume::PreparedVolume> volume;
  geo::GeoExtent extent;
  double exaggeration;
  geo::LookAt lookAt;
  double bottom = data::isabel::kBottomMeters, top = data::isabel::kTopMeters;
  /** Fraction of pixels the volume must visibly change (guards against a vacuous pass). */
  double minCovered = 0.02;
  /** Largest error of any pixel, 8-bit: issue 21's bound (a sparkle was 16..47). */
  double maxError = 8.0;
  /** Time blending: the next step and its weight. */
  std::shared_ptr<const volume::PreparedVolume> next = nullptr;
  double fraction = 0.0;
  /** Non-uniform lon, lat, vertical axes (empty: even spacing). */
  std::array<volume::AxisMap, 3> axes{};
};

volume::VolumePlacement placementOf(const Case& c) {
  volume::VolumePlacement p;
  p.extent = c.extent;
  p.bottomMeters = c.bottom;
  p.topMeters = c.top;
  p.nx = c.volume->nx();
  p.ny = c.volume->ny();
  p.nz = c.volume->nz();
  for (int a = 0; a < 3; ++a) p.axes[a] = c.axes[std::size_t(a)];
  return p;
}

struct Outcome {
  reference::ImageError adaptive, paper;
  double covered = 0.0;
};

Outcome run(const Case& c) {
  static std::unique_ptr<scene::Renderer> renderer = [] {
    auto r = scene::Renderer::create(test::device(), test::shaders());
    if (!r) FAIL(r.error().message);
    return std::move(r.value());
  }();
  const volume::TransferFunction tf = strongTransfer(c.volume->validMin(), c.volume->validMax());
  const volume::VolumePlacement placement = placementOf(c);
  const volume::VolumeSteps steps{c.volume, c.next, c.fraction};
  renderer->setVolume(steps, volume::TextureFormat::R32F, c.extent.isGlobal());
  renderer->setTransferFunction(tf);
  const geo::Camera camera =
      geo::Camera::fromLookAt(c.lookAt, kWidth, kHeight, geo::radians(45.0), c.exaggeration);
  scene::FrameSettings frame;
  frame.layers = scene::Layers::parse("volume").value();
  frame.exaggeration = c.exaggeration;
  frame.placement = placement;
  auto renderWith = [&](volume::Method m) {
    frame.rayCast.method = m;
    REQUIRE(renderer->render(camera, frame).ok());
    return renderer->readOutput();
  };
  const io::Image adaptive = renderWith(volume::Method::Adaptive);
  const io::Image paper = renderWith(volume::Method::Paper);

  reference::ReferenceScene scene;
  scene.placement = placement;
  scene.steps = steps;
  scene.transfer = &tf;
  scene.sphereLinear = glm::dvec3(scene::kComparisonSphereLinear[0]);
  const io::Image ref = reference::render(camera, scene, c.exaggeration);
  // The same reference scene without a volume: how many pixels the volume changes.
  const volume::TransferFunction clear = volume::TransferFunction::fromStops(
      {{0.0, 0.0, 0.0, 0.0}}, {{0.0, 0.0}}, c.volume->validMin(), c.volume->validMax() + 1.0);
  scene.transfer = &clear;
  const io::Image empty = reference::render(camera, scene, c.exaggeration);

  // For a person looking into a failure: the three pictures, written where this says.
  if (const char* dir = std::getenv("ATMOGLOBE_DEBUG_IMAGES")) {
    std::string n = c.name;
    for (char& ch : n) if (!std::isalnum(static_cast<unsigned char>(ch))) ch = '_';
    (void)io::writePng(std::string(dir) + "/" + n + "_adaptive.png", adaptive);
    (void)io::writePng(std::string(dir) + "/" + n + "_paper.png", paper);
    (void)io::writePng(std::string(dir) + "/" + n + "_ref.png", ref);
  }
  Outcome o;
  o.adaptive = reference::compare(adaptive, ref).value();
  o.paper = reference::compare(paper, ref).value();
  int changed = 0;
  for (std::size_t i = 0; i < ref.rgba.size(); i += 4)
    changed += std::abs(int(ref.rgba[i + 1]) - int(empty.rgba[i + 1])) > 8;
  o.covered = double(changed) / double(kWidth * kHeight);
  return o;
}

io::Image referenceImage(const Case& c) {
  const volume::TransferFunction tf = strongTransfer(c.volume->validMin(), c.volume->validMax());
  reference::ReferenceScene scene;
  scene.placement = placementOf(c);
  scene.steps = {c.volume, c.next, c.fraction};
  scene.transfer = &tf;
  scene.sphereLinear = glm::dvec3(scene::kComparisonSphereLinear[0]);
  return reference::render(
      geo::Camera::fromLookAt(c.lookAt, kWidth, kHeight, geo::radians(45.0), c.exaggeration),
      scene, c.exaggeration);
}

void check(const Case& c) {
  const Outcome o = run(c);
  INFO(c.name << ": adaptive rmse " << o.adaptive.rmse << " max " << o.adaptive.maxError
              << " | paper rmse " << o.paper.rmse << " max " << o.paper.maxError << " | covered "
              << o.covered);
  CHECK(o.covered >= c.minCovered);
  CHECK(o.adaptive.rmse <= 1.0);
  CHECK(o.adaptive.maxError <= c.maxError);
  CHECK(gl::debugErrorCount() == 0);
}

geo::GeoExtent extent(double w, double s, double e, double n) {
  return geo::GeoExtent::fromDegrees(w, s, e, n).value();
}
const geo::GeoExtent kIsabel = extent(-83, 23.7, -62, 41.7);

// A 48×40×16 field: @p value(i, j, k, x, y, z) at each point (x, y, z its normalised
// position), NaN where missing; prepared.
template <typename Value>
std::shared_ptr<const volume::PreparedVolume> smallField(const char* name, Value value) {
  data::Field f{48, 40, 16, std::vector<float>(48 * 40 * 16)};
  for (std::size_t k = 0; k < 16; ++k)
    for (std::size_t j = 0; j < 40; ++j)
      for (std::size_t i = 0; i < 48; ++i)
        f.values[i + 48 * (j + 40 * k)] =
            value(i, j, k, double(i) / 47.0, double(j) / 39.0, double(k) / 15.0);
  return std::make_shared<const volume::PreparedVolume>(
      volume::PreparedVolume::prepare(f, name).value());
}

// The storm's cloud: fine structure, most of the domain empty (tests sampling and skipping).
std::shared_ptr<const volume::PreparedVolume> storm() {
  static auto v = synthetic("QCLOUD", 23, {96, 96, 32});
  return v;
}
// Water vapour fills the whole volume (tests the geometry: shells, walls, poles, seams).
std::shared_ptr<const volume::PreparedVolume> vapour() {
  static auto v = synthetic("QVAPOR", 23, {96, 96, 32});
  return v;
}

}  // namespace

TEST_CASE("hard case: Isabel's extent at k = 1 and k = 25", "[volume][reference]") {
  check({"isabel k=1", storm(), kIsabel, 1.0,
         geo::LookAt::fromDegrees(-74.5, 30.5, 900, -20, -55).value(), 35.0, 19835.0, 0.01});
  check({"isabel k=25", storm(), kIsabel, 25.0,
         geo::LookAt::fromDegrees(-74.5, 30.5, 1100, -20, -50).value()});
}

TEST_CASE("hard case: the paper's stretched extents, one reaching the pole",
          "[volume][reference]") {
  check({"70E-140E x 23N-41.7N", vapour(), extent(70, 23, 140, 41.7), 20.0,
         geo::LookAt::fromDegrees(105, 32, 9000).value()});
  check({"0E-180E x 0N-90N", vapour(), extent(0, 0, 180, 90), 25.0,
         geo::LookAt::fromDegrees(90, 60, 14000, 0, -70).value()});
}

TEST_CASE("hard case: across the antimeridian and the global seam", "[volume][reference]") {
  check({"antimeridian", vapour(), extent(165, 10, -165, 40), 20.0,
         geo::LookAt::fromDegrees(180, 25, 5000).value()});
  static auto globalField = synthetic("QVAPOR", 0, {72, 36, 12});
  check({"global seam", globalField, extent(-180, -90, 180, 90), 40.0,
         geo::LookAt::fromDegrees(180, 20, 15000).value(), 35.0, 19835.0, 0.15});
}

TEST_CASE("hard case: camera inside the volume, and grazing rays", "[volume][reference]") {
  geo::LookAt inside = geo::LookAt::fromDegrees(-73.5, 31.0, 60, 250, 0).value();
  inside.targetHeightMeters = 6000.0;  // the camera sits ~6 km up (scene: 6 km · k)
  check({"camera inside, level", storm(), kIsabel, 20.0, inside});
  geo::LookAt graze = geo::LookAt::fromDegrees(-72.0, 31.0, 400, 250, 0).value();
  graze.targetHeightMeters = 19700.0;  // just under the top shell, looking level along it
  check({"grazing the top shell", storm(), kIsabel, 20.0, graze, 35.0, 19835.0, 0.01});
}

TEST_CASE("hard case: a 1x1 degree extent from 5 km and a far view", "[volume][reference]") {
  check({"1x1 from 5 km", vapour(), extent(-73, 30, -72, 31), 1.0,
         geo::LookAt::fromDegrees(-72.5, 30.5, 5, 0, -60).value(), 35.0, 19835.0, 0.05});
  Case far{"17832 km", vapour(), kIsabel, 25.0,
           geo::LookAt::fromDegrees(-72.5, 32.7, 17832).value()};
  far.minCovered = 0.002;  // a few pixels: that is the case
  check(far);
}

TEST_CASE("time interpolation blends two steps on both renderers", "[volume][reference]") {
  static auto later = synthetic("QCLOUD", 24, {96, 96, 32});
  Case blend{"step 23.5", storm(), kIsabel, 25.0,
             geo::LookAt::fromDegrees(-74.5, 30.5, 1100, -20, -50).value()};
  blend.next = later;
  blend.fraction = 0.5;
  check(blend);
  // Both renderers could ignore the next step alike; the blend must differ from each end.
  Case only23 = blend, only24 = blend;
  only23.next = nullptr;
  only23.fraction = 0.0;
  only24.volume = later;
  only24.next = nullptr;
  only24.fraction = 0.0;
  const io::Image mid = referenceImage(blend), a = referenceImage(only23),
                  b = referenceImage(only24);
  CHECK(reference::compare(mid, a).value().rmse > 0.5);
  CHECK(reference::compare(mid, b).value().rmse > 0.5);
}

TEST_CASE("hard case: non-uniform latitude and vertical axes", "[volume][reference]") {
  // Latitudes spaced like a Gaussian grid (denser towards the edges) and levels spaced like
  // pressure levels (denser near the ground), both through the lookup maps.
  const auto v = vapour();
  std::vector<double> lat(v->ny()), z(v->nz());
  for (std::size_t j = 0; j < lat.size(); ++j)
    lat[j] = 0.5 - 0.5 * std::cos(geo::kPi * double(j) / double(lat.size() - 1));
  for (std::size_t k = 0; k < z.size(); ++k) z[k] = std::pow(double(k) / double(z.size() - 1), 1.8);
  Case c{"non-uniform", v, kIsabel, 25.0,
         geo::LookAt::fromDegrees(-72.5, 30.0, 2500, 10, -45).value()};
  Case latOnly = c, zOnly = c;
  latOnly.axes[1] = volume::AxisMap(lat, false);
  latOnly.name = "lat only";
  check(latOnly);
  zOnly.axes[2] = volume::AxisMap(z, false);
  zOnly.name = "z only";
  check(zOnly);
  c.axes[1] = volume::AxisMap(lat, false);
  c.axes[2] = volume::AxisMap(z, false);
  check(c);
  Case uniform = c;
  uniform.axes = {};
  CHECK(reference::compare(referenceImage(c), referenceImage(uniform)).value().rmse > 1.0);
}

TEST_CASE("depth case: the opaque surface cuts through the volume", "[volume][reference]") {
  // The storm placed from 5 km below sea level to 15 km above: the sphere hides its lower
  // part (the eyewall's base is cut off), rays stop at the G-buffer surface (the paper's partly
  // hidden case) and, where the surface is nearer than the entry, show nothing (hidden).
  check({"surface cuts the volume", storm(), kIsabel, 25.0,
         geo::LookAt::fromDegrees(-74.5, 30.5, 1100, -20, -50).value(), -5000.0, 15000.0, 0.01});
}

TEST_CASE("hard case: missing values beside valid ones", "[volume][reference]") {
  // A smooth field with a missing slab and a checkerboard of missing columns: no value of a
  // missing voxel may show, on either renderer.
  auto v = smallField("missing", [](std::size_t i, std::size_t j, std::size_t k, double x,
                                     double y, double z) {
    float value = float(0.5 + 0.5 * std::sin(6.0 * x) * std::cos(5.0 * y) * (1.0 - z));
    if (i > 30 && k < 6) value = NAN;
    if ((i / 4 + j / 4) % 2 == 0 && i < 20) value = NAN;
    return value;
  });
  check({"missing beside valid", v, kIsabel, 25.0,
         geo::LookAt::fromDegrees(-72.5, 30.0, 2500, 10, -60).value()});
}

TEST_CASE("hard case: missing blobs inside the grid, each step with its own validity box",
          "[volume][reference]") {
  // The validity is stored only over the box around a step's missing voxels
  // (PreparedVolume::validityBox): here boxes inside the grid, away from every edge, where the
  // shaders read 1 beyond the box's faces, and a box on the grid's floor, where the texture
  // clamps as the values do. Two steps with different boxes, blended. A shader that ignored a
  // box would show the filled values of the missing voxels, which the reference never does.
  const auto field = [](bool second) {
    return smallField("blob", [second](std::size_t i, std::size_t j, std::size_t k, double x,
                                       double y, double z) {
      float v = float(0.6 + 0.4 * std::sin(6.0 * x + (second ? 1.0 : 0.0)) * std::cos(5.0 * y) *
                                (1.0 - 0.5 * z));
      const double di = double(i) - 20.0, dj = double(j) - 18.0, dk = double(k) - 11.0;
      if (!second && di * di + dj * dj + 4.0 * dk * dk < 36.0) v = NAN;  // a ball
      if (second && i >= 28 && i <= 36 && j >= 8 && j <= 30 && k <= 5) v = NAN;  // on the floor
      return v;
    });
  };
  const auto a = field(false), b = field(true);
  // The boxes are what this case is about: inside the grid, and on its floor.
  REQUIRE(a->validityBox() == volume::IndexBox{14, 26, 12, 24, 8, 14});
  REQUIRE(b->validityBox() == volume::IndexBox{27, 37, 7, 31, 0, 6});
  const geo::LookAt look = geo::LookAt::fromDegrees(-72.5, 30.0, 2500, 10, -55).value();
  check({"a ball missing inside", a, kIsabel, 25.0, look});
  check({"a block missing on the floor", b, kIsabel, 25.0, look});
  Case blend{"two boxes blended", a, kIsabel, 25.0, look};
  blend.next = b;
  blend.fraction = 0.4;
  check(blend);
}

TEST_CASE("a frame after another view equals the same frame drawn first", "[volume]") {
  // The ray caster clears only what the last frame's footprint and this one's reach: a far view
  // after a near one (and the other way round) must come out as from a fresh renderer, on
  // both methods. Exact equality: the same GL state and inputs give the same pixels.
  const auto v = storm();
  const volume::TransferFunction tf = strongTransfer(v->validMin(), v->validMax());
  Case c{"", v, kIsabel, 10.0, geo::LookAt::fromDegrees(-74.5, 30.5, 600, -20, -50).value()};
  const volume::VolumePlacement placement = placementOf(c);
  auto picture = [&](scene::Renderer& r, const geo::LookAt& look, volume::Method m) {
    const geo::Camera camera =
        geo::Camera::fromLookAt(look, kWidth, kHeight, geo::radians(45.0), c.exaggeration);
    scene::FrameSettings frame;
    frame.layers = scene::Layers::parse("volume").value();
    frame.exaggeration = c.exaggeration;
    frame.placement = placement;
    frame.rayCast.method = m;
    REQUIRE(r.render(camera, frame).ok());
    return r.readOutput();
  };
  auto fresh = [&] {
    auto r = scene::Renderer::create(test::device(), test::shaders());
    REQUIRE(r.ok());
    r.value()->setVolume({v, nullptr, 0.0}, volume::TextureFormat::R32F, false);
    r.value()->setTransferFunction(tf);
    return std::move(r.value());
  };
  const geo::LookAt near = c.lookAt, far = geo::LookAt::fromDegrees(-72.5, 32.7, 9000).value();
  for (volume::Method m : {volume::Method::Adaptive, volume::Method::Paper}) {
    auto a = fresh(), b = fresh();
    const io::Image farFirst = picture(*a, far, m), nearFirst = picture(*b, near, m);
    const io::Image farAfterNear = picture(*b, far, m), nearAfterFar = picture(*a, near, m);
    CHECK(farAfterNear.rgba == farFirst.rgba);
    CHECK(nearAfterFar.rgba == nearFirst.rgba);
  }
}

TEST_CASE("an edited transfer function draws without pre-integration until its table lands",
          "[volume]") {
  // The viewer does not wait for the pre-integrated segments of an edit (~75 ms here). Until
  // they land a frame is the --no-preintegration picture of the new transfer function; after,
  // it is exactly the picture of a renderer that waited. Exact equality: same inputs, same GL.
  const auto v = storm();
  const volume::TransferFunction before = strongTransfer(v->validMin(), v->validMax());
  volume::TransferFunction after = before;
  after.setRange(v->validMin(), 0.5 * (v->validMin() + v->validMax()));
  Case c{"", v, kIsabel, 10.0, geo::LookAt::fromDegrees(-74.5, 30.5, 600, -20, -50).value()};
  const geo::Camera camera =
      geo::Camera::fromLookAt(c.lookAt, kWidth, kHeight, geo::radians(45.0), c.exaggeration);
  auto picture = [&](scene::Renderer& r, bool preintegrated) {
    scene::FrameSettings frame;
    frame.layers = scene::Layers::parse("volume").value();
    frame.exaggeration = c.exaggeration;
    frame.placement = placementOf(c);
    frame.rayCast.preintegrated = preintegrated;
    REQUIRE(r.render(camera, frame).ok());
    return r.readOutput();
  };
  auto fresh = [&](const volume::TransferFunction& tf) {
    auto r = scene::Renderer::create(test::device(), test::shaders());
    REQUIRE(r.ok());
    r.value()->setVolume({v, nullptr, 0.0}, volume::TextureFormat::R32F, false);
    r.value()->setTransferFunction(tf);
    return std::move(r.value());
  };
  auto waited = fresh(after);
  const io::Image withTable = picture(*waited, true), withoutTable = picture(*waited, false);
  REQUIRE(withTable.rgba != withoutTable.rgba);  // not vacuous: the two pictures differ

  auto edited = fresh(before);
  edited->setTransferFunction(after, false);
  const io::Image first = picture(*edited, true);
  CHECK(first.rgba == (edited->rayCaster().preintegrationReady() ? withTable : withoutTable).rgba);
  // Two further edits while the first builds: only the last one's table may land.
  volume::TransferFunction other = after;
  other.setRange(v->validMin(), v->validMax());
  edited->setTransferFunction(other, false);
  edited->setTransferFunction(after, false);
  const auto start = std::chrono::steady_clock::now();
  io::Image last;
  do {
    last = picture(*edited, true);
  } while (!edited->rayCaster().preintegrationReady() &&
           std::chrono::steady_clock::now() - start < std::chrono::seconds(30));
  REQUIRE(edited->rayCaster().preintegrationReady());
  CHECK(last.rgba == withTable.rgba);
}

TEST_CASE("rays only through what can show: the visible part's mesh keeps the picture",
          "[volume]") {
  // With skipping, the adaptive march's entry and exit come from a mesh around the grid points
  // the transfer function can show. The march clips to the whole volume exactly either way,
  // so the picture is the whole mesh's but for rounding where rays now start (a different
  // entry point gives float parameters that differ in the last bits): at most 1 in 8 bits, on
  // under 1 % of the pixels. Showing only the upper part of the range makes that part small.
  const auto v = storm();
  volume::TransferFunction tf = strongTransfer(v->validMin(), v->validMax());
  tf.setRange(v->validMin() + 0.6 * (v->validMax() - v->validMin()), v->validMax());
  auto r = scene::Renderer::create(test::device(), test::shaders());
  REQUIRE(r.ok());
  r.value()->setVolume({v, nullptr, 0.0}, volume::TextureFormat::R32F, false);
  r.value()->setTransferFunction(tf);
  for (const geo::LookAt& look : {geo::LookAt::fromDegrees(-74.5, 30.5, 600, -20, -50).value(),
                                  geo::LookAt::fromDegrees(-72.5, 32.7, 9000).value()}) {
    Case c{"", v, kIsabel, 10.0, look};
    const geo::Camera camera =
        geo::Camera::fromLookAt(look, kWidth, kHeight, geo::radians(45.0), c.exaggeration);
    scene::FrameSettings frame;
    frame.layers = scene::Layers::parse("volume").value();
    frame.exaggeration = c.exaggeration;
    frame.placement = placementOf(c);
    auto picture = [&](bool visibleBounds) {
      frame.rayCast.visibleBounds = visibleBounds;
      REQUIRE(r.value()->render(camera, frame).ok());
      return r.value()->readOutput();
    };
    const io::Image whole = picture(false);
    const gl::Scissor wholeRect = r.value()->rayCaster().footprint();
    const io::Image visible = picture(true);
    const gl::Scissor visibleRect = r.value()->rayCaster().footprint();
    // The visible part's mesh is the one drawn, and it is smaller on screen.
    CHECK(r.value()->rayCaster().drawnMesh().originMeters !=
          r.value()->rayCaster().mesh().originMeters);
    CHECK(visibleRect.width * visibleRect.height < wholeRect.width * wholeRect.height);
    std::size_t differ = 0, shown = 0;
    int worst = 0;
    for (std::size_t i = 0; i < whole.rgba.size(); ++i) {
      const int d = std::abs(int(whole.rgba[i]) - int(visible.rgba[i]));
      worst = std::max(worst, d);
      differ += d > 0 ? 1 : 0;
      shown += whole.rgba[i] > 0 ? 1 : 0;
    }
    INFO("range " << look.rangeMeters / 1000.0 << " km: " << differ << " bytes differ, worst "
                  << worst << ", " << shown << " bytes shown");
    CHECK(shown > 300);
    CHECK(worst <= 1);
    CHECK(double(differ) <= 0.01 * double(whole.rgba.size()));
  }
}
