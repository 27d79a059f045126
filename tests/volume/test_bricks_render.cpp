// The bricked volume drawn through its page table and pool (volume/brick_pool.hpp, PAGED
// shaders) against the same grid drawn whole (one 3D texture), on the GPU, the comparison
// scene. Where the pages name the file's own level everywhere, or a level the whole picture is
// drawn at, both sample the same values at the same indices: the pictures differ only by the
// texture unit's rounding of the two textures' coordinates (a pool is larger than the grid),
// so the tolerance is RMSE ≤ 0.25 and no channel off by more than 3 (8-bit). On a field that
// is linear in the grid's indices every level of detail is the file's field, so any mix of
// levels, bricks at level 0 beside bricks at level 2, must draw the file's picture: a seam at a
// brick's edge would be a step in the colour ramp, many levels high.
#include <catch2/catch.hpp>
#include <memory>

#include "atmoglobe/data/isabel.hpp"
#include "atmoglobe/data/levels.hpp"
#include "atmoglobe/reference/compare.hpp"
#include "atmoglobe/io/image.hpp"
#include "atmoglobe/reference/reference_renderer.hpp"
#include "atmoglobe/scene/renderer.hpp"
#include "atmoglobe/volume/brick_pool.hpp"
#include "atmoglobe/volume/volume_source.hpp"
#include "plane_dataset.hpp"
#include "scene_renderer.hpp"

using namespace atmo;

namespace {

constexpr double kPlaneTolRmse = 0.25, kPlaneTolMax = 3.0;

// A colour ramp over the plane's values, translucent (every layer of the march counts).
volume::TransferFunction ramp(double lo, double hi) {
  return volume::TransferFunction::fromStops(
      {{0.0, 0.1, 0.2, 0.9}, {0.5, 0.9, 0.9, 0.2}, {1.0, 0.9, 0.1, 0.1}},
      {{0.0, 0.02}, {1.0, 0.08}}, lo, hi);
}

struct Scene {
  std::shared_ptr<const data::Dataset> data;
  volume::LoadedVolume whole;  // the grid drawn whole (its placement and settings are the pages')
  volume::TransferFunction tf;
  geo::Camera camera;
  double k = 5.0;
};

Scene sceneOf(std::shared_ptr<const data::Dataset> d, const std::string& variable, double time,
              volume::TransferFunction tf, const geo::LookAt& look, double k) {
  volume::VolumeRequest r;
  r.variable = variable;
  r.time = time;
  auto v = volume::loadVolume(d, r);
  REQUIRE(v.ok());
  Scene s{std::move(d), std::move(v.value()), std::move(tf),
          geo::Camera::fromLookAt(look, 160, 120, geo::radians(45.0), k), k};
  return s;
}

scene::FrameSettings frameOf(const Scene& s) {
  scene::FrameSettings frame;
  frame.slice = s.whole.slice;
  frame.layers = scene::Layers::parse("volume").value();
  frame.exaggeration = s.k;
  frame.placement = s.whole.placement;
  frame.rayCast = s.whole.rayCast;
  return frame;
}

// @p withVolume false: the sphere and sky alone.
io::Image drawWhole(const Scene& s, const volume::VolumeSteps& steps, bool withVolume = true) {
  scene::Renderer& r = test::renderer();
  r.setVolume(steps, volume::TextureFormat::R32F, false);
  r.setTransferFunction(s.tf);
  scene::FrameSettings frame = frameOf(s);
  frame.layers.set(scene::Layer::Volume, withVolume);
  REQUIRE(r.render(s.camera, frame).ok());
  return r.readOutput();
}

// The pages @p levelOf (per level-0 brick) of step @p step (and @p next blended by @p fraction).
io::Image drawPaged(const Scene& s, const volume::BrickSource& source,
                    const std::vector<std::uint8_t>& levelOf, std::uint32_t step,
                    std::optional<std::uint32_t> next = std::nullopt, double fraction = 0.0) {
  const volume::PageLayout& layout = source.layout();
  volume::PageChoice c = volume::coarsestPages(layout);
  c.levelOf = levelOf;
  std::vector<volume::BrickKey> keys = c.bricks;
  const auto& f = layout.levels()[0];
  for (std::size_t i = 0; i < levelOf.size(); ++i) {
    const auto b = layout.bricksUnder(i % f.bricksX, i / f.bricksX, levelOf[i]);
    for (std::size_t y = b.y0; y <= b.y1; ++y)
      for (std::size_t x = b.x0; x <= b.x1; ++x)
        keys.push_back({0, levelOf[i], std::uint32_t(x), std::uint32_t(y)});
  }
  std::sort(keys.begin(), keys.end());
  keys.erase(std::unique(keys.begin(), keys.end()), keys.end());
  c.bricks = keys;
  scene::Renderer& r = test::renderer();
  auto pool = r.brickPool(layout, volume::TextureFormat::R32F, 2 * keys.size());
  REQUIRE(pool.ok());
  pool.value()->beginFrame();
  std::vector<volume::BrickKey> missing = pool.value()->need(keys, step);
  if (next) {
    const auto more = pool.value()->need(keys, *next);
    missing.insert(missing.end(), more.begin(), more.end());
  }
  REQUIRE(volume::loadBricks(*pool.value(), source, missing).ok());
  r.setTransferFunction(s.tf);
  r.showPages(c, step, next ? &c : nullptr, next.value_or(0), fraction);
  REQUIRE(r.paged());
  // Sampled at the file's indices: the file's placement (the pages' level-0 grid).
  scene::FrameSettings frame = frameOf(s);
  frame.placement = volume::placementFor(source.fine(), std::nullopt, {});
  REQUIRE(r.render(s.camera, frame).ok());
  io::Image out = r.readOutput();
  r.dropPages();
  return out;
}

std::shared_ptr<const data::Dataset> plane(std::optional<test::PlaneDataset::Hole> hole = {},
                                           std::size_t steps = 1) {
  return std::make_shared<test::PlaneDataset>(150, 110, 12, false, hole, steps);
}

// Over the plane's middle (−67.5°, 28.5°) from the south-west, oblique.
const geo::LookAt kPlaneLook = geo::LookAt::fromDegrees(-67.5, 28.5, 900.0, 30.0, -35.0).value();

}  // namespace

