// The GL-free volume pieces: transfer functions, the bounding mesh's guarantees, axis maps.
#include <unistd.h>
#include <catch2/catch.hpp>
#include <limits>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <random>
#include <glm/geometric.hpp>

#include "atmoglobe/volume/axis_map.hpp"
#include "atmoglobe/volume/bounding_mesh.hpp"
#include "atmoglobe/volume/cartesian.hpp"
#include "atmoglobe/volume/step_delivery.hpp"
#include "atmoglobe/volume/preintegration.hpp"
#include "atmoglobe/volume/prepared_volume.hpp"
#include "atmoglobe/volume/transfer_function.hpp"

using namespace atmo;
using namespace atmo::volume;

namespace {
std::string writeTemp(const std::string& name, const std::string& text) {
  const auto p = std::filesystem::temp_directory_path() / (std::to_string(::getpid()) + name);
  std::ofstream(p) << text;
  return p.string();
}

// A placement and the exaggeration it is drawn at.
struct Placed {
  VolumePlacement p;
  double k;
};
Placed placement(double w, double s, double e, double n, double k) {
  VolumePlacement p;
  p.extent = geo::GeoExtent::fromDegrees(w, s, e, n).value();
  p.bottomMeters = 35.0;
  p.topMeters = 19835.0;
  p.nx = 200;
  p.ny = 100;
  p.nz = 50;
  return {p, k};
}
}  // namespace

TEST_CASE("presets and JSON transfer functions", "[volume][tf]") {
  for (const auto& name : TransferFunction::presetNames())
    REQUIRE(TransferFunction::preset(name, 0, 1).ok());
  REQUIRE_FALSE(TransferFunction::preset("rainbow", 0, 1).ok());
  const auto tf = TransferFunction::preset("cloud", 0.0, 10.0).value();
  REQUIRE(tf.evaluate(-1.0).w == 0.0);  // outside the range: transparent
  REQUIRE(tf.evaluate(11.0).w == 0.0);
  REQUIRE(tf.evaluate(10.0).w > tf.evaluate(5.0).w);  // the cloud ramp rises
  const auto visible = tf.visibleRange();
  REQUIRE(visible[0] > 0.0);  // the lowest values of cloud are transparent
  REQUIRE(visible[1] >= 10.0);

  const auto good =
      writeTemp("tf.json", R"({"range": [2, 4], "colormap": [[0, 1, 0, 0], [1, 0, 0, 1]],
                                             "opacity": [[0, 0], [1, 0.5]]})");
  auto loaded = TransferFunction::load(good, 0, 1);
  REQUIRE(loaded.ok());
  REQUIRE(loaded->minValue() == 2.0);
  REQUIRE(loaded->evaluate(4.0).w == Approx(0.5));
  REQUIRE(loaded->evaluate(2.0).x == Approx(1.0));  // sRGB 1 → linear 1, red at the bottom
  for (const char* bad :
       {R"({"opacity": [[0, 2]]})", R"({"range": [3, 1], "opacity": [[0, 0]]})",
        R"({"colormap": "nope", "opacity": [[0, 0]]})", R"({"colormap": "viridis"})", "{not json",
        R"({"opacity": [[1, 0], [0, 1]]})"}) {
    auto r = TransferFunction::load(writeTemp("bad.json", bad), 0, 1);
    INFO(bad);
    REQUIRE_FALSE(r.ok());
    REQUIRE(r.error().message.find("bad.json") != std::string::npos);
  }
  REQUIRE_FALSE(TransferFunction::load("/no/such/tf.json", 0, 1).ok());
}

