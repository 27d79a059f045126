// The 2D field layer's sampling rule (data/surface_grid.hpp), which the GPU layer follows:
// bilinear over the valid nodes, half a cell beyond the edges, the seam of a wrapping grid, a
// grid across the antimeridian, and the GPU's index tables against the exact index.
#include <catch2/catch.hpp>

#include <cmath>
#include <limits>
#include <numbers>
#include <vector>

#include "atmoglobe/data/surface_grid.hpp"

using namespace atmo;

namespace {

constexpr float kMissing = std::numeric_limits<float>::quiet_NaN();

// Nodes from @p first, @p n of them, @p step apart (degrees).
std::vector<double> nodes(double first, std::size_t n, double step) {
  std::vector<double> v;
  for (std::size_t i = 0; i < n; ++i) v.push_back(first + double(i) * step);
  return v;
}

// The shader's read of a table (shaders/common_field.glsl, fieldTable): linear between entries.
double tableIndex(const std::vector<float>& table, double x) {
  const double p = std::clamp(x, 0.0, 1.0) * double(table.size() - 1);
  const auto i = std::min(std::size_t(p), table.size() - 2);
  return double(table[i]) + (p - double(i)) * double(table[i + 1] - table[i]);
}

}  // namespace

TEST_CASE("a 2D field: bilinear between nodes, over the valid ones only", "[data][surface]") {
  data::SurfaceGrid g{nodes(0.0, 3, 10.0), nodes(0.0, 3, 10.0), false, {}};
  // Values 0..8, x fastest.
  std::vector<float> v{0, 1, 2, 3, 4, 5, 6, 7, 8};
  // At nodes the node's value; between them the bilinear mean (exact in double: 1e-12).
  CHECK(data::sampleSurface(g, v, 10.0, 10.0) == Approx(4.0).margin(1e-12));
  CHECK(data::sampleSurface(g, v, 5.0, 5.0) == Approx(2.0).margin(1e-12));
  CHECK(data::sampleSurface(g, v, 12.5, 0.0) == Approx(1.25).margin(1e-12));
  // One of the four missing: the mean of the other three by their weights.
  v[4] = kMissing;
  CHECK(data::sampleSurface(g, v, 5.0, 5.0) == Approx((0.0 + 1.0 + 3.0) / 3.0).margin(1e-12));
  // Near the missing node its weight is over half: missing.
  CHECK(std::isnan(data::sampleSurface(g, v, 9.0, 9.0)));
  // Two diagonal ones missing weigh exactly half at the centre: still a value.
  v[0] = kMissing;
  CHECK(data::sampleSurface(g, v, 5.0, 5.0) == Approx(2.0).margin(1e-12));
  v[1] = kMissing;  // three of four: missing
  CHECK(std::isnan(data::sampleSurface(g, v, 5.0, 5.0)));
}

TEST_CASE("a 2D field reaches half a cell beyond its edge nodes, not further", "[data][surface]") {
  data::SurfaceGrid g{nodes(-20.0, 5, 10.0), nodes(30.0, 3, 5.0), false, {}};
  std::vector<float> v(15);
  for (std::size_t i = 0; i < v.size(); ++i) v[i] = float(i % 5);  // the column's index
  CHECK(data::sampleSurface(g, v, -24.9, 35.0) == Approx(0.0).margin(1e-12));
  CHECK(data::sampleSurface(g, v, 24.9, 35.0) == Approx(4.0).margin(1e-12));
  CHECK(data::sampleSurface(g, v, 0.0, 27.6) == Approx(2.0).margin(1e-12));
  CHECK(std::isnan(data::sampleSurface(g, v, -25.1, 35.0)));
  CHECK(std::isnan(data::sampleSurface(g, v, 25.1, 35.0)));
  CHECK(std::isnan(data::sampleSurface(g, v, 0.0, 27.4)));
  CHECK(std::isnan(data::sampleSurface(g, v, 0.0, 42.6)));
  // Longitudes in any convention: 340° is −20°.
  CHECK(data::sampleSurface(g, v, 340.0, 35.0) == Approx(0.0).margin(1e-12));
}

TEST_CASE("a wrapping 2D field interpolates across its seam, and one across the antimeridian "
          "is found from either side",
          "[data][surface]") {
  // 0, 90, 180, 270: the cell from 270 back to 360 joins the last column to the first.
  data::SurfaceGrid global{nodes(0.0, 4, 90.0), nodes(-45.0, 2, 90.0), true, {}};
  std::vector<float> v{0, 1, 2, 3, 0, 1, 2, 3};
  CHECK(data::surfaceLonIndex(global, 315.0) == Approx(3.5).margin(1e-12));
  CHECK(data::sampleSurface(global, v, 315.0, 0.0) == Approx(1.5).margin(1e-12));
  CHECK(data::sampleSurface(global, v, -45.0, 0.0) == Approx(1.5).margin(1e-12));
  // No edge: every longitude has a value.
  CHECK(std::isfinite(data::sampleSurface(global, v, 359.99, 0.0)));
  // A regional grid from 170° to 200° (served ascending past 180°).
  data::SurfaceGrid pacific{nodes(170.0, 4, 10.0), nodes(0.0, 2, 10.0), false, {}};
  CHECK(data::surfaceLonIndex(pacific, -175.0) == Approx(1.5).margin(1e-12));
  CHECK(data::surfaceLonIndex(pacific, 185.0) == Approx(1.5).margin(1e-12));
  CHECK(data::surfaceLonIndex(pacific, 166.0) == Approx(-0.4).margin(1e-12));
  CHECK(std::isnan(data::surfaceLonIndex(pacific, 0.0)));
}

