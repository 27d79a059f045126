#pragma once
/** @file
 * Imagery finer than one texture holds: the terrain's own quadtree of longitude/latitude tiles
 * (terrain.hpp), each cut from a georeferenced raster (io::Raster: a GeoTIFF, a COG, a VRT of a
 * tile set) at 256 × 256 texels plus a one-texel apron (so bilinear filtering is seamless across
 * tile edges), read on a worker thread from the overview that fits, kept within a budget. A
 * terrain tile draws the imagery tile of its own key, or of its ancestor at the raster's finest
 * level; what is not read yet is drawn from the nearest ancestor read, and the global texture
 * under it shows where the raster has no data. So a 21600 × 10800 image costs what the view
 * shows, not its size.
 */
#include <condition_variable>
#include <deque>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "atmoglobe/globe/terrain.hpp"
#include "atmoglobe/io/raster.hpp"

namespace atmo::globe {

/** @brief Texels across an imagery tile, inside its apron. */
inline constexpr int kImageryTileTexels = 256;
/** @brief Texels across the tile's image: the interior and a one-texel apron on each side. */
inline constexpr int kImageryTileImage = kImageryTileTexels + 2;

/** @brief One tile's imagery: RGBA8, north row first, alpha 0 where the raster has no data. */
struct ImageryTile {
  TileKey key;
  io::Image image;  ///< kImageryTileImage², empty when the read failed
};

/** @brief The smallest quadtree level whose tile texels are at most @p degreesPerTexel. */
int imageryLevelFor(double degreesPerTexel);

/** @brief The box an imagery tile's image covers: the tile's bounds and the apron, degrees. */
io::LonLatBox imageryTileBox(const TileKey& key);

class ImageryTiles {
 public:
  /**
   * @brief Tiles of @p raster from level @p coarsestLevel (coarser ones add nothing to the global
   * texture under them) down to the level that resolves the raster's pixels; @p budgetTiles
   * built tiles at most (266 kB each).
   */
  ImageryTiles(std::shared_ptr<const io::Raster> raster, int coarsestLevel,
               std::size_t budgetTiles = 256);
  ~ImageryTiles();
  ImageryTiles(const ImageryTiles&) = delete;
  ImageryTiles& operator=(const ImageryTiles&) = delete;

  /** @brief The imagery tile terrain tile @p key draws at full detail; none where the tile is
   * coarser than coarsestLevel or outside the raster. */
  std::optional<TileKey> want(const TileKey& key) const;
  /**
   * @brief For each of @p wanted, the tile itself or its nearest built ancestor (null: none
   * built). What is missing is queued (replacing the last queue); @p wait builds it first.
   */
  std::vector<std::shared_ptr<const ImageryTile>> resolve(const std::vector<TileKey>& wanted,
                                                          bool wait);
  std::size_t pending() const;
  int finestLevel() const { return finest_; }
  int coarsestLevel() const { return coarsest_; }
  const io::Raster& raster() const { return *raster_; }
  /** @brief The first read that failed, empty when none did. */
  std::string error() const;

 private:
  void work();
  void evict();

  std::shared_ptr<const io::Raster> raster_;
  int coarsest_ = 0, finest_ = 0;
  std::size_t budget_;
  mutable std::mutex mutex_;
  std::condition_variable wake_;
  std::map<TileKey, std::shared_ptr<const ImageryTile>> built_;
  std::map<TileKey, std::uint64_t> lastUsed_;
  std::deque<TileKey> queue_;
  std::size_t building_ = 0;
  std::uint64_t frame_ = 0;
  std::string error_;
  bool stop_ = false;
  std::thread worker_;
};

}  // namespace atmo::globe
