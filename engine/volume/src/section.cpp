#include "atmoglobe/volume/section.hpp"

#include <fmt/format.h>
#include <algorithm>
#include <cmath>
#include <glm/geometric.hpp>

#include "atmoglobe/core/parse.hpp"
#include "atmoglobe/geo/earth.hpp"

namespace atmo::volume {

namespace {

using glm::dvec3;

// The point a fraction @p f of the way from unit @p a to unit @p b (angle @p angle) along the
// great circle: the spherical interpolation, in the form without 1/sin for tiny angles.
dvec3 slerp(const dvec3& a, const dvec3& b, double angle, double f) {
  if (angle < 1e-9) return glm::normalize(a + f * (b - a));
  const double s = std::sin(angle);
  return (std::sin((1.0 - f) * angle) / s) * a + (std::sin(f * angle) / s) * b;
}

SectionPoint pointOf(const dvec3& u) {
  return {std::atan2(u.y, u.x), std::atan2(u.z, std::hypot(u.x, u.y))};
}

// Cells crossed per metre of path at @p u going along unit tangent @p tangent (ground metres).
double crossingsPerMeter(const dvec3& geographic, const dvec3& geographicTangent,
                         const VolumePlacement& p) {
  if (p.lattice) {  // a lattice's cells along its own axes, at the map scale there
    const SectionPoint g = pointOf(geographic);
    const geo::LocalFrame f = geo::localFrame(g.longitudeRadians, g.latitudeRadians);
    const glm::dvec2 t(glm::dot(geographicTangent, f.east), glm::dot(geographicTangent, f.north));
    const GroundAxes a =
        groundAxes(p, g.longitudeRadians, g.latitudeRadians, geo::kEarthRadiusMeters, 1e-6);
    const glm::dvec2 cell = a.metresPerUnit / glm::dvec2(double(p.nx - 1), double(p.ny - 1));
    return std::abs(glm::dot(t, a.u)) / cell.x + std::abs(glm::dot(t, a.v)) / cell.y;
  }
  // In the grid's axes, where its cells are lon/lat cells (a rotated pole's turn).
  const dvec3 u = p.rotation.gridOf(geographic), tangent = p.rotation.gridOf(geographicTangent);
  const SectionPoint g = pointOf(u);
  const geo::LocalFrame f = geo::localFrame(g.longitudeRadians, g.latitudeRadians);
  const double e = std::abs(glm::dot(tangent, f.east)), n = std::abs(glm::dot(tangent, f.north));
  const double cellsX = double(p.wraps() ? p.nx : p.nx - 1), cellsY = double(p.ny - 1);
  const double qx = std::clamp(
      p.extent.longitudeOffsetRadians(g.longitudeRadians) / p.extent.widthRadians(), 0.0, 1.0);
  const double qy = std::clamp(
      (g.latitudeRadians - p.extent.southRadians()) / p.extent.heightRadians(), 0.0, 1.0);
  const double cx = p.axes[0].empty() ? 1.0 / cellsX : p.axes[0].cellSize(qx);
  const double cy = p.axes[1].empty() ? 1.0 / cellsY : p.axes[1].cellSize(qy);
  const double R = geo::kEarthRadiusMeters;
  // The width of a cell shrinks towards the poles; a floor keeps a pole crossing finite.
  const double dx = cx * p.extent.widthRadians() * R * std::max(std::cos(g.latitudeRadians), 1e-6);
  const double dy = cy * p.extent.heightRadians() * R;
  return e / dx + n / dy;
}

}  // namespace

Result<std::vector<SectionPoint>> parseSectionPoints(const std::string& option,
                                                     const std::string& text) {
  const std::string expected = fmt::format(
      "expected 2 to {} points LON,LAT (degrees) separated by ';'", kMaxSectionPoints);
  const auto parts = splitList(text, ';');
  if (parts.size() < 2 || parts.size() > kMaxSectionPoints)
    return makeUsageError(fmt::format("{} '{}': {}", option, text, expected));
  std::vector<SectionPoint> out;
  for (const auto& part : parts) {
    auto v = parseNumberList(option, part, 2, expected);
    if (!v) return makeUsageError(fmt::format("{} '{}': point '{}': {}", option, text, part, expected));
    const double lon = (*v)[0], lat = (*v)[1];
    if (std::abs(lon) > 360.0)
      return makeUsageError(
          fmt::format("{} '{}': longitude {} beyond ±360 degrees", option, text, lon));
    if (std::abs(lat) > 90.0)
      return makeUsageError(
          fmt::format("{} '{}': latitude {} outside −90..90 degrees", option, text, lat));
    out.push_back({geo::wrapLongitude(geo::radians(lon)), geo::radians(lat)});
  }
  for (std::size_t i = 0; i + 1 < out.size(); ++i) {
    const double angle = centralAngle(out[i], out[i + 1]);
    if (angle * geo::kEarthRadiusMeters < 1.0)
      return makeUsageError(fmt::format("{} '{}': points {} and {} are the same place; expected "
                                        "a path between distinct points",
                                        option, text, i + 1, i + 2));
    if (angle > geo::kPi - 1e-6)
      return makeUsageError(fmt::format("{} '{}': points {} and {} are antipodal (no one great "
                                        "circle joins them); expected a point between them",
                                        option, text, i + 1, i + 2));
  }
  return out;
}

std::string formatSectionPoints(const std::vector<SectionPoint>& points, int decimals) {
  std::string out;
  for (const auto& p : points) {
    if (!out.empty()) out += ';';
    const double lon = geo::degrees(p.longitudeRadians), lat = geo::degrees(p.latitudeRadians);
    out += decimals < 0 ? fmt::format("{:.17g},{:.17g}", lon, lat)
                        : fmt::format("{:.{}f},{:.{}f}", lon, decimals, lat, decimals);
  }
  return out;
}

dvec3 unitVector(const SectionPoint& p) {
  return geo::surfaceNormal(p.longitudeRadians, p.latitudeRadians);
}

double centralAngle(const SectionPoint& a, const SectionPoint& b) {
  const dvec3 ua = unitVector(a), ub = unitVector(b);
  return std::atan2(glm::length(glm::cross(ua, ub)), glm::dot(ua, ub));
}

double pathLengthMeters(const std::vector<SectionPoint>& points) {
  double angle = 0.0;
  for (std::size_t i = 0; i + 1 < points.size(); ++i) angle += centralAngle(points[i], points[i + 1]);
  return angle * geo::kEarthRadiusMeters;
}

PathSample pointAlong(const std::vector<SectionPoint>& points, double distanceMeters) {
  const double R = geo::kEarthRadiusMeters;
  double start = 0.0;
  for (std::size_t i = 0; i + 1 < points.size(); ++i) {
    const double angle = centralAngle(points[i], points[i + 1]);
    const bool last = i + 2 == points.size();
    if (distanceMeters <= start + angle * R || last) {
      const double f = std::clamp((distanceMeters - start) / (angle * R), 0.0, 1.0);
      const SectionPoint g =
          pointOf(slerp(unitVector(points[i]), unitVector(points[i + 1]), angle, f));
      return {g.longitudeRadians, g.latitudeRadians, start + f * angle * R};
    }
    start += angle * R;
  }
  return {points.front().longitudeRadians, points.front().latitudeRadians, 0.0};
}

Result<std::vector<PathSample>> samplePath(const std::vector<SectionPoint>& points,
                                           const VolumePlacement& placement) {
  const double R = geo::kEarthRadiusMeters;
  std::vector<PathSample> out;
  double start = 0.0;
  for (std::size_t i = 0; i + 1 < points.size(); ++i) {
    const dvec3 a = unitVector(points[i]), b = unitVector(points[i + 1]);
    const double angle = centralAngle(points[i], points[i + 1]);
    const dvec3 axis = glm::normalize(glm::cross(a, b));  // the segment's plane normal
    const auto emit = [&](double f) {
      const SectionPoint g = pointOf(slerp(a, b, angle, f));
      out.push_back({g.longitudeRadians, g.latitudeRadians, start + f * angle * R});
    };
    if (i == 0) emit(0.0);
    // March along the arc: each step the local crossing distance, so every cell gets a sample.
    double f = 0.0;
    while (true) {
      const dvec3 u = slerp(a, b, angle, f);
      const dvec3 tangent = glm::normalize(glm::cross(axis, u));
      const double step = 1.0 / crossingsPerMeter(u, tangent, placement);
      f += step / (angle * R);
      if (f >= 1.0 - 1e-9) break;
      emit(f);
      if (out.size() >= kMaxSectionSamples)
        return makeUsageError(fmt::format(
            "section path: {:.0f} km needs more than {} samples at the grid's spacing; expected "
            "a shorter path",
            pathLengthMeters(points) / 1000.0, kMaxSectionSamples));
    }
    emit(1.0);
    start += angle * R;
  }
  return out;
}

bool pathTouchesExtent(const std::vector<PathSample>& samples, const VolumePlacement& placement) {
  return std::any_of(samples.begin(), samples.end(), [&](const PathSample& s) {
    return onGrid(placement, placement.rotation.gridOf(
                                 geo::Cartographic{s.longitudeRadians, s.latitudeRadians, 0.0}));
  });
}

CurtainMesh buildCurtainMesh(const std::vector<SectionPoint>& points,
                             const VolumePlacement& placement, double exaggeration) {
  CurtainMesh m;
  m.exaggeration = exaggeration;
  const double R = geo::kEarthRadiusMeters;
  const double rBottom = R + placement.bottomMeters * exaggeration;
  const double rTop = R + placement.topMeters * exaggeration;
  if (points.size() < 2) return m;
  m.originMeters = unitVector(points.front()) * R;
  for (std::size_t i = 0; i + 1 < points.size(); ++i) {
    const dvec3 a = unitVector(points[i]), b = unitVector(points[i + 1]);
    const double angle = centralAngle(points[i], points[i + 1]);
    const int columns = std::max(1, int(std::ceil(angle / kCurtainColumnRadians)));
    const double half = 0.5 * angle / double(columns);
    // The top edge's chords touch the top shell at their middles: pushed out by 1 / cos.
    const double top = rTop / std::cos(half);
    auto vertex = [&](int c, double r) {
      const dvec3 u = slerp(a, b, angle, double(c) / double(columns));
      return glm::vec3(u * r - m.originMeters);
    };
    for (int c = 0; c < columns; ++c) {
      const glm::vec3 b0 = vertex(c, rBottom), t0 = vertex(c, top);
      const glm::vec3 b1 = vertex(c + 1, rBottom), t1 = vertex(c + 1, top);
      m.positions.insert(m.positions.end(), {b0, t0, b1, b1, t0, t1});
    }
  }
  return m;
}

}  // namespace atmo::volume