TEST_CASE("pages at the file's level draw the grid drawn whole", "[volume][bricks][gpu]") {
  Scene s = sceneOf(plane(), "v", 0.0, ramp(-30.0, 100.0), kPlaneLook, 5.0);
  auto source = volume::BrickSource::open(s.data, "v", {});
  REQUIRE(source.ok());
  const io::Image whole = drawWhole(s, s.whole.steps);
  const io::Image paged =
      drawPaged(s, *source.value(), std::vector<std::uint8_t>(source.value()->layout().fineBricks(), 0), 0);
  const auto e = reference::compare(paged, whole).value();
  INFO("rmse " << e.rmse << " max " << e.maxError);
  CHECK(e.rmse <= kPlaneTolRmse);
  CHECK(e.maxError <= kPlaneTolMax);
  // (The picture is not empty: the ramp covers much of it.)
  const auto blank = reference::compare(whole, drawWhole(s, s.whole.steps, false)).value();
  CHECK(blank.rmse > 20.0);
}

TEST_CASE("bricks of three levels side by side draw a linear field without a seam",
          "[volume][bricks][gpu]") {
  Scene s = sceneOf(plane(), "v", 0.0, ramp(-30.0, 100.0), kPlaneLook, 5.0);
  auto source = volume::BrickSource::open(s.data, "v", {});
  REQUIRE(source.ok());
  const volume::PageLayout& layout = source.value()->layout();
  const auto& f = layout.levels()[0];
  std::vector<std::uint8_t> levels(layout.fineBricks());
  for (std::size_t i = 0; i < levels.size(); ++i)
    levels[i] = std::uint8_t(((i % f.bricksX) + (i / f.bricksX)) % 3);  // 0, 1, 2 diagonally
  const io::Image whole = drawWhole(s, s.whole.steps);
  const io::Image paged = drawPaged(s, *source.value(), levels, 0);
  const auto e = reference::compare(paged, whole).value();
  INFO("rmse " << e.rmse << " max " << e.maxError);
  CHECK(e.rmse <= kPlaneTolRmse);
  CHECK(e.maxError <= kPlaneTolMax);
}

