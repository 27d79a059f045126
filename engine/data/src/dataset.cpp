#include <fmt/format.h>
#include <algorithm>
#include <atomic>
#include <cmath>
#include <filesystem>

#include "atmoglobe/core/parse.hpp"
#include "atmoglobe/data/dataset.hpp"
#include "atmoglobe/data/global.hpp"
#include "atmoglobe/data/isabel.hpp"
#include "atmoglobe/data/step_cache.hpp"
#include "netcdf_reader.hpp"

namespace atmo::data {

namespace {
std::atomic<std::uint64_t> gBytesRead{0};
}  // namespace

std::uint64_t bytesRead() { return gBytesRead.load(std::memory_order_relaxed); }

void countRead(std::uint64_t bytes) { gBytesRead.fetch_add(bytes, std::memory_order_relaxed); }

std::string defaultVariable(const Dataset& dataset) {
  if (dataset.variable("QCLOUD")) return "QCLOUD";
  return dataset.variables().empty() ? std::string() : dataset.variables().front().name;
}

void Axis::classify() {
  ascending = values.size() < 2 || values.back() > values.front();
  uniform = true;
  if (values.size() > 2) {
    const double step = (values.back() - values.front()) / double(values.size() - 1);
    for (std::size_t i = 1; i < values.size(); ++i)
      if (std::abs((values[i] - values[i - 1]) - step) > 1e-6 * std::abs(step)) uniform = false;
  }
}

const char* toString(VerticalKind kind) {
  switch (kind) {
    case VerticalKind::Height:
      return "height";
    case VerticalKind::Pressure:
      return "pressure";
    case VerticalKind::Depth:
      return "depth";
    case VerticalKind::Hybrid:
      return "hybrid";
    case VerticalKind::TerrainFollowing:
      return "terrain-following";
  }
  return "?";
}

FieldStats computeStats(const Field& field) {
  FieldStats s;
  std::size_t missing = 0;
  float lo = std::numeric_limits<float>::infinity(), hi = -lo;
  for (float v : field.values) {
    if (std::isnan(v)) {
      ++missing;
      continue;
    }
    lo = std::min(lo, v);
    hi = std::max(hi, v);
  }
  if (missing < field.values.size()) {
    s.min = double(lo);
    s.max = double(hi);
  }
  s.missingFraction = field.values.empty() ? 1.0 : double(missing) / double(field.values.size());
  return s;
}

Result<const Variable*> Dataset::variable(const std::string& name) const {
  for (const auto& v : variables_)
    if (v.name == name) return &v;
  if (auto it = unsupported_.find(name); it != unsupported_.end())
    return makeError(fmt::format("{}: variable '{}' {}", source_, name, it->second));
  std::vector<std::string> names;
  for (const auto& v : variables_) names.push_back(v.name);
  return makeError(
      fmt::format("{}: no variable '{}'; valid: {}", source_, name, fmt::join(names, ", ")));
}

Status Dataset::checkLevels(std::size_t step, std::size_t first, std::size_t count) const {
  const std::size_t steps = std::max<std::size_t>(time_.size(), 1);
  if (step >= steps)
    return makeError(fmt::format("{}: step {} out of range 0..{}", source_, step, steps - 1));
  if (count == 0 || first + count > vertical_.size())
    return makeError(fmt::format("{}: levels {}..{} out of range 0..{}", source_, first,
                                 first + count - 1, vertical_.size() - 1));
  return Ok{};
}

Result<Field> Dataset::readLevels(const std::string& variable, std::size_t step,
                                  std::size_t first, std::size_t count) const {
  if (auto s = checkLevels(step, first, count); !s) return s.error();
  auto whole = readStep(variable, step);
  if (!whole) return whole.error();
  const std::size_t plane = whole->nx * whole->ny;
  Field f{whole->nx, whole->ny, count, {}};
  f.values.assign(whole->values.begin() + std::ptrdiff_t(first * plane),
                  whole->values.begin() + std::ptrdiff_t((first + count) * plane));
  if (whole->heights && (first > 0 || count < whole->nz))
    f.heights = std::make_shared<const std::vector<float>>(
        whole->heights->begin() + std::ptrdiff_t(first * plane),
        whole->heights->begin() + std::ptrdiff_t((first + count) * plane));
  else
    f.heights = whole->heights;
  return f;
}

std::optional<geo::Lattice> Dataset::lattice() const {
  if (!latticeProjection_ || lon_.values.empty() || lat_.values.empty()) return std::nullopt;
  return geo::Lattice{*latticeProjection_, lon_.values.front(), lat_.values.front(),
                      lon_.values.back(), lat_.values.back()};
}

geo::Cartographic Dataset::columnAt(std::size_t i, std::size_t j) const {
  if (latticeProjection_) {
    const geo::MapProjection::LonLat q = latticeProjection_->inverse({lon_.values[i], lat_.values[j]});
    return geo::Cartographic{q.lon, q.lat, 0.0};
  }
  return gridRotation_.earthOf(geo::Cartographic{lon_.values[i], lat_.values[j], 0.0});
}

void Dataset::describeAs(const Dataset& d) {
  source_ = d.source_;
  lon_ = d.lon_;
  lat_ = d.lat_;
  vertical_ = d.vertical_;
  time_ = d.time_;
  verticalKind_ = d.verticalKind_;
  timeLabels_ = d.timeLabels_;
  extent_ = d.extent_;
  gridRotation_ = d.gridRotation_;
  latticeProjection_ = d.latticeProjection_;
  variables_ = d.variables_;
  warnings_ = d.warnings_;
  resampling_ = d.resampling_;
  horizontal_ = d.horizontal_;
  mapGrid_ = d.mapGrid_;
  groundMeters_ = d.groundMeters_;
  groundSource_ = d.groundSource_;
  columnLevels_ = d.columnLevels_;
  columnBottom_ = d.columnBottom_;
  columnTop_ = d.columnTop_;
  unsupported_ = d.unsupported_;
}

void Dataset::keepColumnLevels(const std::vector<float>& heights, std::size_t nx, std::size_t ny,
                               std::size_t nz) {
  const std::size_t plane = nx * ny;
  double lo = std::numeric_limits<double>::infinity(), hi = -lo;
  for (std::size_t c = 0; c < plane; ++c) {
    lo = std::min(lo, double(heights[c]));
    hi = std::max(hi, double(heights[c + plane * (nz - 1)]));
  }
  const double margin = kColumnLevelMargin * (hi - lo);
  columnBottom_ = lo - margin;
  columnTop_ = hi + margin;
  columnLevels_ = true;
}

Status Dataset::checkColumnBounds(const std::vector<float>& heights, std::size_t nx,
                                  std::size_t ny, std::size_t nz, std::size_t step) const {
  const std::size_t plane = nx * ny;
  for (std::size_t c = 0; c < plane; ++c) {
    const double lo = heights[c], hi = heights[c + plane * (nz - 1)];
    if (lo < columnBottom_ || hi > columnTop_)
      return makeError(fmt::format(
          "{}: step {}: column ({}, {}) spans {:.1f} .. {:.1f} m, outside {:.1f} .. {:.1f} m "
          "(step 0's levels widened by {:.0f} %); expected levels near step 0's, or --resample",
          source_, step, c % nx, c / nx, lo, hi, columnBottom_, columnTop_,
          100.0 * kColumnLevelMargin));
  }
  return Ok{};
}

std::pair<double, double> Dataset::levelBounds() const {
  if (columnLevels_) return {columnBottom_, columnTop_};
  if (vertical_.values.empty()) return {0.0, 0.0};
  return {vertical_.values.front(), vertical_.values.back()};
}

Status Dataset::checkWindow(const ColumnWindow& w) const {
  const std::size_t nx = lon_.size(), ny = lat_.size();
  const bool across = w.x0 < nx && w.nx >= 1 && (w.x0 + w.nx <= nx || (lon_.wraps && w.nx <= nx));
  if (!across || w.ny == 0 || w.y0 + w.ny > ny)
    return makeError(fmt::format("{}: columns {}+{} x {}+{} out of the grid's {}x{}{}", source_,
                                 w.x0, w.nx, w.y0, w.ny, nx, ny,
                                 lon_.wraps ? " (its longitude wraps)" : ""));
  return Ok{};
}

void copyWindow(const Field& from, const ColumnWindow& w, Field& to, std::size_t toLevel) {
  for (std::size_t k = 0; k < from.nz; ++k)
    for (std::size_t j = 0; j < w.ny; ++j) {
      const float* row = from.values.data() + from.nx * (w.y0 + j + from.ny * k);
      float* out = to.values.data() + to.nx * (j + to.ny * (toLevel + k));
      // Up to the seam, then on from the first column (a window across a wrapping longitude).
      const std::size_t first = std::min(w.nx, from.nx - w.x0);
      std::copy(row + w.x0, row + w.x0 + first, out);
      std::copy(row, row + (w.nx - first), out + first);
    }
}

std::size_t Dataset::levelSlab(const std::string& variable, std::size_t bytes) const {
  const std::size_t plane = std::max<std::size_t>(lon_.size() * lat_.size() * sizeof(float), 1);
  std::size_t levels = std::max<std::size_t>(bytes / plane, 1);
  // Whole chunks, where one chunk's levels stay within 1 GiB (a file chunked by whole steps
  // of a large grid is read in parts, each decompressing its chunk again: slower, but memory
  // stays a slab).
  constexpr std::size_t kMostChunkSlabBytes = std::size_t(1) << 30;
  if (const std::size_t chunk = levelsPerChunk(variable);
      chunk > 0 && chunk * plane <= kMostChunkSlabBytes)
    levels = std::max<std::size_t>(levels / chunk, 1) * chunk;
  return std::min(levels, std::max<std::size_t>(vertical_.size(), 1));  // the step at most
}

Result<Field> Dataset::readWindow(const std::string& variable, std::size_t step,
                                  const ColumnWindow& window, std::size_t first,
                                  std::size_t count) const {
  if (auto s = checkLevels(step, first, count); !s) return s.error();
  if (auto s = checkWindow(window); !s) return s.error();
  const std::size_t perSlab = levelSlab(variable);
  Field f{window.nx, window.ny, count, std::vector<float>(window.columns() * count)};
  Field heights{window.nx, window.ny, count, {}};
  if (columnLevels_) heights.values.resize(window.columns() * count);
  for (std::size_t k = 0; k < count; k += perSlab) {
    const std::size_t n = std::min(perSlab, count - k);
    auto slab = readLevels(variable, step, first + k, n);
    if (!slab) return slab.error();
    if (slab->nx != lon_.size() || slab->ny != lat_.size() || slab->nz != n)
      return makeError(fmt::format("{}: '{}' step {} levels {}..{} came as {}x{}x{}, expected "
                                   "{}x{}x{}",
                                   source_, variable, step, first + k, first + k + n - 1, slab->nx,
                                   slab->ny, slab->nz, lon_.size(), lat_.size(), n));
    copyWindow(slab.value(), window, f, k);
    if (columnLevels_) {
      if (!slab->heights || slab->heights->size() != slab->values.size())
        return makeError(fmt::format("{}: '{}' step {} came without its columns' heights",
                                     source_, variable, step));
      copyWindow(Field{slab->nx, slab->ny, n, *slab->heights}, window, heights, k);
    }
  }
  if (columnLevels_) f.heights = std::make_shared<const std::vector<float>>(std::move(heights.values));
  return f;
}

Result<GridSize> GridSize::parse(const std::string& text) {
  GridSize g;
  std::size_t* out[3] = {&g.nx, &g.ny, &g.nz};
  const std::vector<std::string> parts = splitList(text, 'x');
  const auto bad = [&] {
    return makeError(fmt::format("--grid '{}': expected NXxNYxNZ with each from {} to {}", text,
                                 kPointsPerAxis.min, kPointsPerAxis.max));
  };
  if (parts.size() != 3) return bad();
  for (std::size_t i = 0; i < 3; ++i) {
    const auto n = parseInteger(parts[i]);
    if (!n || !kPointsPerAxis.contains(*n)) return bad();
    *out[i] = std::size_t(*n);
  }
  return g;
}

namespace {

// The detail seed of a synthetic spec: none for "synthetic:isabel", the default for
// "synthetic:isabel:detail", N for "synthetic:isabel:detail=N".
Result<std::optional<std::uint32_t>> syntheticDetail(const std::string& spec) {
  const auto bad = [&] {
    return makeUsageError(fmt::format(
        "DATA '{}': unknown synthetic dataset; expected synthetic:isabel, "
        "synthetic:isabel:detail, synthetic:isabel:detail=SEED (SEED 0..4294967295) or "
        "synthetic:global",
        spec));
  };
  if (spec == "synthetic:isabel") return std::optional<std::uint32_t>();
  if (spec == "synthetic:isabel:detail")
    return std::optional<std::uint32_t>(isabel::kDefaultDetailSeed);
  const std::string prefix = "synthetic:isabel:detail=";
  if (spec.rfind(prefix, 0) != 0) return bad();
  const auto seed = parseInteger(spec.substr(prefix.size()));
  if (!seed || *seed < 0 || *seed > 4294967295LL) return bad();
  return std::optional<std::uint32_t>(std::uint32_t(*seed));
}

}  // namespace

Result<std::unique_ptr<Dataset>> openDataset(const std::string& spec, const OpenOptions& options) {
  if (spec.rfind("synthetic:", 0) == 0) {
    auto detail = spec == "synthetic:global" ? Result<std::optional<std::uint32_t>>(std::nullopt)
                                              : syntheticDetail(spec);
    if (!detail) return detail.error();
    // Refused before anything is allocated: one step must fit the step cache's default budget
    // (a quarter of this machine's memory), or nothing that reads it can hold it.
    const GridSize& g = options.syntheticGrid;
    const double stepBytes = double(g.nx) * double(g.ny) * double(g.nz) * sizeof(float);
    const double budget = double(StepCacheBase::defaultBudget());
    if (stepBytes > budget)
      return makeUsageError(fmt::format(
          "--grid {}x{}x{}: one step is {:.1f} GB, more than a quarter of this machine's memory "
          "({:.1f} GB of {:.1f} GB); expected a grid whose step fits",
          g.nx, g.ny, g.nz, stepBytes / 1e9, budget / 1e9, 4.0 * budget / 1e9));
    if (spec == "synthetic:global") return global::openSynthetic(options.syntheticGrid);
    return isabel::openSynthetic(options.syntheticGrid, detail.value());
  }
  std::error_code ec;
  const std::filesystem::path path(spec);
  if (!std::filesystem::exists(path, ec))
    return makeError(fmt::format("{}: no such file or folder", spec));
  if (std::filesystem::is_directory(path, ec)) return isabel::openRawFolder(path);
  std::vector<std::string> warnings;
  return openNetcdf(spec, warnings, options.resample);
}

Result<std::unique_ptr<Dataset>> openSurfaceNetcdf(const std::string& path) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec))
    return makeError(fmt::format("{}: no such file", path));
  std::vector<std::string> warnings;
  return openNetcdfSurface(path, warnings);
}

Result<OpenedData> openDataOrFields(const std::string& spec, const OpenOptions& options) {
  auto volume = openDataset(spec, options);
  if (volume) return OpenedData{std::move(volume.value()), false, {}};
  std::error_code ec;
  if (!std::filesystem::is_regular_file(spec, ec)) return volume.error();
  auto fields = openSurfaceNetcdf(spec);
  if (fields) return OpenedData{std::move(fields.value()), true, volume.error().message};
  // Neither: both reasons, where they differ (a file that is no NetCDF gives one).
  std::string why = fields.error().message;
  if (why.rfind(spec + ": ", 0) == 0) why.erase(0, spec.size() + 2);
  if (volume.error().message.find(why) != std::string::npos) return volume.error();
  Error e = volume.error();
  e.message += "; as 2D fields: " + why;
  return e;
}

}  // namespace atmo::data
