#pragma once
/** @file
 * The bricked, multi-resolution volume (no GL): a step cut into bricks at every level of detail
 * (data/levels.hpp), the bricks a view needs, and the page table that finds them
 * (docs/RENDERING.md, "Bricks and the page table").
 *
 * A brick is kPageCells × kPageCells cells of one level's columns, every vertical level (the
 * vertical is kept at every level of detail, so a brick never needs a neighbour above or below):
 * kPagePoints² points a layer, the last row and column shared with the next brick. Trilinear
 * sampling of a point inside a brick reads only that brick's points, so neighbouring bricks of
 * one level join without a seam and no apron texels are stored: the shared edge is the apron.
 * 32 cells: a brick of Isabel's 100 levels is 436 KB as float, the pool of a 1 GB budget holds
 * about 2400, and the page table of a 3600×1800 grid is 113×57 entries at level 0.
 *
 * Sampling (shaders/common_volume.glsl, PAGED) goes in two lookups from the file's fractional
 * index: the level map (one entry per level-0 brick: the level the view chose there) gives
 * the level ℓ; the point's index at ℓ is the file's index over the level's spacing (the level's
 * points lie on the file's axes at fineIndex(i) = i·spacing, data::LevelAxis), and that level's
 * slot table gives the pool slot holding the brick. A brick not resident falls back to coarser
 * levels; the coarsest level is always resident.
 */
#include <cmath>
#include <compare>
#include <condition_variable>
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <functional>
#include <map>
#include <memory>
#include <mutex>
#include <set>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "atmoglobe/core/result.hpp"
#include "atmoglobe/data/dataset.hpp"
#include "atmoglobe/data/levels.hpp"
#include "atmoglobe/volume/level_choice.hpp"
#include "atmoglobe/volume/prepared_volume.hpp"

namespace atmo::volume {

/** @brief Cells per brick side (columns); kPagePoints points with the shared edge. */
inline constexpr std::size_t kPageCells = ATMO_PAGE_CELLS;  // the shaders' PAGE_CELLS
inline constexpr std::size_t kPagePoints = kPageCells + 1;
/** @brief Skipping sub-blocks per brick side (kBrickSize cells each). */
inline constexpr std::size_t kPageSubBlocks = kPageCells / kBrickSize;
static_assert(kPageCells % kBrickSize == 0);
/** @brief The most levels a page table addresses (the shader's arrays). */
inline constexpr int kMostPageLevels = 16;
/** @brief The most pool slots along x and y: a side of kPagePoints texels each within the
 * portable 2048 texels. */
inline constexpr std::size_t kMostSlotsPerSide = kPortableTextureSize / kPagePoints;

/** @brief A brick: which step, which level, which column of bricks. */
struct BrickKey {
  std::uint32_t step = 0;
  int level = 0;
  std::uint32_t bx = 0, by = 0;
  auto operator<=>(const BrickKey&) const = default;
};

/** @brief One level's bricks and where its slot table lies in the page atlas. */
struct PageLevel {
  data::LevelGrid grid;
  std::size_t cellsX = 0, cellsY = 0;    ///< cells (points − 1; points where x wraps)
  std::size_t bricksX = 0, bricksY = 0;  ///< ⌈cells / kPageCells⌉
  std::size_t tableRow = 0;              ///< its first row in the page atlas
  double spacingX = 1.0, spacingY = 1.0; ///< the file's cells per cell of the level
};

/** @brief Every level's bricks of one grid. */
class PageLayout {
 public:
  /** @brief Levels 0 … data::coarsestLevel(fine), at most kMostPageLevels. */
  static PageLayout of(const data::Dataset& fine);
  const std::vector<PageLevel>& levels() const { return levels_; }
  int coarsest() const { return int(levels_.size()) - 1; }
  std::size_t nz() const { return nz_; }
  bool wraps() const { return wraps_; }
  /** @brief Bricks of level 0 (the level map's entries). */
  std::size_t fineBricks() const { return levels_[0].bricksX * levels_[0].bricksY; }
  /** @brief The page atlas (RG16UI): the level map in rows 0 … level 0's bricksY − 1, then
   * each level's slot table from its tableRow; as wide as level 0's bricks. */
  std::size_t tableWidth() const { return levels_[0].bricksX; }
  std::size_t tableHeight() const { return tableHeight_; }
  /** @brief Floats of one brick's values. */
  std::size_t brickTexels() const { return kPagePoints * kPagePoints * nz_; }
  /** @brief The bricks of @p level that sampling inside level-0 brick (@p fbx, @p fby) reads:
   * [x0, x1] × [y0, y1], inclusive. */
  struct BrickRange {
    std::size_t x0 = 0, x1 = 0, y0 = 0, y1 = 0;
  };
  BrickRange bricksUnder(std::size_t fbx, std::size_t fby, int level) const;
  /** @brief Level @p level's bricks touching the file's cells [x0, x1] × [y0, y1]. */
  BrickRange bricksOver(double x0, double x1, double y0, double y1, int level) const;

