#include "atmoglobe/globe/imagery_tiles.hpp"

#include <algorithm>
#include <cmath>

#include "atmoglobe/geo/earth.hpp"

namespace atmo::globe {

namespace {
constexpr int kDeepestImageryLevel = 19;  // the terrain's deepest level (terrain.hpp)

// Degrees across a tile of @p level (level 0: 180°).
double tileDegrees(int level) { return 180.0 / std::ldexp(1.0, level); }
}  // namespace

int imageryLevelFor(double degreesPerTexel) {
  for (int level = 0; level < kDeepestImageryLevel; ++level)
    if (tileDegrees(level) / kImageryTileTexels <= degreesPerTexel) return level;
  return kDeepestImageryLevel;
}

io::LonLatBox imageryTileBox(const TileKey& key) {
  const TileBounds b = tileBounds(key);
  const double texel = tileDegrees(key.level) / kImageryTileTexels;
  return {geo::degrees(b.west) - texel, geo::degrees(b.south) - texel,
          geo::degrees(b.east) + texel, geo::degrees(b.north) + texel};
}

ImageryTiles::ImageryTiles(std::shared_ptr<const io::Raster> raster, int coarsestLevel,
                           std::size_t budgetTiles)
    : raster_(std::move(raster)), budget_(std::max<std::size_t>(budgetTiles, 32)) {
  finest_ = imageryLevelFor(std::min(raster_->pixelLon(), raster_->pixelLat()));
  coarsest_ = std::clamp(coarsestLevel, 0, finest_);
  worker_ = std::thread([this] { work(); });
}

ImageryTiles::~ImageryTiles() {
  {
    std::lock_guard lock(mutex_);
    stop_ = true;
    queue_.clear();
  }
  wake_.notify_all();
  worker_.join();
}

std::optional<TileKey> ImageryTiles::want(const TileKey& key) const {
  if (key.level < coarsest_) return std::nullopt;
  TileKey k = key;
  while (k.level > finest_) k = k.parent();
  // Outside the raster (and its copies a turn east and west): the global texture alone.
  const TileBounds b = tileBounds(k);
  const io::LonLatBox& r = raster_->bounds();
  const double west = geo::degrees(b.west), east = geo::degrees(b.east);
  if (geo::degrees(b.north) <= r.south || geo::degrees(b.south) >= r.north) return std::nullopt;
  for (double shift : {-360.0, 0.0, 360.0})
    if (west < r.east + shift && east > r.west + shift) return k;
  return std::nullopt;
}

void ImageryTiles::work() {
  std::unique_lock lock(mutex_);
  for (;;) {
    wake_.wait(lock, [this] { return stop_ || !queue_.empty(); });
    if (stop_) return;
    const TileKey key = queue_.front();
    queue_.pop_front();
    if (built_.count(key)) continue;
    ++building_;
    lock.unlock();
    auto tile = std::make_shared<ImageryTile>();
    tile->key = key;
    auto image = raster_->readRgba(imageryTileBox(key), kImageryTileImage, kImageryTileImage);
    lock.lock();
    --building_;
    if (image)
      tile->image = std::move(image.value());
    else if (error_.empty())
      error_ = image.error().message;
    built_[key] = std::move(tile);
    lastUsed_[key] = frame_;
    wake_.notify_all();
  }
}

std::vector<std::shared_ptr<const ImageryTile>> ImageryTiles::resolve(
    const std::vector<TileKey>& wanted, bool wait) {
  std::unique_lock lock(mutex_);
  ++frame_;
  queue_.clear();
  // Coarse first: an ancestor read quickly stands in while the finer tiles come.
  std::vector<TileKey> missing;
  for (const TileKey& k : wanted) {
    for (TileKey a = k; a.level >= coarsest_; a = a.parent()) {
      if (!built_.count(a)) missing.push_back(a);
      if (a.level == 0) break;
    }
  }
  std::sort(missing.begin(), missing.end(),
            [](const TileKey& a, const TileKey& b) { return a.level < b.level || (a.level == b.level && a < b); });
  missing.erase(std::unique(missing.begin(), missing.end()), missing.end());
  // Only the nearest missing ancestor level of each wanted tile and the tile itself: reading
  // every level between would double the reads of a view.
  for (const TileKey& k : missing)
    if (k.level == coarsest_ || std::find(wanted.begin(), wanted.end(), k) != wanted.end())
      queue_.push_back(k);
  if (!queue_.empty()) wake_.notify_all();
  if (wait) wake_.wait(lock, [this] { return queue_.empty() && building_ == 0; });

  std::vector<std::shared_ptr<const ImageryTile>> out;
  out.reserve(wanted.size());
  for (const TileKey& k : wanted) {
    std::shared_ptr<const ImageryTile> found;
    for (TileKey a = k; a.level >= coarsest_; a = a.parent()) {
      if (auto it = built_.find(a); it != built_.end()) {
        found = it->second;
        lastUsed_[a] = frame_;
        break;
      }
      if (a.level == 0) break;
    }
    out.push_back(std::move(found));
  }
  evict();
  return out;
}

void ImageryTiles::evict() {
  if (built_.size() <= budget_) return;
  std::vector<std::pair<std::uint64_t, TileKey>> byAge;
  for (const auto& [key, tile] : built_)
    if (lastUsed_[key] != frame_) byAge.push_back({lastUsed_[key], key});
  std::sort(byAge.begin(), byAge.end());
  for (const auto& [age, key] : byAge) {
    if (built_.size() <= budget_) break;
    built_.erase(key);
    lastUsed_.erase(key);
  }
}

std::size_t ImageryTiles::pending() const {
  std::lock_guard lock(mutex_);
  return queue_.size() + building_;
}

std::string ImageryTiles::error() const {
  std::lock_guard lock(mutex_);
  return error_;
}

}  // namespace atmo::globe
