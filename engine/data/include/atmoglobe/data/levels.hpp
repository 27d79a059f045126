#pragma once
/** @file
 * Levels of detail of a dataset's grid, built from the file as it is (no conversion step).
 *
 * Level ℓ halves the horizontal axes ℓ times: an axis of n points (n − 1 cells, n around a
 * wrapping longitude) keeps ⌈cells / 2^ℓ⌉ cells, at least one, spread evenly over the same
 * index range,
 * so the level's first and last points lie on the file's (the extent is the same at every
 * level) and an evenly spaced axis stays evenly spaced. A level's coordinates are the file's
 * axes read at its (fractional) indices, linearly between the file's points: non-uniform levels
 * and latitudes keep their place exactly, at every level (the renderers sample any axis
 * through its map, volume/axis_map.hpp).
 *
 * A level's value at a point is the file's values averaged under a tent of the level's spacing
 * (weight 1 − |d| / s at index distance d, separable over the three axes: the restriction of
 * the file's values that linear interpolation at the level undoes; near a grid's edge the tent
 * narrows to stay symmetric, so the edge points are the file's own), counting valid values only:
 *   value = Σ w·v / Σ_valid w,   kept where Σ_valid w ≥ ½ Σ w, missing (NaN) elsewhere.
 * A missing value never leaks into a valid one, and the data's edge stays where the file's is,
 * within half a level cell (the same ≥ ½ rule the renderers apply between points,
 * volume/prepared_volume.hpp).
 *
 * The vertical axis keeps the file's levels at every level of detail. Atmospheric grids are
 * thin (Isabel's cells are 4 km across and 200 m deep): a column's few thin cloud layers are
 * what its opacity adds up from, and averaging them into thicker ones before the transfer
 * function changes the picture seen from above more than anything else (a far view of the
 * 2000×2000×100 storm at 0.5 px: covered RMSE 26.6 against the file's grid with the vertical
 * halved, 2.2 with it kept; docs/BENCHMARKS.md, "Session 19"). LevelAxis and LevelBuilder
 * halve any axis; LevelGrid::of is where the vertical is kept.
 *
 * The filter is built a few of the file's levels at a time (LevelBuilder), so a level of a step
 * larger than memory is made holding only the level and one slab of the file.
 */
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <memory>
#include <utility>
#include <vector>

#include "atmoglobe/core/result.hpp"
#include "atmoglobe/data/dataset.hpp"

namespace atmo::data {

/** @brief The finest level a user may ask for (a 4096-point axis is two points at level 12). */
inline constexpr int kMostDetailLevel = 12;

/** @brief One axis at one level: its points and the tent that makes each from the file's. */
struct LevelAxis {
  std::size_t finePoints = 0;  ///< the file's points along the axis
  std::size_t points = 0;      ///< the level's points
  bool wraps = false;          ///< a global longitude: the last cell joins the first point
  /** @brief The level's spacing in the file's cells (1 at level 0; ≤ 2^ℓ). */
  double spacing = 1.0;
  /** @brief The fractional file index of level point @p i. */
  double fineIndex(std::size_t i) const { return double(i) * spacing; }
  /** @brief The axis of @p finePoints points (at least 1) at @p level (≥ 0). */
  static LevelAxis of(std::size_t finePoints, bool wraps, int level);
  /** @brief Per level point, the file's points under its tent and their weights (summing to
   * the tent's total, weightSum(i)). */
  struct Tap {
    std::size_t fine;
    float weight;
  };
  std::vector<std::vector<Tap>> taps() const;
};

/** @brief The three axes of a grid at a level: x (longitude), y (latitude), z (vertical, the
 * file's levels at every level). */
struct LevelGrid {
  LevelAxis x, y, z;
  int level = 0;
  std::size_t points() const { return x.points * y.points * z.points; }
  /** @brief The grid of @p dataset at @p level. */
  static LevelGrid of(const Dataset& dataset, int level);
};

/**
 * @brief The coarsest level that still has more than two points on some horizontal axis: past
 * it a level has nothing left to drop (the levels a choice ranges over are 0 … this).
 */
int coarsestLevel(const Dataset& dataset);

/**
 * @brief Builds one level of one step from the file's levels, given in order a slab at a time:
 * holds the level's sums (two floats a level point) and nothing of the file's but what add()
 * is given.
 */
class LevelBuilder {
 public:
  explicit LevelBuilder(const LevelGrid& grid);
  /** @brief The file's levels first … first + slab.nz − 1 (slab's nx, ny the file's). Slabs
   * come in order, each once; levels no level point of finish()'s needs may be left out. */
  void add(const Field& slab, std::size_t first);
  /** @brief The level's points at levels @p first … @p first + @p count − 1 (all of them by
   * default): averaged values, NaN where missing; for levels in their columns (slabs with
   * Field::heights) each node's height too, averaged under the same tents. After the file's levels under their tents
   * (fineLevels()) were added. */
  Field finish(std::size_t first = 0, std::size_t count = SIZE_MAX);
  /** @brief The file's levels [first, last] that the level's levels @p first … @p first +
   * @p count − 1 are made from. */
  std::pair<std::size_t, std::size_t> fineLevels(std::size_t first, std::size_t count) const;

