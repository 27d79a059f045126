// Isabel raw bricks: one file per variable per hour, VARfNN.bin or VARfNN.bin.gz, each
// nx·ny·nz big-endian float32 with x fastest, 1.0e35 below the ground (docs/DATA.md).
#include <fmt/format.h>
#include <zlib.h>
#include <algorithm>
#include <bit>
#include <cmath>
#include <cstring>
#include <fstream>
#include <map>
#include <regex>
#include <set>

#include "atmoglobe/core/large_buffer.hpp"
#include "atmoglobe/data/isabel.hpp"
#include "atmoglobe/data/step_cache.hpp"
#include "atmoglobe/io/atomic_file.hpp"

namespace atmo::data::isabel {

namespace fs = std::filesystem;

namespace {

constexpr const char* kGridFile = "isabel-grid.txt";
constexpr const char* kWindSpeed = "wspd";
// Isabel marks below-ground voxels with 1.0e35; anything this large is no physical value of any
// Isabel variable (the largest magnitude is ~5.5e3 Pa), so ≥ 1e30 counts as missing.
constexpr float kMissingThreshold = 1.0e30f;

std::uint32_t byteSwap(std::uint32_t v) {
  return (v >> 24) | ((v >> 8) & 0xff00u) | ((v << 8) & 0xff0000u) | (v << 24);
}

float decodeBigEndian(const unsigned char* p) {
  std::uint32_t u;
  std::memcpy(&u, p, 4);
  if constexpr (std::endian::native == std::endian::little) u = byteSwap(u);
  return std::bit_cast<float>(u);
}

void encodeBigEndian(float f, unsigned char* p) {
  std::uint32_t u = std::bit_cast<std::uint32_t>(f);
  if constexpr (std::endian::native == std::endian::little) u = byteSwap(u);
  std::memcpy(p, &u, 4);
}

// Reads the whole file (gzip-compressed or not) into @p out, expecting exactly one brick of
// @p grid: straight into the field's memory (a second 100 MB buffer for a full Isabel step cost
// as much in page faults as the read).
Status readBrick(const fs::path& path, const GridSize& grid, unsigned char* out) {
  const std::size_t expected = grid.nx * grid.ny * grid.nz * 4;
  std::size_t got = 0;
  bool longer = false;  // a byte beyond the brick
  if (path.extension() == ".gz") {
    gzFile gz = gzopen(path.c_str(), "rb");
    if (gz == nullptr) return makeError(fmt::format("{}: cannot open", path.string()));
    // A 1 MiB buffer (zlib allocates three times that) for bricks of tens of MB; no more than
    // the compressed file for small ones.
    std::error_code sizeError;
    const std::uintmax_t packed = std::filesystem::file_size(path, sizeError);
    gzbuffer(gz, unsigned(std::clamp<std::uintmax_t>(sizeError ? 1u << 20 : packed, 8192, 1u << 20)));
    unsigned char extra = 0;
    while (got <= expected) {
      unsigned char* to = got < expected ? out + got : &extra;
      const unsigned chunk =
          got < expected ? unsigned(std::min<std::size_t>(expected - got, 1u << 30)) : 1u;
      const int n = gzread(gz, to, chunk);
      if (n < 0) {
        int code = 0;
        const std::string why = gzerror(gz, &code);
        gzclose(gz);
        return makeError(
            fmt::format("{}: corrupt gzip data after {} bytes: {}", path.string(), got, why));
      }
      if (n == 0) break;
      got += std::size_t(n);
    }
    int code = 0;
    const char* why = gzerror(gz, &code);
    // A gzip stream cut short reads as end-of-file with Z_BUF_ERROR.
    const bool cut = code == Z_BUF_ERROR;
    const std::string message = why != nullptr ? why : "";
    gzclose(gz);
    if (cut && got < expected)
      return makeError(fmt::format("{}: truncated gzip stream ({} of {} bytes): {}", path.string(),
                                   got, expected, message));
    longer = got > expected;
  } else {
    std::ifstream in(path, std::ios::binary);
    if (!in) return makeError(fmt::format("{}: cannot open", path.string()));
    in.read(reinterpret_cast<char*>(out), std::streamsize(expected));
    got = std::size_t(in.gcount());
    longer = got == expected && in.peek() != std::ifstream::traits_type::eof();
  }
  if (got != expected || longer)
    return makeError(fmt::format("{}: {} {} bytes, expected {} ({}x{}x{} big-endian float32)",
                                 path.string(), longer ? "more than" : "only",
                                 longer ? expected : got, expected, grid.nx, grid.ny, grid.nz));
  countRead(expected);
  return Ok{};
}

class RawFolder final : public Dataset {
 public:
  RawFolder(fs::path folder, GridSize grid, std::map<std::string, std::map<int, fs::path>> files)
      : folder_(std::move(folder)), grid_(grid), files_(std::move(files)) {
    source_ = folder_.string();
    fillAxes(grid_, lon_, lat_, vertical_);
    extent_ = geo::GeoExtent::fromDegrees(kWestDeg, kSouthDeg, kEastDeg, kNorthDeg).value();
    std::set<int> hours;
    for (const auto& [name, steps] : files_)
      for (const auto& [hour, path] : steps) hours.insert(hour);
    hours_.assign(hours.begin(), hours.end());
    time_.name = "time";
    time_.units = "s";
    for (int h : hours_) {
      time_.values.push_back(double(h) * 3600.0);
      timeLabels_.push_back(fmt::format("hour {:02}", h));
    }
    time_.classify();
    for (const auto& [name, steps] : files_) {
      Variable v{name,
                 "",
                 "",
                 {"time", "z", "y", "x"},
                 std::nan(""),
                 std::nan(""),
                 "values >= 1e30 (Isabel's 1.0e35 below ground) and non-finite values",
                 ""};
      for (const auto& info : isabel::variables())
        if (name == info.name) {
          v.longName = info.longName;
          v.units = info.units;
          v.nominalMin = info.min;
          v.nominalMax = info.max;
        }
      variables_.push_back(std::move(v));
    }
    // Horizontal wind speed from the wind components, as for WRF files (wrf.hpp's "wspd").
    if (files_.count("U") && files_.count("V") && !files_.count(kWindSpeed))
      variables_.push_back({kWindSpeed,
                            "horizontal wind speed sqrt(U² + V²)",
                            "m/s",
                            {"time", "z", "y", "x"},
                            0.0,
                            std::nan(""),
                            "derived from U and V: missing where either is",
                            ""});
  }

