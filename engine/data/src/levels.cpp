#include "atmoglobe/data/levels.hpp"

#include "level_cache.hpp"

#include <fmt/format.h>
#include <spdlog/spdlog.h>
#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <cassert>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <limits>
#include <numbers>

namespace atmo::data {

LevelAxis LevelAxis::of(std::size_t finePoints, bool wraps, int level) {
  assert(level >= 0);
  LevelAxis a;
  a.finePoints = finePoints;
  a.wraps = wraps;
  a.points = finePoints;
  if (finePoints <= 1 || level == 0) return a;
  const std::size_t cells = wraps ? finePoints : finePoints - 1;
  // A wrapping axis keeps four cells at least (a ring of fewer is no longer round).
  const std::size_t least = wraps ? std::min<std::size_t>(4, cells) : 1;
  const double halved = std::ldexp(double(cells), -std::min(level, 60));
  const std::size_t kept = std::max<std::size_t>(least, std::size_t(std::ceil(halved - 1e-9)));
  a.points = wraps ? kept : kept + 1;
  a.spacing = double(cells) / double(kept);
  return a;
}

std::vector<std::vector<LevelAxis::Tap>> LevelAxis::taps() const {
  std::vector<std::vector<Tap>> out(points);
  const auto n = std::ptrdiff_t(finePoints);
  for (std::size_t i = 0; i < points; ++i) {
    const double c = fineIndex(i);
    // The tent's radius: the spacing, but no further than the grid's edge, so that the tent
    // stays symmetric about its point (a one-sided tent would move an edge value inwards, by a
    // third of a cell on a gradient); the first and last points are the file's own.
    const double radius = wraps ? spacing : std::min({spacing, c, double(finePoints - 1) - c});
    if (radius < 1.0) {
      out[i].push_back({std::size_t(std::lround(c)), 1.0f});
      continue;
    }
    // Every file point strictly inside the tent; at spacing 1 only c itself.
    const auto lo = std::ptrdiff_t(std::floor(c - radius)) + 1;
    const auto hi = std::ptrdiff_t(std::ceil(c + radius)) - 1;
    for (std::ptrdiff_t j = lo; j <= hi; ++j) {
      const double w = 1.0 - std::abs(double(j) - c) / radius;
      if (w <= 1e-12) continue;
      const std::ptrdiff_t f = wraps ? ((j % n) + n) % n : j;
      out[i].push_back({std::size_t(f), float(w)});
    }
  }
  return out;
}

LevelGrid LevelGrid::of(const Dataset& d, int level) {
  // The vertical keeps its levels (levels.hpp): halved with the others, it cost a far view of
  // the 2000×2000×100 storm a covered RMSE of 26.6 against the file's level, kept 2.2, at 0.5 px
  // (docs/BENCHMARKS.md, "Session 19").
  return {LevelAxis::of(d.longitude().size(), d.longitude().wraps, level),
          LevelAxis::of(d.latitude().size(), false, level),
          LevelAxis::of(d.vertical().size(), false, 0), level};
}

int coarsestLevel(const Dataset& d) {
  for (int level = 0; level < kMostDetailLevel; ++level) {
    const LevelGrid a = LevelGrid::of(d, level), b = LevelGrid::of(d, level + 1);
    if (a.x.points == b.x.points && a.y.points == b.y.points) return level;
  }
  return kMostDetailLevel;
}

namespace {
std::vector<double> totals(const std::vector<std::vector<LevelAxis::Tap>>& taps) {
  std::vector<double> out;
  out.reserve(taps.size());
  for (const auto& list : taps) {
    double s = 0.0;
    for (const auto& t : list) s += double(t.weight);
    out.push_back(s);
  }
  return out;
}
}  // namespace

LevelBuilder::LevelBuilder(const LevelGrid& grid)
    : grid_(grid),
      tx_(grid.x.taps()),
      ty_(grid.y.taps()),
      tz_(grid.z.taps()),
      byFineLevel_(grid.z.finePoints),
      sum_(grid.points(), 0.0f),
      validWeight_(grid.points(), 0.0f),
      totalX_(totals(tx_)),
      totalY_(totals(ty_)),
      totalZ_(totals(tz_)) {
  for (std::size_t k = 0; k < tz_.size(); ++k)
    for (const auto& t : tz_[k]) byFineLevel_[t.fine].push_back({k, t.weight});
}

// One file level's x pass over each row, then y pass into the level's plane: Σ w·v over the
// valid values and Σ w of their weights, per level point.
void LevelBuilder::restrictPlane(const float* level, std::size_t nx, std::size_t ny,
                                 std::vector<float>& planeSum, std::vector<float>& planeWeight) {
  const std::size_t cx = grid_.x.points, cy = grid_.y.points;
  std::vector<float>& rowSum = rowSum_;  // the x pass, kept between levels (no allocation each)
  std::vector<float>& rowWeight = rowWeight_;
  rowSum.resize(ny * cx);
  rowWeight.resize(ny * cx);
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, ny), [&](const auto& rows) {
    for (std::size_t j = rows.begin(); j != rows.end(); ++j) {
      const float* row = level + j * nx;
      for (std::size_t i = 0; i < cx; ++i) {
        float s = 0.0f, w = 0.0f;
        for (const auto& t : tx_[i]) {
          const float v = row[t.fine];
          if (!std::isnan(v)) {
            s += t.weight * v;
            w += t.weight;
          }
        }
        rowSum[j * cx + i] = s;
        rowWeight[j * cx + i] = w;
      }
    }
  });
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, cy), [&](const auto& rows) {
    for (std::size_t j = rows.begin(); j != rows.end(); ++j) {
      float* ps = planeSum.data() + j * cx;
      float* pw = planeWeight.data() + j * cx;
      std::fill(ps, ps + cx, 0.0f);
      std::fill(pw, pw + cx, 0.0f);
      for (const auto& t : ty_[j])
        for (std::size_t i = 0; i < cx; ++i) {
          ps[i] += t.weight * rowSum[t.fine * cx + i];
          pw[i] += t.weight * rowWeight[t.fine * cx + i];
        }
    }
  });
}