TEST_CASE("the bounding mesh encloses the volume and closes properly", "[volume][mesh]") {
  for (const Placed& placed : {placement(-83, 23.7, -62, 41.7, 1), placement(-83, 23.7, -62, 41.7, 25),
                 placement(0, 0, 180, 90, 25), placement(170, -10, -170, 10, 20),
                 placement(-180, -90, 180, 90, 40)}) {
    const VolumePlacement& p = placed.p;
    const BoundingMesh m = BoundingMesh::build(p, placed.k);
    REQUIRE(m.indices.size() % 3 == 0);
    const double rTop = geo::kEarthRadiusMeters + p.topMeters * placed.k;
    const double rBottom = geo::kEarthRadiusMeters + p.bottomMeters * placed.k;
    std::size_t outward = 0, inward = 0;
    for (std::size_t t = 0; t < m.indices.size(); t += 3) {
      const glm::dvec3 a = m.originMeters + glm::dvec3(m.positions[m.indices[t]]);
      const glm::dvec3 b = m.originMeters + glm::dvec3(m.positions[m.indices[t + 1]]);
      const glm::dvec3 c = m.originMeters + glm::dvec3(m.positions[m.indices[t + 2]]);
      const glm::dvec3 n = glm::normalize(glm::cross(b - a, c - a));
      const double facing = glm::dot(n, glm::normalize(a + b + c));
      const bool top = glm::length(a) > rTop - 10.0 && glm::length(b) > rTop - 10.0 &&
                       glm::length(c) > rTop - 10.0;
      if (top) {
        // Every point of a top-shell triangle lies at or beyond the top sphere: the mesh
        // encloses the volume. Slack 3 m: the vertices are float32 relative to the origin.
        ++outward;
        INFO("triangle at " << geo::degrees(geo::toCartographic(a).longitudeRadians) << ","
                            << geo::degrees(geo::toCartographic(a).latitudeRadians) << " / "
                            << geo::degrees(geo::toCartographic(b).longitudeRadians) << ","
                            << geo::degrees(geo::toCartographic(b).latitudeRadians) << " / "
                            << geo::degrees(geo::toCartographic(c).longitudeRadians) << ","
                            << geo::degrees(geo::toCartographic(c).latitudeRadians) << " extent "
                            << p.extent.toString());
        REQUIRE(facing > 0.0);
        for (int i = 0; i <= 8; ++i)
          for (int j = 0; i + j <= 8; ++j) {
            const glm::dvec3 q = a + (b - a) * (i / 8.0) + (c - a) * (j / 8.0);
            REQUIRE(glm::length(q) >= rTop - 3.0);
          }
      }
      if (glm::length(a) < rBottom + 10.0 && glm::length(b) < rBottom + 10.0 &&
          glm::length(c) < rBottom + 10.0) {
        ++inward;
        REQUIRE(facing < 0.0);  // bottom-shell triangles face the Earth's centre
      }
    }
    REQUIRE(outward > 0);
    REQUIRE(inward > 0);
    // Never more than one segment per data cell.
    REQUIRE(m.lonSegments <= (p.extent.isGlobal() ? p.nx : p.nx - 1));
    REQUIRE(m.latSegments <= p.ny - 1);
  }
  // The hull is conservative on its walls too: no point of any triangle lies inside the data
  // (by more than 3 m, the float32 vertices). A wall along a parallel is a chord running
  // poleward of it: into the data for a south wall north of the equator, or a north wall
  // south of it (the tiny first cells of a stretched axis lost their sliver: the non-uniform
  // hard cases' max 18 in tests/volume/test_hard_cases.cpp).
  for (const Placed& placed : {placement(-83, 23.7, -62, 41.7, 25), placement(-83, -41.7, -62, -23.7, 25),
                               placement(70, 23, 140, 41.7, 20), placement(0, 0, 180, 90, 25)}) {
    const VolumePlacement& p = placed.p;
    const BoundingMesh m = BoundingMesh::build(p, placed.k);
    const double rTop = geo::kEarthRadiusMeters + p.topMeters * placed.k;
    const double rBottom = geo::kEarthRadiusMeters + p.bottomMeters * placed.k;
    const double slack = 3.0;  // metres
    std::size_t inside = 0;
    for (std::size_t t = 0; t < m.indices.size(); t += 3) {
      const glm::dvec3 a = m.originMeters + glm::dvec3(m.positions[m.indices[t]]);
      const glm::dvec3 b = m.originMeters + glm::dvec3(m.positions[m.indices[t + 1]]);
      const glm::dvec3 c = m.originMeters + glm::dvec3(m.positions[m.indices[t + 2]]);
      for (int i = 0; i <= 8; ++i)
        for (int j = 0; i + j <= 8; ++j) {
          const glm::dvec3 q = a + (b - a) * (i / 8.0) + (c - a) * (j / 8.0);
          const double r = glm::length(q), lat = std::asin(q.z / r);
          const double lon = p.extent.longitudeOffsetRadians(std::atan2(q.y, q.x));
          // Inside by more than the slack, in metres along each axis.
          const double east = std::min(lon, p.extent.widthRadians() - lon) * r * std::cos(lat);
          const double north =
              std::min(lat - p.extent.southRadians(), p.extent.northRadians() - lat) * r;
          inside += r > rBottom + slack && r < rTop - slack && east > slack && north > slack;
        }
    }
    INFO("extent " << p.extent.toString());
    CHECK(inside == 0);
  }
  // A global extent has no east/west walls: every vertex is on a shell.
  const BoundingMesh global = BoundingMesh::build(placement(-180, -60, 180, 60, 10).p, 10.0);
  const BoundingMesh regional = BoundingMesh::build(placement(-180, -60, 179, 60, 10).p, 10.0);
  REQUIRE(global.indices.size() < regional.indices.size());
}

