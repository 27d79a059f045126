// Which level of detail a volume is drawn at (volume/level_choice.hpp): what fits, what a
// view needs, and a refusal before anything is read. No data is read here: the synthetic
// storm opens without generating a step.
#include <catch2/catch.hpp>

#include <chrono>

#include "atmoglobe/data/dataset.hpp"
#include "atmoglobe/data/levels.hpp"
#include "atmoglobe/geo/camera.hpp"
#include "atmoglobe/geo/earth.hpp"
#include "atmoglobe/volume/level_choice.hpp"
#include "atmoglobe/volume/volume_source.hpp"

using namespace atmo;
using namespace atmo::volume;

namespace {

std::shared_ptr<const data::Dataset> storm(std::size_t nx, std::size_t ny, std::size_t nz) {
  data::OpenOptions open;
  open.syntheticGrid = data::GridSize{nx, ny, nz};
  return std::shared_ptr<const data::Dataset>(data::openDataset("synthetic:isabel", open).value());
}

// Axes only: a grid of any size that is never read (reading fails, and would be seen).
class AxesOnly final : public data::Dataset {
 public:
  AxesOnly(std::size_t nx, std::size_t ny, std::size_t nz) {
    source_ = "axes-only";
    for (std::size_t i = 0; i < nx; ++i)
      lon_.values.push_back(-1.0 + 0.5 * double(i) / double(nx - 1));
    for (std::size_t j = 0; j < ny; ++j)
      lat_.values.push_back(0.2 + 0.4 * double(j) / double(ny - 1));
    for (std::size_t k = 0; k < nz; ++k) vertical_.values.push_back(200.0 * double(k));
    for (data::Axis* a : {&lon_, &lat_, &vertical_}) a->classify();
    time_.values = {0.0};
    variables_ = {{"v", "", "", {}, 0.0, 1.0, "", ""}};
  }
  Result<data::Field> readStep(const std::string&, std::size_t) const override {
    return makeError("axes-only: read");
  }
};

ViewNeed viewFrom(const data::Dataset& d, double rangeKm, double pitchDeg = -90.0) {
  const geo::GeoExtent& e = d.extent();
  const auto look =
      geo::LookAt::fromDegrees(geo::degrees(e.centerLongitudeRadians()),
                               geo::degrees(e.centerLatitudeRadians()), rangeKm, 0.0, pitchDeg)
          .value();
  return {geo::Camera::fromLookAt(look, 320, 180), placementFor(d), 1.0, 1.0};
}

}  // namespace

TEST_CASE("a grid that fits whole is drawn at level 0 from any distance", "[volume][levels]") {
  const auto d = storm(100, 100, 40);
  const LevelLimits roomy{std::size_t(1) << 30, 2048, 1e9};
  for (const double rangeKm : {50.0, 3000.0, 40000.0}) {
    const LevelChoice c = chooseLevel(*d, roomy, viewFrom(*d, rangeKm)).value();
    INFO(rangeKm << " km");
    CHECK(c.level == 0);
    CHECK(c.finestFitting == 0);
    CHECK_FALSE(c.window);  // drawn whole, as it always was
  }
}