void LevelBuilder::add(const Field& slab, std::size_t first) {
  assert(slab.nx == grid_.x.finePoints && slab.ny == grid_.y.finePoints);
  assert(first >= next_ && first + slab.nz <= grid_.z.finePoints);
  const std::size_t nx = slab.nx, ny = slab.ny, plane = grid_.x.points * grid_.y.points;
  // Levels in their columns (Field::heights): each node's height is averaged under the same
  // tents as the values (all of them: a height is never missing), so a level's columns rise
  // as the file's do and its nodes lie at the mean height of the values they average.
  const bool heights = slab.heights != nullptr;
  if (heights && heightSum_.empty()) {
    heightSum_.assign(grid_.points(), 0.0f);
    heightWeight_.assign(grid_.points(), 0.0f);
  }
  // Per file level, its plane (restrictPlane), added to the level planes whose tents hold it.
  std::vector<float> planeSum(plane), planeWeight(plane), hSum, hWeight;
  if (heights) {
    hSum.resize(plane);
    hWeight.resize(plane);
  }
  for (std::size_t fz = 0; fz < slab.nz; ++fz) {
    const auto& targets = byFineLevel_[first + fz];
    if (targets.empty()) continue;
    restrictPlane(slab.values.data() + fz * nx * ny, nx, ny, planeSum, planeWeight);
    if (heights) restrictPlane(slab.heights->data() + fz * nx * ny, nx, ny, hSum, hWeight);
    for (const auto& [k, w] : targets) {
      float* s = sum_.data() + k * plane;
      float* v = validWeight_.data() + k * plane;
      for (std::size_t p = 0; p < plane; ++p) {
        s[p] += w * planeSum[p];
        v[p] += w * planeWeight[p];
      }
      if (!heights) continue;
      float* hs = heightSum_.data() + k * plane;
      float* hw = heightWeight_.data() + k * plane;
      for (std::size_t p = 0; p < plane; ++p) {
        hs[p] += w * hSum[p];
        hw[p] += w * hWeight[p];
      }
    }
  }
  next_ = first + slab.nz;
}

std::pair<std::size_t, std::size_t> LevelBuilder::fineLevels(std::size_t first,
                                                             std::size_t count) const {
  assert(count > 0 && first + count <= tz_.size());
  std::size_t lo = SIZE_MAX, hi = 0;
  for (std::size_t k = first; k < first + count; ++k)
    for (const auto& t : tz_[k]) {
      lo = std::min(lo, t.fine);
      hi = std::max(hi, t.fine);
    }
  return {lo, hi};
}