  Result<Field> readStep(const std::string& name, std::size_t step) const override {
    auto v = variable(name);
    if (!v) return v.error();
    if (name == kWindSpeed && !files_.count(kWindSpeed)) {
      auto u = readStep("U", step);
      if (!u) return u.error();
      auto w = readStep("V", step);
      if (!w) return w.error();
      for (std::size_t i = 0; i < u->values.size(); ++i)
        u->values[i] = std::hypot(u->values[i], w->values[i]);  // NaN stays NaN
      return u;
    }
    if (step >= hours_.size())
      return makeError(
          fmt::format("{}: step {} out of range 0..{}", source_, step, hours_.size() - 1));
    const auto& steps = files_.at(name);
    const auto it = steps.find(hours_[step]);
    if (it == steps.end())
      return makeError(fmt::format("{}: {}f{:02}.bin(.gz) is missing for step {}", source_, name,
                                   hours_[step], step));
    const std::size_t count = grid_.nx * grid_.ny * grid_.nz;
    Field f{grid_.nx, grid_.ny, grid_.nz, reusableFloats(count)};  // every value read
    auto* bytes = reinterpret_cast<unsigned char*>(f.values.data());
    if (auto s = readBrick(it->second, grid_, bytes); !s) return s.error();
    for (std::size_t i = 0; i < count; ++i) {  // decoded in place
      const float x = decodeBigEndian(bytes + 4 * i);
      f.values[i] = (!std::isfinite(x) || std::abs(x) >= kMissingThreshold)
                        ? std::numeric_limits<float>::quiet_NaN()
                        : x;
    }
    return f;
  }

