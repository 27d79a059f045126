#pragma once
/** @file
 * One step of one variable made ready for sampling on both renderers (no GL here).
 *
 * Missing values and linear filtering: a NaN (or Isabel's 1.0e35) would smear into every sample
 * whose trilinear footprint touches it. So each voxel carries a validity (1 valid, 0 missing) in
 * a second channel, and every missing voxel next to a valid one (26-neighbourhood) takes the mean
 * of its valid neighbours as its value. Trilinear interpolation of the value then mixes only
 * valid-looking numbers, and a sample counts as valid when its interpolated validity is ≥ 0.5:
 * the data's edge sits half-way between the last valid and the first missing voxel, and no
 * invented value ever reaches the transfer function from a missing voxel. Cells with no valid
 * corner have validity 0 and are never used, so one fill pass is complete.
 *
 * Memory: the validity is stored only over validityBox(), the box around the missing voxels
 * (Isabel's ground, ~0.7 % of the grid, in its lowest levels), a byte a point, and not at all
 * where every voxel is valid; outside the box every voxel is valid. A 500×500×100 step holds
 * its 100 MB of values and little else. docs/DEVELOPING.md ("Memory") has the budget.
 */
#include <cstddef>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "atmoglobe/core/result.hpp"
#include "atmoglobe/core/shader_interface.hpp"
#include "atmoglobe/data/dataset.hpp"
#include "atmoglobe/volume/isosurface.hpp"
#include "atmoglobe/volume/transfer_function.hpp"

namespace atmo::volume {

/** @brief How the texture stores values. */
enum class TextureFormat { R32F, R16F, R8 };
/** @brief "r32f", "r16f", "r8". */
const char* toString(TextureFormat format);
Result<TextureFormat> parseTextureFormat(const std::string& text);

/** @brief A closed value interval. */
struct ValueRange {
  double min = 0.0, max = 1.0;
  bool operator==(const ValueRange&) const = default;
};

/** @brief The values a frame shows, which empty-space skipping must keep: @p tf's visible range
 * (unless the isosurfaces are drawn alone) and each isosurface's value. */
std::vector<ValueRange> shownValueRanges(const TransferFunction& tf, const IsoSettings& iso);

/** @brief Cells per brick column side for min/max empty-space skipping. */
inline constexpr std::size_t kBrickSize = ATMO_BRICK_SIZE;  // the shaders' BRICK too

/** @brief Grid points [x0, x1] × [y0, y1] × [z0, z1] (inclusive); empty when x1 < x0. */
struct IndexBox {
  std::size_t x0 = 1, x1 = 0, y0 = 1, y1 = 0, z0 = 1, z1 = 0;
  bool empty() const { return x1 < x0; }
  bool operator==(const IndexBox&) const = default;
};

class PreparedVolume {
 public:
  PreparedVolume() = default;
  PreparedVolume(const PreparedVolume&) = default;
  PreparedVolume(PreparedVolume&&) = default;
  PreparedVolume& operator=(const PreparedVolume&) = default;
  PreparedVolume& operator=(PreparedVolume&&) = default;
  /** @brief Gives the values' buffer back for the next step read (core/large_buffer.hpp). */
  ~PreparedVolume();
  /**
   * @brief Fills missing neighbours, computes the valid range and the min/max per layer. The
   * field's values are moved in: pass an rvalue to avoid a copy.
   */
  static Result<PreparedVolume> prepare(data::Field field, const std::string& label);

  std::size_t nx() const { return nx_; }
  std::size_t ny() const { return ny_; }
  std::size_t nz() const { return nz_; }
  /** @brief Values with missing neighbours filled (x fastest); far-missing voxels hold validMin. */
  const std::vector<float>& values() const { return values_; }
  /** @brief 1 for a valid voxel, 0 for a missing one (voxel index i, x fastest). */
  float validity(std::size_t i) const;
  /** @brief 1 for a valid voxel, 0 for a missing one. */
  float validityAt(std::size_t x, std::size_t y, std::size_t z) const {
    const IndexBox& b = validityBox_;
    if (validity_.empty() || x < b.x0 || x > b.x1 || y < b.y0 || y > b.y1 || z < b.z0 || z > b.z1)
      return 1.0f;
    return validity_[(x - b.x0) + (b.x1 - b.x0 + 1) * ((y - b.y0) + (b.y1 - b.y0 + 1) * (z - b.z0))] != 0
               ? 1.0f
               : 0.0f;
  }
  /** @brief No voxel is missing (no validity is stored). */
  bool allValid() const { return validity_.empty(); }
  /**
   * @brief The grid points whose validity is stored: every missing voxel's box dilated by one
   * point (its faces hold valid points, so trilinear filtering that crosses them reads 1, as
   * everywhere outside), the whole width where it reaches the first or last column (a wrapping
   * grid's seam joins them). Empty when every voxel is valid.
   */
  const IndexBox& validityBox() const { return validityBox_; }
  /** @brief The validity over validityBox() (x fastest): 0 missing, 255 valid, a texture's
   * texels. */
  const std::vector<std::uint8_t>& boxValidity() const { return validity_; }
  /** @brief Where each column has its own levels (data::Dataset::columnLevels()): every
   * node's height, metres above sea level (the field's data::Field::heights, shared with the
   * step's other variables); null where the levels are the placement's. */
  const std::shared_ptr<const std::vector<float>>& heights() const { return heights_; }
  /** @brief With heights(): per level, the lowest and highest height any column gives it
   * (how far the march may jump through layers that show nothing), and its mean height as a
   * share of its column's span from the first level to the last (σ, 0 at level 0, 1 at the
   * last: where the column search starts). Empty without heights(). */
  struct LevelSpan {
    float lowest = 0.0f, highest = 0.0f;
    double meanShare = 0.0;
  };
  const std::vector<LevelSpan>& levelSpans() const { return levelSpans_; }
  /** @brief Bytes held: values, validity (where any voxel is missing) and the brick tables. */
  std::size_t bytes() const;
  double validMin() const { return validMin_; }
  double validMax() const { return validMax_; }

