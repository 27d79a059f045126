// The bricked volume's CPU side (volume/bricks.hpp): the layout of bricks and page atlas, a
// brick's points against the whole level's, the bricks a view chooses, the page texels and the
// skipping masks against the whole grid's.
#include <catch2/catch.hpp>
#include <cmath>
#include <memory>

#include "atmoglobe/data/isabel.hpp"
#include "atmoglobe/data/levels.hpp"
#include "atmoglobe/volume/bounding_mesh.hpp"
#include "atmoglobe/volume/bricks.hpp"
#include "atmoglobe/volume/prepared_volume.hpp"
#include "atmoglobe/volume/volume_source.hpp"
#include "plane_dataset.hpp"
#include "rotated_dataset.hpp"

using namespace atmo;
using volume::BrickKey;
using volume::kPageCells;
using volume::kPagePoints;

namespace {

// The whole of @p level of @p d, prepared as one grid (what a brick must agree with).
volume::PreparedVolume wholeLevel(const data::Dataset& d, int level) {
  const data::Field fine = d.readStep("v", 0).value();
  const data::Field f = level == 0 ? fine : data::restrictField(fine, data::LevelGrid::of(d, level));
  return volume::PreparedVolume::prepare(f, "whole").value();
}

// Whether point (x, y, z) or one of its 26 neighbours is valid.
bool nearValid(const volume::PreparedVolume& v, std::size_t x, std::size_t y, std::size_t z) {
  for (std::size_t k = z == 0 ? 0 : z - 1; k <= std::min(z + 1, v.nz() - 1); ++k)
    for (std::size_t j = y == 0 ? 0 : y - 1; j <= std::min(y + 1, v.ny() - 1); ++j)
      for (std::size_t i = x == 0 ? 0 : x - 1; i <= std::min(x + 1, v.nx() - 1); ++i)
        if (v.validityAt(i, j, k) != 0.0f) return true;
  return false;
}

}  // namespace

TEST_CASE("a brick layout: 32 cells a brick at every level, the page atlas' rows",
          "[volume][bricks]") {
  // Isabel's grid: 499 cells → 16 bricks at level 0, 250 cells → 8 at level 1, …
  auto isabel = data::isabel::openSynthetic(data::GridSize{500, 500, 100});
  const volume::PageLayout l = volume::PageLayout::of(*isabel);
  REQUIRE(l.levels().size() == std::size_t(data::coarsestLevel(*isabel) + 1));
  CHECK(l.levels()[0].bricksX == 16);
  CHECK(l.levels()[1].bricksX == 8);
  CHECK(l.levels()[1].spacingX == Approx(499.0 / 250.0));
  CHECK(l.levels().back().bricksX == 1);
  // The level map's 16 rows, then each level's table.
  CHECK(l.levels()[0].tableRow == 16);
  CHECK(l.levels()[1].tableRow == 32);
  CHECK(l.tableWidth() == 16);
  std::size_t rows = 16;
  for (const auto& level : l.levels()) rows += level.bricksY;
  CHECK(l.tableHeight() == rows);
  CHECK(l.brickTexels() == kPagePoints * kPagePoints * 100);
  // A level-0 brick reads the level-1 brick under it only (its cells 0..32 are 0..16 there).
  const auto r = l.bricksUnder(0, 0, 1);
  CHECK(r.x0 == 0);
  CHECK(r.x1 == 0);
  // Brick 1 (cells 32..64) at level 1: cells 16.03..32.06, across the edge at 32.
  const auto r1 = l.bricksUnder(1, 1, 1);
  CHECK(r1.x0 == 0);
  CHECK(r1.x1 == 1);
}

