#include "level_cache.hpp"

#include <fmt/format.h>
#include <spdlog/spdlog.h>
#include <sys/stat.h>

#include <cstring>
#include <fstream>
#include <mutex>
#include <set>
#include <vector>

#include "atmoglobe/io/atomic_file.hpp"

namespace atmo::data {

namespace {

constexpr char kMagic[8] = {'A', 'T', 'M', 'O', 'L', 'V', 'L', '1'};
constexpr std::uint32_t kVersion = 1;

// The header of a cache file: what it holds and whose it is.
struct Header {
  char magic[8];
  std::uint32_t version, nx, ny, nz;
  std::uint64_t identity, values;
};
static_assert(sizeof(Header) == 40);

std::uint64_t fnv1a(const std::string& s) {
  std::uint64_t h = 1469598103934665603ull;
  for (unsigned char c : s) {
    h ^= c;
    h *= 1099511628211ull;
  }
  return h;
}

// Says @p message once per process (a cache that cannot be written says so once, not a step).
void warnOnce(const std::string& key, const std::string& message) {
  static std::mutex m;
  static std::set<std::string> said;
  const std::lock_guard lock(m);
  if (said.insert(key).second) spdlog::warn("{}", message);
}

}  // namespace

std::optional<LevelCache> LevelCache::of(const std::filesystem::path& root,
                                         const std::string& dataFile) {
  if (root.empty()) return std::nullopt;
  std::error_code ec;
  const std::filesystem::path canonical = std::filesystem::canonical(dataFile, ec);
  if (ec || !std::filesystem::is_regular_file(canonical, ec)) return std::nullopt;
  struct stat st {};
  if (::stat(canonical.c_str(), &st) != 0) return std::nullopt;
  LevelCache c;
  c.identity_ = fmt::format("{} size {} mtime {}.{:09} device {} inode {}", canonical.string(),
                            std::uint64_t(st.st_size), std::int64_t(st.st_mtim.tv_sec),
                            std::int64_t(st.st_mtim.tv_nsec), std::uint64_t(st.st_dev),
                            std::uint64_t(st.st_ino));
  c.hash_ = fnv1a(c.identity_);
  c.folder_ = root / fmt::format("{:016x}", c.hash_);
  return c;
}

std::filesystem::path LevelCache::fileOf(const std::string& variable, int level,
                                         std::size_t step) const {
  return folder_ / fmt::format("{}-L{}-S{}.lvl", variable, level, step);
}

bool LevelCache::has(const std::string& variable, int level, std::size_t step, std::size_t nx,
                     std::size_t ny, std::size_t nz) const {
  std::ifstream in(fileOf(variable, level, step), std::ios::binary);
  Header h{};
  if (!in.read(reinterpret_cast<char*>(&h), sizeof h)) return false;
  std::error_code ec;
  const auto size = std::filesystem::file_size(fileOf(variable, level, step), ec);
  return !ec && std::memcmp(h.magic, kMagic, 8) == 0 && h.version == kVersion && h.nx == nx &&
         h.ny == ny && h.nz == nz && h.identity == hash_ && h.values == nx * ny * nz &&
         size == sizeof h + h.values * sizeof(float);
}

std::optional<Field> LevelCache::read(const std::string& variable, int level, std::size_t step,
                                      std::size_t nx, std::size_t ny, std::size_t nz,
                                      std::size_t first, std::size_t count) const {
  return readWindow(variable, level, step, nx, ny, nz, ColumnWindow{0, nx, 0, ny}, first, count);
}

std::optional<Field> LevelCache::readWindow(const std::string& variable, int level,
                                            std::size_t step, std::size_t nx, std::size_t ny,
                                            std::size_t nz, const ColumnWindow& w,
                                            std::size_t first, std::size_t count) const {
  const std::filesystem::path file = fileOf(variable, level, step);
  std::error_code ec;
  if (!std::filesystem::exists(file, ec)) return std::nullopt;
  if (!has(variable, level, step, nx, ny, nz)) {
    warnOnce(file.string(), fmt::format("level cache {}: corrupt or not this file's (expected "
                                        "{}x{}x{} points of {}); removed, built again",
                                        file.string(), nx, ny, nz, identity_));
    std::filesystem::remove(file, ec);
    return std::nullopt;
  }
  std::ifstream in(file, std::ios::binary);
  const std::size_t plane = nx * ny;
  Field f{w.nx, w.ny, count, std::vector<float>(w.columns() * count)};
  // A run of @p n values from point @p at of the step into @p out.
  const auto run = [&](std::size_t at, std::size_t n, float* out) {
    in.seekg(std::streamoff(sizeof(Header) + at * sizeof(float)));
    const bool read = bool(in.read(reinterpret_cast<char*>(out), std::streamsize(n * sizeof(float))));
    if (read) countRead(n * sizeof(float));
    return read;
  };
  bool ok = true;
  if (w.x0 == 0 && w.nx == nx && w.y0 == 0 && w.ny == ny) {
    ok = run(first * plane, f.values.size(), f.values.data());
  } else {
    // Row by row, up to the seam and on from the first column (a window across it).
    const std::size_t east = std::min(w.nx, nx - w.x0);
    for (std::size_t k = 0; k < count && ok; ++k)
      for (std::size_t j = 0; j < w.ny && ok; ++j) {
        const std::size_t row = nx * (w.y0 + j + ny * (first + k));
        float* out = f.values.data() + w.nx * (j + w.ny * k);
        ok = run(row + w.x0, east, out) && (east == w.nx || run(row, w.nx - east, out + east));
      }
  }
  if (!ok) {
    warnOnce(file.string(),
             fmt::format("level cache {}: cannot be read; reading the data file", file.string()));
    return std::nullopt;
  }
  return f;
}

bool LevelCache::write(const std::string& variable, int level, std::size_t step,
                       const Field& f) const {
  std::error_code ec;
  std::filesystem::create_directories(folder_, ec);
  if (ec) {
    warnOnce(folder_.string(), fmt::format("level cache {}: cannot be made ({}); going on "
                                           "without it",
                                           folder_.string(), ec.message()));
    return false;
  }
  // Whose levels these are, for a person who looks in the folder.
  const std::filesystem::path source = folder_ / "source.txt";
  if (!std::filesystem::exists(source, ec)) (void)io::writeFileAtomic(source, identity_ + "\n");
  Header h{};
  std::memcpy(h.magic, kMagic, 8);
  h.version = kVersion;
  h.nx = std::uint32_t(f.nx);
  h.ny = std::uint32_t(f.ny);
  h.nz = std::uint32_t(f.nz);
  h.identity = hash_;
  h.values = f.values.size();
  std::vector<unsigned char> bytes(sizeof h + f.values.size() * sizeof(float));
  std::memcpy(bytes.data(), &h, sizeof h);
  std::memcpy(bytes.data() + sizeof h, f.values.data(), f.values.size() * sizeof(float));
  const std::filesystem::path file = fileOf(variable, level, step);
  if (auto s = io::writeFileAtomic(file, bytes); !s) {
    warnOnce(folder_.string(), fmt::format("level cache {}: {}; going on without it",
                                           folder_.string(), s.error().message));
    return false;
  }
  return true;
}

}  // namespace atmo::data
