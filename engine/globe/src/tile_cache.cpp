#include "atmoglobe/globe/tile_cache.hpp"

#include <algorithm>
#include <set>

namespace atmo::globe {

TileCache::TileCache(std::shared_ptr<const TerrainModel> model, std::size_t budgetTiles)
    : model_(std::move(model)), budget_(std::max<std::size_t>(budgetTiles, 64)) {
  for (int x = 0; x < 2; ++x) {
    const TileKey root{0, x, 0};
    built_[root] = std::make_shared<const TileMesh>(buildTileMesh(*model_, root));
  }
  worker_ = std::thread([this] { work(); });
}

TileCache::~TileCache() {
  {
    std::lock_guard lock(mutex_);
    stop_ = true;
    queue_.clear();
  }
  wake_.notify_all();
  worker_.join();
}

void TileCache::work() {
  std::unique_lock lock(mutex_);
  for (;;) {
    wake_.wait(lock, [this] { return stop_ || !queue_.empty(); });
    if (stop_) return;
    const TileKey key = queue_.front();
    queue_.pop_front();
    if (built_.count(key)) continue;
    ++building_;
    lock.unlock();
    auto mesh = std::make_shared<const TileMesh>(buildTileMesh(*model_, key));
    lock.lock();
    --building_;
    built_[key] = std::move(mesh);
    lastUsed_[key] = frame_;
    wake_.notify_all();
  }
}

std::vector<std::shared_ptr<const TileMesh>> TileCache::resolve(const std::vector<TileKey>& wanted,
                                                                bool wait) {
  std::unique_lock lock(mutex_);
  ++frame_;
  queue_.clear();
  for (const TileKey& k : wanted)
    if (!built_.count(k)) queue_.push_back(k);
  if (!queue_.empty()) wake_.notify_all();
  if (wait) wake_.wait(lock, [this] { return queue_.empty() && building_ == 0; });

  // Each wanted tile, or its nearest built ancestor; an ancestor drawn replaces every wanted
  // tile inside it.
  std::set<TileKey> chosen;
  for (const TileKey& k : wanted) {
    TileKey t = k;
    while (!built_.count(t) && t.level > 0) t = t.parent();
    chosen.insert(t);
  }
  std::vector<std::shared_ptr<const TileMesh>> out;
  std::vector<TileKey> keep;
  for (const TileKey& t : chosen) {
    bool covered = false;
    for (TileKey a = t; a.level > 0 && !covered;) {
      a = a.parent();
      covered = chosen.count(a) > 0;
    }
    if (covered) continue;
    out.push_back(built_.at(t));
    lastUsed_[t] = frame_;
    keep.push_back(t);
  }
  evict(keep);
  return out;
}

void TileCache::evict(const std::vector<TileKey>& keep) {
  if (built_.size() <= budget_) return;
  std::vector<std::pair<std::uint64_t, TileKey>> byAge;
  for (const auto& [key, mesh] : built_)
    if (key.level > 0 && std::find(keep.begin(), keep.end(), key) == keep.end())
      byAge.push_back({lastUsed_[key], key});
  std::sort(byAge.begin(), byAge.end());
  for (const auto& [age, key] : byAge) {
    if (built_.size() <= budget_) break;
    built_.erase(key);
    lastUsed_.erase(key);
  }
}

std::size_t TileCache::pending() const {
  std::lock_guard lock(mutex_);
  return queue_.size() + building_;
}

std::size_t TileCache::size() const {
  std::lock_guard lock(mutex_);
  return built_.size();
}

}  // namespace atmo::globe
