#include "atmoglobe/volume/prepared_volume.hpp"

#include <fmt/format.h>
#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <algorithm>
#include <bit>
#include <cassert>
#include <cmath>
#include <cstring>
#include <limits>
#if defined(__SSE2__)
#include <emmintrin.h>
#endif

#include "atmoglobe/core/large_buffer.hpp"

namespace atmo::volume {

namespace {

// IEEE half precision rounding (round to nearest even) of a float, back as float: what an R16F
// texture stores.
float toHalfAndBack(float x) {
  if (!std::isfinite(x)) return x;
  const float a = std::abs(x);
  if (a >= 65520.0f) return std::copysign(std::numeric_limits<float>::infinity(), x);
  if (a < 6.103515625e-05f) {  // subnormal half: fixed step 2^-24
    return std::nearbyint(x * 16777216.0f) / 16777216.0f;
  }
  int e = 0;
  std::frexp(a, &e);                            // a = m · 2^e, m in [0.5, 1)
  const float step = std::ldexp(1.0f, e - 11);  // 10 mantissa bits after the leading one
  return std::nearbyint(x / step) * step;
}

// Widens [lo, hi] by the values of row[0, n) that are not NaN; true where one is NaN. Four lanes
// at a time where SSE2 is there: its MINPS/MAXPS return the second operand when the first is
// NaN, so a missing value changes neither bound, and the result is the scalar loop's exactly.
bool widenRange(const float* row, std::size_t n, float& lo, float& hi) {
  std::size_t i = 0;
  bool missing = false;
#if defined(__SSE2__)
  if (n >= 4) {
    __m128 mn = _mm_set1_ps(lo), mx = _mm_set1_ps(hi), nan = _mm_setzero_ps();
    for (; i + 4 <= n; i += 4) {
      const __m128 v = _mm_loadu_ps(row + i);
      nan = _mm_or_ps(nan, _mm_cmpunord_ps(v, v));
      mn = _mm_min_ps(v, mn);
      mx = _mm_max_ps(v, mx);
    }
    alignas(16) float a[4], b[4];
    _mm_store_ps(a, mn);
    _mm_store_ps(b, mx);
    for (int l = 0; l < 4; ++l) lo = std::min(lo, a[l]), hi = std::max(hi, b[l]);
    missing = _mm_movemask_ps(nan) != 0;
  }
#endif
  for (; i < n; ++i) {
    const float v = row[i];
    missing |= std::isnan(v);
    if (v < lo) lo = v;  // false for NaN
    if (v > hi) hi = v;
  }
  return missing;
}

}  // namespace

const char* toString(TextureFormat format) {
  switch (format) {
    case TextureFormat::R32F:
      return "r32f";
    case TextureFormat::R16F:
      return "r16f";
    case TextureFormat::R8:
      return "r8";
  }
  return "?";
}

Result<TextureFormat> parseTextureFormat(const std::string& text) {
  if (text == "r32f") return TextureFormat::R32F;
  if (text == "r16f") return TextureFormat::R16F;
  if (text == "r8") return TextureFormat::R8;
  return makeError(fmt::format("--format '{}': expected r32f, r16f or r8", text));
}

Result<PreparedVolume> PreparedVolume::prepare(data::Field field, const std::string& label) {
  PreparedVolume p;
  p.nx_ = field.nx;
  p.ny_ = field.ny;
  p.nz_ = field.nz;
  const std::size_t n = field.values.size();
  if (n != p.nx_ * p.ny_ * p.nz_ || p.nx_ < 2 || p.ny_ < 2 || p.nz_ < 2)
    return makeError(fmt::format("{}: field is not a 3D grid of at least 2x2x2", label));
  p.values_ = std::move(field.values);  // taken, not copied: a full Isabel step is 100 MB
  if (field.heights)
    if (auto s = p.takeHeights(std::move(field.heights), label); !s) return s.error();
  const std::size_t nx = p.nx_, ny = p.ny_, nz = p.nz_;
  auto at = [&](std::size_t i, std::size_t j, std::size_t k) { return i + nx * (j + ny * k); };
  // Row by row, in float and without branches (vectorised: a full Isabel step is 25 M values,
  // scanned on the stream's worker for every step played); a row with a missing value is
  // scanned again for the box.
  float lo = std::numeric_limits<float>::infinity(), hi = -lo;
  IndexBox box{nx, 0, ny, 0, nz, 0};  // of the missing voxels
  for (std::size_t k = 0; k < nz; ++k)
    for (std::size_t j = 0; j < ny; ++j) {
      const float* row = p.values_.data() + at(0, j, k);
      if (!widenRange(row, nx, lo, hi)) continue;
      for (std::size_t i = 0; i < nx; ++i)
        if (std::isnan(row[i]))
          box = {std::min(box.x0, i), std::max(box.x1, i), std::min(box.y0, j),
                 std::max(box.y1, j), std::min(box.z0, k), std::max(box.z1, k)};
    }
  if (!(lo <= hi)) return makeError(fmt::format("{}: every value is missing", label));
  p.validMin_ = lo;
  p.validMax_ = hi;

  // Missing voxels next to valid ones filled (the validity box), then the brick columns.
  std::vector<std::uint8_t> farMissing;
  if (box.x0 <= box.x1) farMissing = p.fillMissing(box, lo);
  p.computeBricks(farMissing);
  return p;
}

// The columns' heights, checked (finite, rising in every column: the column search of
// shaders/common_volume.glsl and the reference rely on it) and summed up per level.
Status PreparedVolume::takeHeights(std::shared_ptr<const std::vector<float>> heights,
                                   const std::string& label) {
  const std::size_t plane = nx_ * ny_;
  if (heights->size() != plane * nz_)
    return makeError(fmt::format("{}: {} column heights for {}x{}x{} nodes", label,
                                 heights->size(), nx_, ny_, nz_));
  const std::vector<float>& z = *heights;
  levelSpans_.assign(nz_, {std::numeric_limits<float>::infinity(),
                           -std::numeric_limits<float>::infinity(), 0.0});
  for (std::size_t c = 0; c < plane; ++c) {
    const double bottom = z[c], span = double(z[c + plane * (nz_ - 1)]) - bottom;
    for (std::size_t k = 0; k < nz_; ++k) {
      const float h = z[c + plane * k];
      if (!std::isfinite(h) || (k > 0 && !(h > z[c + plane * (k - 1)])))
        return makeError(fmt::format(
            "{}: column ({}, {}) level {} stands at {} m, not above level {}; expected heights "
            "that rise in every column",
            label, c % nx_, c / nx_, k, h, k == 0 ? 0 : k - 1));
      LevelSpan& l = levelSpans_[k];
      l.lowest = std::min(l.lowest, h);
      l.highest = std::max(l.highest, h);
      l.meanShare += (double(h) - bottom) / span / double(plane);
    }
  }
  levelSpans_.front().meanShare = 0.0;  // exactly, whatever the rounding
  levelSpans_.back().meanShare = 1.0;
  heights_ = std::move(heights);
  return Ok{};
}

// Missing voxels filled with the mean of their valid neighbours (the values trilinear filtering
// mixes with valid ones), the validity stored over the box around them; returns, over that
// box, the missing voxels with no valid neighbour (never part of a sample with validity ≥ 0.5;
// they take @p lo).
std::vector<std::uint8_t> PreparedVolume::fillMissing(IndexBox box, float lo) {
  PreparedVolume& p = *this;
  const std::size_t nx = p.nx_, ny = p.ny_, nz = p.nz_;
  auto at = [&](std::size_t i, std::size_t j, std::size_t k) { return i + nx * (j + ny * k); };
  std::vector<std::uint8_t> farMissing;
  // Dilated by one point, so that its faces hold valid points and trilinear filtering across
  // them reads 1 outside; the whole width where it reaches an end column (a wrapping grid's
  // seam joins the two).
  box = {box.x0 == 0 ? 0 : box.x0 - 1, std::min(box.x1 + 1, nx - 1),
         box.y0 == 0 ? 0 : box.y0 - 1, std::min(box.y1 + 1, ny - 1),
         box.z0 == 0 ? 0 : box.z0 - 1, std::min(box.z1 + 1, nz - 1)};
  if (box.x0 == 0 || box.x1 == nx - 1) box.x0 = 0, box.x1 = nx - 1;
  p.validityBox_ = box;
  const std::size_t bw = box.x1 - box.x0 + 1, bh = box.y1 - box.y0 + 1,
                    bd = box.z1 - box.z0 + 1;
  std::vector<std::uint8_t> validity(bw * bh * bd, 0);
  for (std::size_t k = 0; k < bd; ++k)
    for (std::size_t j = 0; j < bh; ++j)
      for (std::size_t i = 0; i < bw; ++i)
        validity[i + bw * (j + bh * k)] =
            std::isnan(p.values_[at(box.x0 + i, box.y0 + j, box.z0 + k)]) ? 0 : 255;
  p.validity_ = std::move(validity);
  farMissing.assign(p.validity_.size(), 0);
  for (std::size_t k = box.z0; k <= box.z1; ++k)
    for (std::size_t j = box.y0; j <= box.y1; ++j)
      for (std::size_t i = box.x0; i <= box.x1; ++i) {
        if (p.validityAt(i, j, k) != 0.0f) continue;
        double sum = 0.0;
        int count = 0;
        for (std::size_t kk = k == 0 ? 0 : k - 1; kk <= std::min(k + 1, nz - 1); ++kk)
          for (std::size_t jj = j == 0 ? 0 : j - 1; jj <= std::min(j + 1, ny - 1); ++jj)
            for (std::size_t ii = i == 0 ? 0 : i - 1; ii <= std::min(i + 1, nx - 1); ++ii) {
              if (p.validityAt(ii, jj, kk) != 0.0f) {
                sum += double(p.values_[at(ii, jj, kk)]);
                ++count;
              }
            }
        p.values_[at(i, j, k)] = count > 0 ? float(sum / count) : float(lo);
        farMissing[(i - box.x0) + bw * ((j - box.y0) + bh * (k - box.z0))] = count == 0;
      }
  return farMissing;
}

// Per brick column, the min/max of each level, then of each layer (a layer reads its two
// levels); @p farMissing (over the validity box) marks voxels that never take part.
void PreparedVolume::computeBricks(const std::vector<std::uint8_t>& farMissing) {
  PreparedVolume& p = *this;
  const std::size_t nx = p.nx_, ny = p.ny_, nz = p.nz_;
  auto at = [&](std::size_t i, std::size_t j, std::size_t k) { return i + nx * (j + ny * k); };
  const auto far = [&](std::size_t i, std::size_t j, std::size_t k) {
    const IndexBox& b = p.validityBox_;
    return !farMissing.empty() && i >= b.x0 && i <= b.x1 && j >= b.y0 && j <= b.y1 &&
           k >= b.z0 && k <= b.z1 &&
           farMissing[(i - b.x0) + (b.x1 - b.x0 + 1) * ((j - b.y0) + (b.y1 - b.y0 + 1) * (k - b.z0))] != 0;
  };
  // Brick columns: column b covers sample positions [8b, 8b + 8) sideways in index space,
  // whose trilinear footprints read voxels 8b … 8b + 8.
  p.bx_ = (nx - 1 + kBrickSize - 1) / kBrickSize;
  p.by_ = (ny - 1 + kBrickSize - 1) / kBrickSize;
  // Brick columns, level by level, then layer by layer (a layer reads its two levels).
  const std::size_t columns = p.bx_ * p.by_;
  std::vector<float> levelMin(columns * nz, std::numeric_limits<float>::infinity());
  std::vector<float> levelMax(columns * nz, -std::numeric_limits<float>::infinity());
  // Row by row: each row's spans [8b, 8b + 8] go into the one or two brick rows that hold it.
  for (std::size_t k = 0; k < nz; ++k)
    for (std::size_t j = 0; j < ny; ++j) {
      const float* row = p.values_.data() + at(0, j, k);
      const IndexBox& b = p.validityBox_;
      const bool farInRow = !farMissing.empty() && j >= b.y0 && j <= b.y1 && k >= b.z0 && k <= b.z1;
      const std::size_t q = j / kBrickSize;
      const bool inQ = q < p.by_;                          // brick row q: rows 8q … 8q + 8
      const bool inBelow = j % kBrickSize == 0 && q > 0;  // the last row of brick row q − 1
      for (std::size_t bi = 0; bi < p.bx_; ++bi) {
        float mn = std::numeric_limits<float>::infinity(), mx = -mn;
        const std::size_t i1 = std::min((bi + 1) * kBrickSize, nx - 1);
        if (!farInRow) {
          for (std::size_t i = bi * kBrickSize; i <= i1; ++i) {
            mn = std::min(mn, row[i]);
            mx = std::max(mx, row[i]);
          }
        } else {
          for (std::size_t i = bi * kBrickSize; i <= i1; ++i) {
            // Filled missing voxels take part in interpolation too, so they count.
            if (far(i, j, k)) continue;
            mn = std::min(mn, row[i]);
            mx = std::max(mx, row[i]);
          }
        }
        const auto merge = [&](std::size_t brickRow) {
          float& lmn = levelMin[bi + p.bx_ * (brickRow + p.by_ * k)];
          float& lmx = levelMax[bi + p.bx_ * (brickRow + p.by_ * k)];
          lmn = std::min(lmn, mn);
          lmx = std::max(lmx, mx);
        };
        if (inQ) merge(q);
        if (inBelow) merge(q - 1);
      }
    }
  const std::size_t layers = nz - 1;
  p.layerMin_.resize(columns * layers);
  p.layerMax_.resize(columns * layers);
  for (std::size_t l = 0; l < layers; ++l)
    for (std::size_t c = 0; c < columns; ++c) {
      p.layerMin_[c + columns * l] = std::min(levelMin[c + columns * l], levelMin[c + columns * (l + 1)]);
      p.layerMax_[c + columns * l] = std::max(levelMax[c + columns * l], levelMax[c + columns * (l + 1)]);
    }
}

PreparedVolume::~PreparedVolume() { recycleFloats(std::move(values_)); }

std::size_t PreparedVolume::bytes() const {
  // (The heights, shared with the step's other variables, count with each.)
  return values_.size() * sizeof(float) + validity_.size() +
         (layerMin_.size() + layerMax_.size()) * sizeof(float) +
         (heights_ ? heights_->size() * sizeof(float) : 0);
}

namespace {

// One value as @p format stores it (R8 over @p r8, whose width is @p range).
float stored(float v, TextureFormat format, ValueRange r8, double range) {
  switch (format) {
    case TextureFormat::R32F:
      return v;
    case TextureFormat::R16F:
      return toHalfAndBack(v);
    case TextureFormat::R8: {
      const double q = std::nearbyint(std::clamp((double(v) - r8.min) / range, 0.0, 1.0) * 255.0);
      return float(r8.min + q / 255.0 * range);
    }
  }
  return v;
}

}  // namespace

std::vector<float> PreparedVolume::quantized(TextureFormat format, ValueRange r8) const {
  std::vector<float> out = zeroedFloats(values_.size());
  const double range = std::max(r8.max - r8.min, 1e-30);
  for (std::size_t i = 0; i < values_.size(); ++i) out[i] = stored(values_[i], format, r8, range);
  return out;
}

double PreparedVolume::quantizationError(TextureFormat format, ValueRange r8) const {
  if (format == TextureFormat::R32F) return 0.0;
  // Voxel by voxel: no quantized copy of a 100 MB step is made to measure it.
  const double range = std::max(r8.max - r8.min, 1e-30);
  double worst = 0.0;
  std::size_t i = 0;
  for (std::size_t z = 0; z < nz_; ++z)
    for (std::size_t y = 0; y < ny_; ++y)
      for (std::size_t x = 0; x < nx_; ++x, ++i)
        if (validityAt(x, y, z) != 0.0f)
          worst = std::max(worst, std::abs(double(stored(values_[i], format, r8, range)) -
                                           double(values_[i])));
  return worst;
}

float PreparedVolume::validity(std::size_t i) const {
  if (validity_.empty()) return 1.0f;
  return validityAt(i % nx_, (i / nx_) % ny_, i / (nx_ * ny_));
}

std::vector<std::uint32_t> PreparedVolume::layerMasks(double visibleLo, double visibleHi) const {
  const std::size_t columns = bx_ * by_, layers = nz_ - 1, words = layerMaskWords();
  std::vector<std::uint32_t> own(columns * words, 0u);
  for (std::size_t l = 0; l < layers; ++l)
    for (std::size_t c = 0; c < columns; ++c) {
      const float mn = layerMin_[c + columns * l], mx = layerMax_[c + columns * l];
      if (mn <= mx && double(mx) >= visibleLo && double(mn) <= visibleHi)
        own[c * words + l / 32] |= 1u << (l % 32);
    }
  // Dilated over the 3 × 3 columns around.
  std::vector<std::uint32_t> out(columns * words, 0u);
  for (std::size_t j = 0; j < by_; ++j)
    for (std::size_t i = 0; i < bx_; ++i)
      for (std::size_t w = 0; w < words; ++w) {
        std::uint32_t bits = 0u;
        for (std::size_t jj = j == 0 ? 0 : j - 1; jj <= std::min(j + 1, by_ - 1); ++jj)
          for (std::size_t k = 0; k < 3; ++k) {
            const std::size_t ii = (i + bx_ - 1 + k) % bx_;
            bits |= own[(ii + bx_ * jj) * words + w];
          }
        out[(i + bx_ * j) * words + w] = bits;
      }
  return out;
}

std::vector<ValueRange> shownValueRanges(const TransferFunction& tf, const IsoSettings& iso) {
  std::vector<ValueRange> ranges;
  if (iso.showVolume || iso.empty()) {
    const auto [lo, hi] = tf.visibleRange();
    ranges.push_back({lo, hi});
  }
  for (const IsoSurface& s : iso.surfaces) ranges.push_back({s.value, s.value});
  return ranges;
}

std::vector<std::uint16_t> nearestVisibleLayers(const std::vector<std::uint32_t>& masks,
                                                std::size_t columns, std::size_t layers) {
  std::vector<std::uint16_t> out;
  nearestVisibleLayers(masks, columns, layers, out);
  return out;
}

void nearestVisibleLayers(const std::vector<std::uint32_t>& masks, std::size_t columns,
                          std::size_t layers, std::vector<std::uint16_t>& out) {
  constexpr std::uint16_t kNone = 0xFFFF;
  const std::size_t words = (layers + 31) / 32;
  assert(masks.size() == columns * words && layers < kNone);
  out.resize(columns * layers * 2);
  // Layer by layer over a run of columns, each column's nearest so far carried along: the
  // output is written in its own order (a layer's columns are neighbours), not a column's
  // layers a texture row apart (10 ms for a 2000 × 2000 grid's 62 500 columns before).
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, columns, 2048), [&](const auto& r) {
    std::vector<std::uint16_t> nearest(r.size());
    const auto sweep = [&](std::size_t l, int side) {
      for (std::size_t c = r.begin(); c < r.end(); ++c) {
        std::uint16_t& n = nearest[c - r.begin()];
        if ((masks[c * words + l / 32] >> (l % 32)) & 1u) n = std::uint16_t(l);
        out[(c + columns * l) * 2 + std::size_t(side)] = n;
      }
    };
    std::fill(nearest.begin(), nearest.end(), kNone);
    for (std::size_t l = 0; l < layers; ++l) sweep(l, 0);  // below (or at) each layer
    std::fill(nearest.begin(), nearest.end(), kNone);
    for (std::size_t l = layers; l-- > 0;) sweep(l, 1);  // above (or at)
  });
}

