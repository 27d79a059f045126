#include "atmoglobe/volume/brick_pool.hpp"

#include <algorithm>
#include <cmath>
#include <tuple>

#include <fmt/format.h>
#include <tbb/parallel_for.h>

#include "atmoglobe/core/shader_interface.hpp"
#include "volume_block.hpp"

namespace atmo::volume {

std::size_t BrickPool::slotsFor(const PageLayout& layout, TextureFormat format,
                                std::size_t budgetBytes) {
  const std::size_t texel = (format == TextureFormat::R16F ? 2 : 4) + 1;  // and the validity
  const std::size_t brick = layout.brickTexels() * texel;
  return std::min(budgetBytes / std::max<std::size_t>(brick, 1), kMostSlotsPerSide * kMostSlotsPerSide);
}

Result<std::unique_ptr<BrickPool>> BrickPool::create(const PageLayout& layout,
                                                     TextureFormat format, std::size_t slots) {
  if (format == TextureFormat::R8)
    return makeError("bricks: the r8 format is not paged (it is normalised over a whole step); "
                     "use r16f or r32f");
  if (slots == 0 || slots > kMostSlotsPerSide * kMostSlotsPerSide)
    return makeError(fmt::format("bricks: {} slots is outside 1..{}", slots,
                                 kMostSlotsPerSide * kMostSlotsPerSide));
  if (layout.nz() > kPortableTextureSize || layout.nz() < 2)
    return makeError(fmt::format("bricks: {} levels is outside 2..{}", layout.nz(), kPortableTextureSize));
  if (layout.tableWidth() > 0xFFFF || layout.tableHeight() > 0xFFFF)
    return makeError("bricks: the page table is too large");
  std::unique_ptr<BrickPool> p(new BrickPool());
  p->tick_ = 1;
  p->layout_ = layout;
  p->format_ = format;
  p->slots_ = slots;
  p->slotsX_ = std::min(kMostSlotsPerSide, std::size_t(std::ceil(std::sqrt(double(slots)))));
  p->slotsY_ = (slots + p->slotsX_ - 1) / p->slotsX_;
  p->pool_ = gl::Texture::create3D(format == TextureFormat::R16F ? gl::Format::R16F : gl::Format::R32F,
                                   int(p->slotsX_ * kPagePoints), int(p->slotsY_ * kPagePoints),
                                   int(layout.nz()));
  p->pool_.setFilter(gl::Filter::Linear, gl::Filter::Linear);
  for (gl::Texture& t : p->pages_) {
    t = gl::Texture::create2D(gl::Format::RG16UI, int(layout.tableWidth()), int(layout.tableHeight()));
    t.setFilter(gl::Filter::Nearest, gl::Filter::Nearest);
  }
  p->slot_.resize(slots);
  return p;
}

Status BrickPool::grow(std::size_t slots) {
  if (slots <= slots_) return Ok{};
  if (slots > kMostSlotsPerSide * kMostSlotsPerSide)
    return makeError(fmt::format("bricks: {} slots is outside 1..{}", slots,
                                 kMostSlotsPerSide * kMostSlotsPerSide));
  const std::size_t sx = std::min(kMostSlotsPerSide, std::size_t(std::ceil(std::sqrt(double(slots)))));
  const std::size_t sy = (slots + sx - 1) / sx;
  const int P = int(kPagePoints), d = int(layout_.nz());
  gl::Texture pool = gl::Texture::create3D(format_ == TextureFormat::R16F ? gl::Format::R16F : gl::Format::R32F,
                                           int(sx * kPagePoints), int(sy * kPagePoints), d);
  pool.setFilter(gl::Filter::Linear, gl::Filter::Linear);
  gl::Texture validity;
  if (validity_.name() != 0) {
    validity = gl::Texture::create3D(gl::Format::R8, pool.width(), pool.height(), d);
    validity.setFilter(gl::Filter::Linear, gl::Filter::Linear);
  }
  for (std::size_t i = 0; i < slots_; ++i) {
    if (!slot_[i].key) continue;
    const int ox = int((i % slotsX_) * kPagePoints), oy = int((i / slotsX_) * kPagePoints);
    const int nx = int((i % sx) * kPagePoints), ny = int((i / sx) * kPagePoints);
    pool.copyBoxFrom(pool_, ox, oy, 0, nx, ny, 0, P, P, d);
    if (validity.name() != 0) validity.copyBoxFrom(validity_, ox, oy, 0, nx, ny, 0, P, P, d);
  }
  pool_ = std::move(pool);
  validity_ = std::move(validity);
  slotsX_ = sx;
  slotsY_ = sy;
  slots_ = slots;
  slot_.resize(slots);
  return Ok{};
}

std::vector<BrickKey> BrickPool::need(const std::vector<BrickKey>& keys, std::uint32_t step) {
  std::vector<BrickKey> missing;
  for (BrickKey k : keys) {
    k.step = step;
    if (auto it = slotOf_.find(k); it != slotOf_.end())
      slot_[it->second].needed = tick_;
    else
      missing.push_back(k);
  }
  return missing;
}

std::vector<BrickKey> BrickPool::need(const PageChoice& choice, const ShownSteps& shown) {
  std::vector<BrickKey> missing = need(choice.bricks, shown.step);
  if (shown.blend) {
    const std::vector<BrickKey> more = need(choice.bricks, shown.step + 1);
    missing.insert(missing.end(), more.begin(), more.end());
  }
  return missing;
}

Status BrickPool::put(Brick brick) {
  if (brick.values.size() != layout_.brickTexels())
    return makeError("bricks: a brick of the wrong size");
  if (slotOf_.count(brick.key)) return Ok{};
  // A free slot, else the least recently needed one not needed now.
  std::size_t best = slots_;
  for (std::size_t i = 0; i < slots_; ++i) {
    const Slot& s = slot_[i];
    if (!s.key) {
      best = i;
      break;
    }
    if (s.needed < tick_ && (best == slots_ || s.needed < slot_[best].needed)) best = i;
  }
  if (best == slots_)
    return makeError(fmt::format("bricks: every one of the pool's {} slots is needed", slots_));
  Slot& s = slot_[best];
  if (s.key) slotOf_.erase(*s.key);
  const int x = int((best % slotsX_) * kPagePoints), y = int((best / slotsX_) * kPagePoints);
  const int P = int(kPagePoints), d = int(layout_.nz());
  pool_.uploadFloatBox(x, y, 0, P, P, d, brick.values);
  if (!brick.validity.empty() && validity_.name() == 0) {
    validity_ = gl::Texture::create3D(gl::Format::R8, pool_.width(), pool_.height(), d);
    validity_.setFilter(gl::Filter::Linear, gl::Filter::Linear);
    // Every slot filled before held valid values only (the others are never sampled before a
    // brick fills them, its validity with it): 255 there, a slot at a time, not the whole
    // texture (123 MB for a 2000 x 2000 grid's pool, half a second on llvmpipe).
    const std::vector<std::uint8_t> valid(layout_.brickTexels(), 255);
    for (std::size_t i = 0; i < slots_; ++i)
      if (slot_[i].key)
        validity_.uploadUnorm8Box(int((i % slotsX_) * kPagePoints), int((i / slotsX_) * kPagePoints), 0, P, P, d, valid);
  }
  if (validity_.name() != 0) {
    if (brick.validity.empty()) brick.validity.assign(layout_.brickTexels(), 255);
    validity_.uploadUnorm8Box(x, y, 0, P, P, d, brick.validity);
  }
  s.key = brick.key;
  s.version = ++versions_;
  s.needed = tick_;
  slotOf_[brick.key] = best;
  // Only the key and the ranges are kept: the values are the pool's now (`values = {}` would
  // keep their 436 KB of capacity a slot, as many bytes again as the pool).
  s.ranges = Brick{brick.key, {}, {}, std::move(brick.layerMin), std::move(brick.layerMax)};
  s.bits = subBlockBits(s.ranges, layout_.nz() - 1, shownRanges_);
  s.detail = subBlockDetail(s.ranges, layout_.nz() - 1, detail_);
  ++uploads_;
  return Ok{};
}

void BrickPool::show(const PageChoice& current, std::uint32_t step, const PageChoice* next,
                     std::uint32_t nextStep, double fraction) {
  const auto slotOf = [&](const BrickKey& k) -> std::optional<std::size_t> {
    if (auto it = slotOf_.find(k); it != slotOf_.end()) return it->second;
    return std::nullopt;
  };
  choice_[0] = current;
  step_[0] = step;
  hasNext_ = next != nullptr && fraction > 0.0;
  choice_[1] = hasNext_ ? *next : current;
  step_[1] = hasNext_ ? nextStep : step;
  fraction_ = hasNext_ ? fraction : 0.0;
  for (int s = 0; s < 2; ++s)
    pages_[s].uploadUint16(pageTexels(layout_, choice_[s], step_[s], slotOf));
  shown_ = true;
}

void BrickPool::updateSkipping(const TransferFunction& tf, const IsoSettings& iso) {
  // Each slot's bits are kept for the ranges shown: only a new function or isosurface set
  // recomputes them all (and the masks over every column); a new brick gets its own in put().
  if (std::vector<ValueRange> ranges = shownValueRanges(tf, iso); ranges != shownRanges_) {
    shownRanges_ = std::move(ranges);
    tbb::parallel_for(std::size_t(0), slots_, [&](std::size_t i) {
      if (slot_[i].key) slot_[i].bits = subBlockBits(slot_[i].ranges, layout_.nz() - 1, shownRanges_);
    });
    for (Slot& slot : slot_) slot.version = ++versions_;
  }
  setDetail(TransferDetail(tf, iso));
  updateMasks();
}

std::uint64_t BrickPool::regionSignature(int s, std::size_t fb,
                                         const std::vector<std::vector<std::int64_t>>& slots) const {
  // What the columns of level-0 brick fb read (ownColumnBits: the chosen level, coarser where a
  // brick is missing): the level, then each brick's slot and version, a level at a time until
  // one is wholly resident (the bricks under the whole brick: at least what any column reads).
  const auto mix = [](std::uint64_t h, std::uint64_t v) {
    v += 0x9e3779b97f4a7c15ull + (h << 6) + (h >> 2);
    v ^= v >> 31;
    v *= 0xbf58476d1ce4e5b9ull;
    return h ^ (v ^ (v >> 29));
  };
  const PageLevel& f = layout_.levels()[0];
  const int chosen = choice_[s].levelOf[fb];
  std::uint64_t h = mix(0x51ed270b27a3c1a5ull, std::uint64_t(chosen));
  for (int level = chosen; level <= layout_.coarsest(); ++level) {
    const auto r = layout_.bricksUnder(fb % f.bricksX, fb / f.bricksX, level);
    const PageLevel& l = layout_.levels()[std::size_t(level)];
    bool all = true;
    for (std::size_t y = r.y0; y <= r.y1; ++y)
      for (std::size_t x = r.x0; x <= r.x1; ++x) {
        const std::int64_t slot = slots[std::size_t(level)][x + l.bricksX * y];
        all = all && slot >= 0;
        h = mix(h, slot < 0 ? ~0ull : (std::uint64_t(slot) << 32) ^ slot_[std::size_t(slot)].version);
      }
    if (all) break;
  }
  return h;
}

namespace {

// nearestVisibleLayers' jump table for the columns @p r only (the rest of @p out as it is).
void nearestVisibleIn(const std::vector<std::uint32_t>& masks, std::size_t cx, std::size_t cy,
                      std::size_t layers, ColumnRect r, std::vector<std::uint16_t>& out) {
  constexpr std::uint16_t kNone = 0xFFFF;
  const std::size_t words = (layers + 31) / 32, columns = cx * cy;
  tbb::parallel_for(r.j0, r.j1, [&](std::size_t j) {
    for (std::size_t i = r.i0; i < r.i1; ++i) {
      const std::size_t c = i + cx * j;
      std::uint16_t below = kNone, above = kNone;
      for (std::size_t l = 0; l < layers; ++l) {
        if ((masks[c * words + l / 32] >> (l % 32)) & 1u) below = std::uint16_t(l);
        out[(c + columns * l) * 2] = below;
      }
      for (std::size_t l = layers; l-- > 0;) {
        if ((masks[c * words + l / 32] >> (l % 32)) & 1u) above = std::uint16_t(l);
        out[(c + columns * l) * 2 + 1] = above;
      }
    }
  });
}

}  // namespace

ColumnRect BrickPool::columnsOf(std::size_t fb) const {
  // A level-0 brick's mask columns (the last brick's to the grid's last column).
  const std::size_t cx = maskColumnsX(layout_), cy = maskColumnsY(layout_);
  const std::size_t per = kPageCells / kBrickSize;
  const PageLevel& f = layout_.levels()[0];
  const std::size_t bx = fb % f.bricksX, by = fb / f.bricksX;
  return ColumnRect{bx * per, bx + 1 == f.bricksX ? cx : std::min(cx, (bx + 1) * per), by * per,
                    by + 1 == f.bricksY ? cy : std::min(cy, (by + 1) * per)};
}

std::vector<std::vector<std::int64_t>> BrickPool::slotTable(std::uint32_t step) const {
  // Each level's bricks' slots for @p step (−1: not resident), looked up once.
  std::vector<std::vector<std::int64_t>> slots(std::size_t(layout_.coarsest()) + 1);
  for (int level = 0; level <= layout_.coarsest(); ++level) {
    const PageLevel& l = layout_.levels()[std::size_t(level)];
    auto& at = slots[std::size_t(level)];
    at.assign(l.bricksX * l.bricksY, -1);
    for (std::size_t y = 0; y < l.bricksY; ++y)
      for (std::size_t x = 0; x < l.bricksX; ++x)
        if (auto it = slotOf_.find({step, level, std::uint32_t(x), std::uint32_t(y)}); it != slotOf_.end())
          at[x + l.bricksX * y] = std::int64_t(it->second);
  }
  return slots;
}

bool BrickPool::updateStepMasks(int s, std::vector<char>& dirty) {
  const std::size_t cx = maskColumnsX(layout_), cy = maskColumnsY(layout_);
  const std::size_t words = (layout_.nz() - 1 + 31) / 32;
  StepMasks& m = stepMasks_[s];
  bool any = false;
  if (m.own.empty()) {
    m.own.assign(cx * cy * words, 0u);
    m.signature.assign(dirty.size(), 0u);
    std::fill(dirty.begin(), dirty.end(), char(1));
    any = true;
  }
  const std::vector<std::vector<std::int64_t>> slots = slotTable(step_[s]);
  LevelBits bits(slots.size());
  for (std::size_t level = 0; level < slots.size(); ++level) {
    bits[level].resize(slots[level].size());
    for (std::size_t b = 0; b < slots[level].size(); ++b)
      bits[level][b] = slots[level][b] < 0 ? nullptr : slot_[std::size_t(slots[level][b])].bits.data();
  }
  for (std::size_t fb = 0; fb < dirty.size(); ++fb) {
    const std::uint64_t sig = regionSignature(s, fb, slots);
    if (sig == m.signature[fb] && !dirty[fb]) continue;
    m.signature[fb] = sig;
    ownColumnBits(layout_, bits, choice_[s], columnsOf(fb), m.own.data());
    dirty[fb] = 1;
    any = true;
  }
  return any;
}

void BrickPool::remakeMasks(const std::vector<char>& dirty) {
  const std::size_t cx = maskColumnsX(layout_), cy = maskColumnsY(layout_);
  const std::size_t words = (layout_.nz() - 1 + 31) / 32, layers = layout_.nz() - 1;
  const PageLevel& f = layout_.levels()[0];
  masks_.resize(cx * cy * words, 0u);
  // The steps' bits ORed over the dirty bricks' columns.
  for (std::size_t fb = 0; fb < dirty.size(); ++fb) {
    if (!dirty[fb]) continue;
    const ColumnRect r = columnsOf(fb);
    for (std::size_t j = r.j0; j < r.j1; ++j)
      for (std::size_t i = r.i0; i < r.i1; ++i)
        for (std::size_t w = 0; w < words; ++w) {
          const std::size_t at = (i + cx * j) * words + w;
          own_[at] = stepMasks_[0].own[at] | (stepMasks_[1].own.empty() ? 0u : stepMasks_[1].own[at]);
        }
  }
  nearest_.resize(cx * cy * layers * 2);
  std::vector<char> touched(cx * cy, 0);
  const bool fresh = nearestVisible_.name() == 0;
  if (fresh) nearestVisible_ = gl::Texture::create3D(gl::Format::RG16UI, int(cx), int(cy), int(layers));
  for (std::size_t by = 0; by < f.bricksY; ++by) {
    // Dilated and the jump table made over one box a row of level-0 bricks: from the first
    // dirty one's columns to the last's, and one more each side (a column's dilation reads its
    // neighbours'; x taken round).
    std::size_t first = f.bricksX, last = 0;
    for (std::size_t bx = 0; bx < f.bricksX; ++bx)
      if (dirty[bx + f.bricksX * by]) first = std::min(first, bx), last = bx;
    if (first == f.bricksX) continue;
    ColumnRect r{columnsOf(first + f.bricksX * by).i0, columnsOf(last + f.bricksX * by).i1,
                 columnsOf(f.bricksX * by).j0, columnsOf(f.bricksX * by).j1};
    const bool whole = r.i0 == 0 || r.i1 == cx;
    r = {whole ? 0 : r.i0 - 1, whole ? cx : r.i1 + 1, r.j0 == 0 ? 0 : r.j0 - 1, std::min(cy, r.j1 + 1)};
    dilateColumns(layout_, own_.data(), r, masks_.data());
    nearestVisibleIn(masks_, cx, cy, layers, r, nearest_);
    for (std::size_t j = r.j0; j < r.j1; ++j) std::fill_n(touched.begin() + std::ptrdiff_t(r.i0 + cx * j), r.i1 - r.i0, char(1));
    if (!fresh) nearestVisible_.uploadUint16Box(int(r.i0), int(r.j0), 0, int(r.i1 - r.i0), int(r.j1 - r.j0),
                                                int(layers), nearest_, int(cx), int(cy));
  }
  masksUpdated_ = std::size_t(std::count(touched.begin(), touched.end(), char(1)));
  const data::LevelGrid& g = layout_.levels()[0].grid;
  visibleBox_ = volume::visibleBox(masks_, cx, cy, g.x.points, g.y.points, layout_.nz());
  if (fresh) {
    nearestVisible_.uploadUint16(nearest_);
    nearestVisible_.setFilter(gl::Filter::Nearest, gl::Filter::Nearest);
  }
}

void BrickPool::updateMasks() {
  const std::size_t words = (layout_.nz() - 1 + 31) / 32;
  std::vector<char> dirty(layout_.fineBricks(), 0);
  bool any = own_.empty();
  if (own_.empty()) own_.assign(maskColumnsX(layout_) * maskColumnsY(layout_) * words, 0u);
  any = updateStepMasks(0, dirty) || any;
  if (hasNext_) {
    any = updateStepMasks(1, dirty) || any;
  } else if (!stepMasks_[1].own.empty()) {  // no second step: its bits go
    stepMasks_[1] = {};
    std::fill(dirty.begin(), dirty.end(), char(1));
    any = true;
  }
  masksUpdated_ = 0;
  if (any || nearestVisible_.name() == 0) remakeMasks(dirty);
}

void BrickPool::setDetail(TransferDetail detail) {
  if (detail == detail_) return;
  detail_ = std::move(detail);
  tbb::parallel_for(std::size_t(0), slots_, [&](std::size_t i) {
    if (slot_[i].key) slot_[i].detail = subBlockDetail(slot_[i].ranges, layout_.nz() - 1, detail_);
  });
}

const float* BrickPool::detailOf(const BrickKey& key) const {
  const auto it = slotOf_.find(key);
  return it == slotOf_.end() || slot_[it->second].detail.empty() ? nullptr : slot_[it->second].detail.data();
}

std::size_t BrickPool::bytes() const {
  return pool_.bytes() + validity_.bytes() + pages_[0].bytes() + pages_[1].bytes() +
         nearestVisible_.bytes();
}

std::size_t BrickPool::hostBytes() const {
  std::size_t n = 0;
  for (const Slot& s : slot_) {
    const Brick& b = s.ranges;
    n += (b.values.capacity() + b.layerMin.capacity() + b.layerMax.capacity()) * sizeof(float) +
         b.validity.capacity() + s.bits.capacity() * sizeof(std::uint32_t) +
         s.detail.capacity() * sizeof(float);
  }
  return n;
}

void BrickPool::bind() const {
  pool_.bind(ATMO_RAYCAST_VOLUME);
  pool_.bind(ATMO_RAYCAST_VOLUME_NEXT);
  // Without a validity texture the shaders never read the unit (uPaging.y = 0).
  (validity_.name() != 0 ? validity_ : pool_).bind(ATMO_RAYCAST_VALIDITY);
  (validity_.name() != 0 ? validity_ : pool_).bind(ATMO_RAYCAST_VALIDITY_NEXT);
  pages_[0].bind(ATMO_RAYCAST_PAGES);
  pages_[1].bind(ATMO_RAYCAST_PAGES_NEXT);
}

std::array<glm::vec4, 2> BrickPool::validityBox(int which) const {
  (void)which;
  return {glm::vec4(0.0f), glm::vec4(1.0f)};  // the validity is the pool's, by brick
}

void BrickPool::fillPaging(VolumeBlockData& b) const {
  for (int l = 0; l <= layout_.coarsest(); ++l) {
    const PageLevel& level = layout_.levels()[std::size_t(l)];
    b.pageLevels[l] = glm::vec4(float(level.spacingX), float(level.spacingY), float(level.bricksX),
                                float(level.bricksY));
    b.pageRows[l / 4][l % 4] = float(level.tableRow);
  }
  b.poolScale = glm::vec4(1.0f / float(pool_.width()), 1.0f / float(pool_.height()),
                          1.0f / float(pool_.depth()), float(slotsX_));
  b.paging = glm::ivec4(layout_.coarsest(), validity_.name() != 0 ? 1 : 0, 0, 0);
}

Status loadBricks(BrickPool& pool, const BrickSource& source, const std::vector<BrickKey>& keys,
                  const std::function<void(std::size_t, std::size_t)>& progress) {
  // The file's own bricks a slab of levels at a time for many at once (BrickSource::readFine),
  // row by row so that each batch's window is compact; coarser ones a brick at a time (the
  // level cache's rows, or a held step), on the task pool.
  std::vector<BrickKey> fine, coarse;
  for (const BrickKey& k : keys) (k.level == 0 ? fine : coarse).push_back(k);
  std::sort(fine.begin(), fine.end(), [](const BrickKey& a, const BrickKey& b) {
    return std::tie(a.step, a.by, a.bx) < std::tie(b.step, b.by, b.bx);
  });
  const std::size_t window = (kPagePoints + 2) * (kPagePoints + 2) * source.layout().nz() * sizeof(float);
  const std::size_t perBatch = std::max<std::size_t>(BrickSource::kBatchBytes / window, 1);
  std::size_t done = 0;
  for (std::size_t first = 0; first < fine.size();) {
    std::size_t end = first;
    while (end < fine.size() && end - first < perBatch && fine[end].step == fine[first].step) ++end;
    auto read = source.readFine({fine.begin() + std::ptrdiff_t(first), fine.begin() + std::ptrdiff_t(end)});
    if (!read) return read.error();
    for (Brick& b : read.value())
      if (auto s = pool.put(std::move(b)); !s) return s;
    done += end - first;
    first = end;
    if (progress) progress(done, keys.size());
  }
  constexpr std::size_t kBatch = 64;  // 28 MB of Isabel's bricks as float
  for (std::size_t first = 0; first < coarse.size(); first += kBatch) {
    const std::size_t n = std::min(kBatch, coarse.size() - first);
    std::vector<std::optional<Result<Brick>>> read(n);
    tbb::parallel_for(std::size_t(0), n, [&](std::size_t i) { read[i] = source.read(coarse[first + i]); });
    for (auto& r : read) {
      if (!*r) return r->error();
      if (auto s = pool.put(std::move(r->value())); !s) return s;
    }
    done += n;
    if (progress) progress(done, keys.size());
  }
  return Ok{};
}

Result<LoadedPages> loadRefined(BrickPool& pool, const BrickSource& source, PageChoice choice,
                                const ShownSteps& shown, const ViewNeed& need,
                                const TransferFunction* tf, const IsoSettings& iso,
                                std::size_t slotsPerStep,
                                const std::function<void(std::size_t, std::size_t)>& progress) {
  LoadedPages out;
  if (tf) pool.setDetail(TransferDetail(*tf, iso));  // the slots' detail under this function
  const PageChoice pixelRule = choice;
  for (int pass = 0;; ++pass) {
    if (pass > 0) pool.beginFrame();  // the bricks a refined brick no longer reads may go
    const std::vector<BrickKey> missing = pool.need(choice, shown);
    if (auto s = loadBricks(pool, source, missing, pass == 0 ? progress : nullptr); !s) return s.error();
    out.read += missing.size();
    if (!tf || pass > kMostLevelsFiner + source.layout().coarsest()) break;
    // The detail of the step shown (its first, where two are blended).
    const Refinement r = refinePages(
        source.layout(), source.fine(), need, choice,
        [&](const BrickKey& k) { return pool.detailOf({shown.step, k.level, k.bx, k.by}); }, slotsPerStep);
    out.heldBack = r.heldBack;
    if (r.choice.levelOf == choice.levelOf) break;
    choice = r.choice;
  }
  for (std::size_t i = 0; i < choice.levelOf.size(); ++i)
    if (choice.levelOf[i] < pixelRule.levelOf[i]) ++out.refined;
  out.choice = std::move(choice);
  return out;
}

}  // namespace atmo::volume
