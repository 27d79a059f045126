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

#include "atmoglobe/volume/volume_source.hpp"
#include "comparison_scene.hpp"
#include "headless.hpp"
#include "ridge_dataset.hpp"

using namespace atmo;

namespace {

volume::LoadedVolume load(bool fixedHeights) {
  std::shared_ptr<const data::Dataset> d = std::make_shared<test::RidgeColumns>(fixedHeights);
  volume::VolumeRequest r;
  r.variable = "fog";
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