TEST_CASE("the GPU's axis tables give the node index within 0.001 of a cell", "[data][surface]") {
  // A uniform axis: the table is linear, exact but for float rounding. Gaussian-like
  // latitudes (cells narrowing towards the poles by a cosine) and an axis whose cells grow
  // geometrically (3 % a cell, a stretched regional grid: 5.7 times from end to end) are
  // interpolated between 4096 entries: where a node's kink falls between two entries the
  // index is off by a part of the entry's spacing over the cell, so the rule holds where the
  // smallest cell spans several entries (an axis whose cells differ 300 times is off by 0.015
  // of its finest cell: measured while writing this test). The tolerance,
  // 0.001 cell, is ten times finer than the 0.01 of a cell the projected grids are held to
  // (issue 37) and far below a pixel at any magnification a 96-row grid is seen at.
  std::vector<double> gaussian, stretched{0.0};
  for (int i = 0; i < 96; ++i)
    gaussian.push_back(std::asin(-1.0 + (2.0 * i + 1.0) / 96.0) * 180.0 / std::numbers::pi);
  for (int i = 1; i < 60; ++i) stretched.push_back(stretched.back() + 0.1 * std::pow(1.03, i));
  for (const auto& axis : {nodes(-90.0, 181, 1.0), gaussian, stretched}) {
    const std::vector<float> table = data::surfaceAxisTable(axis, false);
    REQUIRE(table.size() == std::size_t(data::kSurfaceTableSize));
    const data::SurfaceGrid g{nodes(0.0, 2, 1.0), axis, false, {}};
    const double span = axis.back() - axis.front();
    double worst = 0.0;
    for (int i = 0; i <= 100000; ++i) {
      const double d = span * double(i) / 100000.0;
      const double exact = data::surfaceLatIndex(g, axis.front() + d);
      const double gpu = tableIndex(table, d / span) * double(axis.size() - 1);
      worst = std::max(worst, std::abs(gpu - exact));
    }
    INFO("nodes " << axis.size() << ", worst " << worst << " cells");
    CHECK(worst < 1e-3);
  }
  // A wrapping axis' table runs to the first node + 360 (index n there).
  const std::vector<float> wrap = data::surfaceAxisTable(nodes(0.0, 144, 2.5), true);
  CHECK(wrap.back() == Approx(1.0).margin(1e-7));
  CHECK(tableIndex(wrap, 358.75 / 360.0) * 144.0 == Approx(143.5).margin(1e-3));
}

TEST_CASE("real file: CORDEX EUR-11's near-surface temperature on its rotated grid lies over "
          "Europe",
          "[data][surface][rotated][real]") {
  // Debian's NCL sample (docs/DATA.md's table): tas(time, height = 1, rlat, rlon) about the
  // pole at 162° W, 39.25° N, January 2006. A 2D field with its one height level.
  const char* path = "/usr/share/ncarg/data/nug/tas_rotated_grid_EUR11.nc";
  auto d = data::openSurfaceNetcdf(path);
  INFO((d ? std::string() : d.error().message));
  REQUIRE(d.ok());
  REQUIRE_FALSE(d.value()->gridRotation().isIdentity());
  const data::SurfaceGrid g = data::SurfaceGrid::of(*d.value());
  const data::Field f = d.value()->readStep("tas", 0).value();
  const auto tas = [&](double lon, double lat) { return data::sampleSurface(g, f.values, lon, lat); };
  // Placed by the pole, the field's geography is the Earth's: in January the Alps (Jungfrau
  // region, 8° E 46.5° N) are colder than the Po valley beside them (10° E, 45° N) by more than
  // 8 K, and the Atlantic off Portugal (-12° E, 40° N) warmer than Lapland (25° E, 68° N) by
  // more than 15 K (19.9 K in this file). Read as geographic degrees, the grid would lie off
  // West Africa and these points outside it.
  CHECK(tas(8.0, 46.5) < tas(10.0, 45.0) - 8.0);
  CHECK(tas(-12.0, 40.0) > tas(25.0, 68.0) + 15.0);
  CHECK(std::isnan(tas(-2.0, 0.0)));  // the grid's own (-2, 0) as if geographic
}