ValueRange VolumeSteps::normalization() const {
  ValueRange r = current->validRange();
  if (next) {
    r.min = std::min(r.min, next->validMin());
    r.max = std::max(r.max, next->validMax());
  }
  return r;
}

IndexBox visibleBox(const std::vector<std::uint32_t>& masks, const PreparedVolume& v) {
  return visibleBox(masks, v.bricksX(), v.bricksY(), v.nx(), v.ny(), v.nz());
}

IndexBox visibleBox(const std::vector<std::uint32_t>& masks, std::size_t columnsX,
                    std::size_t columnsY, std::size_t nx, std::size_t ny, std::size_t nz) {
  const std::size_t layers = nz - 1, words = (layers + 31) / 32, columns = columnsX * columnsY;
  assert(masks.size() == columns * words);
  std::size_t bx0 = columnsX, bx1 = 0, by0 = columnsY, by1 = 0, l0 = layers, l1 = 0;
  bool any = false;
  for (std::size_t c = 0; c < columns; ++c) {
    // The lowest and highest set bits of the column's words (a word a time, not a bit).
    std::size_t lo = layers, hi = 0;
    for (std::size_t w = 0; w < words; ++w)
      if (const std::uint32_t m = masks[c * words + w]; m != 0u) {
        lo = std::min(lo, w * 32 + std::size_t(std::countr_zero(m)));
        hi = std::max(hi, w * 32 + std::size_t(std::bit_width(m)) - 1);
      }
    if (lo == layers) continue;
    const std::size_t bx = c % columnsX, by = c / columnsX;
    bx0 = std::min(bx0, bx);
    bx1 = std::max(bx1, bx);
    by0 = std::min(by0, by);
    by1 = std::max(by1, by);
    l0 = std::min(l0, lo);
    l1 = std::max(l1, hi);
    any = true;
  }
  if (!any) return {};
  // Column b holds cells [b·B, (b + 1)·B), so points b·B … (b + 1)·B; layer l lies between
  // levels l and l + 1.
  return {bx0 * kBrickSize, std::min((bx1 + 1) * kBrickSize, nx - 1),
          by0 * kBrickSize, std::min((by1 + 1) * kBrickSize, ny - 1),
          l0,               l1 + 1};
}

}  // namespace atmo::volume
