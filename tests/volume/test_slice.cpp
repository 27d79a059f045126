// Horizontal slices (issue 20) against the CPU double-precision reference, in the comparison
// scene: the slice an opaque surface at R + H·k coloured by its own transfer function, the
// volume drawn down to it. Tolerance as the volume's hard cases: covered RMSE ≤ 1.0 (8-bit),
// no covered pixel off by more than 8. The depth merge with terrain and the volume is tested on
// known geometry in tests/scene/test_terrain_render.cpp.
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

// The comparison scene with the volume's own transfer function.
reference::ImageError compareWithReference(const volume::LoadedVolume& v, double k,
                                           const geo::LookAt& look) {
  return test::compareWithReference(v, k, look, v.transfer);
}

volume::LoadedVolume load(const std::string& spec, const std::string& variable, double height,
                          data::OpenOptions open = {}, bool aboveGround = false) {
  std::shared_ptr<const data::Dataset> d = data::openDataset(spec, open).value();
  volume::VolumeRequest r;
  r.variable = variable;
  r.time = spec == "synthetic:isabel" ? 24.0 : 0.0;
  volume::SliceRequest slice;
  slice.heightMeters = height;
  slice.aboveGround = aboveGround;
  // The colours over the step's whole range, the scenes these tolerances were set on (a slice's
  // default range is its own values' since session 22: steeper colours, so the same sampling
  // difference is more levels; tests/volume/test_transfer_defaults.cpp tests that range).
  r.transfer.defaultRange = volume::TransferRequest::Default::WholeRange;
  slice.transfer.defaultRange = volume::TransferRequest::Default::WholeRange;
  r.slice = slice;
  auto v = volume::loadVolume(d, r);
  REQUIRE(v.ok());
  REQUIRE(v->slice.has_value());
  return std::move(v.value());
}

}  // namespace

TEST_CASE("a slice against the reference: the storm at 5 km, the ECHAM5 grid at 5 km",
          "[volume][reference][slice]") {
  data::OpenOptions small;
  small.syntheticGrid = data::GridSize{100, 100, 40};
  const volume::LoadedVolume storm = load("synthetic:isabel", "QCLOUD", 5000.0, small);
  // The viewer's storm view, the volume above the slice and the slice's colours through it.
  const reference::ImageError e =
      compareWithReference(storm, 20.0, geo::LookAt::fromDegrees(-74.5, 30.5, 1200, -20, -50).value());
  INFO("storm: covered " << e.coveredPixels << " px, rmse " << e.rmseCovered << " max "
                         << e.maxCovered);
  REQUIRE(e.enoughCoverage());
  CHECK(e.rmseCovered <= 1.0);
  CHECK(e.maxCovered <= 8.0);
  // A global Gaussian grid with pressure levels: non-uniform latitude and height axes, the
  // slice across the antimeridian and to the closed poles.
  const volume::LoadedVolume echam =
      load("/usr/share/ncarg/data/nug/rectilinear_grid_3D.nc", "t", 5000.0);
  const reference::ImageError g =
      compareWithReference(echam, 5.0, geo::LookAt::fromDegrees(180, 60, 12000, 0, -70).value());
  INFO("ECHAM5: covered " << g.coveredPixels << " px, rmse " << g.rmseCovered << " max "
                          << g.maxCovered);
  REQUIRE(g.enoughCoverage());
  CHECK(g.rmseCovered <= 1.0);
  CHECK(g.maxCovered <= 8.0);
  WARN("slice: storm covered rmse " << e.rmseCovered << " max " << e.maxCovered
                                    << "; ECHAM5 covered rmse " << g.rmseCovered << " max "
                                    << g.maxCovered);
  CHECK(gl::debugErrorCount() == 0);
}

TEST_CASE("a slice above ground against the reference: over the Appalachians", "[volume][reference][slice]") {
  // 1 km above the synthetic terrain (a coastal plain and a 1.1 km ridge) at k = 20, seen
  // obliquely over the land with the storm's bands beyond: the GPU's mesh places each fragment,
  // which samples the exact surface at its longitude and latitude; the reference finds the
  // crossing of the ray with that surface by bisection. Tolerance as the slice's.
  data::OpenOptions small;
  small.syntheticGrid = data::GridSize{100, 100, 40};
  const volume::LoadedVolume storm = load("synthetic:isabel", "QCLOUD", 1000.0, small, true);
  REQUIRE(storm.slice->groundMeters != nullptr);
  const reference::ImageError e = compareWithReference(
      storm, 20.0, geo::LookAt::fromDegrees(-78.5, 34.5, 1300, 20, -45).value());
  INFO("above ground: covered " << e.coveredPixels << " px, rmse " << e.rmseCovered << " max "
                                << e.maxCovered);
  REQUIRE(e.enoughCoverage());
  CHECK(e.coveredFraction > 0.3);
  CHECK(e.rmseCovered <= 1.0);
  CHECK(e.maxCovered <= 8.0);
  WARN("slice above ground: storm covered rmse " << e.rmseCovered << " max " << e.maxCovered);
  // Data that does not say where its ground is: refused, naming the option.
  std::shared_ptr<const data::Dataset> echam =
      data::openDataset("/usr/share/ncarg/data/nug/rectilinear_grid_3D.nc").value();
  volume::VolumeRequest r;
  r.variable = "t";
  volume::SliceRequest agl;
  agl.heightMeters = 1000.0;
  agl.aboveGround = true;
  r.slice = agl;
  const auto refused = volume::loadVolume(echam, r);
  REQUIRE_FALSE(refused.ok());
  CHECK(refused.error().usage);
  CHECK(refused.error().message.find("--slice-agl 1000") != std::string::npos);
  CHECK(refused.error().message.find("ground") != std::string::npos);
}

TEST_CASE("a slice outside the data's heights is refused", "[volume][slice]") {
  std::shared_ptr<const data::Dataset> d =
      data::openDataset("synthetic:isabel", {data::GridSize{20, 20, 5}}).value();
  volume::VolumeRequest r;
  volume::SliceRequest slice;
  slice.heightMeters = 30000.0;
  r.slice = slice;
  const auto v = volume::loadVolume(d, r);
  REQUIRE_FALSE(v.ok());
  CHECK(v.error().usage);
  CHECK(v.error().message.find("--slice 30000") != std::string::npos);
}