TEST_CASE("axis maps invert positions and report cell sizes", "[volume][axis]") {
  const AxisMap m({0.0, 0.1, 0.4, 1.0}, false);
  REQUIRE(m.index(0.0) == 0.0);
  REQUIRE(m.index(0.1) == Approx(1.0));
  REQUIRE(m.index(0.25) == Approx(1.5));
  REQUIRE(m.index(1.0) == Approx(3.0));
  REQUIRE(m.cellSize(0.2) == Approx(0.3));
  REQUIRE(m.minCellSize() == Approx(0.1));
  const AxisMap wrap({0.0, 0.5}, true);  // two cells around, the second back to 1 ≡ 0
  REQUIRE(wrap.cells() == 2.0);
  REQUIRE(wrap.index(0.75) == Approx(1.5));
}

TEST_CASE("missing values are filled from valid neighbours only", "[volume][prepared]") {
  data::Field f{3, 3, 3, std::vector<float>(27, 2.0f)};
  f.values[13] = NAN;                                     // the centre
  for (std::size_t i = 0; i < 9; ++i) f.values[i] = NAN;  // the whole bottom layer
  f.values[26] = 8.0f;
  const auto p = PreparedVolume::prepare(f, "t").value();
  REQUIRE(p.validity(13) == 0.0f);
  REQUIRE(!p.allValid());
  // The centre's 26 neighbours: 9 missing below, 16 at 2.0, 1 at 8.0 → mean of the valid 17.
  REQUIRE(p.values()[13] == Approx((16 * 2.0 + 8.0) / 17.0));
  REQUIRE(p.validMin() == 2.0);
  REQUIRE(p.validMax() == 8.0);
  REQUIRE(p.quantizationError(TextureFormat::R32F, p.validRange()) == 0.0);
  REQUIRE(p.quantizationError(TextureFormat::R8, p.validRange()) <=
          (8.0 - 2.0) / 255.0 / 2.0 + 1e-7);
  data::Field empty{2, 2, 2, std::vector<float>(8, NAN)};
  REQUIRE_FALSE(PreparedVolume::prepare(empty, "all missing").ok());
}

