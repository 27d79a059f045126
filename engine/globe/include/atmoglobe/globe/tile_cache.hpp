#pragma once
/** @file
 * Built terrain tiles, kept within a budget, built on a worker thread. The frame asks for the
 * tiles it wants; what is not built yet is drawn as its nearest built ancestor (which then
 * replaces every wanted tile inside it, so nothing overlaps) and queued. Never blocks unless
 * asked to (headless pictures want every tile).
 */
#include <condition_variable>
#include <deque>
#include <map>
#include <memory>
#include <mutex>
#include <thread>
#include <vector>

#include "atmoglobe/globe/terrain.hpp"

namespace atmo::globe {

class TileCache {
 public:
  /** @brief @p budgetTiles built tiles at most (about 56 kB each); level 0 is built at once. */
  TileCache(std::shared_ptr<const TerrainModel> model, std::size_t budgetTiles = 2048);
  ~TileCache();
  TileCache(const TileCache&) = delete;
  TileCache& operator=(const TileCache&) = delete;

  /**
   * @brief The meshes to draw for @p wanted. Missing tiles are queued (replacing the previous
   * queue: what the view no longer wants is never built); with @p wait they are built first.
   */
  std::vector<std::shared_ptr<const TileMesh>> resolve(const std::vector<TileKey>& wanted,
                                                       bool wait);
  /** @brief Tiles queued or being built. */
  std::size_t pending() const;
  std::size_t size() const;
  const TerrainModel& model() const { return *model_; }

 private:
  void work();
  void evict(const std::vector<TileKey>& keep);

  std::shared_ptr<const TerrainModel> model_;
  std::size_t budget_;
  mutable std::mutex mutex_;
  std::condition_variable wake_;
  std::map<TileKey, std::shared_ptr<const TileMesh>> built_;
  std::map<TileKey, std::uint64_t> lastUsed_;
  std::deque<TileKey> queue_;
  std::size_t building_ = 0;
  std::uint64_t frame_ = 0;
  bool stop_ = false;
  std::thread worker_;
};

}  // namespace atmo::globe
