// WRF files drawn by the ray caster against the CPU double-precision reference (issue 18's hard
// cases): a Lambert conformal domain on the Tibetan Plateau at k = 20, oblique; rays grazing the
// terrain-following bottom; a moving nest between two steps. Both files are sampled as the model
// wrote them: the Lambert lattice, and every column's own levels (the reference's column search,
// engine/reference/src/reference_renderer.cpp), the data ending at each column's first level.
// Tolerance over the pixels the data covers, 8-bit: RMSE ≤ 1.0, the bar of every hard case
// (tests/volume/test_hard_cases.cpp), the 99th percentile ≤ 6 (measured 1, 1 and 4, the last on
// the moving nest's edges, below), and no pixel off by more than 12 instead of the hard cases'
// 8, for a measured reason: a moving nest's edges, where the time blend weighs each step by its
// validity there, a rational function inside a cell that the ray caster's segments take as
// linear between their ends (7 at a few of 3 300 pixels, against 1 between whole steps of the same
// file). The reference steps 1/32 of a voxel, not its default 1/8: rays grazing the columns'
// bottom, which tilts with the terrain by k, cross it in slivers its 1/8 misses (13 at a
// silhouette pixel of the grazing view, where 1/32 measures 5; the ray caster stops on the
// column's first level itself). Measured on llvmpipe: RMSE 0.17, 0.35 and 0.75, max 1, 5 and 7.
#include <catch2/catch.hpp>

#include "atmoglobe/data/dataset.hpp"
#include "atmoglobe/volume/volume_source.hpp"
#include "comparison_scene.hpp"
#include "headless.hpp"

using namespace atmo;

namespace {

const std::string kWrf = ATMO_WRF_DIR;

volume::LoadedVolume load(const std::string& file, const std::string& variable, double time) {
  std::shared_ptr<const data::Dataset> d = data::openDataset(kWrf + "/" + file).value();
  volume::VolumeRequest r;
  r.variable = variable;
  r.time = time;
  auto v = volume::loadVolume(d, r);
  INFO((v ? std::string() : v.error().message));
  REQUIRE(v.ok());
  return std::move(v.value());
}

// The hard cases' transfer function (tests/volume/test_hard_cases.cpp): opacity up to 0.25 per
// voxel length over viridis, so geometry and sampling errors show instead of fading into haze.
volume::TransferFunction visible(const volume::LoadedVolume& v) {
  return test::hardCaseTransfer(v.steps.current->validMin(), v.steps.current->validMax());
}

void check(const std::string& name, const volume::LoadedVolume& v, double k,
           const geo::LookAt& look) {
  const reference::ImageError e =
      test::compareWithReference(v, k, look, visible(v), 160, 120, 1.0 / 32.0);
  INFO(name << ": covered " << e.coveredPixels << " px, rmse " << e.rmseCovered << " max "
            << e.maxCovered);
  REQUIRE(e.enoughCoverage());
  CHECK(e.coveredPixels >= 800);
  CHECK(e.rmseCovered <= 1.0);
  CHECK(e.p99Covered <= 6.0);
  CHECK(e.maxCovered <= 12.0);
  WARN("WRF " << name << ": covered " << e.coveredPixels << " px, rmse " << e.rmseCovered
              << " p99 " << e.p99Covered << " max " << e.maxCovered);
}

}  // namespace

TEST_CASE("WRF hard cases against the reference: Lambert at k = 20, the terrain-following "
          "bottom, a moving nest between steps",
          "[volume][reference][wrf]") {
  // The Lambert domain (85.6..88.4°E, 29..31°N): water vapour at k = 20 seen obliquely.
  const auto lambert = load("lambert_d01_cropped.nc", "QVAPOR", 0.0);
  check("Lambert k = 20 oblique", lambert, 20.0,
        geo::LookAt::fromDegrees(87.0, 30.0, 1000, 15, -40).value());
  // Grazing the bottom: from just above the plateau's lowest level (4.5 km, × 20), looking
  // across the domain nearly level, where the terrain-following columns start at different
  // heights (each column's data ends at its own first level).
  check("Lambert grazing the bottom", lambert, 20.0,
        geo::LookAt::fromDegrees(87.0, 29.9, 260, 0, -8).value());
  // The Katrina nest between steps 1 and 2 (it moved): wind speed at k = 20, the whole union in
  // view, with the edges where only one of the steps has data.
  const auto katrina = load("katrina_mercator_d02.nc", "wspd", 1.5);
  check("Katrina moving nest at step 1.5", katrina, 20.0,
        geo::LookAt::fromDegrees(-90.0, 22.5, 1000, 10, -50).value());
}
