// Terrain-following levels sampled in their columns (data::Dataset::columnLevels()) drawn by
// the ray caster against the CPU double-precision reference: a fog layer 150 m above the ground
// over a 3 km ridge (tests/support/ridge_dataset.hpp), at k = 1 and k = 20. The ray caster finds
// a point's level in its column by a bisection on the heights in float and stops on the levels
// it crosses by regula falsi (shaders/common_volume.glsl, shaders/raycast/steps.glsl); the
// reference searches the same bilinear heights in double
// (engine/reference/src/reference_renderer.cpp). The bar of the hard cases
// (tests/volume/test_hard_cases.cpp): over the pixels the data covers, 8-bit, RMSE ≤ 0.5, no
// pixel off by more than 8. The reference steps 1/16 of a voxel, not its default 1/8: the
// layer's levels tilt with the ridge (by k, drawn), and a ray crosses a thin layer's sliver in
// less than 1/8 of the untilted voxel (tests/volume/test_wrf_render.cpp). Measured on llvmpipe:
// RMSE 0.30 at k = 1 and 0.41 at k = 20, max 1 and 3 (0.26 and 0.32 against a 1/32 reference).
#include <catch2/catch.hpp>

#include "atmoglobe/volume/isosurface.hpp"
#include "atmoglobe/volume/volume_source.hpp"
#include "comparison_scene.hpp"
#include "global_columns.hpp"
#include "headless.hpp"
#include "ridge_dataset.hpp"

using namespace atmo;

namespace {

volume::LoadedVolume load(bool fixedHeights, const std::optional<volume::SliceRequest>& slice = {},
                          const std::optional<volume::SectionRequest>& section = {}) {
  std::shared_ptr<const data::Dataset> d = std::make_shared<test::RidgeColumns>(fixedHeights);
  volume::VolumeRequest r;
  r.variable = "fog";
  r.slice = slice;
  r.section = section;
  auto v = volume::loadVolume(d, r);
  INFO((v ? std::string() : v.error().message));
  REQUIRE(v.ok());
  REQUIRE(v->placement.columns == !fixedHeights);
  return std::move(v.value());
}

}  // namespace

TEST_CASE("terrain-following levels over a 3 km ridge, a layer 150 m above the ground",
          "[volume][reference][columns]") {
  const auto native = load(false), fixed = load(true);
  const auto tf = test::hardCaseTransfer(0.0, 1.0, 0.1);
  // Across the ridge from its west side, low and oblique: the layer follows the slope.
  test::checkHardCase("ridge k = 1", native, 1.0,
                      geo::LookAt::fromDegrees(10.0, 45.0, 60, 75, -15).value(), tf, 1.0 / 16.0);
  // At k = 20, the same against the columns' one reference picture: the ray caster on the
  // columns, and the same field on fixed heights (as --resample), the picture the native path
  // avoids (docs/RENDERING.md, "Levels in their columns"): the layer, 150 m above a ground that
  // rises 3 km, on heights ~100 m apart, sits in one fixed layer or the next, bands on the
  // ridge's flank. The fixed heights differ by far more (their bands, and their thinner
  // voxels' opacity: the transfer function's is per voxel) than the columns do (measured on
  // llvmpipe: RMSE 26.7, max 65, against 0.41, max 3).
  const geo::Camera camera = test::comparisonCamera(
      geo::LookAt::fromDegrees(10.0, 45.0, 260, 75, -25).value(), 160, 120, 20.0);
  const test::ReferencePicture ref = test::referencePicture(native, 20.0, camera, tf, 1.0 / 16.0);
  const reference::ImageError own = test::compareWith(native, 20.0, camera, tf, ref);
  const reference::ImageError steps = test::compareWith(fixed, 20.0, camera, tf, ref);
  INFO("ridge k = 20: covered " << own.coveredPixels << " px, rmse " << own.rmseCovered << " max "
                                << own.maxCovered << "; fixed heights rmse " << steps.rmseCovered);
  REQUIRE(own.enoughCoverage());
  CHECK(own.coveredPixels >= 1500);
  CHECK(own.rmseCovered <= 0.5);
  CHECK(own.maxCovered <= 8.0);
  CHECK(steps.rmseCovered >= 10.0 * own.rmseCovered);
  WARN("ridge at k = 20: columns RMSE " << own.rmseCovered << " max " << own.maxCovered
                                        << ", fixed heights RMSE " << steps.rmseCovered
                                        << " max " << steps.maxCovered);
}