TEST_CASE("a brick holds its level's own points, missing ones filled as in the whole grid",
          "[volume][bricks]") {
  // A hole across brick edges (columns 28..40, rows 60..70, the lowest 3 levels): the fill of
  // a missing point next to a valid one takes its neighbours across the brick's edge too.
  const test::PlaneDataset d(100, 90, 6, false, test::PlaneDataset::Hole{28, 40, 60, 70, 3});
  const volume::PageLayout layout = volume::PageLayout::of(d);
  for (int level : {0, 1}) {
    const volume::PreparedVolume whole = wholeLevel(d, level);
    auto levelData = data::levelDataset(
        std::shared_ptr<const data::Dataset>(std::shared_ptr<const data::Dataset>{}, &d), level, {});
    REQUIRE(levelData.ok());
    const auto& L = layout.levels()[std::size_t(level)];
    for (std::uint32_t by = 0; by < L.bricksY; ++by)
      for (std::uint32_t bx = 0; bx < L.bricksX; ++bx) {
        auto b = volume::readBrick(*levelData.value(), layout, "v", {0, level, bx, by});
        REQUIRE(b.ok());
        std::size_t differ = 0, invalidDiffer = 0;
        for (std::size_t k = 0; k < layout.nz(); ++k)
          for (std::size_t j = 0; j < kPagePoints; ++j)
            for (std::size_t i = 0; i < kPagePoints; ++i) {
              // Past the grid's last point the last point is repeated.
              const std::size_t x = std::min(bx * kPageCells + i, whole.nx() - 1);
              const std::size_t y = std::min(by * kPageCells + j, whole.ny() - 1);
              const std::size_t at = i + kPagePoints * (j + kPagePoints * k);
              const float valid = b->validity.empty() ? 1.0f : b->validity[at] / 255.0f;
              if (valid != whole.validityAt(x, y, k)) ++invalidDiffer;
              // Valid points, and missing ones next to a valid one (the filled values trilinear
              // filtering mixes in); the rest are never part of a valid sample.
              if (b->values[at] != whole.values()[x + whole.nx() * (y + whole.ny() * k)] &&
                  nearValid(whole, x, y, k))
                ++differ;
            }
        INFO("level " << level << " brick " << bx << "," << by);
        CHECK(differ == 0);
        CHECK(invalidDiffer == 0);
      }
  }
  // A brick with no valid value is all missing, not an error.
  const test::PlaneDataset holes(40, 40, 4, false, test::PlaneDataset::Hole{0, 39, 0, 39, 4});
  auto empty = volume::readBrick(holes, volume::PageLayout::of(holes), "v", {0, 0, 0, 0});
  REQUIRE(empty.ok());
  CHECK(std::all_of(empty->validity.begin(), empty->validity.end(), [](auto v) { return v == 0; }));
  // A key outside the layout is refused with its range.
  auto outside = volume::readBrick(holes, volume::PageLayout::of(holes), "v", {0, 0, 5, 0});
  REQUIRE_FALSE(outside.ok());
  CHECK_THAT(outside.error().message, Catch::Contains("outside level 0's 2x2 bricks"));
}

TEST_CASE("the bricks a view needs: fine near the camera, coarse far and out of view",
          "[volume][bricks]") {
  auto isabel = data::isabel::openSynthetic(data::GridSize{500, 500, 100});
  const volume::PageLayout layout = volume::PageLayout::of(*isabel);
  const volume::VolumePlacement placement = volume::placementFor(*isabel, std::nullopt, {});
  // Low over the storm's south-west corner looking north-east: the near corner fine.
  const auto look = geo::LookAt::fromDegrees(-80.0, 25.0, 60.0, 45.0, -20.0).value();
  const geo::Camera camera = geo::Camera::fromLookAt(look, 640, 360, geo::radians(45.0), 5.0);
  const volume::ViewNeed view{camera, placement, 5.0, 1.0, true};
  auto c = volume::choosePages(layout, *isabel, view, 100000);
  REQUIRE(c.ok());
  const auto& f = layout.levels()[0];
  int finest = 99, coarsest = -1;
  for (std::uint8_t l : c->levelOf) {
    finest = std::min<int>(finest, l);
    coarsest = std::max<int>(coarsest, l);
  }
  CHECK(finest == 0);                      // under the camera: the file's points
  CHECK(coarsest == layout.coarsest());    // behind it: out of view
  // The brick under the camera's target (−80°, 25°: cells 71, 36 of 499).
  CHECK(c->levelOf[2 + f.bricksX * 1] == 0);
  CHECK(c->levelOf[f.bricksX * f.bricksY - 1] >= 2);  // the north-east one, far
  CHECK(c->bricksWanted == c->bricks.size());
  CHECK(c->pixelError == 1.0);
  // Every brick that sampling reads is there, and the coarsest level whole.
  for (std::size_t i = 0; i < c->levelOf.size(); ++i) {
    const auto r = layout.bricksUnder(i % f.bricksX, i / f.bricksX, c->levelOf[i]);
    for (std::size_t y = r.y0; y <= r.y1; ++y)
      for (std::size_t x = r.x0; x <= r.x1; ++x)
        CHECK(std::binary_search(c->bricks.begin(), c->bricks.end(),
                                 BrickKey{0, c->levelOf[i], std::uint32_t(x), std::uint32_t(y)}));
  }
  // Fewer slots: the error rises until the bricks fit, never past what the pool holds.
  auto fewer = volume::choosePages(layout, *isabel, view, c->bricks.size() / 3);
  REQUIRE(fewer.ok());
  CHECK(fewer->bricks.size() <= c->bricks.size() / 3);
  CHECK(fewer->pixelError > 1.0);
  CHECK(fewer->bricksWanted == c->bricks.size());
  // Too few for even the coarsest level: refused, naming the data and the counts.
  const std::size_t least = volume::coarsestPages(layout).bricks.size();
  auto zero = volume::choosePages(layout, *isabel, view, least - 1);
  REQUIRE_FALSE(zero.ok());
  CHECK_THAT(zero.error().message, Catch::Contains("coarsest level needs"));
}