 private:
  fs::path folder_;
  GridSize grid_;
  std::map<std::string, std::map<int, fs::path>> files_;
  std::vector<int> hours_;
};

}  // namespace

Result<std::unique_ptr<Dataset>> openRawFolder(const fs::path& folder) {
  static const std::regex name(R"(^([A-Za-z]+)f(\d\d)\.bin(\.gz)?$)");
  std::map<std::string, std::map<int, fs::path>> files;
  std::error_code ec;
  // Error-code forms throughout: an entry that cannot be examined (a symlink loop, a dangling
  // link, no permission) is skipped, never thrown.
  fs::directory_iterator it(folder, ec), end;
  for (; !ec && it != end; it.increment(ec)) {
    const fs::directory_entry& entry = *it;
    std::smatch m;
    const std::string file = entry.path().filename().string();
    std::error_code entryEc;
    if (!entry.is_regular_file(entryEc) || entryEc || !std::regex_match(file, m, name)) continue;
    const int hour = std::stoi(m[2].str());
    if (hour < 1 || hour > 99) continue;
    auto& slot = files[m[1].str()][hour];
    // Prefer the uncompressed copy when both exist: it reads faster.
    if (slot.empty() || !m[3].matched) slot = entry.path();
  }
  if (ec)
    return makeError(fmt::format("{}: cannot list folder: {}", folder.string(), ec.message()));
  if (files.empty())
    return makeError(
        fmt::format("{}: no Isabel files (expected VARfNN.bin or VARfNN.bin.gz, "
                    "e.g. QCLOUDf01.bin.gz)",
                    folder.string()));
  GridSize grid;
  const fs::path gridFile = folder / kGridFile;
  if (fs::exists(gridFile, ec)) {
    std::ifstream in(gridFile);
    std::size_t nx = 0, ny = 0, nz = 0;
    if (!(in >> nx >> ny >> nz) || nx < 2 || ny < 2 || nz < 2 || nx > 4096 || ny > 4096 ||
        nz > 4096)
      return makeError(fmt::format("{}: expected three grid sizes \"NX NY NZ\" from 2 to 4096",
                                   gridFile.string()));
    grid = {nx, ny, nz};
  }
  // A step is read whole (its bytes, then its floats): refused before anything is allocated
  // when it cannot fit the memory budget the step cache keeps.
  const double bytes = 8.0 * double(grid.nx) * double(grid.ny) * double(grid.nz);
  if (bytes > double(StepCacheBase::defaultBudget()))
    return makeError(fmt::format(
        "{}: one step of its {}x{}x{} grid needs {:.2f} GB to read, more than {}; expected a "
        "grid whose step fits",
        folder.string(), grid.nx, grid.ny, grid.nz, bytes / 1e9, StepCacheBase::describeBudget()));
  return std::unique_ptr<Dataset>(new RawFolder(folder, grid, std::move(files)));
}

Status writeRaw(const Dataset& dataset, const fs::path& folder,
                const std::vector<std::string>& variables, std::size_t firstStep,
                std::size_t lastStep, const Progress& progress) {
  std::error_code ec;
  if (!fs::is_directory(folder, ec))
    return makeError(fmt::format("{}: folder does not exist", folder.string()));
  const geo::GeoExtent isabel =
      geo::GeoExtent::fromDegrees(kWestDeg, kSouthDeg, kEastDeg, kNorthDeg).value();
  if (std::abs(dataset.extent().westRadians() - isabel.westRadians()) > 1e-9 ||
      std::abs(dataset.extent().widthRadians() - isabel.widthRadians()) > 1e-9 ||
      std::abs(dataset.extent().southRadians() - isabel.southRadians()) > 1e-9 ||
      std::abs(dataset.extent().northRadians() - isabel.northRadians()) > 1e-9)
    return makeError(
        fmt::format("{}: raw Isabel files carry no georeference, so only data on "
                    "Isabel's extent can be written as raw",
                    dataset.source()));
  if (lastStep >= dataset.time().size() || firstStep > lastStep)
    return makeError(fmt::format("steps {}-{}: outside the dataset's 1-{}", firstStep + 1,
                                 lastStep + 1, dataset.time().size()));
  for (const auto& v : variables)
    if (auto r = dataset.variable(v); !r) return r.error();

  const std::size_t nx = dataset.longitude().size(), ny = dataset.latitude().size(),
                    nz = dataset.vertical().size();
  if (nx != 500 || ny != 500 || nz != 100) {
    if (auto s = io::writeFileAtomic(folder / kGridFile, fmt::format("{} {} {}\n", nx, ny, nz)); !s)
      return s;
  } else {
    fs::remove(folder / kGridFile, ec);
  }
  const std::size_t total = variables.size() * (lastStep - firstStep + 1);
  std::size_t done = 0;
  std::vector<unsigned char> bytes;
  for (const auto& name : variables) {
    for (std::size_t step = firstStep; step <= lastStep; ++step) {
      auto field = dataset.readStep(name, step);
      if (!field) return field.error();
      bytes.resize(field->values.size() * 4);
      for (std::size_t i = 0; i < field->values.size(); ++i) {
        const float x = field->values[i];
        encodeBigEndian(std::isnan(x) ? kBelowGround : x, bytes.data() + 4 * i);
      }
      const int hour = int(std::lround(dataset.time().values[step] / 3600.0));
      const fs::path file = folder / fmt::format("{}f{:02}.bin", name, hour);
      if (auto s = io::writeFileAtomic(file, bytes); !s) return s;
      if (progress) progress(++done, total);
    }
  }
  return Ok{};
}

}  // namespace atmo::data::isabel