 private:
  LevelGrid grid_;
  std::vector<std::vector<LevelAxis::Tap>> tx_, ty_, tz_;
  // Per file level, the level points it adds to (index into tz_'s lists' owners), with weights.
  std::vector<std::vector<std::pair<std::size_t, float>>> byFineLevel_;
  // One file level's plane at the level's x and y (Σ w·v over valid values, their Σ w).
  void restrictPlane(const float* level, std::size_t nx, std::size_t ny,
                     std::vector<float>& planeSum, std::vector<float>& planeWeight);
  std::vector<float> rowSum_, rowWeight_;         // restrictPlane's x pass, reused
  std::vector<float> sum_, validWeight_;          // Σ w·v over valid values, Σ_valid w
  std::vector<float> heightSum_, heightWeight_;   // the same of Field::heights, where given
  std::vector<double> totalX_, totalY_, totalZ_;  // Σ w per level point and axis
  std::size_t next_ = 0;
};

/**
 * @brief One step's level made from a whole field (tests and small grids; a file is read by
 * slabs through levelDataset).
 */
Field restrictField(const Field& fine, const LevelGrid& grid);

/**
 * @brief Where the levels of files are kept (docs/DATA.md, "The level cache"):
 * $ATMOGLOBE_CACHE_DIR, else $XDG_CACHE_HOME/atmoglobe/levels, else
 * ~/.cache/atmoglobe/levels; empty (no cache) where $ATMOGLOBE_CACHE_DIR is "off" or no
 * folder can be named.
 */
std::filesystem::path levelCacheFolder();

/**
 * @brief @p fine seen at @p level: axes, extent, variables and times as the file's, each step
 * read a slab of the file's levels at a time and averaged (LevelBuilder), the ground under the
 * level's columns averaged likewise. Level 0 is @p fine itself. A whole step is served from the
 * level cache under @p cacheRoot where it is there; otherwise built, with every coarser level
 * in the same pass over the file, and kept there (a data file only; nothing is fatal: a cache
 * that cannot be used is said once and the file read).
 */
Result<std::shared_ptr<const Dataset>> levelDataset(
    std::shared_ptr<const Dataset> fine, int level,
    const std::filesystem::path& cacheRoot = levelCacheFolder());

/** @brief What buildLevelCache did for one variable's step. */
struct CachedStep {
  std::size_t built = 0;   ///< levels built from the file and kept
  std::size_t reused = 0;  ///< levels already there
};

/**
 * @brief Builds levels @p first … coarsestLevel() of step @p step of @p variable of @p fine in
 * one pass over the file and keeps them under @p cacheRoot (those already kept are not built
 * again). Fails where @p fine is not a data file, the step cannot be read or the cache cannot
 * be written.
 */
Result<CachedStep> buildLevelCache(const Dataset& fine, const std::string& variable,
                                   std::size_t step, int first,
                                   const std::filesystem::path& cacheRoot);

}  // namespace atmo::data