 private:
  std::vector<PageLevel> levels_;
  std::size_t nz_ = 0, tableHeight_ = 0;
  bool wraps_ = false;
};

/** @brief One brick's points, ready for the pool. */
struct Brick {
  BrickKey key;
  /** @brief kPagePoints² × nz values (x fastest), missing ones next to valid ones filled as
   * PreparedVolume fills them; past the grid's last point the last point repeated. */
  std::vector<float> values;
  /** @brief 0 missing, 255 valid, per value; empty where every value is valid. */
  std::vector<std::uint8_t> validity;
  /** @brief Per skipping sub-block (kPageSubBlocks² of them, x fastest) and layer (sub-block
   * + kPageSubBlocks²·layer): the valid values' range over the sub-block's points at the
   * layer's two levels (min > max where none is valid). */
  std::vector<float> layerMin, layerMax;
};

/**
 * @brief Reads brick @p key of @p variable from @p level (the dataset at the key's level,
 * data::levelDataset): one window of its points and one more each side (so that missing values
 * at its edge are filled from their neighbours in the next brick, as in the whole grid).
 */
Result<Brick> readBrick(const data::Dataset& level, const PageLayout& layout,
                        const std::string& variable, const BrickKey& key);

/**
 * @brief Where a grid's bricks are read from: the file at level 0 and the level cache's levels
 * (data::levelDataset, built in one pass over the file the first time a coarser level is
 * read, and kept). Reads may come from several threads (each dataset holds the NetCDF lock).
 */
class BrickSource {
 public:
  static Result<std::shared_ptr<BrickSource>> open(
      std::shared_ptr<const data::Dataset> fine, std::string variable,
      std::filesystem::path cacheRoot = data::levelCacheFolder());
  const PageLayout& layout() const { return layout_; }
  const data::Dataset& fine() const { return *fine_; }
  const std::string& variable() const { return variable_; }
  /** @brief The dataset at @p level (made on first use). */
  Result<std::shared_ptr<const data::Dataset>> level(int level) const;
  Result<Brick> read(const BrickKey& key) const;
  /**
   * @brief Bricks of the file's own level (level 0) of one step, read together a slab of the
   * file's levels at a time, each slab one window around all of them: a chunk of the file
   * (netCDF-4: its chunks may span the whole grid) is decompressed once for the lot, not once a
   * brick. @p keys: level 0, one step, at most kBatchBytes of windows. The bricks are made
   * from the windows on the task pool (@p onPool), or on the calling thread (BrickLoader's
   * worker, which stays below the frames' threads).
   */
  Result<std::vector<Brick>> readFine(const std::vector<BrickKey>& keys, bool onPool = true) const;
  /** @brief The most bytes of bricks' windows readFine() is given at once. */
  static constexpr std::size_t kBatchBytes = std::size_t(64) << 20;
  /** @brief The most bytes of coarse levels' whole steps held to cut bricks from. */
  static constexpr std::size_t kHeldLevelBytes = std::size_t(128) << 20;

 private:
  BrickSource() = default;
  std::shared_ptr<const data::Dataset> fine_;
  std::string variable_;
  std::filesystem::path cacheRoot_;
  PageLayout layout_;
  mutable std::mutex mutex_;
  mutable std::vector<std::shared_ptr<const data::Dataset>> levels_;
  mutable std::mutex heldMutex_;
  mutable std::map<std::pair<int, std::size_t>, std::shared_ptr<const data::Field>> held_;
  mutable std::size_t heldBytes_ = 0;
};

/** @brief The same cut from a whole step of the key's level. */
Result<Brick> readBrick(const data::Field& step, const PageLayout& layout, const BrickKey& key);

/**
 * @brief Reads bricks on a worker for a window that never waits (the viewer): ask() replaces
 * what is wanted (the latest ask wins; keys read already or being read are not read again),
 * take() hands over what has been read since. Errors are kept, the first one said by
 * takeError(); the worker goes on with the rest.
 */
class BrickLoader {
 public:
  explicit BrickLoader(std::shared_ptr<const BrickSource> source);
  ~BrickLoader();
  BrickLoader(const BrickLoader&) = delete;
  BrickLoader& operator=(const BrickLoader&) = delete;
  /** @brief Wants @p keys, in that order (the first read first). */
  void ask(std::vector<BrickKey> keys);
  /** @brief Up to @p most bricks read since the last take. */
  std::vector<Brick> take(std::size_t most);
  /** @brief Bricks asked for and not yet taken (being read, or read and waiting). */
  std::size_t pending() const;
  /** @brief The first read that failed since the last call, if any. */
  std::optional<std::string> takeError();
  /** @brief The most of the file's own bricks read together (BrickSource::readFine). */
  static constexpr std::size_t kFineBatch = 64;
  /** @brief The most bricks read and waiting to be taken (the worker waits past it). */
  static constexpr std::size_t kMostWaiting = 128;
  /** @brief The worker's niceness (Linux): below the threads that draw. */
  static constexpr int kNice = 10;