TEST_CASE(
    "a grid too large is drawn at the finest level that fits, coarser where the view "
    "cannot show more",
    "[volume][levels]") {
  const auto d = storm(100, 100, 40);  // 400 000 points
  // 110 000 points: level 1 (51×51×40 = 104 040) fits, level 0 does not.
  const LevelLimits tight{110000, 2048, 1e6};
  const LevelChoice none = chooseLevel(*d, tight).value();
  CHECK(none.level == 1);
  CHECK(none.wanted == -1);
  // Close: the view wants the file's level, and gets it over the part in view (a few columns
  // of the 100×100 straight below a camera 300 km up, well within the limit).
  const LevelChoice close = chooseLevel(*d, tight, viewFrom(*d, 300.0)).value();
  CHECK(close.wanted == 0);
  CHECK(close.level == 0);
  REQUIRE(close.window);
  CHECK(close.window->columns() * 40 <= tight.mostPoints);
  CHECK(close.window->nx < 100);
  CHECK(close.window->ny < 100);
  // Where a window may not be drawn (an extent override): the finest whole level that fits.
  ViewNeed moved = viewFrom(*d, 300.0);
  moved.window = false;
  const LevelChoice whole = chooseLevel(*d, tight, moved).value();
  CHECK(whole.level == 1);
  CHECK_FALSE(whole.window);
  CHECK(whole.voxelPixels > 1.0);  // said: the drawn level is coarser than the view's error
  // A part in view too large for the limit: a coarser level over its part, or whole.
  const LevelLimits tighter{20000, 2048, 1e6};
  const LevelChoice coarser = chooseLevel(*d, tighter, viewFrom(*d, 1500.0, -60.0)).value();
  CHECK(coarser.level >= 1);
  if (coarser.window) CHECK(coarser.window->columns() * 40 <= tighter.mostPoints);
  // Far: the coarsest level whose voxel is within 1 px, and the next coarser is not.
  const ViewNeed far = viewFrom(*d, 30000.0);
  const LevelChoice c = chooseLevel(*d, tight, far).value();
  INFO("level " << c.level << ", " << c.voxelPixels << " px at " << c.nearestMeters << " m");
  CHECK(c.level >= 2);
  CHECK(c.level == c.wanted);
  CHECK(c.voxelPixels <= 1.0);
  const auto nearest = nearestVisiblePoint(far.camera, far.placement, 1.0).value();
  CHECK(voxelPixels(data::LevelGrid::of(*d, c.level + 1), far.placement, far.camera, 1.0, nearest) >
        1.0);
  // The nearest point straight below the camera: the range less the top's 19.8 km, 2 % at most
  // nearer (the rays' step) and never farther.
  CHECK(nearest.meters <= 30000e3 - 19800.0 + 1.0);
  CHECK(nearest.meters >= (30000e3 - 19800.0) / 1.02);
  // A larger error asked for never gives a finer level.
  ViewNeed loose = far;
  loose.pixelError = 4.0;
  CHECK(chooseLevel(*d, tight, loose).value().level >= c.level);
}

TEST_CASE(
    "a view that sees none of the volume wants its coarsest level, a camera inside it "
    "the file's",
    "[volume][levels]") {
  const auto d = storm(100, 100, 40);
  const LevelLimits tight{110000, 2048, 1e6};
  // Looking at the horizon away from the data, from the far side of the Earth.
  const auto away = geo::LookAt::fromDegrees(100.0, -30.0, 2000.0, 0.0, -90.0).value();
  ViewNeed elsewhere = viewFrom(*d, 1000.0);
  elsewhere.camera = geo::Camera::fromLookAt(away, 320, 180);
  CHECK_FALSE(nearestVisiblePoint(elsewhere.camera, elsewhere.placement, 1.0));
  const LevelChoice c = chooseLevel(*d, tight, elsewhere).value();
  CHECK(c.wanted == data::coarsestLevel(*d));
  // A camera 5 km up inside the storm's box.
  const ViewNeed inside = viewFrom(*d, 5.0, -10.0);
  const auto at = nearestVisiblePoint(inside.camera, inside.placement, 1.0);
  REQUIRE(at);
  CHECK(at->meters == 0.0);
  CHECK(chooseLevel(*d, tight, inside).value().wanted == 0);
}

