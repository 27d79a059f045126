#pragma once
// The levels of a file kept on disk (docs/DATA.md, "The level cache"), so that a level is built
// from the file once, not at every open: one file per variable, level and step under a folder
// named by the data file's identity (its path, size, modification time, device and inode), so
// that a changed file is never served from a stale cache. Each cache file starts with a header
// (magic, version, its grid, the identity's hash, its values) checked on every read; a file
// that does not match is removed and built again. Writes are atomic: a crash leaves no half
// file. Nothing here is fatal: a folder that cannot be made or written, a full disk, a corrupt
// file, each is said once and the data is read from the file as without a cache.
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>

#include "atmoglobe/data/dataset.hpp"

namespace atmo::data {

class LevelCache {
 public:
  /** @brief The cache of @p dataFile's levels under @p root; nullopt where the data is not a
   * regular file (synthetic data, a folder of raw bricks) or its identity cannot be read. */
  static std::optional<LevelCache> of(const std::filesystem::path& root,
                                      const std::string& dataFile);
  /** @brief Levels @p first … @p first + @p count − 1 of a cached level step of @p nx × @p ny
   * × @p nz points; nullopt where it is not cached (or was corrupt: then removed, and said). */
  std::optional<Field> read(const std::string& variable, int level, std::size_t step,
                            std::size_t nx, std::size_t ny, std::size_t nz, std::size_t first,
                            std::size_t count) const;
  /** @brief The same, of the columns @p window only (read row by row). */
  std::optional<Field> readWindow(const std::string& variable, int level, std::size_t step,
                                  std::size_t nx, std::size_t ny, std::size_t nz,
                                  const ColumnWindow& window, std::size_t first,
                                  std::size_t count) const;
  /** @brief Keeps a whole level step; false (said once) where it cannot be written. */
  bool write(const std::string& variable, int level, std::size_t step, const Field& f) const;
  /** @brief Whether a level step is cached (a header that matches). */
  bool has(const std::string& variable, int level, std::size_t step, std::size_t nx, std::size_t ny,
           std::size_t nz) const;
  const std::filesystem::path& folder() const { return folder_; }

 private:
  std::filesystem::path fileOf(const std::string& variable, int level, std::size_t step) const;
  std::filesystem::path folder_;
  std::string identity_;
  std::uint64_t hash_ = 0;
};

}  // namespace atmo::data