TEST_CASE("the storm's pages at level 1: its level's values, the file's opacity per length",
          "[volume][bricks][gpu]") {
  data::OpenOptions small;
  small.syntheticGrid = data::GridSize{120, 110, 30};
  std::shared_ptr<const data::Dataset> fine = data::openDataset("synthetic:isabel", small).value();
  auto level1 = data::levelDataset(fine, 1, {});
  REQUIRE(level1.ok());
  const auto look = geo::LookAt::fromDegrees(-72.0, 31.0, 1500.0, 20.0, -50.0).value();
  Scene s = sceneOf(level1.value(), "QCLOUD", 24.0, volume::TransferFunction(), look, 10.0);
  auto source = volume::BrickSource::open(fine, "QCLOUD", {});
  REQUIRE(source.ok());
  const std::vector<std::uint8_t> level(source.value()->layout().fineBricks(), 1);
  // The sampler: a slice (one sample a pixel, no march) through the pages at level 1 is the
  // slice through the whole level 1, above the ground (below, where the storm's missing ground
  // is, a pixel on the data's edge may fall either side of validity ½ in the filter's rounding).
  for (double h : {3000.0, 8000.0}) {
    volume::Slice slice;
    slice.heightMeters = h;
    slice.transfer = ramp(0.0, 0.0009);
    s.whole.slice = slice;
    s.tf = volume::TransferFunction::fromStops({{0.0, 1.0, 1.0, 1.0}, {1.0, 1.0, 1.0, 1.0}},
                                               {{0.0, 0.0}, {1.0, 0.0}}, 0.0, 1.0);
    const auto e = reference::compare(drawPaged(s, *source.value(), level, 24),
                                      drawWhole(s, s.whole.steps)).value();
    INFO("slice at " << h << " m: rmse " << e.rmse << " max " << e.maxError);
    CHECK(e.rmse <= kPlaneTolRmse);
    CHECK(e.maxError <= kPlaneTolMax);
  }
  s.whole.slice.reset();
  // The march. Pages at level 0 draw the storm as the whole grid does (missing ground and all).
  // Pages at level 1 count a sample's opacity per the file's voxel length (the length the
  // picture of the file's own points counts by), where the whole level 1 counts per its own
  // voxel, twice as long sideways: their errors against the CPU reference of the file's points
  // are the level's, and within a quarter of each other (measured 7.39 and 7.16 covered RMSE:
  // a 120×110 storm halved loses its rain bands' edges).
  s.tf = s.whole.transfer;
  Scene full = sceneOf(fine, "QCLOUD", 24.0, s.tf, look, 10.0);
  full.tf = s.tf;
  const io::Image paged0 = drawPaged(full, *source.value(), std::vector<std::uint8_t>(level.size(), 0), 24);
  const auto same = reference::compare(paged0, drawWhole(full, full.whole.steps)).value();
  INFO("pages at level 0 against the whole grid: rmse " << same.rmse << " max " << same.maxError);
  CHECK(same.rmse <= kPlaneTolRmse);
  CHECK(same.maxError <= kPlaneTolMax);
  reference::ReferenceScene scene = reference::sceneOf(full.whole, &full.tf);
  scene.sphereLinear = glm::dvec3(scene::kComparisonSphereLinear[0]);
  const io::Image ref = reference::render(s.camera, scene, s.k);
  const io::Image background = reference::renderBackground(s.camera, scene);
  const auto paged1 = reference::compare(drawPaged(s, *source.value(), level, 24), ref, &background).value();
  const auto whole1 = reference::compare(drawWhole(s, s.whole.steps), ref, &background).value();
  INFO("covered rmse against the file's reference: pages at level 1 " << paged1.rmseCovered
       << ", whole level 1 " << whole1.rmseCovered);
  REQUIRE(paged1.enoughCoverage());
  CHECK(std::abs(paged1.rmseCovered - whole1.rmseCovered) <= 0.25 * whole1.rmseCovered);
}

