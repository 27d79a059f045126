// Vertical curtains (issue 20) against the CPU double-precision reference, in the comparison
// scene: the curtain an opaque surface along great-circle segments from the bottom to the top
// of the data at R + h·k, the volume drawn in front of it. The reference meets each segment's
// plane exactly; the GPU draws a mesh in those planes and samples per pixel. Tolerance as the
// slices' and the volume's hard cases: covered RMSE ≤ 1.0 (8-bit), no covered pixel off by more
// than 8 (a pixel on the curtain's edge may fall on either side of it). The depth merge with
// terrain and the volume is tested on known geometry in tests/scene/test_terrain_render.cpp.
#include <catch2/catch.hpp>
#include <memory>
#include <string>

#include "atmoglobe/data/isabel.hpp"
#include "atmoglobe/gl/debug.hpp"
#include "atmoglobe/reference/reference_renderer.hpp"
#include "atmoglobe/scene/renderer.hpp"
#include "atmoglobe/volume/volume_source.hpp"
#include "headless.hpp"
#include "comparison_scene.hpp"
#include "scene_renderer.hpp"

using namespace atmo;

namespace {

// The comparison scene with the volume, or without it (a transfer function that shows
// nothing, so the curtain stands alone).
reference::ImageError compareWithReference(const volume::LoadedVolume& v, double k,
                                           const geo::LookAt& look, bool withVolume) {
  static const volume::TransferFunction clear = volume::TransferFunction::fromStops(
      {{0.0, 1.0, 1.0, 1.0}, {1.0, 1.0, 1.0, 1.0}}, {{0.0, 0.0}, {1.0, 0.0}}, 0.0, 1.0);
  return test::compareWithReference(v, k, look, withVolume ? v.transfer : clear);
}

volume::LoadedVolume load(const std::string& spec, const std::string& variable,
                          const std::string& path, data::OpenOptions open = {}) {
  std::shared_ptr<const data::Dataset> d = data::openDataset(spec, open).value();
  volume::VolumeRequest r;
  r.variable = variable;
  r.time = spec == "synthetic:isabel" ? 24.0 : 0.0;
  volume::SectionRequest section;
  section.points = volume::parseSectionPoints("--section", path).value();
  r.section = section;
  auto v = volume::loadVolume(d, r);
  REQUIRE(v.ok());
  REQUIRE(v->section.has_value());
  return std::move(v.value());
}

}  // namespace

TEST_CASE("a curtain against the reference: through the storm's eye, across the antimeridian "
          "to the pole",
          "[volume][reference][section]") {
  data::OpenOptions small;
  small.syntheticGrid = data::GridSize{100, 100, 40};
  // Through the eye at hour 25 (−74.43, 32.33) with a corner in it, seen obliquely from the
  // south-east at k = 15: alone, and behind the volume.
  const volume::LoadedVolume storm =
      load("synthetic:isabel", "QCLOUD", "-79,30.5;-74.43,32.33;-70,35.5", small);
  const auto look = geo::LookAt::fromDegrees(-72.5, 29.0, 900, -25, -30).value();
  for (const bool withVolume : {false, true}) {
    const reference::ImageError e = compareWithReference(storm, 15.0, look, withVolume);
    INFO("storm, volume " << withVolume << ": covered " << e.coveredPixels << " px, rmse "
                          << e.rmseCovered << " max " << e.maxCovered);
    REQUIRE(e.enoughCoverage());
    CHECK(e.coveredPixels >= 1000);
    CHECK(e.rmseCovered <= 1.0);
    CHECK(e.maxCovered <= 8.0);
    WARN("curtain: storm (volume " << withVolume << ") covered rmse " << e.rmseCovered << " max "
                                   << e.maxCovered);
  }
  // A global Gaussian grid with pressure levels (non-uniform latitude and height axes), the
  // path across the antimeridian and over the closed pole at k = 50.
  const volume::LoadedVolume echam = load("/usr/share/ncarg/data/nug/rectilinear_grid_3D.nc", "t",
                                          "150,60;-170,75;-100,88", {});
  const reference::ImageError g =
      compareWithReference(echam, 50.0, geo::LookAt::fromDegrees(-170, 55, 5000, 0, -45).value(), false);
  INFO("ECHAM5: covered " << g.coveredPixels << " px, rmse " << g.rmseCovered << " max "
                          << g.maxCovered);
  REQUIRE(g.enoughCoverage());
  CHECK(g.coveredPixels >= 1000);
  CHECK(g.rmseCovered <= 1.0);
  CHECK(g.maxCovered <= 8.0);
  WARN("curtain: ECHAM5 covered rmse " << g.rmseCovered << " max " << g.maxCovered);
  CHECK(gl::debugErrorCount() == 0);
}

TEST_CASE("a section whose path misses the data is refused", "[volume][section]") {
  std::shared_ptr<const data::Dataset> d =
      data::openDataset("synthetic:isabel", {data::GridSize{20, 20, 5}}).value();
  volume::VolumeRequest r;
  volume::SectionRequest section;
  section.points = volume::parseSectionPoints("--section", "10,10;12,11").value();
  r.section = section;
  const auto v = volume::loadVolume(d, r);
  REQUIRE_FALSE(v.ok());
  CHECK(v.error().usage);
  CHECK(v.error().message.find("does not cross the data's extent") != std::string::npos);
}
