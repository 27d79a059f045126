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
    // Every slot filled before held valid values only.
    const std::vector<std::uint8_t> valid(std::size_t(pool_.width()) * pool_.height() * d, 255);
    validity_.uploadUnorm8Box(0, 0, 0, pool_.width(), pool_.height(), d, valid);
  }
  if (validity_.name() != 0) {
    if (brick.validity.empty()) brick.validity.assign(layout_.brickTexels(), 255);
    validity_.uploadUnorm8Box(x, y, 0, P, P, d, brick.validity);
  }
  s.key = brick.key;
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
  // recomputes them all; a new brick gets its own in put().
  if (std::vector<ValueRange> ranges = shownValueRanges(tf, iso); ranges != shownRanges_) {
    shownRanges_ = std::move(ranges);
    tbb::parallel_for(std::size_t(0), slots_, [&](std::size_t i) {
      if (slot_[i].key) slot_[i].bits = subBlockBits(slot_[i].ranges, layout_.nz() - 1, shownRanges_);
    });
  }
  setDetail(TransferDetail(tf, iso));
  std::vector<std::uint32_t> masks;
  for (int s = 0; s < (hasNext_ ? 2 : 1); ++s) {
    const std::vector<std::uint32_t> m = pagedLayerMasks(
        layout_, choice_[s], step_[s], [&](const BrickKey& k) -> const std::uint32_t* {
          auto it = slotOf_.find(k);
          return it == slotOf_.end() ? nullptr : slot_[it->second].bits.data();
        });
    if (masks.empty()) masks.assign(m.size(), 0u);
    for (std::size_t i = 0; i < m.size(); ++i) masks[i] |= m[i];
  }
  // New bricks often leave a column's bits as they were (a finer brick under the same
  // function): the table, 25 MB for a 2000 × 2000 grid, is then left as it is.
  if (masks == masks_ && nearestVisible_.name() != 0) return;
  masks_ = masks;
  const std::size_t cx = maskColumnsX(layout_), cy = maskColumnsY(layout_);
  const data::LevelGrid& g = layout_.levels()[0].grid;
  visibleBox_ = volume::visibleBox(masks, cx, cy, g.x.points, g.y.points, layout_.nz());
  nearestVisibleLayers(masks, cx * cy, layout_.nz() - 1, nearest_);
  if (nearestVisible_.name() == 0)
    nearestVisible_ = gl::Texture::create3D(gl::Format::RG16UI, int(cx), int(cy), int(layout_.nz() - 1));
  nearestVisible_.uploadUint16(nearest_);
  nearestVisible_.setFilter(gl::Filter::Nearest, gl::Filter::Nearest);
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