TEST_CASE("pages blend two steps and keep missing values out as the whole grid does",
          "[volume][bricks][gpu]") {
  // A hole across four bricks below level 6; two steps a third of the ramp apart.
  auto d = plane(test::PlaneDataset::Hole{20, 70, 30, 80, 6}, 2);
  Scene s = sceneOf(d, "v", 0.5, ramp(-30.0, 100.0), kPlaneLook, 5.0);
  REQUIRE(s.whole.steps.next);
  auto source = volume::BrickSource::open(s.data, "v", {});
  REQUIRE(source.ok());
  const std::size_t n = source.value()->layout().fineBricks();
  const io::Image whole = drawWhole(s, s.whole.steps);
  const io::Image paged = drawPaged(s, *source.value(), std::vector<std::uint8_t>(n, 0), 0, 1, 0.5);
  const auto e = reference::compare(paged, whole).value();
  INFO("rmse " << e.rmse << " max " << e.maxError);
  CHECK(e.rmse <= kPlaneTolRmse);
  CHECK(e.maxError <= kPlaneTolMax);
  // Step 0 alone differs: the blend is there.
  const io::Image first = drawPaged(s, *source.value(), std::vector<std::uint8_t>(n, 0), 0);
  CHECK(reference::compare(first, whole).value().rmse > 1.0);
}

TEST_CASE("a pool refuses a brick when every slot is needed, and r8", "[volume][bricks][gpu]") {
  auto d = plane();
  auto source = volume::BrickSource::open(d, "v", {});
  REQUIRE(source.ok());
  const volume::PageLayout& layout = source.value()->layout();
  (void)test::renderer();  // the GL context
  auto r8 = volume::BrickPool::create(layout, volume::TextureFormat::R8, 4);
  REQUIRE_FALSE(r8.ok());
  CHECK_THAT(r8.error().message, Catch::Contains("r8"));
  auto pool = volume::BrickPool::create(layout, volume::TextureFormat::R16F, 2);
  REQUIRE(pool.ok());
  const std::vector<volume::BrickKey> keys{{0, 0, 0, 0}, {0, 0, 1, 0}, {0, 0, 2, 0}};
  pool.value()->beginFrame();
  auto missing = pool.value()->need(keys, 0);
  CHECK(missing.size() == 3);
  REQUIRE(pool.value()->put(source.value()->read(keys[0]).value()).ok());
  REQUIRE(pool.value()->put(source.value()->read(keys[1]).value()).ok());
  const auto full = pool.value()->put(source.value()->read(keys[2]).value());
  REQUIRE_FALSE(full.ok());
  CHECK_THAT(full.error().message, Catch::Contains("every one of the pool's 2 slots is needed"));
  // The next frame needs only the third: the least recently needed slot takes it.
  pool.value()->beginFrame();
  (void)pool.value()->need({keys[2]}, 0);
  REQUIRE(pool.value()->put(source.value()->read(keys[2]).value()).ok());
  CHECK(pool.value()->holds(keys[2]));
  CHECK(pool.value()->uploads() == 3);
  // A slot keeps its brick's ranges, not its values (the pool texture has those): under a
  // tenth of a brick's values a slot. (Keeping the values' capacity once held as many bytes
  // again as the pool: a 2000 × 2000 window grew by 1 GB.)
  const std::size_t values = layout.brickTexels() * sizeof(float);
  CHECK(pool.value()->hostBytes() < 2 * values / 10);
}

