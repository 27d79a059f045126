#include "atmoglobe/volume/prepared_volume.hpp"

#include <fmt/format.h>
#include <algorithm>
#include <cassert>
#include <cmath>
#include <cstring>
#include <limits>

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
  p.validity_.assign(n, 0.0f);
  double lo = std::numeric_limits<double>::infinity(), hi = -lo;
  for (std::size_t i = 0; i < n; ++i) {
    if (!std::isnan(p.values_[i])) {
      p.validity_[i] = 1.0f;
      lo = std::min(lo, double(p.values_[i]));
      hi = std::max(hi, double(p.values_[i]));
    }
  }
  if (!(lo <= hi)) return makeError(fmt::format("{}: every value is missing", label));
  p.validMin_ = lo;
  p.validMax_ = hi;

  const std::size_t nx = p.nx_, ny = p.ny_, nz = p.nz_;
  auto at = [&](std::size_t i, std::size_t j, std::size_t k) { return i + nx * (j + ny * k); };
  // Missing voxels with no valid neighbour are never part of a sample with validity ≥ 0.5.
  std::vector<std::uint8_t> farMissing(n, 0);
  for (std::size_t k = 0; k < nz; ++k)
    for (std::size_t j = 0; j < ny; ++j)
      for (std::size_t i = 0; i < nx; ++i) {
        const std::size_t c = at(i, j, k);
        if (p.validity_[c] != 0.0f) continue;
        double sum = 0.0;
        int count = 0;
        for (std::size_t kk = k == 0 ? 0 : k - 1; kk <= std::min(k + 1, nz - 1); ++kk)
          for (std::size_t jj = j == 0 ? 0 : j - 1; jj <= std::min(j + 1, ny - 1); ++jj)
            for (std::size_t ii = i == 0 ? 0 : i - 1; ii <= std::min(i + 1, nx - 1); ++ii) {
              const std::size_t q = at(ii, jj, kk);
              if (p.validity_[q] != 0.0f) {
                sum += double(p.values_[q]);
                ++count;
              }
            }
        p.values_[c] = count > 0 ? float(sum / count) : float(lo);
        farMissing[c] = count == 0;
      }

  // Brick columns: column b covers sample positions [8b, 8b + 8) sideways in index space,
  // whose trilinear footprints read voxels 8b … 8b + 8.
  p.bx_ = (nx - 1 + kBrickSize - 1) / kBrickSize;
  p.by_ = (ny - 1 + kBrickSize - 1) / kBrickSize;
  // Brick columns, level by level, then layer by layer (a layer reads its two levels).
  const std::size_t columns = p.bx_ * p.by_;
  std::vector<float> levelMin(columns * nz, std::numeric_limits<float>::infinity());
  std::vector<float> levelMax(columns * nz, -std::numeric_limits<float>::infinity());
  for (std::size_t k = 0; k < nz; ++k)
    for (std::size_t bj = 0; bj < p.by_; ++bj)
      for (std::size_t bi = 0; bi < p.bx_; ++bi) {
        float mn = std::numeric_limits<float>::infinity(), mx = -mn;
        for (std::size_t j = bj * kBrickSize; j <= std::min((bj + 1) * kBrickSize, ny - 1); ++j)
          for (std::size_t i = bi * kBrickSize; i <= std::min((bi + 1) * kBrickSize, nx - 1); ++i) {
            const std::size_t c = at(i, j, k);
            // Filled missing voxels take part in interpolation too, so they count.
            if (farMissing[c] != 0) continue;
            mn = std::min(mn, p.values_[c]);
            mx = std::max(mx, p.values_[c]);
          }
        levelMin[bi + p.bx_ * (bj + p.by_ * k)] = mn;
        levelMax[bi + p.bx_ * (bj + p.by_ * k)] = mx;
      }
  const std::size_t layers = nz - 1;
  p.layerMin_.resize(columns * layers);
  p.layerMax_.resize(columns * layers);
  for (std::size_t l = 0; l < layers; ++l)
    for (std::size_t c = 0; c < columns; ++c) {
      p.layerMin_[c + columns * l] = std::min(levelMin[c + columns * l], levelMin[c + columns * (l + 1)]);
      p.layerMax_[c + columns * l] = std::max(levelMax[c + columns * l], levelMax[c + columns * (l + 1)]);
    }
  return p;
}

