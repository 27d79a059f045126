// Levels of detail (data/levels.hpp): the axes of each level, the missing-aware tent average
// against a brute-force evaluation of its formula, slab-by-slab building against the whole, and
// a dataset seen at a level.
#include <catch2/catch.hpp>

#include <unistd.h>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <numbers>
#include <random>

#include "atmoglobe/data/dataset.hpp"
#include "atmoglobe/data/levels.hpp"
#include "atmoglobe/data/window.hpp"
#include "ridge_dataset.hpp"

using namespace atmo;
using namespace atmo::data;

namespace {

constexpr float kNaN = std::numeric_limits<float>::quiet_NaN();

Field randomField(std::size_t nx, std::size_t ny, std::size_t nz, double missingShare,
                  unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<float> value(-5.0f, 5.0f);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  Field f{nx, ny, nz, {}};
  for (std::size_t p = 0; p < nx * ny * nz; ++p)
    f.values.push_back(u(rng) < missingShare ? kNaN : value(rng));
  return f;
}

// The level's formula evaluated point by point in double from the taps of each axis.
Field bruteForce(const Field& fine, const LevelGrid& g) {
  const auto tx = g.x.taps(), ty = g.y.taps(), tz = g.z.taps();
  Field out{g.x.points, g.y.points, g.z.points, {}};
  for (std::size_t k = 0; k < g.z.points; ++k)
    for (std::size_t j = 0; j < g.y.points; ++j)
      for (std::size_t i = 0; i < g.x.points; ++i) {
        double sum = 0.0, valid = 0.0, total = 0.0;
        for (const auto& a : tx[i])
          for (const auto& b : ty[j])
            for (const auto& c : tz[k]) {
              const double w = double(a.weight) * double(b.weight) * double(c.weight);
              const float v = fine.values[a.fine + fine.nx * (b.fine + fine.ny * c.fine)];
              total += w;
              if (!std::isnan(v)) {
                sum += w * double(v);
                valid += w;
              }
            }
        // (Exactly half the weight valid counts as valid, within float's rounding of the
        // builder's sums: levels.cpp's 1e-5.)
        out.values.push_back(valid > 0.0 && valid >= 0.5 * total * (1.0 - 1e-5) ? float(sum / valid)
                                                                                : kNaN);
      }
  return out;
}

// A dataset of an analytic field on a small grid, read a level at a time as the file readers
// do (each readLevels call counted).
class PlaneDataset final : public Dataset {
 public:
  PlaneDataset(std::size_t nx, std::size_t ny, std::size_t nz, bool global) {
    source_ = "plane";
    const double west = global ? 0.0 : 0.1, width = global ? 2.0 * std::numbers::pi : 0.4;
    for (std::size_t i = 0; i < nx; ++i)
      lon_.values.push_back(west + width * double(i) / double(global ? nx : nx - 1));
    lon_.wraps = global;
    for (std::size_t j = 0; j < ny; ++j)
      lat_.values.push_back(-0.3 + 0.6 * double(j) / double(ny - 1));
    // Stretched levels: non-uniform, as pressure-derived heights are.
    for (std::size_t k = 0; k < nz; ++k) vertical_.values.push_back(100.0 * double(k * k + k));
    lon_.classify();
    lon_.wraps = global;
    lat_.classify();
    vertical_.classify();
    time_.values = {0.0};
    timeLabels_ = {"t0"};
    variables_ = {{"v", "", "1", {"time", "z", "y", "x"}, 0.0, 1.0, "", ""}};
    groundMeters_.assign(nx * ny, 0.0f);
    for (std::size_t j = 0; j < ny; ++j)
      for (std::size_t i = 0; i < nx; ++i) groundMeters_[i + nx * j] = float(10 * i + j);
  }
  static double value(std::size_t i, std::size_t j, std::size_t k) {
    return 0.5 * double(i) - 0.25 * double(j) + 2.0 * double(k);
  }
  Result<Field> readStep(const std::string&, std::size_t) const override {
    return readLevels("v", 0, 0, vertical_.size());
  }
  Result<Field> readLevels(const std::string&, std::size_t, std::size_t first,
                           std::size_t count) const override {
    ++reads;
    Field f{lon_.size(), lat_.size(), count, {}};
    for (std::size_t k = first; k < first + count; ++k)
      for (std::size_t j = 0; j < lat_.size(); ++j)
        for (std::size_t i = 0; i < lon_.size(); ++i) f.values.push_back(float(value(i, j, k)));
    return f;
  }
  mutable int reads = 0;
};

}  // namespace