TEST_CASE("a far view: bricks finer where the transfer function shows detail draw the file's "
          "picture, the pixel rule alone does not", "[volume][bricks][gpu]") {
  // The far-view case small enough for CI: a 256 × 256 × 30 storm from 4000 km, where
  // the pixel rule (cells within 1 px) takes level 1 and 2 bricks whose averaged cloud the
  // cloud function classifies otherwise than the file's points (docs/RENDERING.md, "What a
  // level costs in error"). Refined by detail (volume/page_refinement.hpp) the cloud's bricks
  // are the file's and the clear air's stay coarse. Bar: the issue's, over the covered pixels
  // against the CPU reference of the file's points, RMSE ≤ 0.5 and p99 ≤ 8; and the pixel
  // rule at least four times as far off (measured on llvmpipe: 0.19, p99 1, against 3.27, p99
  // 17; 66 bricks against 19), so that the
  // case can fail.
  data::OpenOptions grid;
  grid.syntheticGrid = data::GridSize{256, 256, 30};
  std::shared_ptr<const data::Dataset> fine = data::openDataset("synthetic:isabel", grid).value();
  const auto look = geo::LookAt::fromDegrees(-72.0, 28.0, 4000.0, 20.0, -60.0).value();
  Scene s = sceneOf(fine, "QCLOUD", 24.0, volume::TransferFunction(), look, 5.0);
  s.tf = s.whole.transfer;
  auto source = volume::BrickSource::open(fine, "QCLOUD", {});
  REQUIRE(source.ok());
  const volume::PageLayout& layout = source.value()->layout();
  scene::Renderer& r = test::renderer();
  r.setTransferFunction(s.tf);
  scene::FrameSettings frame = frameOf(s);
  frame.placement = volume::placementFor(*fine, std::nullopt, {});
  const volume::ViewNeed need{s.camera, frame.placement, s.k, 1.0, true};
  const auto draw = [&](bool byDetail, volume::LoadedPages& loaded) {
    auto choice = volume::choosePages(layout, *fine, need, 1024);
    REQUIRE(choice.ok());
    r.dropPages(true);
    auto pool = r.brickPool(layout, volume::TextureFormat::R32F, 1024);
    REQUIRE(pool.ok());
    pool.value()->beginFrame();
    const volume::ShownSteps shown = volume::ShownSteps::at(24.0, fine->time().size());
    auto l = volume::loadRefined(*pool.value(), *source.value(), choice.value(), shown, need,
                                 byDetail ? &s.tf : nullptr, {}, 1024);
    REQUIRE(l.ok());
    loaded = l.value();
    r.showPages(loaded.choice, shown.step);
    REQUIRE(r.render(s.camera, frame).ok());
    io::Image out = r.readOutput();
    r.dropPages(true);
    return out;
  };
  volume::LoadedPages byPixels, byDetail;
  const io::Image pixelsPicture = draw(false, byPixels);
  const io::Image detailPicture = draw(true, byDetail);
  const auto finest = [](const volume::PageChoice& c) {
    return int(*std::min_element(c.levelOf.begin(), c.levelOf.end()));
  };
  REQUIRE(finest(byPixels.choice) >= 1);  // the pixel rule draws no file point here
  CHECK(byPixels.refined == 0);
  CHECK(byDetail.refined > 0);
  CHECK(finest(byDetail.choice) == 0);
  // Clear air stays coarse: not every brick in view is refined.
  std::size_t coarse = 0;
  for (std::size_t i = 0; i < byDetail.choice.levelOf.size(); ++i)
    coarse += byDetail.choice.levelOf[i] == byPixels.choice.levelOf[i] && byPixels.choice.levelOf[i] > 0;
  CHECK(coarse > 0);
  reference::ReferenceScene scene = reference::sceneOf(s.whole, &s.tf);
  scene.sphereLinear = glm::dvec3(scene::kComparisonSphereLinear[0]);
  const io::Image ref = reference::render(s.camera, scene, s.k);
  const io::Image background = reference::renderBackground(s.camera, scene);
  const auto pixels = reference::compare(pixelsPicture, ref, &background).value();
  const auto detail = reference::compare(detailPicture, ref, &background).value();
  INFO("covered rmse (p99): pixel rule " << pixels.rmseCovered << " (" << pixels.p99Covered
       << "), detail " << detail.rmseCovered << " (" << detail.p99Covered << "); "
       << byDetail.refined << " bricks refined, " << byDetail.choice.bricks.size() << " against "
       << byPixels.choice.bricks.size() << "; covered " << detail.coveredPixels << " px");
  REQUIRE(detail.enoughCoverage());
  CHECK(detail.rmseCovered <= 0.5);
  CHECK(detail.p99Covered <= 8.0);
  CHECK(pixels.rmseCovered >= 4.0 * detail.rmseCovered);
}

