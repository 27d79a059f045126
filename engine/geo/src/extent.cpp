#include "atmoglobe/geo/extent.hpp"

#include <fmt/format.h>
#include <algorithm>
#include <cmath>

namespace atmo::geo {

namespace {
// Width below this counts as degenerate; a width within it of 2π counts as global. 1e-12 rad is
// 6 µm on the ground: far below any grid spacing, far above double rounding of degree inputs.
constexpr double kAngleEpsilon = 1e-12;
}  // namespace

Result<GeoExtent> GeoExtent::fromDegrees(double westDeg, double southDeg, double eastDeg,
                                         double northDeg) {
  const auto name = fmt::format("extent {},{},{},{}", westDeg, southDeg, eastDeg, northDeg);
  for (double v : {westDeg, southDeg, eastDeg, northDeg}) {
    if (!std::isfinite(v)) return makeError(name + ": every edge must be a finite number");
  }
  if (southDeg < -90.0 || northDeg > 90.0)
    return makeError(name + ": latitudes must lie within -90..90 degrees");
  if (!(southDeg < northDeg)) return makeError(name + ": south must be less than north");
  if (westDeg < -360.0 || westDeg > 720.0 || eastDeg < -360.0 || eastDeg > 720.0)
    return makeError(name + ": longitudes must lie within -360..720 degrees");
  const double spanDeg = eastDeg - westDeg;
  if (std::abs(spanDeg) > 360.0 + 1e-9)
    return makeError(name + ": east and west are more than 360 degrees apart");
  double width;
  if (std::abs(std::abs(spanDeg) - 360.0) <= 1e-9) {
    width = kTwoPi;
  } else {
    width = std::fmod(radians(spanDeg), kTwoPi);
    if (width < 0.0) width += kTwoPi;
  }
  if (width < kAngleEpsilon) return makeError(name + ": west and east are the same meridian");
  return GeoExtent(wrapLongitude(radians(westDeg)), radians(southDeg), width, radians(northDeg));
}

GeoExtent GeoExtent::global() { return GeoExtent(-kPi, -0.5 * kPi, kTwoPi, 0.5 * kPi); }

double GeoExtent::eastRadians() const {
  const double east = wrapLongitude(westRadians_ + widthRadians_);
  return east == -kPi ? kPi : east;
}

bool GeoExtent::isGlobal() const { return widthRadians_ >= kTwoPi - kAngleEpsilon; }

bool GeoExtent::crossesAntimeridian() const {
  return !isGlobal() && westRadians_ + widthRadians_ > kPi;
}

double GeoExtent::centerLongitudeRadians() const {
  return wrapLongitude(westRadians_ + 0.5 * widthRadians_);
}

double GeoExtent::longitudeOffsetRadians(double longitudeRadians) const {
  double offset = std::fmod(longitudeRadians - westRadians_, kTwoPi);
  if (offset < 0.0) offset += kTwoPi;
  if (isGlobal()) return offset;
  // Outside the extent: fold the gap in half so each side continues its nearer edge.
  if (offset > widthRadians_ + 0.5 * (kTwoPi - widthRadians_)) offset -= kTwoPi;
  return offset;
}

bool GeoExtent::contains(double longitudeRadians, double latitudeRadians) const {
  if (latitudeRadians < southRadians_ || latitudeRadians > northRadians_) return false;
  const double offset = longitudeOffsetRadians(longitudeRadians);
  return offset >= 0.0 && offset <= widthRadians_;
}

std::string GeoExtent::toString() const {
  return fmt::format("{:g},{:g},{:g},{:g}", degrees(westRadians_), degrees(southRadians_),
                     degrees(eastRadians()), degrees(northRadians_));
}

std::pair<double, double> shortestArc(const std::vector<double>& sorted, double period) {
  double gap = sorted.front() + period - sorted.back();
  std::pair<double, double> arc{sorted.front(), sorted.back()};
  for (std::size_t i = 1; i < sorted.size(); ++i)
    if (sorted[i] - sorted[i - 1] > gap) {
      gap = sorted[i] - sorted[i - 1];
      arc = {sorted[i], sorted[i - 1] + period};
    }
  return arc;
}

GeoExtent outlineBounds(const std::function<glm::dvec2(double u, double v)>& lonLatAt,
                        double margin, bool northPole, bool southPole, bool allLongitudes) {
  constexpr int kPerEdge = 256;
  std::vector<double> lons;
  double south = kPi, north = -kPi;
  const auto add = [&](double u, double v) {
    const glm::dvec2 q = lonLatAt(u, v);
    lons.push_back(std::remainder(q.x, kTwoPi));
    south = std::min(south, q.y);
    north = std::max(north, q.y);
  };
  for (int i = 0; i <= kPerEdge; ++i) {
    const double t = double(i) / kPerEdge;
    add(t, 0.0);
    add(t, 1.0);
    add(0.0, t);
    add(1.0, t);
  }
  south = southPole ? -kPi / 2.0 : std::max(south - margin, -kPi / 2.0);
  north = northPole ? kPi / 2.0 : std::min(north + margin, kPi / 2.0);
  const auto everyLongitude = [&] {
    return GeoExtent::fromDegrees(-180.0, degrees(south), 180.0, degrees(north)).value();
  };
  if (northPole || southPole || allLongitudes) return everyLongitude();
  std::sort(lons.begin(), lons.end());
  auto [west, east] = shortestArc(lons, kTwoPi);
  west -= margin;
  east += margin;
  if (east - west >= kTwoPi) return everyLongitude();
  return GeoExtent::fromDegrees(degrees(west), degrees(south), degrees(east), degrees(north))
      .value();
}

glm::dvec3 VolumeMapping::normalizedCoordinates(const glm::dvec3& positionMeters,
                                                double exaggeration) const {
  const Cartographic c = toCartographic(positionMeters, exaggeration);
  return {extent.longitudeOffsetRadians(c.longitudeRadians) / extent.widthRadians(),
          (c.latitudeRadians - extent.southRadians()) / extent.heightRadians(),
          (c.heightMeters - bottomMeters) / (topMeters - bottomMeters)};
}

glm::dvec3 VolumeMapping::positionMeters(const glm::dvec3& uvs, double exaggeration) const {
  const Cartographic c{extent.westRadians() + uvs.x * extent.widthRadians(),
                       extent.southRadians() + uvs.y * extent.heightRadians(),
                       bottomMeters + uvs.z * (topMeters - bottomMeters)};
  return toCartesian(c, exaggeration);
}

}  // namespace atmo::geo