TEST_CASE("validity is stored over the missing voxels' box only", "[volume][prepared]") {
  // Box: the missing voxels' bounding box dilated by one point (its faces valid), the whole
  // width where it reaches an end column; outside it every voxel is valid and nothing is stored.
  data::Field f{20, 10, 6, std::vector<float>(20 * 10 * 6, 1.0f)};
  const auto at = [](std::size_t i, std::size_t j, std::size_t k) { return i + 20 * (j + 10 * k); };
  f.values[at(8, 4, 2)] = NAN;
  f.values[at(10, 5, 3)] = NAN;
  const auto p = PreparedVolume::prepare(f, "t").value();
  CHECK(p.validityBox() == IndexBox{7, 11, 3, 6, 1, 4});
  CHECK(p.boxValidity().size() == 5 * 4 * 4);
  for (std::size_t k = 0; k < 6; ++k)
    for (std::size_t j = 0; j < 10; ++j)
      for (std::size_t i = 0; i < 20; ++i) {
        const float expected = std::isnan(f.values[at(i, j, k)]) ? 0.0f : 1.0f;
        REQUIRE(p.validityAt(i, j, k) == expected);
        REQUIRE(p.validity(at(i, j, k)) == expected);
      }
  // The box's faces hold valid points only (what lets the shaders read 1 beyond them).
  const IndexBox& b = p.validityBox();
  for (std::size_t k = b.z0; k <= b.z1; ++k)
    for (std::size_t j = b.y0; j <= b.y1; ++j)
      for (std::size_t i = b.x0; i <= b.x1; ++i)
        if (i == b.x0 || i == b.x1 || j == b.y0 || j == b.y1 || k == b.z0 || k == b.z1)
          REQUIRE(p.validityAt(i, j, k) == 1.0f);
  CHECK(p.bytes() < 20 * 10 * 6 * sizeof(float) + 200 + 4096);

  // A missing voxel in the second column: the box spans the whole width (a wrapping seam).
  data::Field g{20, 10, 6, std::vector<float>(20 * 10 * 6, 1.0f)};
  g.values[at(1, 4, 2)] = NAN;
  const auto q = PreparedVolume::prepare(g, "t").value();
  CHECK(q.validityBox() == IndexBox{0, 19, 3, 5, 1, 3});
  // Every voxel valid: nothing stored.
  const auto all = PreparedVolume::prepare(data::Field{4, 4, 4, std::vector<float>(64, 2.0f)}, "t").value();
  CHECK(all.allValid());
  CHECK(all.validityBox().empty());
  CHECK(all.boxValidity().empty());
}

TEST_CASE("transfer functions save and load back identically", "[volume][tf]") {
  const auto dir = std::filesystem::temp_directory_path();
  for (const auto& name : volume::TransferFunction::presetNames()) {
    auto tf = volume::TransferFunction::preset(name, -3.0, 7.5);
    REQUIRE(tf.ok());
    // An edited curve: the round trip must keep the points, not only the preset.
    auto edited = tf.value();
    edited.setOpacity({{0.0, 0.0}, {0.37, 0.21}, {0.81, 0.05}, {1.0, 0.4}});
    const auto path = (dir / ("atmoglobe_tf_" + name + ".json")).string();
    REQUIRE(edited.save(path).ok());
    auto back = volume::TransferFunction::load(path, 0.0, 1.0);
    REQUIRE(back.ok());
    CHECK(back->minValue() == -3.0);
    CHECK(back->maxValue() == 7.5);
    CHECK(back->colormapName() == name);
    // Bit-identical tables: the same stops through the same code (JSON keeps doubles exactly).
    REQUIRE(back->table() == edited.table());
  }
  // Explicit colour stops round-trip too.
  auto custom = volume::TransferFunction::fromStops({{0.0, 0.1, 0.2, 0.3}, {1.0, 0.9, 0.8, 0.7}},
                                                    {{0.0, 0.0}, {1.0, 0.5}}, 1.0, 2.0);
  auto parsed = volume::TransferFunction::parse(custom.toJson(), 0.0, 1.0, "inline");
  REQUIRE(parsed.ok());
  REQUIRE(parsed->table() == custom.table());
  CHECK_FALSE(volume::TransferFunction::parse("{\"opacity\": 3}", 0, 1, "inline").ok());
}