TEST_CASE("a budget too small for even the coarsest level is refused before anything is read",
          "[volume][levels]") {
  const auto d = std::make_shared<AxesOnly>(4000, 4000, 100);  // 6.4 GB a step as float
  const auto start = std::chrono::steady_clock::now();
  const auto r = chooseLevel(*d, LevelLimits{4, 2048, 48.0});
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  REQUIRE_FALSE(r.ok());
  CHECK(r.error().message.find("axes-only: even its coarsest level") != std::string::npos);
  CHECK(r.error().message.find("--memory-budget") != std::string::npos);
  // (Not a timing test: a second is a thousand times what the choice takes; reading the step
  // would take a minute.)
  CHECK(seconds < 1.0);
  // The limits from a budget: a quarter kept for the rest of the process.
  const LevelLimits l = LevelLimits::of(1'500'000'000, kViewerBytesPerPoint);
  CHECK(l.mostPoints == std::size_t(1'500'000'000ull * 3 / 4 / 32));
  CHECK(l.mostAxisPoints == kPortableTextureSize);
  // 5000 columns exceed every GL's texture: level 1 (2501) does too, level 2 (1251) fits.
  const LevelLimits roomy{std::size_t(1) << 40, 2048, 1e12};
  CHECK(chooseLevel(AxesOnly(5000, 100, 10), roomy).value().level == 2);
  CHECK(chooseLevel(*d, roomy).value().level == 1);  // 4000: 2001 at level 1
}

TEST_CASE("a box of the file's indices at a level: the points its cells touch, around the seam",
          "[volume][levels][window]") {
  data::LevelGrid g{data::LevelAxis::of(100, true, 0), data::LevelAxis::of(50, false, 0),
                    data::LevelAxis::of(10, false, 0), 0};
  // Columns 95 .. 105 of a wrapping 100: 94 .. 106 with one more each side, over the seam.
  const auto w = windowAtLevel(VisibleBox{95.0, 105.0, 10.2, 20.7}, g).value();
  CHECK(w.x0 == 94);
  CHECK(w.nx == 13);
  CHECK(w.y0 == 9);
  CHECK(w.ny == 14);  // 9 .. 22: floor(10.2) − 1 to ceil(20.7) + 1
  // At level 1 (spacing 2): the level's points 46 .. 54 (47.5 .. 52.5 widened), across 50's seam.
  data::LevelGrid g1{data::LevelAxis::of(100, true, 1), data::LevelAxis::of(50, false, 1),
                     data::LevelAxis::of(10, false, 0), 1};
  const auto w1 = windowAtLevel(VisibleBox{95.0, 105.0, 10.2, 20.7}, g1).value();
  CHECK(w1.x0 == 46);
  CHECK(w1.nx == 9);
  // Clamped at the edges of a grid that does not wrap; the whole grid is no window.
  const auto edge = windowAtLevel(VisibleBox{-3.0, 4.0, 40.0, 60.0}, g).value();
  CHECK(edge.y0 == 39);
  CHECK(edge.ny == 11);  // 39 .. 49
  CHECK_FALSE(windowAtLevel(VisibleBox{-10.0, 200.0, -5.0, 70.0}, g));
  // A box around more than the whole wrapping axis is all of it.
  const auto around = windowAtLevel(VisibleBox{10.0, 109.5, 5.0, 6.0}, g).value();
  CHECK(around.x0 == 0);
  CHECK(around.nx == 100);
}

TEST_CASE("several views (a path's frames): the finest level any wants, over what any sees",
          "[volume][levels][window]") {
  const auto d = storm(100, 100, 40);
  const LevelLimits tight{110000, 2048, 1e6};
  const auto at = [&](double lon, double lat, double rangeKm) {
    ViewNeed v = viewFrom(*d, rangeKm);
    v.camera = geo::Camera::fromLookAt(
        geo::LookAt::fromDegrees(lon, lat, rangeKm, 0.0, -90.0).value(), 320, 180);
    return v;
  };
  const ViewNeed west = at(-78.0, 30.0, 300.0), east = at(-70.0, 31.0, 300.0);
  const LevelChoice a = chooseLevel(*d, tight, west).value();
  const LevelChoice b = chooseLevel(*d, tight, east).value();
  const LevelChoice both = chooseLevel(*d, tight, std::vector<ViewNeed>{west, east}).value();
  REQUIRE(a.window);
  REQUIRE(b.window);
  REQUIRE(both.window);
  CHECK(both.level == 0);
  // The path's part holds each frame's.
  CHECK(both.window->x0 <= std::min(a.window->x0, b.window->x0));
  CHECK(both.window->x0 + both.window->nx >=
        std::max(a.window->x0 + a.window->nx, b.window->x0 + b.window->nx));
  CHECK(both.window->y0 <= std::min(a.window->y0, b.window->y0));
  // A far frame wants a coarse level, a close one the file's: the path gets the finest.
  const LevelChoice mixed =
      chooseLevel(*d, tight, std::vector<ViewNeed>{viewFrom(*d, 30000.0), west}).value();
  CHECK(mixed.wanted == 0);
  // Seen whole from afar, the part in view is all of it: the finest whole level, no window.
  CHECK(mixed.level == 1);
  CHECK_FALSE(mixed.window);
}
