#include "atmoglobe/volume/page_refinement.hpp"

#include <algorithm>
#include <bit>
#include <cmath>
#include <map>

#include "brick_view.hpp"

namespace atmo::volume {

TransferDetail::TransferDetail(const TransferFunction& tf, const IsoSettings& iso)
    : lo_(tf.minValue()), hi_(tf.maxValue()) {
  for (const IsoSurface& s : iso.surfaces) isoValues_.push_back(s.value);
  const std::vector<glm::vec4>& t = tf.table();
  const bool volumeShown = iso.showVolume || iso.empty();
  const std::size_t n = t.size();
  const int levels = int(std::bit_width(n));
  for (int c = 0; c < kChannels; ++c) {
    auto& mn = min_[std::size_t(c)];
    auto& mx = max_[std::size_t(c)];
    mn.assign(std::size_t(levels), std::vector<float>(n, 0.0f));
    mx.assign(std::size_t(levels), std::vector<float>(n, 0.0f));
    for (std::size_t i = 0; i < n && volumeShown; ++i) {
      const float a = t[i].w;
      mn[0][i] = mx[0][i] = c == 3 ? a : t[i][c] * a;  // premultiplied colour, then opacity
    }
    for (int k = 1; k < levels; ++k)
      for (std::size_t i = 0; i + (std::size_t(1) << k) <= n; ++i) {
        const std::size_t j = i + (std::size_t(1) << (k - 1));
        mn[std::size_t(k)][i] = std::min(mn[std::size_t(k) - 1][i], mn[std::size_t(k) - 1][j]);
        mx[std::size_t(k)][i] = std::max(mx[std::size_t(k) - 1][i], mx[std::size_t(k) - 1][j]);
      }
  }
}

double TransferDetail::over(double lo, double hi) const {
  if (empty() || !(lo <= hi)) return 0.0;
  for (double v : isoValues_)
    if (v >= lo && v <= hi) return 255.0;
  const std::size_t n = min_[0][0].size();
  // The entries the values read (linear between two: both ends count), and the transparent
  // outside where the range goes past the function's.
  const double scale = double(n - 1) / std::max(hi_ - lo_, 1e-300);
  const double a = std::clamp((lo - lo_) * scale, 0.0, double(n - 1));
  const double b = std::clamp((hi - lo_) * scale, 0.0, double(n - 1));
  const std::size_t i0 = std::size_t(std::floor(a)), i1 = std::size_t(std::ceil(b));
  const bool outside = lo < lo_ || hi > hi_;
  const int k = int(std::bit_width(i1 - i0 + 1)) - 1;
  const std::size_t j = i1 + 1 - (std::size_t(1) << k);
  double most = 0.0;
  for (int c = 0; c < kChannels; ++c) {
    const auto& mn = min_[std::size_t(c)][std::size_t(k)];
    const auto& mx = max_[std::size_t(c)][std::size_t(k)];
    double low = std::min(mn[i0], mn[j]), high = std::max(mx[i0], mx[j]);
    if (outside) low = std::min(low, 0.0);
    most = std::max(most, high - low);
  }
  return 255.0 * most;
}

std::vector<float> subBlockDetail(const Brick& brick, std::size_t layers, const TransferDetail& detail) {
  constexpr std::size_t S = kPageSubBlocks;
  std::vector<float> out(S * S, 0.0f);
  if (detail.empty()) return out;
  for (std::size_t layer = 0; layer < layers; ++layer)
    for (std::size_t s = 0; s < S * S; ++s) {
      const float mn = brick.layerMin[s + S * S * layer], mx = brick.layerMax[s + S * S * layer];
      if (mn <= mx) out[s] = std::max(out[s], float(detail.over(double(mn), double(mx))));
    }
  return out;
}

namespace {

// The most detail the level-@p level bricks' sub-blocks under level-0 brick @p i show;
// negative where one of those bricks is not resident.
double detailUnder(const PageLayout& layout, std::size_t i, int level,
                   const std::function<const float*(const BrickKey&)>& detailOf) {
  constexpr std::size_t S = kPageSubBlocks;
  const PageLevel& f = layout.levels()[0];
  const PageLevel& l = layout.levels()[std::size_t(level)];
  const double x0 = double((i % f.bricksX) * kPageCells), y0 = double((i / f.bricksX) * kPageCells);
  const double x1 = std::min(x0 + double(kPageCells), double(f.cellsX));
  const double y1 = std::min(y0 + double(kPageCells), double(f.cellsY));
  const auto sub = [](double local) {
    return std::size_t(std::clamp(std::floor(local / double(kBrickSize)), 0.0, double(S - 1)));
  };
  const auto r = layout.bricksUnder(i % f.bricksX, i / f.bricksX, level);
  double most = 0.0;
  for (std::size_t by = r.y0; by <= r.y1; ++by)
    for (std::size_t bx = r.x0; bx <= r.x1; ++bx) {
      const float* d = detailOf({0, level, std::uint32_t(bx), std::uint32_t(by)});
      if (!d) return -1.0;
      const double lx0 = x0 / l.spacingX - double(bx * kPageCells), lx1 = x1 / l.spacingX - double(bx * kPageCells);
      const double ly0 = y0 / l.spacingY - double(by * kPageCells), ly1 = y1 / l.spacingY - double(by * kPageCells);
      if (lx1 <= 0.0 || ly1 <= 0.0 || lx0 >= double(kPageCells) || ly0 >= double(kPageCells)) continue;
      for (std::size_t sy = sub(ly0); sy <= sub(ly1 - 1e-6); ++sy)
        for (std::size_t sx = sub(lx0); sx <= sub(lx1 - 1e-6); ++sx)
          most = std::max(most, double(d[sx + S * sy]));
    }
  return most;
}

// The bricks each level-0 brick's level reads, counted (the coarsest level's are always in).
class BrickCount {
 public:
  BrickCount(const PageLayout& layout, const std::vector<std::uint8_t>& levelOf) : layout_(layout) {
    total_ = detail::bricksOf(layout, {}).size();  // the coarsest level
    for (std::size_t i = 0; i < levelOf.size(); ++i) add(i, levelOf[i], +1);
  }
  // The bricks in all were level-0 brick @p i drawn at @p to rather than @p from.
  std::size_t totalIf(std::size_t i, int from, int to) {
    std::size_t t = total_;
    forEach(i, to, [&](const BrickKey& k) { t += count_.count(k) ? 0 : 1; });
    forEach(i, from, [&](const BrickKey& k) {
      const auto it = count_.find(k);
      t -= it != count_.end() && it->second == 1 ? 1 : 0;
    });
    return t;
  }
  void move(std::size_t i, int from, int to) {
    add(i, to, +1);
    add(i, from, -1);
  }