std::vector<float> PreparedVolume::quantized(TextureFormat format, ValueRange r8) const {
  std::vector<float> out(values_.size());
  const double range = std::max(r8.max - r8.min, 1e-30);
  for (std::size_t i = 0; i < values_.size(); ++i) {
    const float v = values_[i];
    switch (format) {
      case TextureFormat::R32F:
        out[i] = v;
        break;
      case TextureFormat::R16F:
        out[i] = toHalfAndBack(v);
        break;
      case TextureFormat::R8: {
        const double q = std::nearbyint(std::clamp((double(v) - r8.min) / range, 0.0, 1.0) * 255.0);
        out[i] = float(r8.min + q / 255.0 * range);
        break;
      }
    }
  }
  return out;
}

double PreparedVolume::quantizationError(TextureFormat format, ValueRange r8) const {
  const std::vector<float> q = quantized(format, r8);
  double worst = 0.0;
  for (std::size_t i = 0; i < q.size(); ++i)
    if (validity_[i] != 0.0f) worst = std::max(worst, std::abs(double(q[i]) - double(values_[i])));
  return worst;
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

std::vector<std::uint16_t> nearestVisibleLayers(const std::vector<std::uint32_t>& masks,
                                                std::size_t columns, std::size_t layers) {
  constexpr std::uint16_t kNone = 0xFFFF;
  const std::size_t words = (layers + 31) / 32;
  assert(masks.size() == columns * words && layers < kNone);
  std::vector<std::uint16_t> out(columns * layers * 2, kNone);
  for (std::size_t c = 0; c < columns; ++c) {
    auto set = [&](std::size_t l) { return (masks[c * words + l / 32] >> (l % 32)) & 1u; };
    std::uint16_t below = kNone;
    for (std::size_t l = 0; l < layers; ++l) {
      if (set(l)) below = std::uint16_t(l);
      out[(c + columns * l) * 2] = below;
    }
    std::uint16_t above = kNone;
    for (std::size_t l = layers; l-- > 0;) {
      if (set(l)) above = std::uint16_t(l);
      out[(c + columns * l) * 2 + 1] = above;
    }
  }
  return out;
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
  const std::size_t words = v.layerMaskWords(), columns = v.bricksX() * v.bricksY();
  assert(masks.size() == columns * words);
  std::size_t bx0 = v.bricksX(), bx1 = 0, by0 = v.bricksY(), by1 = 0, l0 = v.layers(), l1 = 0;
  bool any = false;
  for (std::size_t c = 0; c < columns; ++c) {
    for (std::size_t l = 0; l < v.layers(); ++l) {
      if (!((masks[c * words + l / 32] >> (l % 32)) & 1u)) continue;
      const std::size_t bx = c % v.bricksX(), by = c / v.bricksX();
      bx0 = std::min(bx0, bx);
      bx1 = std::max(bx1, bx);
      by0 = std::min(by0, by);
      by1 = std::max(by1, by);
      l0 = std::min(l0, l);
      l1 = std::max(l1, l);
      any = true;
    }
  }
  if (!any) return {};
  // Column b holds cells [b·B, (b + 1)·B), so points b·B … (b + 1)·B; layer l lies between
  // levels l and l + 1.
  return {bx0 * kBrickSize, std::min((bx1 + 1) * kBrickSize, v.nx() - 1),
          by0 * kBrickSize, std::min((by1 + 1) * kBrickSize, v.ny() - 1),
          l0,               l1 + 1};
}

}  // namespace atmo::volume