TEST_CASE("a level's axes halve the cells and keep the grid's first and last points",
          "[data][levels]") {
  // Isabel's 500 points, 499 cells: 250 cells at level 1, spacing 1.996 of the file's cells.
  const LevelAxis a = LevelAxis::of(500, false, 1);
  REQUIRE(a.points == 251);
  REQUIRE(a.spacing == Approx(499.0 / 250.0));
  REQUIRE(a.fineIndex(a.points - 1) == Approx(499.0));
  // A global 0.1° longitude, 3600 points around: 1800, 900, 450 at levels 1, 2, 3.
  for (int level = 1; level <= 3; ++level) {
    const LevelAxis w = LevelAxis::of(3600, true, level);
    REQUIRE(w.points == (3600u >> level));
    REQUIRE(w.spacing == Approx(double(1 << level)));
  }
  // Past its cells an axis stops shrinking: two points (four cells around a wrapping one).
  REQUIRE(LevelAxis::of(9, false, 10).points == 2);
  REQUIRE(LevelAxis::of(16, true, 10).points == 4);
  REQUIRE(LevelAxis::of(5, false, 0).points == 5);
  REQUIRE(LevelAxis::of(1, false, 3).points == 1);
  // Every file point is under some tent, and weights are in (0, 1].
  for (const LevelAxis& axis : {LevelAxis::of(500, false, 2), LevelAxis::of(3600, true, 3),
                                LevelAxis::of(100, false, 1), LevelAxis::of(27, false, 3)}) {
    std::vector<int> covered(axis.finePoints, 0);
    for (const auto& list : axis.taps()) {
      REQUIRE_FALSE(list.empty());
      for (const auto& t : list) {
        REQUIRE(t.fine < axis.finePoints);
        REQUIRE(t.weight > 0.0f);
        REQUIRE(t.weight <= 1.0f);
        covered[t.fine] = 1;
      }
    }
    for (int c : covered) REQUIRE(c == 1);
  }
}

TEST_CASE("a level is the missing-aware tent average, as its formula says", "[data][levels]") {
  // Brute force in double against the builder's separable float passes: a relative 1e-5 is
  // float's rounding over some 64 products of weights (about 2^-23 each, summed).
  for (const double missing : {0.0, 0.2, 0.6}) {
    const Field fine = randomField(23, 17, 11, missing, 7u + unsigned(missing * 10));
    for (int level = 1; level <= 3; ++level) {
      LevelGrid g{LevelAxis::of(23, false, level), LevelAxis::of(17, false, level),
                  LevelAxis::of(11, false, level), level};
      const Field got = restrictField(fine, g);
      const Field want = bruteForce(fine, g);
      REQUIRE(got.values.size() == want.values.size());
      std::size_t missingPoints = 0;
      for (std::size_t p = 0; p < got.values.size(); ++p) {
        INFO("missing share " << missing << ", level " << level << ", point " << p);
        REQUIRE(std::isnan(got.values[p]) == std::isnan(want.values[p]));
        if (std::isnan(want.values[p])) {
          ++missingPoints;
          continue;
        }
        REQUIRE(got.values[p] == Approx(want.values[p]).epsilon(1e-5).margin(1e-5));
      }
      if (missing == 0.0) REQUIRE(missingPoints == 0);
      if (missing == 0.6) REQUIRE(missingPoints > 0);  // the rule can fail, and does here
    }
  }
}