Field LevelBuilder::finish(std::size_t first, std::size_t count) {
  const std::size_t cx = grid_.x.points, cy = grid_.y.points;
  count = std::min(count, grid_.z.points - first);
  assert(next_ > fineLevels(first, count).second);
  Field f{cx, cy, count, {}};
  f.values.resize(cx * cy * count);
  constexpr float kMissing = std::numeric_limits<float>::quiet_NaN();
  for (std::size_t k = 0; k < count; ++k)
    for (std::size_t j = 0; j < cy; ++j)
      for (std::size_t i = 0; i < cx; ++i) {
        const std::size_t p = i + cx * (j + cy * (first + k));
        const double total = totalX_[i] * totalY_[j] * totalZ_[first + k];
        const double valid = validWeight_[p];
        // (A relative tolerance: the sums are float, the totals double.)
        f.values[i + cx * (j + cy * k)] = valid > 0.0 && valid >= 0.5 * total * (1.0 - 1e-5)
                                              ? float(double(sum_[p]) / valid)
                                              : kMissing;
      }
  if (!heightSum_.empty()) {
    std::vector<float> z(cx * cy * count);
    const std::size_t plane = cx * cy;
    for (std::size_t q = 0; q < z.size(); ++q)
      z[q] = float(double(heightSum_[q + plane * first]) / double(heightWeight_[q + plane * first]));
    f.heights = std::make_shared<const std::vector<float>>(std::move(z));
  }
  for (auto* v : {&sum_, &validWeight_, &heightSum_, &heightWeight_, &rowSum_, &rowWeight_}) {
    v->clear();
    v->shrink_to_fit();
  }
  return f;
}

Field restrictField(const Field& fine, const LevelGrid& grid) {
  LevelBuilder b(grid);
  b.add(fine, 0);
  return b.finish();
}

namespace {

// An axis' coordinates at a level: the file's, read linearly at the level's fractional indices
// (a wrapping longitude's last cell runs on to the first point, a turn later).
Axis axisAtLevel(const Axis& fine, const LevelAxis& a) {
  Axis out = fine;
  out.values.clear();
  const std::size_t n = fine.size();
  for (std::size_t i = 0; i < a.points; ++i) {
    const double c = a.fineIndex(i);
    const auto j = std::min<std::size_t>(std::size_t(std::floor(c)), n - 1);
    const double t = c - double(j);
    double next = 0.0;
    if (j + 1 < n) {
      next = fine.values[j + 1];
    } else {
      next = fine.wraps ? fine.values[0] + 2.0 * std::numbers::pi : fine.values[j];
    }
    out.values.push_back(t == 0.0 ? fine.values[j] : fine.values[j] + (next - fine.values[j]) * t);
  }
  out.classify();
  out.wraps = fine.wraps;
  return out;
}

// The file's levels [lo, hi] read a slab at a time (64 MB of floats, one level at least, a
// whole number of the file's chunks: Dataset::levelSlab) into every builder: one pass over the
// file for any number of levels.
// With @p progress, a whole step's build (seconds on a large file) says how far it is, every
// 2 s after the first 2 s.
Status feedBuilders(const Dataset& fine, const std::string& name, std::size_t step, std::size_t lo,
                    std::size_t hi, std::vector<LevelBuilder*> builders,
                    const std::string& progress = {}) {
  const std::size_t nx = fine.longitude().size(), ny = fine.latitude().size();
  // Whole chunks of the file where it has them (a whole step's build starts at level 0, a
  // chunk's edge), so each chunk is decompressed once.
  const std::size_t perSlab = fine.levelSlab(name);
  using Clock = std::chrono::steady_clock;
  auto said = Clock::now();
  for (std::size_t first = lo; first <= hi; first += perSlab) {
    if (!progress.empty() && Clock::now() - said > std::chrono::seconds(2)) {
      spdlog::info("{}: {:.0f} % of the file's levels read", progress,
                   100.0 * double(first - lo) / double(hi + 1 - lo));
      said = Clock::now();
    }
    const std::size_t count = std::min(perSlab, hi + 1 - first);
    auto slab = fine.readLevels(name, step, first, count);
    if (!slab) return slab.error();
    if (slab->nx != nx || slab->ny != ny || slab->nz != count)
      return makeError(
          fmt::format("{}: '{}' step {} levels {}..{} came as {}x{}x{}, expected "
                      "{}x{}x{}",
                      fine.source(), name, step, first, first + count - 1, slab->nx, slab->ny,
                      slab->nz, nx, ny, count));
    for (LevelBuilder* b : builders) b->add(slab.value(), first);
  }
  return Ok{};
}

// Levels @p levels of one step, whole, in one pass over the file.
Result<std::vector<Field>> buildSteps(const Dataset& fine, const std::string& name,
                                      std::size_t step, const std::vector<int>& levels) {
  std::vector<LevelBuilder> builders;
  builders.reserve(levels.size());
  for (int l : levels) builders.emplace_back(LevelGrid::of(fine, l));
  std::vector<LevelBuilder*> all;
  for (auto& b : builders) all.push_back(&b);
  const std::string what =
      fmt::format("{}: building {} step {} at level{} {}", fine.source(), name, step,
                  levels.size() > 1 ? "s" : "",
                  levels.size() > 1 ? fmt::format("{}..{}", levels.front(), levels.back())
                                    : std::to_string(levels.front()));
  spdlog::info("{} from the file's {}x{}x{} points", what, fine.longitude().size(),
               fine.latitude().size(), fine.vertical().size());
  if (auto s = feedBuilders(fine, name, step, 0, fine.vertical().size() - 1, all, what); !s)
    return s.error();
  std::vector<Field> out;
  for (auto& b : builders) out.push_back(b.finish());
  return out;
}

class LevelDataset final : public Dataset {
 public:
  LevelDataset(std::shared_ptr<const Dataset> fine, int level, std::optional<LevelCache> cache)
      : fine_(std::move(fine)), grid_(LevelGrid::of(*fine_, level)), cache_(std::move(cache)) {
    const Dataset& d = *fine_;
    describeAs(d);
    lon_ = axisAtLevel(d.longitude(), grid_.x);
    lat_ = axisAtLevel(d.latitude(), grid_.y);
    vertical_ = axisAtLevel(d.vertical(), grid_.z);
    if (!d.groundHeight().empty()) {
      const LevelGrid ground{grid_.x, grid_.y, LevelAxis::of(1, false, level), level};
      Field g{d.longitude().size(), d.latitude().size(), 1, d.groundHeight()};
      groundMeters_ = restrictField(g, ground).values;
    }
  }