TEST_CASE("the pool's skipping table made again only where bricks or levels changed is the "
          "whole table made again", "[volume][bricks][gpu]") {
  // BrickPool::updateMasks remakes the masks and the jump table over the level-0 bricks whose
  // chosen level or read bricks changed (a signature of slots and versions), and one column
  // around; here after each change they are held, bit for bit, against pagedLayerMasks over
  // the whole grid (and its jump table): coarse pages, finer ones half arrived, all arrived,
  // a new transfer function, two steps blended, one step again.
  data::OpenOptions grid;
  grid.syntheticGrid = data::GridSize{256, 256, 30};
  std::shared_ptr<const data::Dataset> fine = data::openDataset("synthetic:isabel", grid).value();
  auto source = volume::BrickSource::open(fine, "QCLOUD", {});
  REQUIRE(source.ok());
  const volume::PageLayout& layout = source.value()->layout();
  scene::Renderer& r = test::renderer();
  r.dropPages(true);
  auto made = r.brickPool(layout, volume::TextureFormat::R32F, 600);
  REQUIRE(made.ok());
  volume::BrickPool& pool = *made.value();
  // Close over the storm's south-west part, looking north-east: fine there, coarse elsewhere.
  const auto look = geo::LookAt::fromDegrees(-80.0, 22.0, 300.0, 45.0, -40.0).value();
  const geo::Camera camera = geo::Camera::fromLookAt(look, 320, 240, geo::radians(45.0), 5.0);
  const volume::VolumePlacement placement = volume::placementFor(*fine, std::nullopt, {});
  const volume::PageChoice coarse = volume::coarsestPages(layout);
  const volume::PageChoice view =
      volume::choosePages(layout, *fine, {camera, placement, 5.0, 1.0, true}, 600).value();
  REQUIRE(view.bricks.size() > coarse.bricks.size() + 8);
  const std::size_t cx = volume::maskColumnsX(layout), cy = volume::maskColumnsY(layout);
  const auto check = [&](const std::string& what, const volume::PageChoice& c, std::uint32_t step,
                         std::optional<std::uint32_t> next) {
    INFO(what);
    auto whole = volume::pagedLayerMasks(layout, c, step, [&](const volume::BrickKey& k) { return pool.bitsOf(k); });
    if (next) {
      const auto more = volume::pagedLayerMasks(layout, c, *next, [&](const volume::BrickKey& k) { return pool.bitsOf(k); });
      for (std::size_t i = 0; i < whole.size(); ++i) whole[i] |= more[i];
    }
    CHECK(pool.masks() == whole);
    CHECK(pool.nearestTexels() == volume::nearestVisibleLayers(whole, cx * cy, layout.nz() - 1));
    return pool.masksUpdated();
  };
  const auto load = [&](const std::vector<volume::BrickKey>& keys, std::uint32_t step) {
    REQUIRE(volume::loadBricks(pool, *source.value(), pool.need(keys, step)).ok());
  };
  volume::TransferFunction tf = volume::TransferFunction::preset("cloud", 0.0, 0.0005).value();
  r.setTransferFunction(tf);
  pool.beginFrame();
  load(coarse.bricks, 24);
  r.showPages(coarse, 24);
  CHECK(check("coarse pages", coarse, 24, std::nullopt) == cx * cy);  // the first: every column
  // Half of the view's bricks arrive: the rest fall back to coarser ones.
  std::vector<volume::BrickKey> half(view.bricks.begin(), view.bricks.begin() + std::ptrdiff_t(view.bricks.size() / 2));
  load(half, 24);
  r.showPages(view, 24);
  check("half arrived", view, 24, std::nullopt);
  load(view.bricks, 24);
  r.showPages(view, 24);
  const std::size_t rest = check("all arrived", view, 24, std::nullopt);
  CHECK(rest < cx * cy);  // only where bricks arrived
  r.showPages(view, 24);
  CHECK(check("nothing new", view, 24, std::nullopt) == 0);
  tf.setRange(0.0, 0.0002);
  r.setTransferFunction(tf);
  CHECK(check("a new function", view, 24, std::nullopt) == cx * cy);
  load(view.bricks, 25);
  r.showPages(view, 24, &view, 25, 0.5);
  check("two steps blended", view, 24, 25);
  r.showPages(view, 24);
  check("one step again", view, 24, std::nullopt);
  r.dropPages(true);
}

