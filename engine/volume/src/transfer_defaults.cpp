#include "atmoglobe/volume/transfer_defaults.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <string_view>

namespace atmo::volume {

namespace {

std::string lower(std::string s) {
  std::transform(s.begin(), s.end(), s.begin(), [](unsigned char c) { return char(std::tolower(c)); });
  return s;
}

bool contains(const std::string& text, std::string_view part) {
  return text.find(part) != std::string::npos;
}

template <std::size_t N>
bool containsAny(const std::string& text, const std::array<std::string_view, N>& parts) {
  return std::any_of(parts.begin(), parts.end(), [&](std::string_view p) { return contains(text, p); });
}

template <std::size_t N>
bool isOneOf(const std::string& text, const std::array<std::string_view, N>& names) {
  return std::find(names.begin(), names.end(), text) != names.end();
}

// The variable's words, lower case: what the rules look at.
struct Words {
  std::string name, standard, units, longName;
};

bool isCloudOrMoisture(const Words& w) {
  static constexpr std::array<std::string_view, 24> kNames = {
      "qcloud", "qice",  "qsnow", "qrain", "qgraup", "qhail", "qvapor", "cloud",
      "precip", "cldfra", "clwc", "ciwc",  "crwc",   "cswc",  "clw",    "cli",
      "cl",     "hus",   "hur",   "rh",    "q",      "qv",    "shum",   "rhum"};
  static constexpr std::array<std::string_view, 7> kStandard = {
      "cloud", "humidity", "mixing_ratio", "water_vapor", "precipitation", "mass_fraction_of_rain",
      "mass_fraction_of_snow"};
  static constexpr std::array<std::string_view, 5> kUnits = {"kg kg-1", "kg/kg", "g kg-1", "g/kg",
                                                             "kg kg**-1"};
  static constexpr std::array<std::string_view, 6> kLong = {
      "mixing ratio", "humidity", "cloud", "water content", "precipitation", "rain water"};
  return isOneOf(w.name, kNames) || containsAny(w.standard, kStandard) ||
         isOneOf(w.units, kUnits) || containsAny(w.longName, kLong);
}

bool isSigned(const Words& w) {
  static constexpr std::array<std::string_view, 13> kNames = {
      "u", "v", "w", "ua", "va", "wa", "uwnd", "vwnd", "omega", "vort", "div", "p", "vo"};
  static constexpr std::array<std::string_view, 9> kStandard = {
      "eastward_", "northward_", "upward_air_velocity", "vorticity", "divergence", "tendency",
      "anomaly", "x_wind", "y_wind"};
  static constexpr std::array<std::string_view, 7> kLong = {
      "perturbation", "anomaly", "tendency", "vorticity", "divergence", "wind component", "-wind"};
  static constexpr std::array<std::string_view, 7> kVelocity = {"m s-1", "m/s", "m s**-1",
                                                                "pa s-1", "pa/s", "s-1", "1/s"};
  const bool magnitude = contains(w.name, "speed") || contains(w.longName, "speed") ||
                         contains(w.standard, "speed") || contains(w.longName, "magnitude");
  return !magnitude && (isOneOf(w.name, kNames) || containsAny(w.standard, kStandard) ||
                        containsAny(w.longName, kLong) || isOneOf(w.units, kVelocity));
}

bool isTemperature(const Words& w) {
  static constexpr std::array<std::string_view, 11> kNames = {
      "t", "tc", "tk", "temp", "theta", "tas", "ta", "sst", "tos", "t2", "th"};
  static constexpr std::array<std::string_view, 9> kUnits = {
      "k", "degc", "deg_c", "degrees_c", "celsius", "degrees celsius", "c", "degf", "kelvin"};
  return isOneOf(w.name, kNames) || contains(w.standard, "temperature") ||
         isOneOf(w.units, kUnits) || contains(w.longName, "temperature");
}

// Nearest-rank percentile of values already in @p v (reordered).
double nearestRank(std::vector<float>& v, double percent) {
  const auto k = std::size_t(std::clamp(percent / 100.0, 0.0, 1.0) * double(v.size() - 1) + 0.5);
  std::nth_element(v.begin(), v.begin() + std::ptrdiff_t(k), v.end());
  return double(v[k]);
}

// @p volume's valid voxels, evenly strided to at most kPercentileSample.
std::vector<float> validSample(const PreparedVolume& volume) {
  const auto& values = volume.values();
  const std::size_t stride = std::max<std::size_t>(1, values.size() / kPercentileSample);
  std::vector<float> out;
  out.reserve(values.size() / stride + 1);
  for (std::size_t i = 0; i < values.size(); i += stride)
    if (volume.allValid() || volume.validity(i) >= 0.5f) out.push_back(values[i]);
  return out;
}

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// Fractional index of normalised coordinate @p x on axis @p axis of @p p.
double indexOf(const VolumePlacement& p, int axis, double x, std::size_t n) {
  return p.axes[axis].empty() ? std::clamp(x, 0.0, 1.0) * double(n - 1) : p.axes[axis].index(x);
}

}  // namespace

std::string defaultTransferName(const data::Variable& v) {
  const Words w{lower(v.name), lower(v.standardName), lower(v.units), lower(v.longName)};
  if (isCloudOrMoisture(w)) return "cloud";
  if (isSigned(w)) return "diverging";
  if (isTemperature(w)) return "thermal";
  return "viridis";
}

std::vector<float> percentileSample(std::span<const float> values) {
  const std::size_t stride = std::max<std::size_t>(1, values.size() / kPercentileSample);
  std::vector<float> out;
  out.reserve(values.size() / stride + 1);
  for (std::size_t i = 0; i < values.size(); i += stride)
    if (std::isfinite(values[i])) out.push_back(values[i]);
  return out;
}

ValueRange defaultRange(std::vector<float> values) {
  std::erase_if(values, [](float v) { return !std::isfinite(v); });
  if (values.empty()) return {kNaN, kNaN};
  const auto [lowest, highest] = std::minmax_element(values.begin(), values.end());
  const double lo = *lowest, absent = lo + kAbsentFraction * (double(*highest) - lo);
  const auto near = std::size_t(std::count_if(values.begin(), values.end(),
                                              [&](float v) { return double(v) <= absent; }));
  if (2 * near <= values.size()) {
    const double p1 = nearestRank(values, 1.0);
    return {p1, nearestRank(values, 99.0)};
  }
  // Mostly absent: the range of where the field is present.
  std::erase_if(values, [&](float v) { return double(v) <= absent; });
  if (values.empty()) return {lo, lo};
  return {lo, nearestRank(values, 99.0)};
}

ValueRange defaultRange(const PreparedVolume& volume) { return defaultRange(validSample(volume)); }

namespace {
// Height @p h's fractional level in column @p c of levels in their columns (@p heights, each
// node's, rising in each column): linear between its levels, −1 below them, nz above.
double columnIndex(const std::vector<float>& heights, std::size_t columns, std::size_t nz,
                   std::size_t c, double h) {
  if (h < double(heights[c])) return -1.0;
  for (std::size_t k = 0; k + 1 < nz; ++k) {
    const double a = heights[c + columns * k], b = heights[c + columns * (k + 1)];
    if (h <= b) return double(k) + (h - a) / (b - a);
  }
  return double(nz);
}
}  // namespace

std::vector<float> sliceValues(const PreparedVolume& volume, const VolumePlacement& placement,
                               double heightMeters, const std::vector<float>* ground) {
  const std::size_t nx = volume.nx(), ny = volume.ny(), nz = volume.nz(), columns = nx * ny;
  const std::size_t stride = std::max<std::size_t>(1, columns / kPercentileSample);
  const double depth = placement.topMeters - placement.bottomMeters;
  std::vector<float> out;
  for (std::size_t c = 0; c < columns; c += stride) {
    const double h = heightMeters + (ground && c < ground->size() ? double((*ground)[c]) : 0.0);
    const double z = volume.heights() ? columnIndex(*volume.heights(), columns, nz, c, h)
                                      : indexOf(placement, 2, (h - placement.bottomMeters) / depth, nz);
    if (volume.heights() && (z < 0.0 || z > double(nz - 1))) continue;  // below or above its levels
    const auto z0 = std::min(std::size_t(std::max(z, 0.0)), nz - 1), z1 = std::min(z0 + 1, nz - 1);
    const double f = z - double(z0);
    const std::size_t x = c % nx, y = c / nx;
    const std::size_t i0 = c + columns * z0, i1 = c + columns * z1;
    const double validity =
        (1.0 - f) * double(volume.validityAt(x, y, z0)) + f * double(volume.validityAt(x, y, z1));
    if (validity < 0.5) continue;
    out.push_back(float((1.0 - f) * double(volume.values()[i0]) + f * double(volume.values()[i1])));
  }
  return out;
}

std::vector<float> sectionValues(const PreparedVolume& volume, const VolumePlacement& placement,
                                 const std::vector<PathSample>& samples) {
  std::vector<float> out;
  const geo::GeoExtent& e = placement.extent;
  const std::size_t nx = volume.nx(), ny = volume.ny(), columns = nx * ny;
  for (const PathSample& s : samples) {
    if (!e.contains(s.longitudeRadians, s.latitudeRadians)) continue;
    const double u = e.longitudeOffsetRadians(s.longitudeRadians) / e.widthRadians();
    const double v = (s.latitudeRadians - e.southRadians()) / e.heightRadians();
    const auto x = std::min(std::size_t(std::lround(indexOf(placement, 0, u, nx))), nx - 1);
    const auto y = std::min(std::size_t(std::lround(indexOf(placement, 1, v, ny))), ny - 1);
    for (std::size_t z = 0; z < volume.nz(); ++z)
      if (volume.validityAt(x, y, z) >= 0.5f) out.push_back(volume.values()[x + nx * y + columns * z]);
  }
  return out;
}

Result<TransferFunction> makeTransfer(const TransferRequest& r, const data::Variable& variable,
                                      ValueRange shown, const std::string& option) {
  const std::string preset = r.preset.empty() ? defaultTransferName(variable) : r.preset;
  double lo = shown.min, hi = shown.max;
  if (!std::isfinite(lo) || !std::isfinite(hi)) lo = 0.0, hi = 1.0;  // nothing valid shown
  if (r.file.empty() && r.json.empty() && preset == "diverging") {
    const double m = std::max(std::abs(lo), std::abs(hi));
    lo = -m;
    hi = m;
  }
  if (!(lo < hi)) hi = lo + 1.0;  // a constant field: any non-empty range shows it
  if (r.range) {
    lo = r.range->min;
    hi = r.range->max;
  }
  auto tf = !r.json.empty()   ? TransferFunction::parse(r.json, lo, hi, "state transfer_function")
            : !r.file.empty() ? TransferFunction::load(r.file, lo, hi)
                              : TransferFunction::preset(preset, lo, hi);
  // An unknown preset is a bad --tf; a file that cannot be read is bad data.
  if (!tf) return r.json.empty() && r.file.empty() ? makeUsageError(option + " " + tf.error().message)
                                                   : tf.error();
  // A range asked for wins over one a file names.
  if (r.range) tf->setRange(lo, hi);
  return tf;
}

}  // namespace atmo::volume