  Result<Field> readStep(const std::string& name, std::size_t step) const override {
    return readLevels(name, step, 0, grid_.z.points);
  }

  // From the cache where the step is there; a whole step otherwise built with every coarser
  // level in one pass and kept; a part of one built alone from the file's levels under its
  // tents (the storm track's lowest levels), not kept.
  Result<Field> readLevels(const std::string& name, std::size_t step, std::size_t levelFirst,
                           std::size_t levelCount) const override {
    if (auto v = fine_->variable(name); !v) return v.error();
    if (auto s = checkLevels(step, levelFirst, levelCount); !s) return s.error();
    const std::size_t nx = grid_.x.points, ny = grid_.y.points, nz = grid_.z.points;
    if (cache_)
      if (auto hit = cache_->read(name, grid_.level, step, nx, ny, nz, levelFirst, levelCount))
        return std::move(*hit);
    if (cache_ && levelFirst == 0 && levelCount == nz) {
      std::vector<int> levels;
      for (int l = grid_.level; l <= coarsestLevel(*fine_); ++l)
        if (l == grid_.level || !cacheHas(name, l, step)) levels.push_back(l);
      auto built = buildSteps(*fine_, name, step, levels);
      if (!built) return built.error();
      for (std::size_t i = 0; i < levels.size(); ++i)
        if (!cache_->write(name, levels[i], step, (*built)[i])) break;
      return std::move(built->front());
    }
    LevelBuilder builder(grid_);
    const auto [lo, hi] = builder.fineLevels(levelFirst, levelCount);
    if (auto s = feedBuilders(*fine_, name, step, lo, hi, {&builder}); !s) return s.error();
    return builder.finish(levelFirst, levelCount);
  }