TEST_CASE("a pool grown keeps its bricks where they were drawn from", "[volume][bricks][gpu]") {
  // BrickPool::grow: new textures with more slots, the resident bricks copied over at their
  // slot numbers; the pages drawn before and after are the same picture, bit for bit (the same
  // texels sampled at the same slot; only the pool's size, and so its texel coordinates, change:
  // the pages' own tolerance, RMSE ≤ 0.25 and 3 levels, for the coordinates' rounding).
  Scene s = sceneOf(plane(test::PlaneDataset::Hole{60, 90, 40, 70, 5}), "v", 0.0, ramp(-30.0, 100.0),
                    kPlaneLook, 5.0);
  auto source = volume::BrickSource::open(s.data, "v", {});
  REQUIRE(source.ok());
  const volume::PageLayout& layout = source.value()->layout();
  volume::PageChoice c = volume::coarsestPages(layout);
  c.levelOf.assign(layout.fineBricks(), 0);
  c.bricks = volume::coarsestPages(layout).bricks;
  const auto& f = layout.levels()[0];
  for (std::size_t i = 0; i < c.levelOf.size(); ++i) {
    const auto b = layout.bricksUnder(i % f.bricksX, i / f.bricksX, 0);
    for (std::size_t y = b.y0; y <= b.y1; ++y)
      for (std::size_t x = b.x0; x <= b.x1; ++x) c.bricks.push_back({0, 0, std::uint32_t(x), std::uint32_t(y)});
  }
  std::sort(c.bricks.begin(), c.bricks.end());
  c.bricks.erase(std::unique(c.bricks.begin(), c.bricks.end()), c.bricks.end());
  scene::Renderer& r = test::renderer();
  r.dropPages(true);
  auto made = r.brickPoolFor(layout, volume::TextureFormat::R32F, c.bricks.size(), 1000);
  REQUIRE(made.ok());
  volume::BrickPool& pool = *made.value();
  CHECK(pool.slots() == c.bricks.size());
  pool.beginFrame();
  REQUIRE(volume::loadBricks(pool, *source.value(), pool.need(c.bricks, 0)).ok());
  r.setTransferFunction(s.tf);
  r.showPages(c, 0);
  scene::FrameSettings frame = frameOf(s);
  frame.placement = volume::placementFor(source.value()->fine(), std::nullopt, {});
  REQUIRE(r.render(s.camera, frame).ok());
  const io::Image before = r.readOutput();
  // Grown for more than it holds: the same pool, the slots asked for, its bricks resident.
  const std::size_t had = pool.slots();
  auto grown = r.brickPoolFor(layout, volume::TextureFormat::R32F, 4 * had, 1000);
  REQUIRE(grown.ok());
  CHECK(grown.value() == &pool);
  CHECK(pool.slots() == std::min<std::size_t>(1000, 4 * had));
  for (const volume::BrickKey& k : c.bricks) CHECK(pool.holds(k));
  r.showPages(c, 0);
  REQUIRE(r.render(s.camera, frame).ok());
  const io::Image after = r.readOutput();
  const auto e = reference::compare(after, before).value();
  INFO("rmse " << e.rmse << " max " << e.maxError);
  CHECK(e.rmse <= kPlaneTolRmse);
  CHECK(e.maxError <= kPlaneTolMax);
  const auto blank = reference::compare(before, drawWhole(s, s.whole.steps, false)).value();
  CHECK(blank.rmse > 5.0);  // the picture shows the field
  // Past the most slots a pool may have: refused, the pool as it was.
  CHECK_FALSE(pool.grow(volume::kMostSlotsPerSide * volume::kMostSlotsPerSide + 1).ok());
  CHECK(pool.slots() == std::min<std::size_t>(1000, 4 * had));
  r.dropPages(true);
}