TEST_CASE("a missing value never reaches a valid level value", "[data][levels]") {
  // A block of missing values (a mountain) in a field of ones: every valid level value is
  // exactly 1 (any weight of a NaN, or of a fill, would move it).
  Field fine{32, 32, 16, std::vector<float>(32 * 32 * 16, 1.0f)};
  for (std::size_t k = 0; k < 6; ++k)
    for (std::size_t j = 8; j < 20; ++j)
      for (std::size_t i = 5; i < 21; ++i) fine.values[i + 32 * (j + 32 * k)] = kNaN;
  for (int level = 1; level <= 3; ++level) {
    const LevelGrid g{LevelAxis::of(32, false, level), LevelAxis::of(32, false, level),
                      LevelAxis::of(16, false, level), level};
    const Field got = restrictField(fine, g);
    std::size_t missing = 0;
    for (float v : got.values) {
      if (std::isnan(v)) {
        ++missing;
        continue;
      }
      REQUIRE(v == 1.0f);
    }
    REQUIRE(missing > 0);
    REQUIRE(missing < got.values.size());
  }
}

TEST_CASE("a gradient is kept where the spacing is whole, at the edges too", "[data][levels]") {
  // 33 points: 32 cells, spacings 2, 4, 8 exactly; a linear field's tent average is the field
  // at the level point (the tent is symmetric on an even lattice; narrowed, not cut, at an
  // edge). Float rounding of values up to 100: 1e-4.
  Field fine{33, 9, 5, {}};
  const auto f = [](double i, double j, double k) { return 0.5 * i - 0.25 * j + 2.0 * k + 10.0; };
  for (std::size_t k = 0; k < 5; ++k)
    for (std::size_t j = 0; j < 9; ++j)
      for (std::size_t i = 0; i < 33; ++i)
        fine.values.push_back(float(f(double(i), double(j), double(k))));
  for (int level = 1; level <= 3; ++level) {
    const LevelGrid g{LevelAxis::of(33, false, level), LevelAxis::of(9, false, level),
                      LevelAxis::of(5, false, level), level};
    const Field got = restrictField(fine, g);
    for (std::size_t k = 0; k < g.z.points; ++k)
      for (std::size_t j = 0; j < g.y.points; ++j)
        for (std::size_t i = 0; i < g.x.points; ++i)
          REQUIRE(got.values[i + g.x.points * (j + g.y.points * k)] ==
                  Approx(f(g.x.fineIndex(i), g.y.fineIndex(j), g.z.fineIndex(k))).margin(1e-4));
  }
}

TEST_CASE("a level built a slab at a time is the level built whole", "[data][levels]") {
  const Field fine = randomField(19, 13, 12, 0.15, 11u);
  for (int level = 1; level <= 2; ++level) {
    const LevelGrid g{LevelAxis::of(19, true, level), LevelAxis::of(13, false, level),
                      LevelAxis::of(12, false, level), level};
    const Field whole = restrictField(fine, g);
    for (std::size_t slab : {std::size_t(1), std::size_t(5)}) {
      LevelBuilder b(g);
      const std::size_t plane = fine.nx * fine.ny;
      for (std::size_t first = 0; first < fine.nz; first += slab) {
        const std::size_t count = std::min(slab, fine.nz - first);
        Field part{fine.nx,
                   fine.ny,
                   count,
                   {fine.values.begin() + std::ptrdiff_t(first * plane),
                    fine.values.begin() + std::ptrdiff_t((first + count) * plane)}};
        b.add(part, first);
      }
      const Field got = b.finish();
      for (std::size_t p = 0; p < got.values.size(); ++p)
        REQUIRE(((std::isnan(got.values[p]) && std::isnan(whole.values[p])) ||
                 got.values[p] == whole.values[p]));
    }
  }
}

