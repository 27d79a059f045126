#include "atmoglobe/globe/heightfield.hpp"

#include <fmt/format.h>
#include <algorithm>
#include <memory>
#include <cmath>
#include <limits>
#include <tuple>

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
  // The terrain is looked up at geographic longitude and latitude.
  if (d.lattice())
    return makeError(fmt::format("{}: elevation '{}' lies on a map projection's lattice ({}); "
                                 "expected a geographic longitude/latitude grid",
                                 path, name, d.lattice()->projection.name()));
  if (!d.gridRotation().isIdentity())
    return makeError(fmt::format("{}: elevation '{}' lies on a grid about a rotated pole ({}); "
                                 "expected a geographic longitude/latitude grid",
                                 path, name, d.gridRotation().describe()));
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

Result<Heightfield> Heightfield::readDem(const io::Raster& raster, const io::LonLatBox& b, int w,
                                         int h) {
  auto read = raster.readValues(1, b, w, h);
  if (!read) return read.error();
  Heightfield f;
  f.source_ = raster.path().string();
  for (int i = 0; i < w; ++i)
    f.lon_.push_back(geo::radians(b.west + (b.east - b.west) * (i + 0.5) / w));
  for (int j = 0; j < h; ++j)
    f.lat_.push_back(geo::radians(b.south + (b.north - b.south) * (j + 0.5) / h));
  f.wraps_ = b.east - b.west >= 359.999;
  f.values_.resize(std::size_t(w) * std::size_t(h));
  const std::vector<float>& v = read.value();
  for (int j = 0; j < h; ++j)  // the raster's rows run north to south; ours south to north
    for (int i = 0; i < w; ++i) {
      float x = v[std::size_t(i) + std::size_t(w) * std::size_t(h - 1 - j)];
      // No height on Earth lies outside these: a fill value the file does not declare as its
      // nodata (etopo5's -1e34 against a declared -1e34 rounded otherwise) is missing.
      if (!(x >= kLowestMeters && x <= kHighestMeters)) x = std::numeric_limits<float>::quiet_NaN();
      f.values_[std::size_t(i) + std::size_t(w) * std::size_t(j)] = x;
    }
  return f;
}

Result<Heightfield> Heightfield::fromRaster(std::shared_ptr<const io::Raster> raster,
                                            Heightfield outside, std::size_t maxSamples) {
  const io::LonLatBox& b = raster->bounds();
  // The DEM's pixels, or fewer by one factor on both axes where they pass the budget.
  const double factor = std::max(1.0, std::sqrt(double(raster->width()) * double(raster->height()) /
                                                double(std::max<std::size_t>(maxSamples, 4))));
  const int w = std::max(2, int(std::floor(raster->width() / factor)));
  const int h = std::max(2, int(std::floor(raster->height() / factor)));
  auto read = readDem(*raster, b, w, h);
  if (!read) return read.error();
  Heightfield f = std::move(read.value());
  if (std::none_of(f.values_.begin(), f.values_.end(), [](float v) { return std::isfinite(v); }))
    return makeError(fmt::format("{}: no elevation in band 1 (every value is its nodata or "
                                 "outside {}..{} m)",
                                 f.source_, kLowestMeters, kHighestMeters));
  f.outside_ = std::make_shared<const Heightfield>(std::move(outside));
  // Tiles finer than the copy read the DEM again where it is finer still.
  if (factor > 1.0) f.raster_ = std::move(raster);
  f.finish();
  return f;
}