 private:
  template <class F>
  void forEach(std::size_t i, int level, F f) const {
    if (level == layout_.coarsest()) return;
    const PageLevel& fl = layout_.levels()[0];
    const auto r = layout_.bricksUnder(i % fl.bricksX, i / fl.bricksX, level);
    for (std::size_t y = r.y0; y <= r.y1; ++y)
      for (std::size_t x = r.x0; x <= r.x1; ++x) f(BrickKey{0, level, std::uint32_t(x), std::uint32_t(y)});
  }
  void add(std::size_t i, int level, int by) {
    forEach(i, level, [&](const BrickKey& k) {
      int& c = count_[k];
      if (c == 0 && by > 0) ++total_;
      c += by;
      if (c == 0) {
        count_.erase(k);
        --total_;
      }
    });
  }
  const PageLayout& layout_;
  std::map<BrickKey, int> count_;
  std::size_t total_ = 0;
};

}  // namespace

Refinement refinePages(const PageLayout& layout, const data::Dataset& fine, const ViewNeed& view,
                       const PageChoice& choice,
                       const std::function<const float*(const BrickKey&)>& detailOf,
                       std::size_t slots) {
  Refinement out;
  out.choice = choice;
  const std::vector<detail::BrickView> views = detail::viewBricks(layout, fine, view);
  const double pixelRadians = detail::pixelRadians(view);
  // Cells under this many pixels are never refined (kMostLevelsFiner under the pixel rule).
  const double floorPixels = choice.pixelError / double(1 << kMostLevelsFiner);
  std::vector<std::uint8_t>& levelOf = out.choice.levelOf;
  BrickCount count(layout, levelOf);
  std::vector<bool> held(levelOf.size(), false);
  // A pass refines each brick showing detail by one level, the most detail on the most pixels
  // first; the next pass reads the finer bricks' detail, where resident.
  for (int pass = 0; pass < kMostLevelsFiner + layout.coarsest(); ++pass) {
    struct Candidate {
      std::size_t i;
      double priority;
    };
    std::vector<Candidate> candidates;
    for (std::size_t i = 0; i < views.size(); ++i) {
      const int level = levelOf[i];
      if (!views[i].inView || level == 0 || held[i]) continue;
      const double pixels = detail::cellPixels(layout, views[i], level, pixelRadians);
      if (pixels <= floorPixels) continue;
      const double d = detailUnder(layout, i, level, detailOf);
      if (d > kDetailThreshold) candidates.push_back({i, d * pixels});
    }
    if (candidates.empty()) break;
    std::stable_sort(candidates.begin(), candidates.end(),
                     [](const Candidate& a, const Candidate& b) { return a.priority > b.priority; });
    for (const Candidate& c : candidates) {
      const int level = levelOf[c.i];
      if (count.totalIf(c.i, level, level - 1) > slots) {
        held[c.i] = true;
        continue;
      }
      count.move(c.i, level, level - 1);
      levelOf[c.i] = std::uint8_t(level - 1);
    }
  }
  for (std::size_t i = 0; i < levelOf.size(); ++i) {
    if (levelOf[i] < choice.levelOf[i]) ++out.refined;
    if (held[i]) ++out.heldBack;
  }
  out.choice.bricks = detail::bricksOf(layout, levelOf);
  return out;
}

}  // namespace atmo::volume
