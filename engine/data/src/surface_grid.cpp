#include "atmoglobe/data/surface_grid.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

namespace atmo::data {

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kDegrees = 180.0 / std::numbers::pi;

// The fractional index of @p d degrees past the first node (0 ≤ d ≤ span) on nodes @p n.
double indexWithin(const std::vector<double>& n, double d) {
  const double c = n.front() + d;
  const auto it = std::upper_bound(n.begin(), n.end(), c);
  if (it == n.begin()) return 0.0;
  if (it == n.end()) return double(n.size() - 1);
  const auto i = std::size_t(it - n.begin()) - 1;
  return double(i) + (c - n[i]) / (n[i + 1] - n[i]);
}

// The fractional index of @p d degrees past the first node on a non-wrapping axis, half a cell
// beyond either end at most (NaN beyond that).
double indexOpen(const std::vector<double>& n, double d) {
  if (n.size() < 2) return std::abs(d) <= 0.5 ? 0.0 : kNaN;  // (one node: no cell size)
  const double span = n.back() - n.front();
  const double first = n[1] - n[0], last = n[n.size() - 1] - n[n.size() - 2];
  double fi;
  if (d < 0.0)
    fi = d / first;
  else if (d > span)
    fi = double(n.size() - 1) + (d - span) / last;
  else
    fi = indexWithin(n, d);
  return fi >= -0.5 && fi <= double(n.size()) - 0.5 ? fi : kNaN;
}

}  // namespace

SurfaceGrid SurfaceGrid::of(const Dataset& d) {
  SurfaceGrid g;
  for (double v : d.longitude().values) g.lonDeg.push_back(v * kDegrees);
  for (double v : d.latitude().values) g.latDeg.push_back(v * kDegrees);
  g.wraps = d.longitude().wraps;
  g.rotation = d.gridRotation();
  return g;
}

double surfaceLonIndex(const SurfaceGrid& g, double lonDeg) {
  if (g.lonDeg.empty() || !std::isfinite(lonDeg)) return kNaN;
  double d = std::fmod(lonDeg - g.lonDeg.front(), 360.0);
  if (d < 0.0) d += 360.0;
  if (g.wraps) {
    const double span = g.lonDeg.back() - g.lonDeg.front();
    if (d <= span) return indexWithin(g.lonDeg, d);
    // The last cell, from the last node round to the first.
    return double(g.nx() - 1) + (d - span) / (360.0 - span);
  }
  // Past the east end by (d − span), or short of the west end by (360 − d): the nearer.
  const double span = g.lonDeg.back() - g.lonDeg.front();
  if (d > span && (d - span) > (360.0 - d)) d -= 360.0;
  return indexOpen(g.lonDeg, d);
}

double surfaceLatIndex(const SurfaceGrid& g, double latDeg) {
  if (g.latDeg.empty() || !std::isfinite(latDeg)) return kNaN;
  return indexOpen(g.latDeg, latDeg - g.latDeg.front());
}

double sampleSurface(const SurfaceGrid& g, std::span<const float> values, double geoLonDeg,
                     double geoLatDeg) {
  double lonDeg = geoLonDeg, latDeg = geoLatDeg;
  if (!g.rotation.isIdentity()) {  // into the grid's own longitude and latitude
    const geo::Cartographic at = g.rotation.gridOf(geo::Cartographic::fromDegrees(lonDeg, latDeg));
    lonDeg = geo::degrees(at.longitudeRadians);
    latDeg = geo::degrees(at.latitudeRadians);
  }
  const double fi = surfaceLonIndex(g, lonDeg), fj = surfaceLatIndex(g, latDeg);
  if (std::isnan(fi) || std::isnan(fj) || values.size() < g.nx() * g.ny()) return kNaN;
  const auto nx = std::ptrdiff_t(g.nx()), ny = std::ptrdiff_t(g.ny());
  const double x0 = std::floor(fi), y0 = std::floor(fj);
  const double fx = fi - x0, fy = fj - y0;
  double sum = 0.0, weight = 0.0;
  for (int dy = 0; dy < 2; ++dy)
    for (int dx = 0; dx < 2; ++dx) {
      auto x = std::ptrdiff_t(x0) + dx, y = std::ptrdiff_t(y0) + dy;
      x = g.wraps ? ((x % nx) + nx) % nx : std::clamp<std::ptrdiff_t>(x, 0, nx - 1);
      y = std::clamp<std::ptrdiff_t>(y, 0, ny - 1);
      const double w = (dx ? fx : 1.0 - fx) * (dy ? fy : 1.0 - fy);
      const float v = values[std::size_t(x + nx * y)];
      if (w > 0.0 && std::isfinite(v)) {
        sum += w * double(v);
        weight += w;
      }
    }
  return weight >= 0.5 ? sum / weight : kNaN;
}

std::vector<float> surfaceAxisTable(const std::vector<double>& n, bool wraps) {
  std::vector<float> table(kSurfaceTableSize, 0.0f);
  if (n.size() < 2) return table;
  const double span = wraps ? 360.0 : n.back() - n.front();
  const double cells = wraps ? double(n.size()) : double(n.size() - 1);
  const double last = n.back() - n.front();
  for (int i = 0; i < kSurfaceTableSize; ++i) {
    const double d = span * double(i) / double(kSurfaceTableSize - 1);
    const double fi = d <= last ? indexWithin(n, d)
                                : double(n.size() - 1) + (d - last) / (span - last);
    table[std::size_t(i)] = float(fi / cells);
  }
  return table;
}

}  // namespace atmo::data