TEST_CASE("the Cartesian baseline box holds the volume, resampled", "[volume][cartesian]") {
  // A field linear in the longitude index: trilinear resampling reproduces it wherever a box
  // voxel centre falls inside the data (to float rounding), and nothing outside.
  data::Field f{20, 16, 6, std::vector<float>(20 * 16 * 6)};
  for (std::size_t k = 0; k < 6; ++k)
    for (std::size_t j = 0; j < 16; ++j)
      for (std::size_t i = 0; i < 20; ++i) f.values[i + 20 * (j + 16 * k)] = float(i);
  const auto prepared = volume::PreparedVolume::prepare(f, "ramp").value();
  volume::VolumePlacement p;
  p.extent = geo::GeoExtent::fromDegrees(-80.0, 30.0, -70.0, 38.0).value();
  p.bottomMeters = 0.0;
  p.topMeters = 10000.0;
  p.nx = 20;
  p.ny = 16;
  p.nz = 6;
  auto box = volume::resampleCartesian(prepared, p, 10.0, 1.0, std::size_t(1) << 24);
  REQUIRE(box.ok());
  const auto& b = box->box;
  // Voxels the size of the data's cells at the centre: 10°/19 of longitude at 34°N, etc.
  CHECK(b.voxelMeters.x == Approx(geo::radians(10.0 / 19.0) * geo::kEarthRadiusMeters *
                                  std::cos(geo::radians(34.0))));
  CHECK(b.voxelMeters.z == Approx(10000.0 / 5.0 * 10.0));
  const auto& v = *box->volume;
  std::size_t inside = 0;
  for (std::size_t z = 0; z < b.nz; ++z)
    for (std::size_t y = 0; y < b.ny; ++y)
      for (std::size_t x = 0; x < b.nx; ++x) {
        const std::size_t at = x + b.nx * (y + b.ny * z);
        if (v.validity(at) < 0.5f) continue;
        ++inside;
        const glm::dvec3 centre = b.cornerMeters + b.axes * ((glm::dvec3(double(x), double(y),
                                                                         double(z)) + 0.5) *
                                                             b.voxelMeters);
        const geo::Cartographic c = geo::toCartographic(centre, 10.0);
        const double expected = (geo::degrees(c.longitudeRadians) + 80.0) / 10.0 * 19.0;
        REQUIRE(double(v.values()[at]) == Approx(expected).margin(1e-3));
      }
  CHECK(inside > 1000);
  // A memory limit it cannot meet is an error, not a silent truncation.
  CHECK_FALSE(volume::resampleCartesian(prepared, p, 10.0, 0.1, 1000).ok());
}

TEST_CASE("pre-integrated segments are the transfer function's integral", "[volume][preint]") {
  const auto tf = TransferFunction::preset("viridis", 0.0, 1.0).value();
  // A ramp of opacity so that neighbouring texels differ.
  TransferFunction ramp = tf;
  ramp.setOpacity({{0.0, 0.0}, {0.3, 0.05}, {0.7, 0.6}, {1.0, 0.9}});
  const int n = TransferFunction::kEntries;
  const auto x = [&](int i) { return (double(i) + 0.5) / n; };
  for (double length : {1.0, 2.5}) {
    const PreintegrationTable table = preintegrate(ramp, length);
    REQUIRE(table.size == n);
    REQUIRE(table.entries.size() == std::size_t(n) * std::size_t(n));
    // A constant value: exactly the opacity correction α′ = 1 − (1 − α)^L, colour c·α′.
    for (int i : {0, 77, 180, 255}) {
      const glm::dvec4 tfv = ramp.evaluate(x(i));
      const glm::dvec4 e = lookup(table, x(i), x(i));
      const double alpha = 1.0 - std::pow(1.0 - tfv.w, length);
      INFO("length " << length << " texel " << i);
      REQUIRE(e.w == Approx(alpha).margin(1e-6));
      for (int c = 0; c < 3; ++c) REQUIRE(e[c] == Approx(tfv[c] * alpha).margin(1e-6));
    }
    // A ramp: against a brute-force quadrature of the emission-absorption integral with 20 000
    // sub-steps. The table takes one sub-step per texel crossed, second-order accurate in
    // them; 2e-3 is under half an 8-bit step (1/255 ≈ 3.9e-3) in every channel.
    for (auto [i, j] : {std::pair{10, 240}, std::pair{240, 10}, std::pair{120, 130},
                        std::pair{0, 255}}) {
      const int steps = 20000;
      double transmittance = 1.0;
      glm::dvec3 colour(0.0);
      for (int s = 0; s < steps; ++s) {
        const double v = x(i) + (x(j) - x(i)) * (s + 0.5) / steps;
        const glm::dvec4 t = ramp.evaluate(v);
        const double a = 1.0 - std::pow(1.0 - t.w, length / steps);
        colour += transmittance * a * glm::dvec3(t);
        transmittance *= 1.0 - a;
      }
      const glm::dvec4 e = lookup(table, x(i), x(j));
      INFO("length " << length << " front " << i << " back " << j);
      REQUIRE(e.w == Approx(1.0 - transmittance).margin(2e-3));
      for (int c = 0; c < 3; ++c) REQUIRE(e[c] == Approx(colour[c]).margin(2e-3));
    }
    // Front to back is not back to front: the nearer colour shows more.
    const glm::dvec4 dense = lookup(table, x(250), x(10)), clear = lookup(table, x(10), x(250));
    REQUIRE(dense.w == Approx(clear.w).margin(1e-6));  // the same optical depth
    REQUIRE(glm::length(glm::dvec3(dense) - glm::dvec3(clear)) > 1e-3);
  }
}