TEST_CASE("isosurfaces, a slice above the ground and a curtain on levels in their columns",
          "[volume][reference][columns]") {
  // The fog's half-value surfaces (two shells, 100 m and 200 m above the ground, over the
  // ridge), a slice 150 m above the ground (through the layer's core, whatever the ground
  // does) and a curtain across the ridge: each found in the columns' own levels by the GPU
  // (shaders/raycast/iso.glsl, the slice and curtain passes) and by the reference in double.
  // The hard cases' bar; the reference at its default 1/8 of a voxel: what these views test
  // is the surfaces, which the reference finds exactly whatever its step (measured on
  // llvmpipe: RMSE 0.20, 0.28, 0.30, max 1, 2, 2; at 1/16 0.20, 0.27, 0.29, max 1, 1, 2, at
  // twice the time).
  const auto tf = test::hardCaseTransfer(0.0, 1.0, 0.1);
  const auto look = geo::LookAt::fromDegrees(10.0, 45.0, 260, 75, -25).value();
  auto iso = load(false);
  iso.rayCast.iso.surfaces = volume::parseIsoList("0.5:white").value();
  test::checkHardCase("ridge isosurfaces k = 20", iso, 20.0, look, tf);
  volume::SliceRequest slice;
  slice.heightMeters = test::RidgeColumns::kLayerMeters;
  slice.aboveGround = true;
  volume::SectionRequest section;
  section.points = volume::parseSectionPoints("--section", "9.3,45.1;10.7,44.9").value();
  // The slice seen over the ridge's flank, its edges out of the picture (a hard edge at the
  // data's end differs by a pixel between the GPU's mesh and the reference's ray, whatever
  // the levels: tests/volume/test_slice.cpp frames its slice likewise).
  const auto agl = load(false, slice);
  test::checkHardCase("ridge slice above ground k = 20", agl, 20.0,
                      geo::LookAt::fromDegrees(10.0, 45.0, 60, 90, -35).value(), tf);
  // Its colours span the values it shows: each column's fog 150 m above its ground, linear in
  // height between the column's own levels (before session 30 the range was read at fixed
  // heights, as if the levels were the axis', and missed the layer).
  double lo = 1e30, hi = -1e30;
  for (std::size_t i = 0; i < test::RidgeColumns::kNx; ++i) {
    const double g = test::RidgeColumns::ground(i, 0), h = g + test::RidgeColumns::kLayerMeters;
    for (std::size_t k = 0; k + 1 < test::RidgeColumns::kNz; ++k) {
      const double a = test::RidgeColumns::levelHeight(g, k), b = test::RidgeColumns::levelHeight(g, k + 1);
      if (h < a || h > b) continue;
      const double fa = test::RidgeColumns::fog(a - g), fb = test::RidgeColumns::fog(b - g);
      const double v = fa + (fb - fa) * (h - a) / (b - a);
      lo = std::min(lo, v);
      hi = std::max(hi, v);
    }
  }
  INFO("slice colours over " << agl.slice->transfer.minValue() << " .. " << agl.slice->transfer.maxValue()
                             << ", its values " << lo << " .. " << hi);
  CHECK(agl.slice->transfer.minValue() >= lo - 1e-3);  // the range's percentiles lie within
  CHECK(agl.slice->transfer.maxValue() <= hi + 1e-3);
  CHECK(agl.slice->transfer.maxValue() - agl.slice->transfer.minValue() >= 0.5 * (hi - lo));
  test::checkHardCase("ridge curtain k = 20", load(false, {}, section), 20.0, look, tf);
}

TEST_CASE("levels in their columns on a global grid: across the antimeridian and over the poles",
          "[volume][reference][columns]") {
  // tests/support/global_columns.hpp: the heights wrap across ±180° and are closed at the poles
  // with the values (the loader's polar caps). A mountain on the antimeridian seen obliquely
  // at k = 20, the South Pole's plateau from 2000 km above, and from 6000 km, where the limb's
  // rays graze the cloud layer; the hard cases' bar, the reference at 1/16 of a voxel as above.
  // Measured on llvmpipe: RMSE 0.10 max 3, 0.11 max 1, 0.12 max 2.
  // (The seam view found the reference counting a ray's voxels across the seam as the whole
  // grid's width, engine/reference/src/reference_renderer.cpp voxelLength: max 63 before. The
  // 6000 km view found a jump over invisible layers going down from a front that its floor's
  // root put already below the floor, on to the ray's turn past the cloud: RMSE 1.5, max 54,
  // a few dozen limb pixels, shaders/raycast/steps.glsl columnJump.)
  std::shared_ptr<const data::Dataset> d = std::make_shared<test::GlobalColumns>();
  volume::VolumeRequest r;
  r.variable = "cloud";
  auto v = volume::loadVolume(d, r);
  INFO((v ? std::string() : v.error().message));
  REQUIRE(v.ok());
  REQUIRE(v->placement.columns);
  REQUIRE(v->placement.wraps());
  const auto tf = test::hardCaseTransfer(0.0, 1.0, 0.1);
  test::checkHardCase("global columns across 180° k = 20", v.value(), 20.0,
                      geo::LookAt::fromDegrees(180.0, 55.0, 3000, 10, -35).value(), tf, 1.0 / 16.0);
  test::checkHardCase("global columns over the South Pole k = 5", v.value(), 5.0,
                      geo::LookAt::fromDegrees(0.0, -90.0, 2000, 0, -90).value(), tf, 1.0 / 16.0);
  test::checkHardCase("global columns' limb from 6000 km k = 5", v.value(), 5.0,
                      geo::LookAt::fromDegrees(0.0, -90.0, 6000, 0, -90).value(), tf, 1.0 / 16.0);
}
