// A picture of a grid too large to draw whole is drawn over the part of its columns in view
// (volume/level_choice.hpp, visibleBox): nothing the camera sees may lie outside that part.
// Checked where it can fail: the CPU reference draws the same view from the whole grid and
// from the window, on views that are close, oblique, grazing, over a corner, at k = 20 and
// from inside the volume, and the two pictures must be the same.
#include <catch2/catch.hpp>

#include "atmoglobe/data/dataset.hpp"
#include "atmoglobe/data/window.hpp"
#include "atmoglobe/geo/camera.hpp"
#include "atmoglobe/reference/reference_renderer.hpp"
#include "atmoglobe/volume/level_choice.hpp"
#include "atmoglobe/volume/volume_source.hpp"

using namespace atmo;

namespace {

volume::LoadedVolume load(std::shared_ptr<const data::Dataset> d) {
  volume::VolumeRequest r;
  // Temperature: a value at every point, so every ray through any column shows it.
  r.variable = "TC";
  // One colour range for both (the default is each grid's own valid range).
  r.transfer.range = volume::ValueRange{-70.0f, 30.0f};
  auto v = volume::loadVolume(std::move(d), r, volume::kNoReadAhead);
  INFO((v.ok() ? std::string("ok") : v.error().message));
  REQUIRE(v.ok());
  return std::move(v.value());
}

struct View {
  const char* name;
  double lon, lat, rangeKm, headingDeg, pitchDeg, k;
};

}  // namespace

TEST_CASE("a picture over the part of the grid in view is the picture of the whole grid",
          "[reference][levels][window]") {
  data::OpenOptions open;
  open.syntheticGrid = data::GridSize{200, 200, 20};
  const std::shared_ptr<const data::Dataset> d(data::openDataset("synthetic:isabel", open).value());
  // Level 0 (800 000 points) does not fit; a part of half of it does.
  const volume::LevelLimits tight{400000, 2048, 1e6};
  const volume::LoadedVolume whole = load(d);
  const volume::TransferFunction& tf = whole.transfer;
  const View views[] = {
      {"straight down, close", -72.0, 30.0, 300.0, 0.0, -90.0, 1.0},
      {"oblique, close", -70.0, 28.0, 120.0, 30.0, -45.0, 1.0},
      {"over the south-west corner", -82.5, 24.0, 400.0, 200.0, -60.0, 1.0},
      {"grazing, near the ground", -75.0, 33.0, 40.0, 80.0, -4.0, 1.0},
      {"at k = 20", -72.0, 30.0, 500.0, 0.0, -70.0, 20.0},
      {"inside the volume", -72.0, 31.0, 6.0, 120.0, -8.0, 1.0},
  };
  int windowed = 0;
  for (const View& v : views) {
    INFO(v.name);
    const auto look =
        geo::LookAt::fromDegrees(v.lon, v.lat, v.rangeKm, v.headingDeg, v.pitchDeg).value();
    const geo::Camera camera = geo::Camera::fromLookAt(look, 128, 72, geo::radians(45.0), v.k);
    const volume::ViewNeed need{camera, whole.placement, v.k, 1.0};
    const volume::LevelChoice c = volume::chooseLevel(*d, tight, need).value();
    if (!c.window || c.level != 0) continue;  // a coarser level or the whole: not this test's
    ++windowed;
    INFO("window " << c.window->x0 << "+" << c.window->nx << " x " << c.window->y0 << "+"
                   << c.window->ny);
    const volume::LoadedVolume part = load(data::windowDataset(d, *c.window).value());
    const io::Image a = reference::render(camera, reference::sceneOf(whole, &tf), v.k);
    const io::Image b = reference::render(camera, reference::sceneOf(part, &tf), v.k);
    const io::Image background = reference::renderBackground(camera, reference::sceneOf(whole));
    const auto e = reference::compare(b, a, &background).value();
    INFO("covered " << e.coveredPixels << " px, max " << e.maxError);
    // Some of the volume is in view (else the test shows nothing)...
    CHECK(e.coveredPixels > 100);
    // ... and it is the same: both sample the same points by the same formulas in double; a
    // point's normalised coordinate differs by rounding (1e-15 of the extent) between the two
    // grids, which can move a channel across one byte's rounding and no more.
    CHECK(e.maxError <= 1.0);
  }
  // The close views were drawn over a window (else nothing above was compared).
  CHECK(windowed >= 4);
}
