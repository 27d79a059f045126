#include "atmoglobe/volume/bounding_mesh.hpp"

#include <algorithm>
#include <cassert>
#include <cmath>
#include <glm/geometric.hpp>

#include "atmoglobe/geo/earth.hpp"

namespace atmo::volume {

namespace {
// Segments are as long as keeps the chord's sagitta R·θ²/8 under a quarter of a voxel's
// (exaggerated) height, and no longer than 2°: the mesh is then a tight hull, so few samples
// fall outside the volume.
double segmentRadians(const VolumePlacement& p, double exaggeration) {
  const double voxelHeight =
      (p.topMeters - p.bottomMeters) / double(std::max<std::size_t>(p.nz - 1, 1)) * exaggeration;
  const double theta = std::sqrt(8.0 * 0.25 * voxelHeight / geo::kEarthRadiusMeters);
  return std::min(theta, 2.0 * geo::kPi / 180.0);
}
// The mesh's triangles over its vertices (double until the end), each facing outward.
struct Faces {
  const std::vector<glm::dvec3>& points;
  std::vector<std::uint32_t>& indices;

  // Adds a triangle facing @p outward, dropping degenerate ones (collapsed pole rows).
  void triangle(std::uint32_t a, std::uint32_t b, std::uint32_t c, const glm::dvec3& outward) {
    const glm::dvec3 n = glm::cross(points[b] - points[a], points[c] - points[a]);
    // Degenerate (a collapsed pole row): area negligible against the longest edge squared.
    // A test against the product of two edges would keep a triangle with one ~0 edge.
    const double longest =
        std::max({glm::length(points[b] - points[a]), glm::length(points[c] - points[b]),
                  glm::length(points[a] - points[c])});
    if (glm::length(n) <= 1e-9 * longest * longest) return;
    if (glm::dot(n, outward) < 0.0) std::swap(b, c);
    indices.insert(indices.end(), {a, b, c});
  }
  void quad(std::uint32_t a, std::uint32_t b, std::uint32_t c, std::uint32_t d,
            const glm::dvec3& outward) {
    triangle(a, b, c, outward);
    triangle(a, c, d, outward);
  }
};

}  // namespace

geo::Camera inGridAxes(const geo::Camera& camera, const VolumePlacement& placement) {
  const geo::GridRotation& r = placement.rotation;
  if (r.isIdentity()) return camera;
  return geo::Camera::fromPose(r.gridOf(camera.positionMeters()), r.gridOf(camera.forward()),
                               r.gridOf(camera.up()), camera.widthPx(), camera.heightPx(),
                               camera.verticalFovRadians());
}

// Longer than a screen (94 lines) on purpose: the segment counts, the shells' radii, the
// equatorward edge rows and the faces all read the same few lambdas over one vertex grid, and
// the hull is only right when they agree; split, each part would take the whole grid again.
BoundingMesh BoundingMesh::build(const VolumePlacement& p, double exaggeration) {
  assert(exaggeration > 0.0);
  BoundingMesh m;
  m.exaggeration = exaggeration;
  const geo::GeoExtent& e = p.extent;
  const bool global = e.isGlobal();
  const bool southPole = e.southRadians() <= -0.5 * geo::kPi + 1e-12;
  const bool northPole = e.northRadians() >= 0.5 * geo::kPi - 1e-12;
  const double segment = segmentRadians(p, exaggeration);
  // Never finer than one segment per data cell, nor more than 1024 along an axis.
  m.lonSegments = std::clamp<std::size_t>(std::size_t(std::ceil(e.widthRadians() / segment)), 1,
                                          std::clamp<std::size_t>(p.nx - 1, 1, 1024));
  m.latSegments = std::clamp<std::size_t>(std::size_t(std::ceil(e.heightRadians() / segment)), 1,
                                          std::clamp<std::size_t>(p.ny - 1, 1, 1024));
  // A global mesh needs enough segments around to stay convex-ish per cell: at least 8.
  if (global) m.lonSegments = std::max<std::size_t>(m.lonSegments, 8);
  const std::size_t nl = m.lonSegments, nb = m.latSegments;
  const double dLon = e.widthRadians() / double(nl), dLat = e.heightRadians() / double(nb);
  // Angular radius of a shell cell's circumscribed circle, bounded by its half-diagonal.
  const double theta = 0.5 * std::hypot(dLon, dLat);
  const double rBottom = geo::kEarthRadiusMeters + p.bottomMeters * exaggeration;
  const double rTop = (geo::kEarthRadiusMeters + p.topMeters * exaggeration) / std::cos(theta);

  m.originMeters =
      rBottom * geo::surfaceNormal(e.centerLongitudeRadians(), e.centerLatitudeRadians());
  auto lonAt = [&](std::size_t i) { return e.westRadians() + dLon * double(i); };
  // A wall along a parallel is flat between its vertices: the chord of the parallel's circle,
  // which runs poleward of it by up to (dLon/2)²/2·sin2φ. Where poleward is into the data (the
  // south wall north of the equator, the north wall south of it) the edge row is moved
  // equatorward so that the chord's middle touches the parallel: tan φ' = tan φ·cos(dLon/2).
  // Without it the hull cut a sliver off the data along that wall (325 m on the ground at
  // 23.7°N with 2° segments), which both methods lost (their rays start at the hull).
  const double halfCos = std::cos(0.5 * dLon);
  auto equatorward = [&](double lat) { return std::atan(std::tan(lat) * halfCos); };
  auto latAt = [&](std::size_t j) {
    if (j == 0 && !southPole && e.southRadians() > 0.0) return equatorward(e.southRadians());
    if (j == nb && !northPole && e.northRadians() < 0.0) return equatorward(e.northRadians());
    return e.southRadians() + dLat * double(j);
  };
  std::vector<glm::dvec3> points;  // double until the end
  auto vertex = [&](std::size_t i, std::size_t j, double radius) {
    points.push_back(radius * geo::surfaceNormal(lonAt(i), latAt(j)));
    return std::uint32_t(points.size() - 1);
  };
  // Grid of vertices per shell: (nl + 1) × (nb + 1).
  std::vector<std::uint32_t> top, bottom;
  for (std::size_t j = 0; j <= nb; ++j)
    for (std::size_t i = 0; i <= nl; ++i) {
      top.push_back(vertex(i, j, rTop));
      bottom.push_back(vertex(i, j, rBottom));
    }
  auto idx = [&](const std::vector<std::uint32_t>& g, std::size_t i, std::size_t j) {
    return g[i + (nl + 1) * j];
  };

  Faces faces{points, m.indices};
  auto quad = [&](std::uint32_t a, std::uint32_t b, std::uint32_t c, std::uint32_t d,
                  const glm::dvec3& outward) { faces.quad(a, b, c, d, outward); };
  auto centre = [&](std::uint32_t a, std::uint32_t c) { return 0.5 * (points[a] + points[c]); };

  for (std::size_t j = 0; j < nb; ++j)
    for (std::size_t i = 0; i < nl; ++i) {
      const auto t0 = idx(top, i, j), t1 = idx(top, i + 1, j), t2 = idx(top, i + 1, j + 1),
                 t3 = idx(top, i, j + 1);
      quad(t0, t1, t2, t3, glm::normalize(centre(t0, t2)));
      const auto b0 = idx(bottom, i, j), b1 = idx(bottom, i + 1, j), b2 = idx(bottom, i + 1, j + 1),
                 b3 = idx(bottom, i, j + 1);
      quad(b0, b1, b2, b3, -glm::normalize(centre(b0, b2)));
    }
  if (!global) {
    const geo::LocalFrame west = geo::localFrame(lonAt(0), 0.0);
    const geo::LocalFrame east = geo::localFrame(lonAt(nl), 0.0);
    for (std::size_t j = 0; j < nb; ++j) {
      quad(idx(bottom, 0, j), idx(bottom, 0, j + 1), idx(top, 0, j + 1), idx(top, 0, j),
           -west.east);
      quad(idx(bottom, nl, j), idx(bottom, nl, j + 1), idx(top, nl, j + 1), idx(top, nl, j),
           east.east);
    }
  }
  for (std::size_t i = 0; i < nl; ++i) {
    if (!southPole) {
      const geo::LocalFrame f = geo::localFrame(lonAt(i) + 0.5 * dLon, latAt(0));
      quad(idx(bottom, i, 0), idx(bottom, i + 1, 0), idx(top, i + 1, 0), idx(top, i, 0), -f.north);
    }
    if (!northPole) {
      const geo::LocalFrame f = geo::localFrame(lonAt(i) + 0.5 * dLon, latAt(nb));
      quad(idx(bottom, i, nb), idx(bottom, i + 1, nb), idx(top, i + 1, nb), idx(top, i, nb),
           f.north);
    }
  }
  m.positions.reserve(points.size());
  for (const auto& q : points) m.positions.push_back(glm::vec3(q - m.originMeters));
  return m;
}

VolumePlacement subPlacement(const VolumePlacement& p, const IndexBox& box) {
  assert(!box.empty() && box.x1 < p.nx && box.y1 < p.ny && box.z1 < p.nz);
  auto position = [&](int a, std::size_t i, std::size_t n) { return gridPosition(p, a, i, n); };
  const geo::GeoExtent& e = p.extent;
  VolumePlacement s;
  const double span = p.topMeters - p.bottomMeters;
  s.bottomMeters = p.bottomMeters + position(2, box.z0, p.nz) * span;
  s.topMeters = p.bottomMeters + position(2, box.z1, p.nz) * span;
  const double south = e.southRadians() + position(1, box.y0, p.ny) * e.heightRadians();
  const double north = e.southRadians() + position(1, box.y1, p.ny) * e.heightRadians();
  double west = e.westRadians(), east = e.westRadians() + e.widthRadians();
  s.nx = p.nx;
  if (!e.isGlobal()) {
    west = e.westRadians() + position(0, box.x0, p.nx) * e.widthRadians();
    east = e.westRadians() + position(0, box.x1, p.nx) * e.widthRadians();
    s.nx = box.x1 - box.x0 + 1;
  }
  s.ny = box.y1 - box.y0 + 1;
  s.nz = box.z1 - box.z0 + 1;
  s.extent = geo::GeoExtent::fromDegrees(geo::degrees(west), geo::degrees(south),
                                         geo::degrees(east), geo::degrees(north))
                 .value();
  return s;
}

}  // namespace atmo::volume