TEST_CASE("a dataset at a level: same extent, axes read at the level's points, slabs read",
          "[data][levels]") {
  for (const bool global : {false, true}) {
    auto fine = std::make_shared<PlaneDataset>(41, 21, 9, global);
    auto level = levelDataset(fine, 2).value();
    REQUIRE(levelDataset(fine, 0).value() == fine);
    REQUIRE_FALSE(levelDataset(fine, kMostDetailLevel + 1).ok());
    const LevelGrid g = LevelGrid::of(*fine, 2);
    REQUIRE(level->longitude().size() == g.x.points);
    REQUIRE(level->latitude().size() == 6);  // 20 cells → 5
    REQUIRE(level->vertical().size() == 9);  // the file's levels, kept
    REQUIRE(level->latitude().values.front() == fine->latitude().values.front());
    REQUIRE(level->latitude().values.back() == fine->latitude().values.back());
    REQUIRE(level->vertical().values.back() == fine->vertical().values.back());
    REQUIRE(level->longitude().wraps == global);
    REQUIRE(level->latitude().uniform);
    REQUIRE_FALSE(level->vertical().uniform);  // the stretched levels stay stretched
    REQUIRE(level->vertical().values == fine->vertical().values);
    REQUIRE(level->extent() == fine->extent());
    REQUIRE(level->groundHeight().size() == g.x.points * g.y.points);
    const int before = fine->reads;
    const Field step = level->readStep("v", 0).value();
    REQUIRE(fine->reads > before);  // by slabs of the file's levels
    REQUIRE(step.nx == g.x.points);
    REQUIRE(step.nz == 9);
    // Away from a wrapping seam the plane is kept (whole spacings: 40 cells around or along
    // and 20 halved twice).
    const Field want = restrictField(fine->readStep("v", 0).value(), g);
    for (std::size_t p = 0; p < step.values.size(); ++p) REQUIRE(step.values[p] == want.values[p]);
    // A range of its levels reads only the file's levels under their tents, and is the step's.
    const int whole = fine->reads;
    const Field top = level->readLevels("v", 0, 8, 1).value();
    REQUIRE(fine->reads == whole + 1);
    const std::size_t plane = g.x.points * g.y.points;
    for (std::size_t p = 0; p < plane; ++p) REQUIRE(top.values[p] == step.values[8 * plane + p]);
    if (!global)
      REQUIRE(step.values[1 + g.x.points * (1 + g.y.points * 4)] ==
              Approx(PlaneDataset::value(4, 4, 4)).margin(1e-4));
  }
}

namespace {

// A data file for the cache to key on (its contents are not read: PlaneDataset makes the
// values), and a cache folder, both fresh.
struct CacheScratch {
  std::filesystem::path dir, file, root;
  CacheScratch() {
    dir =
        std::filesystem::temp_directory_path() / ("atmo_level_cache_" + std::to_string(::getpid()));
    std::filesystem::remove_all(dir);
    std::filesystem::create_directories(dir);
    file = dir / "data.nc";
    std::ofstream(file) << "data";
    root = dir / "cache";
  }
  ~CacheScratch() { std::filesystem::remove_all(dir); }
  std::size_t cached() const {
    std::size_t n = 0;
    std::error_code ec;
    for (const auto& e : std::filesystem::recursive_directory_iterator(root, ec))
      n += e.path().extension() == ".lvl";
    return n;
  }
};

class FilePlane final : public Dataset {
 public:
  FilePlane(const std::string& path, std::shared_ptr<PlaneDataset> plane)
      : plane_(std::move(plane)) {
    source_ = path;
    lon_ = plane_->longitude();
    lat_ = plane_->latitude();
    vertical_ = plane_->vertical();
    time_ = plane_->time();
    variables_ = plane_->variables();
  }
  Result<Field> readStep(const std::string& n, std::size_t s) const override {
    return plane_->readStep(n, s);
  }
  Result<Field> readLevels(const std::string& n, std::size_t s, std::size_t f,
                           std::size_t c) const override {
    return plane_->readLevels(n, s, f, c);
  }
  std::shared_ptr<PlaneDataset> plane_;
};

}  // namespace