  // The window's rows from the cache; else the whole step (built and kept, as readLevels does)
  // and the window kept of it.
  Result<Field> readWindow(const std::string& name, std::size_t step, const ColumnWindow& w,
                           std::size_t first, std::size_t count) const override {
    if (auto v = fine_->variable(name); !v) return v.error();
    if (auto s = checkLevels(step, first, count); !s) return s.error();
    if (auto s = checkWindow(w); !s) return s.error();
    const std::size_t nx = grid_.x.points, ny = grid_.y.points, nz = grid_.z.points;
    if (cache_)
      if (auto hit = cache_->readWindow(name, grid_.level, step, nx, ny, nz, w, first, count))
        return std::move(*hit);
    // (A whole step is what the cache keeps, so it is read whole, then its levels asked for.)
    auto whole = readLevels(name, step, 0, nz);
    if (!whole) return whole.error();
    const auto cut = [&](const Field& from) {
      Field f{w.nx, w.ny, nz, std::vector<float>(w.columns() * nz)};
      copyWindow(from, w, f, 0);
      f.nz = count;
      f.values.erase(f.values.begin(), f.values.begin() + std::ptrdiff_t(first * w.columns()));
      f.values.resize(count * w.columns());
      return f;
    };
    Field f = cut(whole.value());
    if (whole->heights)  // levels in their columns: the window's heights beside its values
      f.heights = std::make_shared<const std::vector<float>>(
          cut(Field{whole->nx, whole->ny, whole->nz, *whole->heights}).values);
    return f;
  }

 private:
  bool cacheHas(const std::string& name, int level, std::size_t step) const {
    const LevelGrid g = LevelGrid::of(*fine_, level);
    return cache_->has(name, level, step, g.x.points, g.y.points, g.z.points);
  }

  std::shared_ptr<const Dataset> fine_;
  LevelGrid grid_;
  std::optional<LevelCache> cache_;
};

}  // namespace

std::filesystem::path levelCacheFolder() {
  if (const char* dir = std::getenv("ATMOGLOBE_CACHE_DIR"))
    return std::string(dir) == "off" ? std::filesystem::path() : std::filesystem::path(dir);
  if (const char* xdg = std::getenv("XDG_CACHE_HOME"); xdg && *xdg)
    return std::filesystem::path(xdg) / "atmoglobe" / "levels";
  if (const char* home = std::getenv("HOME"); home && *home)
    return std::filesystem::path(home) / ".cache" / "atmoglobe" / "levels";
  return {};
}

Result<std::shared_ptr<const Dataset>> levelDataset(std::shared_ptr<const Dataset> fine, int level,
                                                    const std::filesystem::path& cacheRoot) {
  assert(fine);
  if (level < 0 || level > kMostDetailLevel)
    return makeUsageError(fmt::format("--level {}: expected 0 .. {}", level, kMostDetailLevel));
  if (level == 0) return fine;
  // The cache keeps a level's values, not the heights of levels in their columns: such a
  // level is built from the file each time it is read.
  auto cache = fine->columnLevels() ? std::nullopt : LevelCache::of(cacheRoot, fine->source());
  return std::shared_ptr<const Dataset>(
      std::make_shared<LevelDataset>(std::move(fine), level, std::move(cache)));
}

Result<CachedStep> buildLevelCache(const Dataset& fine, const std::string& variable,
                                   std::size_t step, int first,
                                   const std::filesystem::path& cacheRoot) {
  if (auto v = fine.variable(variable); !v) return v.error();
  if (step >= std::max<std::size_t>(fine.time().size(), 1))
    return makeUsageError(fmt::format("{}: step {} out of range 0..{}", fine.source(), step,
                                      std::max<std::size_t>(fine.time().size(), 1) - 1));
  if (fine.columnLevels())
    return makeError(fmt::format("{}: levels in their columns (terrain-following, hybrid) are "
                                 "not kept in the level cache yet; each level is built from the "
                                 "file when it is read (or open it with --resample)",
                                 fine.source()));
  const auto cache = LevelCache::of(cacheRoot, fine.source());
  if (!cache)
    return makeError(
        fmt::format("{}: not a data file whose levels can be kept (a file, not "
                    "synthetic data or a folder), or no cache folder",
                    fine.source()));
  CachedStep done;
  std::vector<int> levels;
  for (int l = std::max(first, 1); l <= coarsestLevel(fine); ++l) {
    const LevelGrid g = LevelGrid::of(fine, l);
    if (cache->has(variable, l, step, g.x.points, g.y.points, g.z.points))
      ++done.reused;
    else
      levels.push_back(l);
  }
  if (levels.empty()) return done;
  auto built = buildSteps(fine, variable, step, levels);
  if (!built) return built.error();
  for (std::size_t i = 0; i < levels.size(); ++i) {
    if (!cache->write(variable, levels[i], step, (*built)[i]))
      return makeError(fmt::format("{}: the level cache {} cannot be written", fine.source(),
                                   cache->folder().string()));
    ++done.built;
  }
  return done;
}

}  // namespace atmo::data
