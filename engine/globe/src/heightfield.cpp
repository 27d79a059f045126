#include "atmoglobe/globe/heightfield.hpp"

#include <fmt/format.h>
#include <algorithm>
#include <cmath>

#include "atmoglobe/data/dataset.hpp"
#include "atmoglobe/geo/earth.hpp"

namespace atmo::globe {

Result<Heightfield> Heightfield::load(const std::string& path, const std::string& variable) {
  auto opened = data::openSurfaceNetcdf(path);
  if (!opened) return opened.error();
  const data::Dataset& d = *opened.value();
  if (d.variables().empty()) return makeError(fmt::format("{}: no 2D elevation variable", path));
  const std::string name = variable.empty() ? d.variables().front().name : variable;
  auto var = d.variable(name);
  if (!var) return var.error();
  std::string units = var.value()->units;
  std::transform(units.begin(), units.end(), units.begin(),
                 [](unsigned char c) { return char(std::tolower(c)); });
  double toMetres = 1.0;
  if (units == "km" || units == "kilometers" || units == "kilometres")
    toMetres = 1000.0;
  else if (!(units == "m" || units == "meter" || units == "meters" || units == "metre" ||
             units == "metres"))
    return makeError(
        fmt::format("{}: elevation '{}' has units '{}'; expected m or km", path, name, units));
  auto field = d.readStep(name, 0);
  if (!field) return field.error();
  Heightfield h;
  h.source_ = path;
  h.lon_ = d.longitude().values;
  h.lat_ = d.latitude().values;
  h.wraps_ = d.longitude().wraps;
  h.values_ = std::move(field.value().values);
  for (float& v : h.values_) v = std::isfinite(v) ? float(double(v) * toMetres) : 0.0f;
  h.finish();
  return h;
}

Heightfield Heightfield::fromFunction(int nLon, int nLat,
                                      const std::function<double(double, double)>& metres) {
  Heightfield h;
  h.source_ = "function";
  for (int i = 0; i < nLon; ++i) h.lon_.push_back(-geo::kPi + geo::kTwoPi * (i + 0.5) / nLon);
  for (int j = 0; j < nLat; ++j) h.lat_.push_back(-0.5 * geo::kPi + geo::kPi * (j + 0.5) / nLat);
  h.wraps_ = true;
  h.values_.resize(std::size_t(nLon) * std::size_t(nLat));
  for (int j = 0; j < nLat; ++j)
    for (int i = 0; i < nLon; ++i)
      h.values_[std::size_t(i + nLon * j)] = float(metres(h.lon_[std::size_t(i)], h.lat_[std::size_t(j)]));
  h.finish();
  return h;
}

void Heightfield::finish() {
  auto uniform = [](const std::vector<double>& a) {
    const double step = (a.back() - a.front()) / double(a.size() - 1);
    for (std::size_t i = 1; i < a.size(); ++i)
      if (std::abs(a[i] - a[i - 1] - step) > 1e-6 * std::abs(step)) return false;
    return true;
  };
  uniformLon_ = uniform(lon_);
  uniformLat_ = uniform(lat_);
  cell_ = std::max((lon_.back() - lon_.front()) / double(lon_.size() - 1),
                   (lat_.back() - lat_.front()) / double(lat_.size() - 1));
  const auto [lo, hi] = std::minmax_element(values_.begin(), values_.end());
  min_ = double(*lo);
  max_ = double(*hi);
}

double Heightfield::locate(const std::vector<double>& axis, double x, bool wrap, bool uniform) {
  const std::size_t n = axis.size();
  if (wrap) {
    // Into [axis[0], axis[0] + 2π); the cell past the last sample wraps to the first.
    x = axis[0] + std::fmod(std::fmod(x - axis[0], geo::kTwoPi) + geo::kTwoPi, geo::kTwoPi);
    if (x >= axis[n - 1]) {
      const double span = axis[0] + geo::kTwoPi - axis[n - 1];
      return double(n - 1) + (x - axis[n - 1]) / span;
    }
  } else if (x < axis[0] || x > axis[n - 1]) {
    return -1.0;
  }
  if (uniform) {
    const double step = (axis[n - 1] - axis[0]) / double(n - 1);
    return std::clamp((x - axis[0]) / step, 0.0, double(n - 1));
  }
  const auto it = std::upper_bound(axis.begin(), axis.end(), x);
  const std::size_t i = std::clamp<std::size_t>(std::size_t(it - axis.begin()), 1, n - 1) - 1;
  return double(i) + (x - axis[i]) / (axis[i + 1] - axis[i]);
}

double Heightfield::sample(double longitudeRadians, double latitudeRadians) const {
  if (values_.empty()) return 0.0;
  const std::size_t nx = lon_.size(), ny = lat_.size();
  const double fx = locate(lon_, longitudeRadians, wraps_, uniformLon_);
  // Latitudes beyond the outer rows (cell-centred grids stop short of the poles) clamp.
  const double lat = std::clamp(latitudeRadians, lat_.front(), lat_.back());
  const double fy = locate(lat_, lat, false, uniformLat_);
  if (fx < 0.0 || fy < 0.0) return 0.0;
  const std::size_t i0 = std::min(std::size_t(fx), nx - 1);
  const std::size_t j0 = std::min(std::size_t(fy), ny - 1);
  const std::size_t i1 = wraps_ ? (i0 + 1) % nx : std::min(i0 + 1, nx - 1);
  const std::size_t j1 = std::min(j0 + 1, ny - 1);
  const double tx = fx - double(i0), ty = fy - double(j0);
  auto v = [&](std::size_t i, std::size_t j) { return double(values_[i + nx * j]); };
  return (1.0 - ty) * ((1.0 - tx) * v(i0, j0) + tx * v(i1, j0)) +
         ty * ((1.0 - tx) * v(i0, j1) + tx * v(i1, j1));
}

}  // namespace atmo::globe