TEST_CASE("page texels: the level map, then each level's slots + 1, 0 where not resident",
          "[volume][bricks]") {
  const test::PlaneDataset d(100, 70, 4, false);
  const volume::PageLayout layout = volume::PageLayout::of(d);
  volume::PageChoice c = volume::coarsestPages(layout);
  c.levelOf[1] = 0;
  const auto texels = volume::pageTexels(layout, c, 0, [](const BrickKey& k) -> std::optional<std::size_t> {
    if (k.level == 0 && k.bx == 1 && k.by == 0) return 7;
    return std::nullopt;
  });
  const std::size_t w = layout.tableWidth();
  REQUIRE(texels.size() == w * layout.tableHeight() * 2);
  CHECK(texels[0] == layout.coarsest());
  CHECK(texels[2] == 0);  // level-0 brick 1 samples level 0
  CHECK(texels[(1 + w * layout.levels()[0].tableRow) * 2] == 8);  // slot 7, + 1
  CHECK(texels[(0 + w * layout.levels()[0].tableRow) * 2] == 0);
}

TEST_CASE("skipping masks of level-0 bricks are the whole grid's", "[volume][bricks]") {
  const test::PlaneDataset d(150, 110, 12, false, test::PlaneDataset::Hole{10, 60, 5, 50, 5});
  const volume::PageLayout layout = volume::PageLayout::of(d);
  std::vector<volume::Brick> bricks;
  volume::PageChoice c = volume::coarsestPages(layout);
  std::fill(c.levelOf.begin(), c.levelOf.end(), std::uint8_t(0));
  for (std::uint32_t by = 0; by < layout.levels()[0].bricksY; ++by)
    for (std::uint32_t bx = 0; bx < layout.levels()[0].bricksX; ++bx)
      bricks.push_back(volume::readBrick(d, layout, "v", {0, 0, bx, by}).value());
  // Each brick's sub-block bits for one range, looked up by key (what BrickPool keeps a slot).
  std::vector<std::vector<std::uint32_t>> bits;
  const auto masksOf = [&](double lo, double hi) {
    bits.clear();
    for (const auto& b : bricks) bits.push_back(volume::subBlockBits(b, layout.nz() - 1, {{lo, hi}}));
    return volume::pagedLayerMasks(layout, c, 0, [&](const BrickKey& k) -> const std::uint32_t* {
      for (std::size_t i = 0; i < bricks.size(); ++i)
        if (bricks[i].key == k) return bits[i].data();
      return nullptr;
    });
  };
  const volume::PreparedVolume whole = wholeLevel(d, 0);
  for (const auto& [lo, hi] : {std::pair{0.0, 1e9}, std::pair{20.0, 30.0}, std::pair{60.0, 61.0}}) {
    const auto paged = masksOf(lo, hi);
    const auto masks = whole.layerMasks(lo, hi);
    INFO("visible " << lo << ".." << hi);
    REQUIRE(volume::maskColumnsX(layout) == whole.bricksX());
    REQUIRE(volume::maskColumnsY(layout) == whole.bricksY());
    std::size_t extra = 0, missing = 0;
    for (std::size_t i = 0; i < masks.size(); ++i) {
      if (paged[i] & ~masks[i]) {
        ++extra;
        if (extra < 4) WARN("extra at column " << i << ": " << paged[i] << " vs " << masks[i]);
      }
      if (masks[i] & ~paged[i]) {
        ++missing;
        if (missing < 4) WARN("missing at column " << i << ": " << paged[i] << " vs " << masks[i]);
      }
    }
    CHECK(extra == 0);
    CHECK(missing == 0);
  }
  // At a coarser level the masks hold every column the whole grid's do (conservative).
  std::fill(c.levelOf.begin(), c.levelOf.end(), std::uint8_t(1));
  bricks.clear();
  auto level1 = data::levelDataset(
      std::shared_ptr<const data::Dataset>(std::shared_ptr<const data::Dataset>{}, &d), 1, {});
  for (std::uint32_t by = 0; by < layout.levels()[1].bricksY; ++by)
    for (std::uint32_t bx = 0; bx < layout.levels()[1].bricksX; ++bx)
      bricks.push_back(volume::readBrick(*level1.value(), layout, "v", {0, 1, bx, by}).value());
  const auto paged = masksOf(20.0, 30.0);
  const auto masks = whole.layerMasks(20.0, 30.0);
  std::size_t missed = 0, set = 0;
  for (std::size_t i = 0; i < masks.size(); ++i) {
    missed += std::size_t(std::popcount(masks[i] & ~paged[i]));
    set += std::size_t(std::popcount(masks[i]));
  }
  CHECK(set > 0);
  CHECK(missed == 0);
}