 private:
  void run();
  std::shared_ptr<const BrickSource> source_;
  mutable std::mutex mutex_;
  std::condition_variable wake_;
  std::vector<BrickKey> wanted_;  // front first
  std::set<BrickKey> reading_;    // being read now
  std::vector<Brick> done_;
  std::optional<std::string> error_;
  bool stop_ = false;
  std::thread worker_;
};

/** @brief The steps a data time shows: its step, and the next one blended by @ref fraction
 * where the time falls between two (and there is a next). */
struct ShownSteps {
  std::uint32_t step = 0;
  double fraction = 0.0;
  bool blend = false;
  static ShownSteps at(double time, std::size_t stepCount) {
    ShownSteps s;
    s.step = std::uint32_t(std::floor(time));
    s.fraction = time - std::floor(time);
    s.blend = s.fraction > 0.0 && std::size_t(s.step) + 1 < stepCount;
    return s;
  }
  std::size_t count() const { return blend ? 2 : 1; }
};

/** @brief The bricks a view needs of one step. */
struct PageChoice {
  /** @brief Per level-0 brick (x fastest): the level sampled there. */
  std::vector<std::uint8_t> levelOf;
  /** @brief Every brick that sampling reads (step 0: the caller's step goes in
   * BrickKey::step), the whole coarsest level included; sorted. */
  std::vector<BrickKey> bricks;
  double pixelError = kDefaultPixelError;  ///< the screen-space error the choice meets
  std::size_t bricksWanted = 0;  ///< bricks at the error asked for (more than slots: coarsened)
};

/**
 * @brief The bricks @p view needs of a grid laid out as @p layout: at each level-0 brick the
 * coarsest level whose cells, at the brick's nearest point to the camera, span at most the
 * view's pixel error; the coarsest level where the brick is out of view (outside the frustum,
 * behind the horizon: volume::visibleBox). Where more than @p slots bricks are wanted, the
 * error is raised by √2 at a time until they fit; fails where even the coarsest level does not.
 */
Result<PageChoice> choosePages(const PageLayout& layout, const data::Dataset& fine,
                               const ViewNeed& view, std::size_t slots);

/** @brief The whole coarsest level (a view that sees nothing, or the floor of any choice). */
PageChoice coarsestPages(const PageLayout& layout);

/**
 * @brief The page atlas' texels (RG16UI, two per entry, x fastest): the level map from @p
 * choice, then each level's slot table, an entry slot + 1 where @p slotOf finds the brick
 * resident, 0 where not.
 */
std::vector<std::uint16_t> pageTexels(
    const PageLayout& layout, const PageChoice& choice, std::uint32_t step,
    const std::function<std::optional<std::size_t>(const BrickKey&)>& slotOf);

/**
 * @brief Per skipping sub-block of @p brick (kPageSubBlocks² of them, x fastest), the
 * `(layers + 31) / 32` words of a bit per layer (Brick::layerMin/layerMax): set where the
 * sub-block holds a valid value in one of @p ranges (what a transfer function or an
 * isosurface shows). What pagedLayerMasks() reads of a brick.
 */
std::vector<std::uint32_t> subBlockBits(const Brick& brick, std::size_t layers,
                                        const std::vector<ValueRange>& ranges);

/**
 * @brief Empty-space skipping over the file's grid (PreparedVolume::layerMasks' layout: columns
 * of kBrickSize cells, a bit per layer, dilated over the 3 × 3 columns around) from the bricks
 * sampled there: a column's bit is set where a brick sub-block the sampler reads in it has its
 * bit set. @p brickBits gives a resident brick's subBlockBits() (null: not resident); it is
 * asked once per brick of the layout.
 */
std::vector<std::uint32_t> pagedLayerMasks(
    const PageLayout& layout, const PageChoice& choice, std::uint32_t step,
    const std::function<const std::uint32_t*(const BrickKey&)>& brickBits);

/** @brief Each level's bricks' subBlockBits() for one step, per brick of the level (x fastest;
 * null where not resident): what the masks read, looked up once. */
using LevelBits = std::vector<std::vector<const std::uint32_t*>>;
LevelBits levelBits(const PageLayout& layout, std::uint32_t step,
                    const std::function<const std::uint32_t*(const BrickKey&)>& brickBits);
/** @brief Mask columns [i0, i1) × [j0, j1). */
struct ColumnRect {
  std::size_t i0 = 0, i1 = 0, j0 = 0, j1 = 0;
};
/** @brief pagedLayerMasks()' own bits (before dilation) of the columns @p r, written into
 * @p own (the whole grid's, columns × words), the rest left as they are. */
void ownColumnBits(const PageLayout& layout, const LevelBits& bits, const PageChoice& choice,
                   ColumnRect r, std::uint32_t* own);
/** @brief @p own dilated over each column's 3 × 3 neighbours, for the columns @p r, into @p out. */
void dilateColumns(const PageLayout& layout, const std::uint32_t* own, ColumnRect r, std::uint32_t* out);

/** @brief The mask columns of the file's grid (PreparedVolume::bricksX/Y for that grid). */
std::size_t maskColumnsX(const PageLayout& layout);
std::size_t maskColumnsY(const PageLayout& layout);

}  // namespace atmo::volume