TEST_CASE(
    "the level cache: built once with the coarser levels, served after, never stale, "
    "never fatal",
    "[data][levels][cache]") {
  CacheScratch s;
  auto plane = std::make_shared<PlaneDataset>(41, 21, 9, false);
  auto fine = std::make_shared<FilePlane>(s.file.string(), plane);
  const Field first = levelDataset(fine, 1, s.root).value()->readStep("v", 0).value();
  const int afterBuild = plane->reads;
  REQUIRE(afterBuild > 0);
  // Levels 1 up to the coarsest were built in that one pass and kept.
  REQUIRE(s.cached() == std::size_t(coarsestLevel(*fine)));
  // Served from the cache: the file is not read again, the values are the same.
  const Field again = levelDataset(fine, 1, s.root).value()->readStep("v", 0).value();
  REQUIRE(plane->reads == afterBuild);
  REQUIRE(again.values == first.values);
  const Field coarser = levelDataset(fine, 2, s.root).value()->readStep("v", 0).value();
  REQUIRE(plane->reads == afterBuild);
  REQUIRE(coarser.values ==
          restrictField(plane->readStep("v", 0).value(), LevelGrid::of(*fine, 2)).values);
  const int before = plane->reads;
  // A part of a cached step is read from the cache too.
  const Field top = levelDataset(fine, 1, s.root).value()->readLevels("v", 0, 4, 1).value();
  REQUIRE(plane->reads == before);
  const std::size_t planeSize = first.nx * first.ny;
  for (std::size_t p = 0; p < planeSize; ++p)
    REQUIRE(top.values[p] == first.values[4 * planeSize + p]);
  // A window of a cached step is read from the cache too, row by row, across the seam of
  // nothing (this grid does not wrap), equal to the step's own columns.
  const ColumnWindow w{3, 7, 2, 5};
  const Field part = levelDataset(fine, 1, s.root).value()->readWindow("v", 0, w, 2, 3).value();
  REQUIRE(plane->reads == before);
  REQUIRE(part.nx == 7);
  REQUIRE(part.ny == 5);
  REQUIRE(part.nz == 3);
  for (std::size_t k = 0; k < 3; ++k)
    for (std::size_t j = 0; j < 5; ++j)
      for (std::size_t i = 0; i < 7; ++i)
        REQUIRE(part.values[i + 7 * (j + 5 * k)] ==
                first.values[(3 + i) + first.nx * ((2 + j) + first.ny * (2 + k))]);
  SECTION("a changed data file is never served from the old cache") {
    std::ofstream(s.file, std::ios::app) << "changed";
    (void)levelDataset(fine, 1, s.root).value()->readStep("v", 0).value();
    REQUIRE(plane->reads > before);
  }
  SECTION("a corrupt cache file is removed and built again") {
    for (const auto& e : std::filesystem::recursive_directory_iterator(s.root))
      if (e.path().filename().string().find("-L1-") != std::string::npos)
        std::filesystem::resize_file(e.path(), 100);
    const Field rebuilt = levelDataset(fine, 1, s.root).value()->readStep("v", 0).value();
    REQUIRE(plane->reads > before);
    REQUIRE(rebuilt.values == first.values);
    REQUIRE(s.cached() == std::size_t(coarsestLevel(*fine)));
  }
  SECTION("a cache that cannot be written: the data is read as without one") {
    const auto blocked = s.file / "cache";  // under a regular file: cannot be made
    const Field plain = levelDataset(fine, 1, blocked).value()->readStep("v", 0).value();
    REQUIRE(plain.values == first.values);
  }
  SECTION("built ahead: each level once, then reused") {
    std::filesystem::remove_all(s.root);
    const CachedStep made = buildLevelCache(*fine, "v", 0, 1, s.root).value();
    REQUIRE(made.built == std::size_t(coarsestLevel(*fine)));
    REQUIRE(made.reused == 0);
    const CachedStep kept = buildLevelCache(*fine, "v", 0, 1, s.root).value();
    REQUIRE(kept.built == 0);
    REQUIRE(kept.reused == made.built);
    REQUIRE_FALSE(buildLevelCache(*fine, "v", 3, 1, s.root).ok());        // one step only
    REQUIRE_FALSE(buildLevelCache(*plane, "v", 0, 1, s.root).ok());       // not a file
    REQUIRE_FALSE(buildLevelCache(*fine, "v", 0, 1, s.file / "x").ok());  // unwritable
  }
}

