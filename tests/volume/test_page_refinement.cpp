// Choosing a brick's level by the transfer function's detail over its values as well as by its
// cells' size (volume/page_refinement.hpp): the detail a function shows over value ranges, and
// the refinement it drives within a pool's slots.
#include <catch2/catch.hpp>

#include <algorithm>
#include <array>
#include <map>

#include "atmoglobe/data/isabel.hpp"
#include "atmoglobe/volume/page_refinement.hpp"
#include "atmoglobe/volume/volume_source.hpp"

using namespace atmo;
using volume::BrickKey;

namespace {

// White, transparent below 0.4, opaque above 0.6, a linear ramp between; over [0, 1].
volume::TransferFunction ramp() {
  return volume::TransferFunction::fromStops({{0.0, 1, 1, 1}, {1.0, 1, 1, 1}},
                                             {{0.0, 0.0}, {0.4, 0.0}, {0.6, 1.0}, {1.0, 1.0}}, 0.0, 1.0);
}

}  // namespace

TEST_CASE("a transfer function's detail over value ranges, in 8-bit units", "[volume][bricks]") {
  const volume::TransferDetail d(ramp());
  // One table entry of the ramp is 255 / (0.2 · 255) = 5 units of opacity: the ranges read
  // the entries either side of their ends, so a range's detail is within two entries (10).
  CHECK(d.over(0.0, 0.3) == 0.0);               // transparent all over
  CHECK(d.over(0.7, 0.95) == Approx(0.0).margin(1e-3));  // opaque white all over: flat
  CHECK(d.over(0.45, 0.55) == Approx(127.5).margin(10.0));
  CHECK(d.over(0.3, 0.7) == Approx(255.0));
  CHECK(d.over(0.9, 1.5) == Approx(255.0));     // past the range: transparent
  CHECK(d.over(-1.0, 0.1) == 0.0);
  CHECK(d.over(0.5, 0.4) == 0.0);               // an empty range
  // An isosurface's value inside a range is all the detail there is.
  volume::IsoSettings iso;
  iso.surfaces = volume::parseIsoList("0.8").value();
  const volume::TransferDetail withIso(ramp(), iso);
  CHECK(withIso.over(0.75, 0.85) == 255.0);
  CHECK(withIso.over(0.85, 0.95) == Approx(0.0).margin(1e-3));
  CHECK(volume::TransferDetail().over(0.0, 1.0) == 0.0);  // no function: nothing shown
}

TEST_CASE("bricks refined where their values show detail, within the slots, a level at a time",
          "[volume][bricks]") {
  auto isabel = data::isabel::openSynthetic(data::GridSize{500, 500, 100});
  const volume::PageLayout layout = volume::PageLayout::of(*isabel);
  const volume::VolumePlacement placement = volume::placementFor(*isabel, std::nullopt, {});
  const auto& f = layout.levels()[0];
  // Far over the storm: the pixel rule takes coarse levels everywhere in view.
  const auto look = geo::LookAt::fromDegrees(-70.0, 30.0, 3000.0, 0.0, -90.0).value();
  const geo::Camera camera = geo::Camera::fromLookAt(look, 160, 120, geo::radians(45.0), 5.0);
  const volume::ViewNeed view{camera, placement, 5.0, 1.0, true};
  const volume::PageChoice rule = volume::choosePages(layout, *isabel, view, 100000).value();
  const int ruleLevel = *std::min_element(rule.levelOf.begin(), rule.levelOf.end());
  REQUIRE(ruleLevel >= 2);
  // Detail in the west half of the grid (its bricks' sub-blocks at every level), none east.
  const auto west = [&](const BrickKey& k) {
    const auto& l = layout.levels()[std::size_t(k.level)];
    return (double(k.bx) + 0.5) * volume::kPageCells * l.spacingX < 0.5 * double(f.cellsX);
  };
  const std::array<float, volume::kPageSubBlocks * volume::kPageSubBlocks> lots = [] {
    std::array<float, volume::kPageSubBlocks * volume::kPageSubBlocks> a{};
    a.fill(100.0f);
    return a;
  }();
  const std::array<float, volume::kPageSubBlocks * volume::kPageSubBlocks> none{};
  const auto everywhere = [&](const BrickKey& k) { return west(k) ? lots.data() : none.data(); };
  const volume::Refinement r = volume::refinePages(layout, *isabel, view, rule, everywhere, 100000);
  std::size_t westFiner = 0, eastFiner = 0;
  for (std::size_t i = 0; i < rule.levelOf.size(); ++i) {
    const int was = rule.levelOf[i], now = r.choice.levelOf[i];
    CHECK(now <= was);
    CHECK(now >= std::max(0, was - volume::kMostLevelsFiner));  // at most three levels finer
    const bool wholeWest = (i % f.bricksX + 1) * volume::kPageCells <= f.cellsX / 2;
    const bool wholeEast = (i % f.bricksX) * volume::kPageCells >= f.cellsX / 2 + volume::kPageCells;
    if (now < was) (wholeEast ? eastFiner : westFiner) += 1;
    if (wholeWest && was < layout.coarsest()) CHECK(now == std::max(0, was - volume::kMostLevelsFiner));
  }
  CHECK(westFiner > 0);
  CHECK(eastFiner == 0);  // flat where nothing shows: the pixel rule's level
  CHECK(r.refined == westFiner);
  CHECK(r.heldBack == 0);
  CHECK(r.choice.bricks.size() > rule.bricks.size());
  // Every brick that sampling reads at the refined levels is in the choice.
  for (std::size_t i = 0; i < r.choice.levelOf.size(); ++i) {
    const auto b = layout.bricksUnder(i % f.bricksX, i / f.bricksX, r.choice.levelOf[i]);
    for (std::size_t y = b.y0; y <= b.y1; ++y)
      for (std::size_t x = b.x0; x <= b.x1; ++x)
        CHECK(std::binary_search(r.choice.bricks.begin(), r.choice.bricks.end(),
                                 BrickKey{0, r.choice.levelOf[i], std::uint32_t(x), std::uint32_t(y)}));
  }
  // Only what is resident says: with only the pixel rule's bricks known, one level finer.
  std::map<BrickKey, bool> known;
  for (const BrickKey& k : rule.bricks) known[k] = true;
  const auto residentOnly = [&](const BrickKey& k) -> const float* {
    return known.count(k) ? everywhere(k) : nullptr;
  };
  const volume::Refinement once = volume::refinePages(layout, *isabel, view, rule, residentOnly, 100000);
  for (std::size_t i = 0; i < rule.levelOf.size(); ++i)
    CHECK(once.choice.levelOf[i] >= std::max(0, rule.levelOf[i] - 1));
  CHECK(once.refined > 0);
  // Slots for a few more bricks than the rule's: never past them, the rest held back.
  const std::size_t slots = rule.bricks.size() + 6;
  const volume::Refinement few = volume::refinePages(layout, *isabel, view, rule, everywhere, slots);
  CHECK(few.choice.bricks.size() <= slots);
  CHECK(few.heldBack > 0);
  CHECK(few.refined < r.refined);
}