TEST_CASE("a rotated grid's bricks are chosen in its own axes: a turned camera chooses the "
          "plain grid's bricks",
          "[volume][bricks][rotated]") {
  // The same lattice twice: about the real North Pole (centred on 0° E, 0° N) and about
  // CORDEX EUR-11's pole (centred on 18° E, 50.75° N); a camera low over the first's south-west
  // corner, and that camera turned with the grid. The views are one view in the grid's axes:
  // the same bricks at the same levels (a choice is made from distances, which the turn keeps).
  const test::RotatedStorm plain(321, 257, 10, false), rotated(321, 257, 10, true);
  const volume::PageLayout layout = volume::PageLayout::of(plain);
  REQUIRE(layout.levels()[0].bricksX >= 10);
  const volume::VolumePlacement pp = volume::placementFor(plain, std::nullopt, {});
  const volume::VolumePlacement rp = volume::placementFor(rotated, std::nullopt, {});
  REQUIRE_FALSE(rp.rotation.isIdentity());
  const geo::Camera a = geo::Camera::fromLookAt(
      geo::LookAt::fromDegrees(-7.0, -5.0, 1500.0, 45.0, -25.0).value(), 160, 90,
      geo::radians(45.0), 5.0);
  const geo::GridRotation& turn = rp.rotation;
  const geo::Camera b = geo::Camera::fromPose(turn.earthOf(a.positionMeters()), turn.earthOf(a.forward()),
                                              turn.earthOf(a.up()), 160, 90, a.verticalFovRadians());
  const auto ca = volume::choosePages(layout, plain, {a, pp, 5.0, 1.0, true}, 100000);
  const auto cb = volume::choosePages(layout, rotated, {b, rp, 5.0, 1.0, true}, 100000);
  REQUIRE(ca.ok());
  REQUIRE(cb.ok());
  CHECK(ca->levelOf == cb->levelOf);
  CHECK(ca->bricks == cb->bricks);
  int fine = 0, coarse = 0;
  for (std::uint8_t l : ca->levelOf) (l == 0 ? fine : coarse) += 1;
  CHECK(fine > 0);    // the near corner at the file's points
  CHECK(coarse > 0);  // the far side coarser
  // The same camera not turned looks at the plain grid's place, off the rotated grid: it sees
  // none of it (only the coarsest level, always resident).
  const auto off = volume::choosePages(layout, rotated, {a, rp, 5.0, 1.0, true}, 100000);
  REQUIRE(off.ok());
  for (std::uint8_t l : off->levelOf) CHECK(l == layout.coarsest());
}