TEST_CASE("a window of a grid: its own points, its extent, read as the window only",
          "[data][levels][window]") {
  for (const bool global : {false, true}) {
    INFO((global ? "global" : "regional"));
    auto plane = std::make_shared<PlaneDataset>(40, 20, 6, global);
    // Across the seam where the longitude wraps (columns 35 .. 39, then 0 .. 4).
    const ColumnWindow w = global ? ColumnWindow{35, 10, 4, 9} : ColumnWindow{12, 10, 4, 9};
    const auto d = windowDataset(plane, w).value();
    REQUIRE(d->longitude().size() == 10);
    REQUIRE(d->latitude().size() == 9);
    REQUIRE(d->vertical().values == plane->vertical().values);
    REQUIRE_FALSE(d->longitude().wraps);
    // The window's longitudes ascend, a turn on past the seam; its latitudes are the grid's.
    for (std::size_t i = 0; i < 10; ++i) {
      const std::size_t at = (w.x0 + i) % 40;
      const double turn = w.x0 + i >= 40 ? 2.0 * std::numbers::pi : 0.0;
      REQUIRE(d->longitude().values[i] == plane->longitude().values[at] + turn);
    }
    for (std::size_t j = 0; j < 9; ++j)
      REQUIRE(d->latitude().values[j] == plane->latitude().values[4 + j]);
    // The extent is that of its outer points (its west taken into −180° .. 180°).
    CHECK(std::remainder(d->extent().westRadians() - d->longitude().values.front(),
                         2.0 * std::numbers::pi) == Approx(0.0).margin(1e-12));
    CHECK(d->extent().widthRadians() ==
          Approx(d->longitude().values.back() - d->longitude().values.front()).margin(1e-12));
    CHECK(d->extent().southRadians() == Approx(d->latitude().values.front()).margin(1e-12));
    // Values and ground: the grid's at the window's columns, every level.
    const Field f = d->readStep("v", 0).value();
    REQUIRE(f.nx == 10);
    REQUIRE(f.nz == 6);
    for (std::size_t k = 0; k < 6; ++k)
      for (std::size_t j = 0; j < 9; ++j)
        for (std::size_t i = 0; i < 10; ++i)
          REQUIRE(f.values[i + 10 * (j + 9 * k)] ==
                  float(PlaneDataset::value((w.x0 + i) % 40, 4 + j, k)));
    for (std::size_t j = 0; j < 9; ++j)
      for (std::size_t i = 0; i < 10; ++i)
        REQUIRE(d->groundHeight()[i + 10 * j] == float(10 * ((w.x0 + i) % 40) + 4 + j));
    // Levels of it, and a window of the window (one of the grid's).
    const Field top = d->readLevels("v", 0, 5, 1).value();
    REQUIRE(top.nz == 1);
    REQUIRE(top.values[0] == float(PlaneDataset::value(w.x0 % 40, 4, 5)));
    const Field inner = d->readWindow("v", 0, ColumnWindow{6, 3, 1, 2}, 0, 2).value();
    REQUIRE(inner.values[0] == float(PlaneDataset::value((w.x0 + 6) % 40, 5, 0)));
    REQUIRE(inner.values.back() == float(PlaneDataset::value((w.x0 + 8) % 40, 6, 1)));
  }
  auto plane = std::make_shared<PlaneDataset>(40, 20, 6, false);
  // The whole grid is the grid itself; a window off the grid, or of one point, is refused.
  REQUIRE(windowDataset(plane, ColumnWindow{0, 40, 0, 20}).value() == plane);
  REQUIRE_FALSE(windowDataset(plane, ColumnWindow{35, 10, 0, 5}).ok());  // past the east edge
  REQUIRE_FALSE(windowDataset(plane, ColumnWindow{0, 1, 0, 5}).ok());
  REQUIRE_FALSE(windowDataset(plane, ColumnWindow{0, 5, 18, 3}).ok());
  REQUIRE_FALSE(plane->readWindow("v", 0, ColumnWindow{38, 4, 0, 2}, 0, 1).ok());
}