std::shared_ptr<const Heightfield> Heightfield::detail(double west, double south, double east,
                                                       double north, double spacing) const {
  if (!raster_ || spacing >= cell_) return nullptr;
  const io::LonLatBox& r = raster_->bounds();
  double w = geo::degrees(west), e = geo::degrees(east);
  double s = geo::degrees(south), n = geo::degrees(north);
  if (n <= r.south || s >= r.north) return nullptr;
  bool overlaps = false;
  for (double shift : {-360.0, 0.0, 360.0}) overlaps = overlaps || (w < r.east + shift && e > r.west + shift);
  if (!overlaps) return nullptr;
  int nx = std::clamp(int(std::ceil((east - west) / spacing)), 2, 1024);
  int ny = std::clamp(int(std::ceil((north - south) / spacing)), 2, 1024);
  // At the file's own pixels or finer: its pixels themselves, the box widened to their edges,
  // so the samples are the file's values (not resampled across a shifted grid).
  const double pl = raster_->pixelLon(), pa = raster_->pixelLat();
  if (geo::degrees(spacing) <= std::max(pl, pa)) {
    w = r.west + std::floor((w - r.west) / pl) * pl;
    e = r.west + std::ceil((e - r.west) / pl) * pl;
    n = r.north - std::floor((r.north - n) / pa) * pa;
    s = r.north - std::ceil((r.north - s) / pa) * pa;
    nx = std::clamp(int(std::lround((e - w) / pl)), 2, 1024);
    ny = std::clamp(int(std::lround((n - s) / pa)), 2, 1024);
  }
  auto read = readDem(*raster_, {w, s, e, n}, nx, ny);
  if (!read) return nullptr;  // a read that fails draws the copy in memory
  auto f = std::make_shared<Heightfield>(std::move(read.value()));
  f->finish();
  return f;
}

double Heightfield::sampleCovered(double lon, double lat) const {
  if (values_.empty()) return std::numeric_limits<double>::quiet_NaN();
  return sampleOwn(lon, lat);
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
  min_ = std::numeric_limits<double>::infinity();
  max_ = -min_;
  for (float v : values_)
    if (std::isfinite(v)) {
      min_ = std::min(min_, double(v));
      max_ = std::max(max_, double(v));
    }
  if (outside_ && !outside_->empty()) {
    min_ = std::min(min_, outside_->minMeters());
    max_ = std::max(max_, outside_->maxMeters());
  }
}

double Heightfield::sampleOwn(double lon, double lat) const {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const std::size_t nx = lon_.size(), ny = lat_.size();
  const double dx = (lon_.back() - lon_.front()) / double(nx - 1);
  const double dy = (lat_.back() - lat_.front()) / double(ny - 1);
  double fx;
  if (wraps_) {
    fx = locate(lon_, lon, true, uniformLon_);
  } else {
    // Into the turn that holds the DEM's west edge; half a pixel beyond the edge nodes.
    const double west = lon_.front() - 0.5 * dx;
    lon = west + std::fmod(std::fmod(lon - west, geo::kTwoPi) + geo::kTwoPi, geo::kTwoPi);
    if (lon > lon_.back() + 0.5 * dx) return nan;
    fx = std::clamp((lon - lon_.front()) / dx, 0.0, double(nx - 1));
  }
  if (lat < lat_.front() - 0.5 * dy || lat > lat_.back() + 0.5 * dy) return nan;
  const double fy = std::clamp((lat - lat_.front()) / dy, 0.0, double(ny - 1));
  const std::size_t i0 = std::min(std::size_t(fx), nx - 1), j0 = std::min(std::size_t(fy), ny - 1);
  const std::size_t i1 = wraps_ ? (i0 + 1) % nx : std::min(i0 + 1, nx - 1);
  const std::size_t j1 = std::min(j0 + 1, ny - 1);
  const double tx = fx - double(i0), ty = fy - double(j0);
  // Bilinear over the valid nodes: a void's edge ends half-way to its first missing node.
  double sum = 0.0, weight = 0.0;
  for (const auto& [i, j, wgt] : {std::tuple{i0, j0, (1 - tx) * (1 - ty)},
                                  std::tuple{i1, j0, tx * (1 - ty)},
                                  std::tuple{i0, j1, (1 - tx) * ty}, std::tuple{i1, j1, tx * ty}}) {
    const float v = values_[i + nx * j];
    if (!std::isfinite(v)) continue;
    sum += wgt * double(v);
    weight += wgt;
  }
  return weight >= 0.5 ? sum / weight : nan;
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
  if (outside_) {
    const double own = sampleOwn(longitudeRadians, latitudeRadians);
    return std::isfinite(own) ? own : outside_->sample(longitudeRadians, latitudeRadians);
  }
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
