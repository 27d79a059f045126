#pragma once
/** @file
 * Choosing a brick's level by what the transfer function makes of its values, not only by its
 * cells' size on screen (docs/RENDERING.md, "Bricks and the page table": "Finer where the
 * transfer function shows detail").
 *
 * A coarser level's values are averages, classified after they are averaged: where the
 * transfer function changes across the values a brick holds (a cloud's edge under a steep
 * opacity ramp), a level whose cells are within a pixel still draws another picture than the
 * file's points do (docs/RENDERING.md, "What a level costs in error"). Where it is flat over
 * them (clear air, a cloud's saturated core) the level is as good as the file. So after the
 * pixel rule (volume::choosePages) has chosen, each brick whose resident level holds values over
 * which the function changes by more than kDetailThreshold (8-bit units) is refined, a level at
 * a time, down to cells kMostLevelsFiner levels under the pixel rule's, the bricks showing the
 * most detail on the most pixels first, as far as the pool holds them. Its finer bricks' own
 * ranges then say whether to go on: the refinement follows what has been read, as a
 * ray-guided renderer follows what its rays missed, from the ranges the bricks carry anyway.
 */
#include <array>
#include <cstddef>
#include <functional>
#include <vector>

#include "atmoglobe/volume/bricks.hpp"
#include "atmoglobe/volume/isosurface.hpp"
#include "atmoglobe/volume/transfer_function.hpp"

namespace atmo::volume {

/** @brief Detail (8-bit units) above which a brick is drawn finer. 2: a change of two levels
 * of opacity per voxel or of a premultiplied colour channel over the brick's values is where
 * a coarse level's far views measured beyond the hard cases' 0.5 RMSE (docs/BENCHMARKS.md,
 * "Session 33"). */
inline constexpr double kDetailThreshold = 2.0;
/** @brief How many levels finer than the pixel rule's the detail may take a brick (cells down
 * to 1/8 of the pixel error). */
inline constexpr int kMostLevelsFiner = 3;

/** @brief How much a transfer function (and the isosurfaces drawn) changes over value ranges. */
class TransferDetail {
 public:
  TransferDetail() = default;
  explicit TransferDetail(const TransferFunction& tf, const IsoSettings& iso = {});
  /**
   * @brief The largest change, 8-bit units, of the opacity per voxel or of a colour channel
   * times the opacity between any two values in [@p lo, @p hi] (values outside the function's
   * range are transparent); 255 where the range holds an isosurface's value.
   */
  double over(double lo, double hi) const;
  /** @brief Whether there is a function at all (a default-made one has no detail anywhere). */
  bool empty() const { return min_[0].empty(); }
  bool operator==(const TransferDetail&) const = default;

 private:
  static constexpr int kChannels = 4;
  double lo_ = 0.0, hi_ = 1.0;
  std::vector<double> isoValues_;
  // Per channel a sparse table over the entries: [k][i] the min (max) of entries i … i + 2^k − 1.
  std::array<std::vector<std::vector<float>>, kChannels> min_, max_;
};

/**
 * @brief Per skipping sub-block of @p brick (kPageSubBlocks² of them, x fastest), the most
 * detail over its layers' ranges (Brick::layerMin/layerMax): what refinePages reads of a
 * resident brick.
 */
std::vector<float> subBlockDetail(const Brick& brick, std::size_t layers, const TransferDetail& detail);

/** @brief What refinePages did. */
struct Refinement {
  PageChoice choice;
  std::size_t refined = 0;  ///< level-0 bricks drawn finer than the pixel rule chose
  std::size_t heldBack = 0; ///< those that showed detail but did not fit the pool
};

/**
 * @brief @p choice (choosePages' for @p view) refined where resident bricks show detail: a
 * level-0 brick drawn at level ℓ > 0 whose level-ℓ bricks' sub-blocks under it show more than
 * kDetailThreshold (@p detailOf: subBlockDetail() of a resident brick of the step, keys with
 * step 0; null where not resident) is drawn at ℓ − 1, and again while the finer bricks are
 * resident and show it, down to kMostLevelsFiner levels under the pixel rule, the most detail
 * times cell pixels first, within @p slots bricks in all.
 */
Refinement refinePages(const PageLayout& layout, const data::Dataset& fine, const ViewNeed& view,
                       const PageChoice& choice,
                       const std::function<const float*(const BrickKey&)>& detailOf,
                       std::size_t slots);

}  // namespace atmo::volume
