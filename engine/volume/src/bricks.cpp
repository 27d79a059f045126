#include "atmoglobe/volume/bricks.hpp"

#include "brick_view.hpp"

#include <algorithm>
#include <cassert>
#include <cmath>
#include <limits>
#include <set>
#include <utility>

#include <sys/resource.h>
#include <sys/syscall.h>
#include <unistd.h>

#include <fmt/format.h>
#include <glm/geometric.hpp>
#include <tbb/parallel_for.h>

#include "atmoglobe/data/netcdf_lock.hpp"
#include "atmoglobe/geo/earth.hpp"

namespace atmo::volume {

namespace {

std::size_t cellsOf(const data::LevelAxis& a) {
  return std::max<std::size_t>(a.wraps ? a.points : a.points - 1, 1);
}

std::size_t bricksOf(std::size_t cells) { return (cells + kPageCells - 1) / kPageCells; }

// A brick's points along one axis of @p points (wrapping or not) as a window read with one
// more point each side where the axis has them: the window's first point and size, and where
// brick point i lies in it.
struct AxisWindow {
  std::size_t first = 0, size = 0, start = 0, points = 0;
  bool wraps = false, whole = false;
  std::size_t of(std::size_t i) const {
    const std::size_t p = start + i;
    if (!wraps) return std::min(p, points - 1) - first;
    if (whole) return p % points;
    return i + 1;  // the window starts one point before the brick
  }
};

AxisWindow axisWindow(std::size_t start, std::size_t points, bool wraps) {
  AxisWindow w;
  w.start = start;
  w.points = points;
  w.wraps = wraps;
  if (wraps) {
    w.whole = points <= kPagePoints + 2;
    w.first = w.whole ? 0 : (start + points - 1) % points;
    w.size = w.whole ? points : kPagePoints + 2;
    return w;
  }
  w.first = start == 0 ? 0 : start - 1;
  const std::size_t last = std::min(start + kPagePoints, points - 1);  // one past the brick's
  w.size = last - w.first + 1;
  return w;
}

// Each brick's skipping ranges: per sub-block and layer, over the sub-block's points at the
// layer's two levels where @p usable (empty: every point) is set: valid points and the missing
// ones filled from a valid neighbour, which trilinear filtering mixes into valid samples (as
// PreparedVolume's ranges count them).
void computeBrickRanges(Brick& b, std::size_t nz, const std::vector<std::uint8_t>& usable) {
  constexpr std::size_t S = kPageSubBlocks, P = kPagePoints;
  const std::size_t layers = nz - 1;
  b.layerMin.assign(S * S * layers, std::numeric_limits<float>::infinity());
  b.layerMax.assign(S * S * layers, -std::numeric_limits<float>::infinity());
  // Per level first (each sub-block's points at one level), then a layer joins two levels.
  std::vector<float> mn(S * S * nz, std::numeric_limits<float>::infinity());
  std::vector<float> mx(S * S * nz, -std::numeric_limits<float>::infinity());
  for (std::size_t k = 0; k < nz; ++k)
    for (std::size_t j = 0; j < P; ++j)
      for (std::size_t i = 0; i < P; ++i) {
        const std::size_t at = i + P * (j + P * k);
        if (!usable.empty() && usable[at] == 0) continue;
        const float v = b.values[at];
        // Point i lies in sub-block i / kBrickSize and, on its edge, in the one before.
        for (std::size_t sy = (j == 0 ? 0 : (j - 1) / kBrickSize); sy <= std::min(j / kBrickSize, S - 1); ++sy)
          for (std::size_t sx = (i == 0 ? 0 : (i - 1) / kBrickSize); sx <= std::min(i / kBrickSize, S - 1); ++sx) {
            const std::size_t s = sx + S * sy + S * S * k;
            mn[s] = std::min(mn[s], v);
            mx[s] = std::max(mx[s], v);
          }
      }
  for (std::size_t l = 0; l < layers; ++l)
    for (std::size_t s = 0; s < S * S; ++s) {
      b.layerMin[s + S * S * l] = std::min(mn[s + S * S * l], mn[s + S * S * (l + 1)]);
      b.layerMax[s + S * S * l] = std::max(mx[s + S * S * l], mx[s + S * S * (l + 1)]);
    }
}

// A missing point (x, y, z) of @p p with a valid one among its 26 neighbours (its value the
// neighbours' mean, PreparedVolume's fill).
bool nextToValid(const PreparedVolume& p, std::size_t x, std::size_t y, std::size_t z) {
  for (std::size_t k = z == 0 ? 0 : z - 1; k <= std::min(z + 1, p.nz() - 1); ++k)
    for (std::size_t j = y == 0 ? 0 : y - 1; j <= std::min(y + 1, p.ny() - 1); ++j)
      for (std::size_t i = x == 0 ? 0 : x - 1; i <= std::min(x + 1, p.nx() - 1); ++i)
        if (p.validityAt(i, j, k) != 0.0f) return true;
  return false;
}

}  // namespace

PageLayout PageLayout::of(const data::Dataset& fine) {
  PageLayout out;
  const int coarsest = std::min(data::coarsestLevel(fine), kMostPageLevels - 1);
  out.nz_ = fine.vertical().size();
  out.wraps_ = fine.longitude().wraps;
  for (int level = 0; level <= coarsest; ++level) {
    PageLevel l;
    l.grid = data::LevelGrid::of(fine, level);
    l.cellsX = cellsOf(l.grid.x);
    l.cellsY = cellsOf(l.grid.y);
    l.bricksX = bricksOf(l.cellsX);
    l.bricksY = bricksOf(l.cellsY);
    l.spacingX = l.grid.x.spacing;
    l.spacingY = l.grid.y.spacing;
    out.levels_.push_back(l);
  }
  std::size_t row = out.levels_[0].bricksY;  // the level map first
  for (PageLevel& l : out.levels_) {
    l.tableRow = row;
    row += l.bricksY;
  }
  out.tableHeight_ = row;
  return out;
}

PageLayout::BrickRange PageLayout::bricksOver(double x0, double x1, double y0, double y1,
                                              int level) const {
  const PageLevel& l = levels_[std::size_t(level)];
  // A margin of a thousandth of a cell: the shader's float division may land a point on the
  // shared edge in either brick.
  constexpr double kMargin = 1e-3;
  const auto range = [](double a, double b, double spacing, std::size_t bricks) {
    const double lo = a / spacing - kMargin, hi = b / spacing + kMargin;
    const auto first = std::size_t(std::clamp(std::floor(lo / double(kPageCells)), 0.0, double(bricks - 1)));
    const auto last = std::size_t(std::clamp(std::floor(hi / double(kPageCells)), 0.0, double(bricks - 1)));
    return std::pair{first, std::max(first, last)};
  };
  const auto [bx0, bx1] = range(x0, x1, l.spacingX, l.bricksX);
  const auto [by0, by1] = range(y0, y1, l.spacingY, l.bricksY);
  return {bx0, bx1, by0, by1};
}

PageLayout::BrickRange PageLayout::bricksUnder(std::size_t fbx, std::size_t fby, int level) const {
  const PageLevel& f = levels_[0];
  const double x0 = double(fbx * kPageCells), y0 = double(fby * kPageCells);
  const double x1 = std::min(x0 + double(kPageCells), double(f.cellsX));
  const double y1 = std::min(y0 + double(kPageCells), double(f.cellsY));
  return bricksOver(x0, x1, y0, y1, level);
}

namespace {
Result<Brick> brickOf(data::Field field, const AxisWindow& wx, const AxisWindow& wy,
                      const PageLayout& layout, const BrickKey& key, const std::string& label);
}  // namespace

namespace {
// @p key within @p layout's levels and bricks.
Status checkKey(const PageLayout& layout, const BrickKey& key) {
  if (key.level < 0 || key.level > layout.coarsest())
    return makeError(fmt::format("brick: level {} is outside 0..{}", key.level, layout.coarsest()));
  const PageLevel& l = layout.levels()[std::size_t(key.level)];
  if (key.bx >= l.bricksX || key.by >= l.bricksY)
    return makeError(fmt::format("brick: {}x{} is outside level {}'s {}x{} bricks", key.bx, key.by,
                                 key.level, l.bricksX, l.bricksY));
  return Ok{};
}
}  // namespace

Result<Brick> readBrick(const data::Dataset& level, const PageLayout& layout,
                        const std::string& variable, const BrickKey& key) {
  if (auto s = checkKey(layout, key); !s) return s.error();
  const PageLevel& l = layout.levels()[std::size_t(key.level)];
  if (level.longitude().size() != l.grid.x.points || level.latitude().size() != l.grid.y.points ||
      level.vertical().size() != layout.nz())
    return makeError(fmt::format("brick: {} is not level {}'s grid", level.source(), key.level));
  const AxisWindow wx = axisWindow(key.bx * kPageCells, l.grid.x.points, layout.wraps());
  const AxisWindow wy = axisWindow(key.by * kPageCells, l.grid.y.points, false);
  auto field = level.readWindow(variable, key.step, {wx.first, wx.size, wy.first, wy.size}, 0,
                                layout.nz());
  if (!field) return field.error();
  return brickOf(std::move(field.value()), wx, wy, layout, key, level.source());
}

Result<Brick> readBrick(const data::Field& step, const PageLayout& layout, const BrickKey& key) {
  if (auto s = checkKey(layout, key); !s) return s.error();
  const PageLevel& l = layout.levels()[std::size_t(key.level)];
  if (step.nx != l.grid.x.points || step.ny != l.grid.y.points || step.nz != layout.nz())
    return makeError(fmt::format("brick: a step of {}x{}x{} is not level {}'s grid", step.nx,
                                 step.ny, step.nz, key.level));
  const AxisWindow wx = axisWindow(key.bx * kPageCells, l.grid.x.points, layout.wraps());
  const AxisWindow wy = axisWindow(key.by * kPageCells, l.grid.y.points, false);
  const data::ColumnWindow w{wx.first, wx.size, wy.first, wy.size};
  data::Field f{w.nx, w.ny, step.nz, std::vector<float>(w.columns() * step.nz)};
  data::copyWindow(step, w, f, 0);
  return brickOf(std::move(f), wx, wy, layout, key, "a level's step");
}

Result<std::vector<Brick>> BrickSource::readFine(const std::vector<BrickKey>& keys, bool onPool) const {
  std::vector<Brick> out;
  if (keys.empty()) return out;
  const PageLevel& l = layout_.levels()[0];
  const std::size_t nx = l.grid.x.points, ny = l.grid.y.points, nz = layout_.nz();
  struct Part {
    AxisWindow wx, wy;
    data::Field field;
  };
  std::vector<Part> parts;
  // The window around every brick's: rows y0..y1, columns x0..x1 (the whole ring where a
  // wrapping grid's windows run over the seam or span it).
  std::size_t x0 = nx, x1 = 0, y0 = ny, y1 = 0;
  bool across = false;
  for (const BrickKey& k : keys) {
    if (k.level != 0 || k.step != keys.front().step)
      return makeError("brick: readFine takes level-0 bricks of one step");
    if (auto s = checkKey(layout_, k); !s) return s.error();
    Part p{axisWindow(k.bx * kPageCells, nx, layout_.wraps()),
           axisWindow(k.by * kPageCells, ny, false), {}};
    p.field = {p.wx.size, p.wy.size, nz, std::vector<float>(p.wx.size * p.wy.size * nz)};
    across = across || p.wx.first + p.wx.size > nx;
    x0 = std::min(x0, p.wx.first);
    x1 = std::max(x1, p.wx.first + p.wx.size - 1);
    y0 = std::min(y0, p.wy.first);
    y1 = std::max(y1, p.wy.first + p.wy.size - 1);
    parts.push_back(std::move(p));
  }
  if (across) x0 = 0, x1 = nx - 1;
  const data::ColumnWindow all{x0, x1 - x0 + 1, y0, y1 - y0 + 1};
  const std::size_t slab = std::max<std::size_t>(
      fine_->levelsPerChunk(variable_) > 0 ? fine_->levelsPerChunk(variable_)
                                           : fine_->levelSlab(variable_),
      1);
  for (std::size_t k0 = 0; k0 < nz; k0 += slab) {
    const std::size_t n = std::min(slab, nz - k0);
    auto f = fine_->readWindow(variable_, keys.front().step, all, k0, n);
    if (!f) return f.error();
    for (Part& p : parts)
      for (std::size_t k = 0; k < n; ++k)
        for (std::size_t j = 0; j < p.wy.size; ++j) {
          const float* row = f->values.data() + all.nx * ((p.wy.first + j - all.y0) + all.ny * k);
          float* to = p.field.values.data() + p.wx.size * (j + p.wy.size * (k0 + k));
          for (std::size_t i = 0; i < p.wx.size; ++i) to[i] = row[(p.wx.first + i) % nx - all.x0];
        }
  }
  out.resize(parts.size());
  std::vector<std::optional<Error>> failed(parts.size());
  const auto make = [&](std::size_t i) {
    auto b = brickOf(std::move(parts[i].field), parts[i].wx, parts[i].wy, layout_, keys[i], fine_->source());
    if (b)
      out[i] = std::move(b.value());
    else
      failed[i] = b.error();
  };
  if (onPool)
    tbb::parallel_for(std::size_t(0), parts.size(), make);
  else
    for (std::size_t i = 0; i < parts.size(); ++i) make(i);
  for (auto& e : failed)
    if (e) return *e;
  return out;
}

namespace {

Result<Brick> brickOf(data::Field field, const AxisWindow& wx, const AxisWindow& wy,
                      const PageLayout& layout, const BrickKey& key, const std::string& label) {
  const std::size_t nz = layout.nz(), P = kPagePoints;
  Brick b;
  b.key = key;
  b.values.assign(layout.brickTexels(), 0.0f);
  std::vector<std::uint8_t> usable;  // empty: every point
  auto prepared = PreparedVolume::prepare(std::move(field), label);
  if (!prepared) {
    // Nothing valid in the window: a brick of missing values (the ground, the sea's land).
    b.validity.assign(layout.brickTexels(), 0);
    usable.assign(layout.brickTexels(), 0);
  } else {
    const PreparedVolume& p = prepared.value();
    const bool anyMissing = !p.allValid();
    if (anyMissing) {
      b.validity.assign(layout.brickTexels(), 255);
      usable.assign(layout.brickTexels(), 1);
    }
    for (std::size_t k = 0; k < nz; ++k)
      for (std::size_t j = 0; j < P; ++j) {
        const std::size_t y = wy.of(j);
        for (std::size_t i = 0; i < P; ++i) {
          const std::size_t x = wx.of(i), at = i + P * (j + P * k);
          b.values[at] = p.values()[x + p.nx() * (y + p.ny() * k)];
          if (anyMissing && p.validityAt(x, y, k) == 0.0f) {
            b.validity[at] = 0;
            usable[at] = nextToValid(p, x, y, k) ? 1 : 0;
          }
        }
      }
  }
  computeBrickRanges(b, nz, usable);
  return b;
}

}  // namespace

Result<std::shared_ptr<BrickSource>> BrickSource::open(std::shared_ptr<const data::Dataset> fine,
                                                       std::string variable,
                                                       std::filesystem::path cacheRoot) {
  if (auto v = fine->variable(variable); !v) return v.error();
  if (fine->longitude().size() < 2 || fine->latitude().size() < 2 || fine->vertical().size() < 2)
    return makeError(fmt::format("{}: a grid of at least 2x2x2 points is paged", fine->source()));
  if (fine->columnLevels())
    return makeError(fmt::format(
        "{}: its levels are sampled in their columns, which bricks do not do yet; expected "
        "--level full, or --resample for fixed heights",
        fine->source()));
  std::shared_ptr<BrickSource> s(new BrickSource());
  s->layout_ = PageLayout::of(*fine);
  s->fine_ = std::move(fine);
  s->variable_ = std::move(variable);
  s->cacheRoot_ = std::move(cacheRoot);
  s->levels_.resize(s->layout_.levels().size());
  s->levels_[0] = s->fine_;
  return s;
}

Result<std::shared_ptr<const data::Dataset>> BrickSource::level(int level) const {
  if (level < 0 || level > layout_.coarsest())
    return makeError(fmt::format("brick: level {} is outside 0..{}", level, layout_.coarsest()));
  std::lock_guard lock(mutex_);
  auto& held = levels_[std::size_t(level)];
  if (!held) {
    auto made = data::levelDataset(fine_, level, cacheRoot_);
    if (!made) return made.error();
    held = std::move(made.value());
  }
  return held;
}

Result<Brick> BrickSource::read(const BrickKey& key) const {
  auto data = level(key.level);
  if (!data) return data.error();
  const PageLevel& l = layout_.levels()[std::size_t(key.level)];
  const std::size_t stepBytes = l.grid.points() * sizeof(float);
  if (key.level == 0 || stepBytes > kHeldLevelBytes)
    return readBrick(*data.value(), layout_, variable_, key);
  // A coarse level small enough is read whole once and its bricks cut from it: where the
  // level cache has the step that is one read of its rows, where it has not (no cache, a
  // synthetic grid) one build of the level instead of one a brick.
  std::shared_ptr<const data::Field> step;
  {
    std::lock_guard lock(heldMutex_);
    const auto at = std::pair{key.level, std::size_t(key.step)};
    if (auto it = held_.find(at); it != held_.end()) {
      step = it->second;
    } else {
      auto read = data.value()->readStep(variable_, key.step);
      if (!read) return read.error();
      step = std::make_shared<const data::Field>(std::move(read.value()));
      // The oldest go first past the bound (a map orders by level, then step: held steps
      // are few).
      while (!held_.empty() && heldBytes_ + stepBytes > kHeldLevelBytes) {
        heldBytes_ -= held_.begin()->second->values.size() * sizeof(float);
        held_.erase(held_.begin());
      }
      held_[at] = step;
      heldBytes_ += stepBytes;
    }
  }
  return readBrick(*step, layout_, key);
}

BrickLoader::BrickLoader(std::shared_ptr<const BrickSource> source)
    : source_(std::move(source)), worker_([this] { run(); }) {}

BrickLoader::~BrickLoader() {
  {
    std::lock_guard lock(mutex_);
    stop_ = true;
  }
  wake_.notify_all();
  worker_.join();
}

void BrickLoader::ask(std::vector<BrickKey> keys) {
  {
    std::lock_guard lock(mutex_);
    // Those being read or read and not taken are not asked for again.
    // Read bricks no longer asked for are let go (the camera moved on): what waits is bounded
    // by what is wanted.
    const std::set<BrickKey> asked(keys.begin(), keys.end());
    std::vector<Brick> kept;
    for (Brick& b : done_)
      if (asked.count(b.key)) kept.push_back(std::move(b));
    done_.swap(kept);
    std::set<BrickKey> have(reading_.begin(), reading_.end());
    for (const Brick& b : done_) have.insert(b.key);
    wanted_.clear();
    for (const BrickKey& k : keys)
      if (!have.count(k)) wanted_.push_back(k);
  }
  wake_.notify_all();
}

std::vector<Brick> BrickLoader::take(std::size_t most) {
  std::lock_guard lock(mutex_);
  std::vector<Brick> out;
  wake_.notify_all();  // room for more
  if (most >= done_.size()) {
    out.swap(done_);
    return out;
  }
  std::vector<Brick> rest;
  for (std::size_t i = 0; i < done_.size(); ++i)
    (i < most ? out : rest).push_back(std::move(done_[i]));
  done_.swap(rest);
  return out;
}

std::size_t BrickLoader::pending() const {
  std::lock_guard lock(mutex_);
  return wanted_.size() + reading_.size() + done_.size();
}

std::optional<std::string> BrickLoader::takeError() {
  std::lock_guard lock(mutex_);
  return std::exchange(error_, std::nullopt);
}

void BrickLoader::run() {
  data::quietNetcdfThread();
  // Below the frames' threads (Linux nice 10: about a tenth of a core they want): a moving
  // view keeps its frame rate where the CPU draws too (llvmpipe), and refines when it stops.
  (void)::setpriority(PRIO_PROCESS, pid_t(::syscall(SYS_gettid)), kNice);
  std::unique_lock lock(mutex_);
  for (;;) {
    // (At most kMostWaiting read and not taken: the rest waits for the frames to take them.)
    wake_.wait(lock, [&] { return stop_ || (!wanted_.empty() && done_.size() < kMostWaiting); });
    if (stop_) return;
    // The file's own bricks together (a chunk decompressed once for the lot: readFine), up to
    // kFineBatch of one step from the front; a coarser one alone.
    std::vector<BrickKey> batch{wanted_.front()};
    wanted_.erase(wanted_.begin());
    if (batch.front().level == 0)
      for (auto it = wanted_.begin(); it != wanted_.end() && batch.size() < kFineBatch;) {
        if (it->level == 0 && it->step == batch.front().step) {
          batch.push_back(*it);
          it = wanted_.erase(it);
        } else {
          ++it;
        }
      }
    reading_.insert(batch.begin(), batch.end());
    lock.unlock();
    std::vector<Result<Brick>> read;
    if (batch.front().level == 0) {
      auto fine = source_->readFine(batch, false);
      if (fine)
        for (Brick& b : fine.value()) read.emplace_back(std::move(b));
      else
        read.emplace_back(fine.error());
    } else {
      read.push_back(source_->read(batch.front()));
    }
    lock.lock();
    for (const BrickKey& k : batch) reading_.erase(k);
    for (auto& brick : read)
      if (brick)
        done_.push_back(std::move(brick.value()));
      else if (!error_)
        error_ = brick.error().message;
  }
}

namespace {

using detail::BrickView;

double axisValue(const data::Axis& a, double index, bool wraps) {
  const std::size_t n = a.size();
  if (n == 1) return a.values[0];
  const double period = wraps ? 2.0 * geo::kPi : 0.0;
  const double limit = wraps ? double(n) : double(n - 1);
  index = std::clamp(index, 0.0, limit);
  const auto i = std::min(std::size_t(index), wraps ? n - 1 : n - 2);
  const double t = index - double(i);
  const double a0 = a.values[i];
  const double a1 = i + 1 < n ? a.values[i + 1] : a.values[0] + period;
  return a0 + (a1 - a0) * t;
}

bool overlapsBox(double c0, double c1, double b0, double b1, double period) {
  for (double shift : {-period, 0.0, period}) {
    if (period == 0.0 && shift != 0.0) continue;
    if (c1 >= b0 + shift && c0 <= b1 + shift) return true;
  }
  return false;
}

// The lattice of a level-0 brick's columns (4 cells of it a side) over the whole grid, each
// point's distance to the eye at the nearest of the volume's bottom and top: neighbouring
// bricks share their edge points, and a point's trigonometry is its row's and column's.
struct ColumnLattice {
  std::size_t nx = 0, ny = 0;
  std::vector<double> lon, lat, meters;  // meters: nx × ny, x fastest
  // A lattice's (VolumePlacement::lattice; lon and lat are then its plane's x and y): each
  // point's latitude, nx × ny, for the map scale at a brick's corners.
  std::vector<double> pointLat;
};

ColumnLattice columnLattice(const PageLayout& layout, const data::Dataset& fine, const ViewNeed& view) {
  const PageLevel& f = layout.levels()[0];
  ColumnLattice L;
  L.nx = 4 * f.bricksX + 1;
  L.ny = 4 * f.bricksY + 1;
  L.lon.resize(L.nx);
  L.lat.resize(L.ny);
  for (std::size_t bx = 0; bx < f.bricksX; ++bx) {
    const double x0 = double(bx * kPageCells), x1 = std::min(x0 + double(kPageCells), double(f.cellsX));
    for (int i = 0; i <= 4; ++i) L.lon[4 * bx + std::size_t(i)] = axisValue(fine.longitude(), x0 + (x1 - x0) * i / 4.0, layout.wraps());
  }
  for (std::size_t by = 0; by < f.bricksY; ++by) {
    const double y0 = double(by * kPageCells), y1 = std::min(y0 + double(kPageCells), double(f.cellsY));
    for (int j = 0; j <= 4; ++j) L.lat[4 * by + std::size_t(j)] = axisValue(fine.latitude(), y0 + (y1 - y0) * j / 4.0, false);
  }
  const double k = view.exaggeration, R = geo::kEarthRadiusMeters;
  // The eye in the grid's axes, where the lattice's longitudes and latitudes are counted.
  const glm::dvec3 eye = view.placement.rotation.gridOf(view.camera.positionMeters());
  const double e2 = glm::dot(eye, eye);
  const auto& lattice = view.placement.lattice;
  std::vector<double> cosLon(L.nx), sinLon(L.nx), cosLat(L.ny), sinLat(L.ny);
  for (std::size_t i = 0; i < L.nx && !lattice; ++i) {
    cosLon[i] = std::cos(L.lon[i]);
    sinLon[i] = std::sin(L.lon[i]);
  }
  for (std::size_t j = 0; j < L.ny && !lattice; ++j) {
    cosLat[j] = std::cos(L.lat[j]);
    sinLat[j] = std::sin(L.lat[j]);
  }
  // A point's unit vector: its row's and column's trigonometry, or a lattice's projection.
  const auto unitAt = [&](std::size_t i, std::size_t j) {
    if (lattice) {
      const geo::MapProjection::LonLat q = lattice->projection.inverse({L.lon[i], L.lat[j]});
      L.pointLat[i + L.nx * j] = q.lat;
      return geo::surfaceNormal(q.lon, q.lat);
    }
    return glm::dvec3(cosLat[j] * cosLon[i], cosLat[j] * sinLon[i], sinLat[j]);
  };
  L.meters.resize(L.nx * L.ny);
  if (lattice) L.pointLat.resize(L.nx * L.ny);
  for (std::size_t j = 0; j < L.ny; ++j) {
    for (std::size_t i = 0; i < L.nx; ++i) {
      // |r·u − e|² = r² + |e|² − 2 r (u · e) at the bottom and top radii r.
      const double ue = glm::dot(unitAt(i, j), eye);
      double best = std::numeric_limits<double>::infinity();
      for (double h : {view.placement.bottomMeters, view.placement.topMeters}) {
        const double r = R + h * k;
        best = std::min(best, std::sqrt(std::max(0.0, r * r + e2 - 2.0 * r * ue)));
      }
      L.meters[i + L.nx * j] = best;
    }
  }
  return L;
}

}  // namespace

namespace detail {

std::vector<BrickView> viewBricks(const PageLayout& layout, const data::Dataset& fine,
                                  const ViewNeed& view) {
  const PageLevel& f = layout.levels()[0];
  std::vector<BrickView> out(layout.fineBricks());
  const auto box = visibleBox(fine, view.camera, view.placement, view.exaggeration);
  if (!box) return out;
  const ColumnLattice L = columnLattice(layout, fine, view);
  const double k = view.exaggeration, R = geo::kEarthRadiusMeters;
  const double bottom = view.placement.bottomMeters, top = view.placement.topMeters;
  const geo::Cartographic eyeGeo =  // in the grid's longitude and latitude
      geo::toCartographic(view.placement.rotation.gridOf(view.camera.positionMeters()), k);
  const double period = layout.wraps() ? double(fine.longitude().size()) : 0.0;
  // A lattice's bricks are boxes of its plane (L's lon and lat are then its x and y): the eye
  // is over one where its point on the plane is in it.
  const auto& lattice = view.placement.lattice;
  geo::MapProjection::Point eyePlane;
  if (lattice) eyePlane = lattice->projection.forward({eyeGeo.longitudeRadians, eyeGeo.latitudeRadians});
  for (std::size_t by = 0; by < f.bricksY; ++by)
    for (std::size_t bx = 0; bx < f.bricksX; ++bx) {
      BrickView& v = out[bx + f.bricksX * by];
      const double x0 = double(bx * kPageCells), y0 = double(by * kPageCells);
      const double x1 = std::min(x0 + double(kPageCells), double(f.cellsX));
      const double y1 = std::min(y0 + double(kPageCells), double(f.cellsY));
      if (!overlapsBox(x0, x1, box->x0, box->x1, period) || y1 < box->y0 || y0 > box->y1) continue;
      v.inView = true;
      const double lon0 = L.lon[4 * bx], lon1 = L.lon[4 * bx + 4];
      const double lat0 = L.lat[4 * by], lat1 = L.lat[4 * by + 4];
      // The nearest of a 5 × 5 lattice of its columns at the bottom and the top, or straight
      // down where the camera is over the brick.
      double nearest = std::numeric_limits<double>::infinity();
      for (std::size_t j = 4 * by; j <= 4 * by + 4; ++j)
        for (std::size_t i = 4 * bx; i <= 4 * bx + 4; ++i) nearest = std::min(nearest, L.meters[i + L.nx * j]);
      const double dLon = std::remainder(eyeGeo.longitudeRadians - lon0, 2.0 * geo::kPi);
      const bool over = lattice ? eyePlane.x >= lon0 && eyePlane.x <= lon1 && eyePlane.y >= lat0 &&
                                      eyePlane.y <= lat1
                                : dLon >= 0.0 && dLon <= lon1 - lon0 &&
                                      eyeGeo.latitudeRadians >= lat0 && eyeGeo.latitudeRadians <= lat1;
      if (over) {
        const double hk = eyeGeo.heightMeters * k;
        nearest = std::min(nearest, std::max({0.0, hk - top * k, bottom * k - hk}));
      }
      v.meters = nearest;
      if (lattice) {  // the plane's cell over the largest map scale at the brick's corners
        double most = 0.0;
        for (const std::size_t j : {4 * by, 4 * by + 4})
          for (const std::size_t i : {4 * bx, 4 * bx + 4})
            most = std::max(most, lattice->planePerMetre(L.pointLat[i + L.nx * j], R));
        v.cellMeters = std::max((lon1 - lon0) / (x1 - x0), (lat1 - lat0) / (y1 - y0)) / most;
        continue;
      }
      const double cosLat = std::max(std::cos(lat0), std::cos(lat1));
      v.cellMeters = R * std::max((lon1 - lon0) * cosLat / (x1 - x0), (lat1 - lat0) / (y1 - y0));
    }
  return out;
}

double pixelRadians(const ViewNeed& view) {
  return 2.0 * std::tan(0.5 * view.camera.verticalFovRadians()) / view.camera.heightPx();
}

double cellPixels(const PageLayout& layout, const BrickView& v, int level, double pixelRadians) {
  const PageLevel& L = layout.levels()[std::size_t(level)];
  return v.cellMeters * std::max(L.spacingX, L.spacingY) / (std::max(v.meters, 1e-3) * pixelRadians);
}

std::vector<BrickKey> bricksOf(const PageLayout& layout, const std::vector<std::uint8_t>& levelOf) {
  const int coarsest = layout.coarsest();
  const PageLevel& f = layout.levels()[0];
  std::set<BrickKey> keys;
  for (std::size_t i = 0; i < levelOf.size(); ++i) {
    const int level = levelOf[i];
    if (level == coarsest) continue;
    const auto r = layout.bricksUnder(i % f.bricksX, i / f.bricksX, level);
    for (std::size_t y = r.y0; y <= r.y1; ++y)
      for (std::size_t x = r.x0; x <= r.x1; ++x)
        keys.insert({0, level, std::uint32_t(x), std::uint32_t(y)});
  }
  const PageLevel& last = layout.levels().back();
  for (std::size_t y = 0; y < last.bricksY; ++y)
    for (std::size_t x = 0; x < last.bricksX; ++x)
      keys.insert({0, coarsest, std::uint32_t(x), std::uint32_t(y)});
  return {keys.begin(), keys.end()};
}

}  // namespace detail

namespace {

PageChoice pagesAt(const PageLayout& layout, const std::vector<BrickView>& views,
                   double pixelRadians, double pixelError) {
  PageChoice c;
  c.pixelError = pixelError;
  const int coarsest = layout.coarsest();
  c.levelOf.assign(layout.fineBricks(), std::uint8_t(coarsest));
  for (std::size_t i = 0; i < views.size(); ++i) {
    if (!views[i].inView) continue;
    int level = 0;
    for (int l = coarsest; l > 0; --l)
      if (detail::cellPixels(layout, views[i], l, pixelRadians) <= pixelError) {
        level = l;
        break;
      }
    c.levelOf[i] = std::uint8_t(level);
  }
  c.bricks = detail::bricksOf(layout, c.levelOf);
  return c;
}

}  // namespace

PageChoice coarsestPages(const PageLayout& layout) {
  return pagesAt(layout, std::vector<BrickView>(layout.fineBricks()), 1.0, kDefaultPixelError);
}

Result<PageChoice> choosePages(const PageLayout& layout, const data::Dataset& fine,
                               const ViewNeed& view, std::size_t slots) {
  const std::vector<BrickView> views = detail::viewBricks(layout, fine, view);
  const double pixelRadians = detail::pixelRadians(view);
  double error = view.pixelError;
  PageChoice c = pagesAt(layout, views, pixelRadians, error);
  const std::size_t wanted = c.bricks.size();
  // Coarser until it fits: each √2 coarsens the most distant level-0 bricks first.
  for (int i = 0; i < 64 && c.bricks.size() > slots; ++i) {
    error *= std::sqrt(2.0);
    c = pagesAt(layout, views, pixelRadians, error);
  }
  if (c.bricks.size() > slots)
    return makeError(fmt::format(
        "{}: even its coarsest level needs {} brick(s) of {:.3g} MB, more than the {} the memory "
        "budget holds",
        fine.source(), coarsestPages(layout).bricks.size(),
        double(layout.brickTexels() * sizeof(float)) / 1e6, slots));
  c.bricksWanted = wanted;
  return c;
}

std::vector<std::uint16_t> pageTexels(
    const PageLayout& layout, const PageChoice& choice, std::uint32_t step,
    const std::function<std::optional<std::size_t>(const BrickKey&)>& slotOf) {
  const std::size_t w = layout.tableWidth();
  std::vector<std::uint16_t> texels(w * layout.tableHeight() * 2, 0);
  const PageLevel& f = layout.levels()[0];
  for (std::size_t i = 0; i < layout.fineBricks(); ++i)
    texels[((i % f.bricksX) + w * (i / f.bricksX)) * 2] = choice.levelOf[i];
  for (int level = 0; level <= layout.coarsest(); ++level) {
    const PageLevel& l = layout.levels()[std::size_t(level)];
    for (std::size_t y = 0; y < l.bricksY; ++y)
      for (std::size_t x = 0; x < l.bricksX; ++x)
        if (auto slot = slotOf({step, level, std::uint32_t(x), std::uint32_t(y)}))
          texels[(x + w * (l.tableRow + y)) * 2] = std::uint16_t(*slot + 1);
  }
  return texels;
}

std::size_t maskColumnsX(const PageLayout& layout) {
  return (layout.levels()[0].grid.x.points - 1 + kBrickSize - 1) / kBrickSize;
}
std::size_t maskColumnsY(const PageLayout& layout) {
  return (layout.levels()[0].grid.y.points - 1 + kBrickSize - 1) / kBrickSize;
}

std::vector<std::uint32_t> subBlockBits(const Brick& brick, std::size_t layers,
                                        const std::vector<ValueRange>& ranges) {
  constexpr std::size_t S = kPageSubBlocks;
  const std::size_t words = (layers + 31) / 32;
  std::vector<std::uint32_t> bits(S * S * words, 0u);
  for (std::size_t layer = 0; layer < layers; ++layer)
    for (std::size_t s = 0; s < S * S; ++s) {
      const float mn = brick.layerMin[s + S * S * layer], mx = brick.layerMax[s + S * S * layer];
      if (!(mn <= mx)) continue;  // no valid value there
      for (const ValueRange& r : ranges)
        if (double(mx) >= r.min && double(mn) <= r.max) {
          bits[s * words + layer / 32] |= 1u << (layer % 32);
          break;
        }
    }
  return bits;
}

namespace {

// One mask column's own bits (before dilation): the sub-blocks under its cells of the bricks
// sampled there, at the level its level-0 brick chose or coarser where a brick is missing
// (every level from the chosen one down counts, until one is wholly resident).
void columnBits(const PageLayout& layout, const std::vector<std::vector<const std::uint32_t*>>& bits,
                int chosen, double x0, double x1, double y0, double y1, std::uint32_t* own) {
  constexpr std::size_t S = kPageSubBlocks;
  const std::size_t words = (layout.nz() - 1 + 31) / 32;
  const auto sub = [](double local) {
    return std::size_t(std::clamp(std::floor(local / double(kBrickSize)), 0.0, double(S - 1)));
  };
  for (int level = chosen; level <= layout.coarsest(); ++level) {
    const PageLevel& l = layout.levels()[std::size_t(level)];
    const auto r = layout.bricksOver(x0, x1, y0, y1, level);
    bool allResident = true;
    for (std::size_t by = r.y0; by <= r.y1; ++by)
      for (std::size_t bx = r.x0; bx <= r.x1; ++bx) {
        const std::uint32_t* b = bits[std::size_t(level)][bx + l.bricksX * by];
        if (!b) {
          allResident = false;
          continue;
        }
        // The sub-blocks under the column's cells at this level. (A brick the margin of
        // bricksOver adds beside the cells shares only its edge points with them: those are
        // in the next brick's ranges too.)
        const double lx0 = x0 / l.spacingX - double(bx * kPageCells), lx1 = x1 / l.spacingX - double(bx * kPageCells);
        const double ly0 = y0 / l.spacingY - double(by * kPageCells), ly1 = y1 / l.spacingY - double(by * kPageCells);
        if (lx1 <= 0.0 || ly1 <= 0.0 || lx0 >= double(kPageCells) || ly0 >= double(kPageCells)) continue;
        for (std::size_t sy = sub(ly0); sy <= sub(ly1 - 1e-6); ++sy)
          for (std::size_t sx = sub(lx0); sx <= sub(lx1 - 1e-6); ++sx)
            for (std::size_t w = 0; w < words; ++w) own[w] |= b[(sx + S * sy) * words + w];
      }
    if (allResident) return;
  }
}

}  // namespace

LevelBits levelBits(const PageLayout& layout, std::uint32_t step,
                    const std::function<const std::uint32_t*(const BrickKey&)>& brickBits) {
  LevelBits bits(std::size_t(layout.coarsest()) + 1);
  for (int level = 0; level <= layout.coarsest(); ++level) {
    const PageLevel& l = layout.levels()[std::size_t(level)];
    auto& at = bits[std::size_t(level)];
    at.assign(l.bricksX * l.bricksY, nullptr);
    for (std::size_t y = 0; y < l.bricksY; ++y)
      for (std::size_t x = 0; x < l.bricksX; ++x)
        at[x + l.bricksX * y] = brickBits({step, level, std::uint32_t(x), std::uint32_t(y)});
  }
  return bits;
}

void ownColumnBits(const PageLayout& layout, const LevelBits& bits, const PageChoice& choice,
                   ColumnRect r, std::uint32_t* own) {
  const std::size_t cx = maskColumnsX(layout), cy = maskColumnsY(layout);
  const std::size_t words = (layout.nz() - 1 + 31) / 32;
  const PageLevel& f = layout.levels()[0];
  tbb::parallel_for(r.j0, r.j1, [&](std::size_t j) {
    for (std::size_t i = r.i0; i < r.i1; ++i) {
      // The column's cells (the last one to the grid's end: a wrapping grid's closing cell).
      const double x0 = double(i * kBrickSize), y0 = double(j * kBrickSize);
      const double x1 = i + 1 == cx ? double(f.cellsX) : x0 + double(kBrickSize);
      const double y1 = j + 1 == cy ? double(f.cellsY) : y0 + double(kBrickSize);
      const std::size_t fb = std::min(i * kBrickSize / kPageCells, f.bricksX - 1) +
                             f.bricksX * std::min(j * kBrickSize / kPageCells, f.bricksY - 1);
      std::uint32_t* column = &own[(i + cx * j) * words];
      std::fill(column, column + words, 0u);
      columnBits(layout, bits, choice.levelOf[fb], x0, x1, y0, y1, column);
    }
  });
}

void dilateColumns(const PageLayout& layout, const std::uint32_t* own, ColumnRect r, std::uint32_t* out) {
  const std::size_t cx = maskColumnsX(layout), cy = maskColumnsY(layout);
  const std::size_t words = (layout.nz() - 1 + 31) / 32;
  // Over the 3 × 3 columns around, as PreparedVolume::layerMasks (x taken round: the first and
  // last columns count as neighbours, which a global grid's seam needs and costs a regional
  // grid's edge columns nothing but a few samples).
  tbb::parallel_for(r.j0, r.j1, [&](std::size_t j) {
    for (std::size_t i = r.i0; i < r.i1; ++i)
      for (std::size_t w = 0; w < words; ++w) {
        std::uint32_t b = 0u;
        for (std::size_t jj = j == 0 ? 0 : j - 1; jj <= std::min(j + 1, cy - 1); ++jj)
          for (std::size_t d = 0; d < 3; ++d) b |= own[((i + cx - 1 + d) % cx + cx * jj) * words + w];
        out[(i + cx * j) * words + w] = b;
      }
  });
}

std::vector<std::uint32_t> pagedLayerMasks(
    const PageLayout& layout, const PageChoice& choice, std::uint32_t step,
    const std::function<const std::uint32_t*(const BrickKey&)>& brickBits) {
  const std::size_t cx = maskColumnsX(layout), cy = maskColumnsY(layout);
  const std::size_t words = (layout.nz() - 1 + 31) / 32;
  const ColumnRect all{0, cx, 0, cy};
  std::vector<std::uint32_t> own(cx * cy * words, 0u), out(own.size(), 0u);
  ownColumnBits(layout, levelBits(layout, step, brickBits), choice, all, own.data());
  dilateColumns(layout, own.data(), all, out.data());
  return out;
}

}  // namespace atmo::volume