TEST_CASE("layer masks mark the visible layers of each brick column and its neighbours",
          "[volume][skipping]") {
  // 33 × 33 × 10 voxels: 4 × 4 brick columns (cells 0–7, 8–15, …), 9 layers. One visible voxel
  // at (12, 20, 4): brick column (1, 2), levels 4 → layers 3 and 4.
  data::Field f{33, 33, 10, std::vector<float>(33 * 33 * 10, 0.0f)};
  f.values[12 + 33 * (20 + 33 * 4)] = 1.0f;
  // And one at (2, 2, 8) beside the western edge: column (0, 0), layers 7 and 8.
  f.values[2 + 33 * (2 + 33 * 8)] = 1.0f;
  const auto v = PreparedVolume::prepare(f, "t").value();
  REQUIRE(v.bricksX() == 4);
  REQUIRE(v.bricksY() == 4);
  REQUIRE(v.layers() == 9);
  REQUIRE(v.layerMaskWords() == 1);
  const std::vector<std::uint32_t> masks = v.layerMasks(0.5, 1.0);
  REQUIRE(masks.size() == 16);
  const auto column = [&](std::size_t i, std::size_t j) { return masks[i + 4 * j]; };
  const std::uint32_t blob = (1u << 3) | (1u << 4), edge = (1u << 7) | (1u << 8);
  // The blob's column and its 8 neighbours, nothing further.
  for (std::size_t j = 0; j < 4; ++j)
    for (std::size_t i = 0; i < 4; ++i) {
      INFO("column " << i << ", " << j);
      const bool nearBlob = i <= 2 && j >= 1;
      // The edge voxel's column (0, 0) reaches (1, ·) and, round the wrap, (3, ·), for j ≤ 1.
      const bool nearEdge = j <= 1 && i != 2;
      REQUIRE(column(i, j) == ((nearBlob ? blob : 0u) | (nearEdge ? edge : 0u)));
    }
  // Nothing is visible when the range excludes every value.
  const std::vector<std::uint32_t> none = v.layerMasks(2.0, 3.0);
  REQUIRE(std::all_of(none.begin(), none.end(), [](std::uint32_t m) { return m == 0u; }));

  // The jump table: nearest set layer at or below, and at or above.
  const std::vector<std::uint16_t> nearest = nearestVisibleLayers(masks, 16, 9);
  REQUIRE(nearest.size() == 16 * 9 * 2);
  const auto at = [&](std::size_t c, std::size_t l, int side) { return nearest[(c + 16 * l) * 2 + std::size_t(side)]; };
  const std::size_t blobColumn = 1 + 4 * 2;
  REQUIRE(at(blobColumn, 0, 0) == 0xFFFF);
  REQUIRE(at(blobColumn, 0, 1) == 3);
  REQUIRE(at(blobColumn, 3, 0) == 3);
  REQUIRE(at(blobColumn, 4, 1) == 4);
  REQUIRE(at(blobColumn, 6, 0) == 4);
  REQUIRE(at(blobColumn, 6, 1) == 0xFFFF);
  const std::size_t both = 0 + 4 * 1;  // beside the blob and the edge voxel
  REQUIRE(at(both, 5, 0) == 4);
  REQUIRE(at(both, 5, 1) == 7);
}