TEST_CASE("levels in their columns: a level's heights are averaged with its values",
          "[data][levels][columns]") {
  // tests/support/ridge_dataset.hpp: terrain-following levels over a 3 km ridge. At level 1
  // each node's height is the tent average of the file's heights under it (the same tent as
  // its value: restrictField of the heights as a field), so the level's columns rise and a
  // node lies at the mean height of what it averages.
  auto fine = std::make_shared<const atmo::test::RidgeColumns>();
  REQUIRE(fine->columnLevels());
  REQUIRE(coarsestLevel(*fine) >= 2);
  const Field whole = fine->readStep("fog", 0).value();
  for (int level : {1, 2}) {
    INFO("level " << level);
    const auto d = levelDataset(fine, level, {}).value();
    CHECK(d->columnLevels());
    const LevelGrid grid = LevelGrid::of(*fine, level);
    const Field f = d->readStep("fog", 0).value();
    REQUIRE(f.heights);
    const Field values = restrictField(whole, grid);
    const Field heights = restrictField(Field{whole.nx, whole.ny, whole.nz, *whole.heights}, grid);
    REQUIRE(f.heights->size() == heights.values.size());
    const std::size_t plane = f.nx * f.ny;
    for (std::size_t q = 0; q < f.values.size(); ++q) {
      // 2e-3 m: float sums of heights up to 12 km.
      REQUIRE(double((*f.heights)[q]) == Approx(double(heights.values[q])).margin(2e-3));
      REQUIRE(f.values[q] == Approx(values.values[q]).margin(1e-6));
      if (q >= plane) REQUIRE((*f.heights)[q] > (*f.heights)[q - plane]);
    }
    // Within the file's bounds (the hull the renderers clip to).
    const auto [lo, hi] = fine->levelBounds();
    CHECK(double(*std::min_element(f.heights->begin(), f.heights->end())) >= lo);
    CHECK(double(*std::max_element(f.heights->begin(), f.heights->end())) <= hi);
    // A window's heights are the step's under it.
    const ColumnWindow w{3, 5, 2, 4};
    const Field part = d->readWindow("fog", 0, w, 2, 6).value();
    REQUIRE(part.heights);
    for (std::size_t k = 0; k < 6; ++k)
      for (std::size_t j = 0; j < w.ny; ++j)
        for (std::size_t i = 0; i < w.nx; ++i)
          REQUIRE((*part.heights)[i + w.nx * (j + w.ny * k)] ==
                  (*f.heights)[(w.x0 + i) + f.nx * ((w.y0 + j) + f.ny * (2 + k))]);
  }
  // The level cache keeps values only: such levels are built from the file, and asking for
  // them to be kept says so.
  auto kept = buildLevelCache(*fine, "fog", 0, 1, std::filesystem::temp_directory_path());
  REQUIRE_FALSE(kept.ok());
  CHECK(kept.error().message.find("not kept in the level cache") != std::string::npos);
}