  ValueRange validRange() const { return {validMin_, validMax_}; }

  /**
   * @brief Values as the chosen format stores them, for the CPU to match the GPU exactly. R8
   * is normalised over @p r8Range (shared by the steps that are blended).
   */
  std::vector<float> quantized(TextureFormat format, ValueRange r8Range) const;
  /** @brief Largest |stored − true| over valid voxels for a format (data units). */
  double quantizationError(TextureFormat format, ValueRange r8Range) const;

  /** @brief Columns of bricks (kBrickSize cells square) across and along the grid. */
  std::size_t bricksX() const { return bx_; }
  std::size_t bricksY() const { return by_; }
  /** @brief Layers (nz − 1; layer l lies between levels l and l + 1). */
  std::size_t layers() const { return nz_ - 1; }
  /** @brief 32-bit words of layerMasks() per column. */
  std::size_t layerMaskWords() const { return (nz_ - 1 + 31) / 32; }
  /**
   * @brief Per column of bricks (bricksX × bricksY, x fastest, layerMaskWords() words each): a
   * bit per layer (layer l at bit l % 32 of word l / 32), set where a voxel of the layer in the
   * column or in its 8 horizontal neighbours (trilinear footprints included) is valid and
   * inside [visibleLo, visibleHi]. Longitude neighbours wrap round (conservative for a
   * regional grid). A ray that moves less than one brick sideways from a point in the column
   * meets visible data only in the layers set. Masks of two steps combine by OR.
   */
  std::vector<std::uint32_t> layerMasks(double visibleLo, double visibleHi) const;

 private:
  std::vector<std::uint8_t> fillMissing(IndexBox box, float lo);
  void computeBricks(const std::vector<std::uint8_t>& farMissing);
  Status takeHeights(std::shared_ptr<const std::vector<float>> heights, const std::string& label);
  std::size_t nx_ = 0, ny_ = 0, nz_ = 0;
  std::vector<float> values_;
  std::shared_ptr<const std::vector<float>> heights_;
  std::vector<LevelSpan> levelSpans_;
  IndexBox validityBox_;
  std::vector<std::uint8_t> validity_;  // over validityBox_; empty: every voxel valid
  double validMin_ = 0.0, validMax_ = 0.0;
  std::size_t bx_ = 0, by_ = 0;
  // Per brick column and layer, NaN-free; min > max where no voxel is valid.
  std::vector<float> layerMin_, layerMax_;
};

/**
 * @brief From layerMasks(): per column and layer (x fastest, then y, then layer), the nearest
 * set layer at or below it and the nearest at or above it, 0xFFFF where there is none; a layer
 * is set where both equal it. The ray caster's jump table (RG16UI).
 */
std::vector<std::uint16_t> nearestVisibleLayers(const std::vector<std::uint32_t>& masks,
                                                std::size_t columns, std::size_t layers);
/** @brief nearestVisibleLayers() into @p out (resized; its memory reused from call to call:
 * the table of a 2000 × 2000 grid is 25 MB, whose fresh pages cost as much as filling it). */
void nearestVisibleLayers(const std::vector<std::uint32_t>& masks, std::size_t columns,
                          std::size_t layers, std::vector<std::uint16_t>& out);

/**
 * @brief The box of grid points around every set column and layer of layerMasks() for @p v:
 * outside it a ray meets nothing the transfer function shows (the masks already hold each
 * column's neighbours, trilinear footprints included). Empty when no bit is set.
 */
IndexBox visibleBox(const std::vector<std::uint32_t>& masks, const PreparedVolume& v);
/** @brief The same for masks of @p columnsX × @p columnsY columns over a grid of @p nx × @p ny ×
 * @p nz points (a paged volume's, volume/bricks.hpp). */
IndexBox visibleBox(const std::vector<std::uint32_t>& masks, std::size_t columnsX,
                    std::size_t columnsY, std::size_t nx, std::size_t ny, std::size_t nz);

/**
 * @brief What is drawn at a fractional time: a step, and optionally the next one blended in.
 * value = (1 − f)·current + f·next and validity likewise, before the ≥ 0.5 rule.
 */
struct VolumeSteps {
  std::shared_ptr<const PreparedVolume> current;
  std::shared_ptr<const PreparedVolume> next;  ///< null: no blending
  double fraction = 0.0;                       ///< weight of `next`, in [0, 1)
  /** @brief The union of both steps' valid ranges (R8 normalisation). */
  ValueRange normalization() const;
};

}  // namespace atmo::volume