TEST_CASE("the jump table and visible box of many columns of several words are bit by bit's",
          "[volume][skipping]") {
  // 10 000 columns (several of the table's runs of columns) of 70 layers (three words), bits
  // at random: nearestVisibleLayers and visibleBox against a layer-by-layer reading here.
  const std::size_t cx = 125, cy = 80, columns = cx * cy, layers = 70, words = 3;
  std::mt19937 random(7);
  std::vector<std::uint32_t> masks(columns * words, 0u);
  for (std::size_t c = 0; c < columns; ++c)
    if (c % 7 != 0)  // some columns empty throughout
      for (std::size_t l = 0; l < layers; ++l)
        if (random() % 13 == 0) masks[c * words + l / 32] |= 1u << (l % 32);
  const auto set = [&](std::size_t c, std::size_t l) { return (masks[c * words + l / 32] >> (l % 32)) & 1u; };
  const std::vector<std::uint16_t> nearest = nearestVisibleLayers(masks, columns, layers);
  REQUIRE(nearest.size() == columns * layers * 2);
  std::size_t wrong = 0;
  for (std::size_t c = 0; c < columns; ++c)
    for (std::size_t l = 0; l < layers; ++l) {
      std::uint16_t below = 0xFFFF, above = 0xFFFF;
      for (std::size_t m = 0; m <= l; ++m)
        if (set(c, m)) below = std::uint16_t(m);
      for (std::size_t m = layers; m-- > l;)
        if (set(c, m)) above = std::uint16_t(m);
      wrong += nearest[(c + columns * l) * 2] != below || nearest[(c + columns * l) * 2 + 1] != above;
    }
  CHECK(wrong == 0);
  // Only a few columns set, far apart: the box is theirs.
  std::fill(masks.begin(), masks.end(), 0u);
  masks[(3 + cx * 5) * words + 1] = 1u << 4;   // column (3, 5), layer 36
  masks[(90 + cx * 60) * words + 2] = 1u << 5;  // column (90, 60), layer 69
  masks[(40 + cx * 9) * words + 0] = 1u << 2;   // column (40, 9), layer 2
  const std::size_t nx = cx * kBrickSize + 1, ny = cy * kBrickSize + 1;
  const IndexBox box = visibleBox(masks, cx, cy, nx, ny, layers + 1);
  CHECK(box == IndexBox{3 * kBrickSize, 91 * kBrickSize, 5 * kBrickSize, 61 * kBrickSize, 2, 70});
}

TEST_CASE("a voxel on a brick boundary belongs to the bricks on both sides", "[volume][skipping]") {
  // 65 × 65 × 10 voxels: 8 × 8 brick columns. Voxel (32, 32) is the last row and column of
  // bricks 3 and the first of bricks 4 (trilinear footprints of either side read it), so columns
  // 3–4 both ways hold it and, with their neighbours, columns 2–5 are marked. A missing voxel
  // next to it (filled from its neighbours) must not hide it.
  data::Field f{65, 65, 10, std::vector<float>(65 * 65 * 10, 0.0f)};
  f.values[32 + 65 * (32 + 65 * 4)] = 1.0f;
  f.values[40 + 65 * (40 + 65 * 6)] = std::numeric_limits<float>::quiet_NaN();
  const auto v = PreparedVolume::prepare(f, "t").value();
  const std::vector<std::uint32_t> masks = v.layerMasks(0.5, 1.0);
  REQUIRE(masks.size() == 64);
  for (std::size_t j = 0; j < 8; ++j)
    for (std::size_t i = 0; i < 8; ++i) {
      INFO("column " << i << ", " << j);
      const bool near = i >= 2 && i <= 5 && j >= 2 && j <= 5;
      REQUIRE(masks[i + 8 * j] == (near ? (1u << 3) | (1u << 4) : 0u));
    }
}

TEST_CASE("the visible box holds every set column and layer, and the part it places",
          "[volume][skipping]") {
  // 41 × 33 × 10 voxels, 5 × 4 brick columns. One visible voxel at (20, 12, 4): column (2, 1),
  // and with its neighbours columns 1–3 × 0–2, layers 3 and 4.
  data::Field f{41, 33, 10, std::vector<float>(41 * 33 * 10, 0.0f)};
  f.values[20 + 41 * (12 + 33 * 4)] = 1.0f;
  const auto v = PreparedVolume::prepare(f, "t").value();
  const IndexBox box = visibleBox(v.layerMasks(0.5, 1.0), v);
  REQUIRE_FALSE(box.empty());
  // Points of columns 1–3 (cells 8–31), 0–2 (cells 0–23), levels of layers 3–4.
  CHECK(box == IndexBox{8, 32, 0, 24, 3, 5});
  CHECK(visibleBox(v.layerMasks(2.0, 3.0), v).empty());

  // Placed on a 40° × 32° extent from 0 to 9 km: 1° and 1 km per cell.
  VolumePlacement p;
  p.extent = geo::GeoExtent::fromDegrees(-80.0, 10.0, -40.0, 42.0).value();
  p.nx = 41;
  p.ny = 33;
  p.nz = 10;
  p.topMeters = 9000.0;
  const VolumePlacement s = subPlacement(p, box);
  CHECK(geo::degrees(s.extent.westRadians()) == Approx(-72.0).margin(1e-9));
  CHECK(geo::degrees(s.extent.widthRadians()) == Approx(24.0).margin(1e-9));
  CHECK(geo::degrees(s.extent.southRadians()) == Approx(10.0).margin(1e-9));
  CHECK(geo::degrees(s.extent.northRadians()) == Approx(34.0).margin(1e-9));
  CHECK(s.bottomMeters == Approx(3000.0));
  CHECK(s.topMeters == Approx(5000.0));
  CHECK((s.nx == 25 && s.ny == 25 && s.nz == 3));
}

TEST_CASE("a new pair of steps is staged on the grid shown, uploaded whole otherwise", "[volume][stream]") {
  // The viewer's per-frame choice (volume/step_delivery.hpp): staging keeps the shown pair on
  // screen while the new one streams in, so it is only right where the texture's size stays.
  const auto step = [](std::size_t nx, float v) {
    return std::make_shared<const volume::PreparedVolume>(
        volume::PreparedVolume::prepare({nx, 3, 2, std::vector<float>(nx * 3 * 2, v)}, "test").value());
  };
  const auto a = step(4, 1.0f), b = step(4, 2.0f), wide = step(5, 3.0f);
  volume::VolumePlacement grid;
  grid.nx = 4, grid.ny = 3, grid.nz = 2;
  using volume::StepDelivery;
  const volume::VolumeSteps none{}, shownA{a, nullptr, 0.0}, toB{b, nullptr, 0.0};
  // Nothing shown yet: uploaded whole.
  CHECK(volume::deliveryOf(none, grid, toB, false, false) == StepDelivery::Upload);
  // The next step on the same grid: staged; the same pair: nothing.
  CHECK(volume::deliveryOf(shownA, grid, toB, false, false) == StepDelivery::Stage);
  CHECK(volume::deliveryOf(shownA, grid, shownA, false, false) == StepDelivery::None);
  // Another blend of the same pair is another picture: staged too.
  const volume::VolumeSteps blend{a, b, 0.25}, blend2{a, b, 0.5};
  CHECK(volume::differs(blend, blend2));
  CHECK(volume::deliveryOf(blend, grid, blend2, false, false) == StepDelivery::Stage);
  // A grid of another size, a new variable or a new format: uploaded whole.
  CHECK(volume::deliveryOf(shownA, grid, {wide, nullptr, 0.0}, false, false) == StepDelivery::Upload);
  CHECK(volume::deliveryOf(shownA, grid, toB, true, false) == StepDelivery::Upload);
  CHECK(volume::deliveryOf(shownA, grid, toB, false, true) == StepDelivery::Upload);
  // The same pair in a new format is uploaded again; a new variable's first frame waits for a
  // step that differs.
  CHECK(volume::deliveryOf(shownA, grid, shownA, false, true) == StepDelivery::Upload);
  CHECK(volume::deliveryOf(shownA, grid, shownA, true, false) == StepDelivery::None);
  // Prefetch: the step after the pair, wrapping at the end.
  CHECK(volume::stepAfterPair(3.4, 48) == 5);
  CHECK(volume::stepAfterPair(46.0, 48) == 0);
  CHECK(volume::stepAfterPair(47.5, 48) == 1);
}
