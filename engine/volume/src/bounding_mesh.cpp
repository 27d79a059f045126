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

glm::dvec2 gridAxesCoordinates(const VolumePlacement& p, double lon, double lat) {
  if (p.lattice) return p.lattice->coordinatesOf(lon, lat);
  return {p.extent.longitudeOffsetRadians(lon) / p.extent.widthRadians(),
          (lat - p.extent.southRadians()) / p.extent.heightRadians()};
}

glm::dvec2 gridCoordinates(const VolumePlacement& p, double lon, double lat) {
  const geo::Cartographic g = p.rotation.gridOf(geo::Cartographic{lon, lat, 0.0});
  return gridAxesCoordinates(p, g.longitudeRadians, g.latitudeRadians);
}

GroundAxes groundAxes(const VolumePlacement& p, double lon, double lat, double rho,
                      double cosFloor) {
  GroundAxes a;
  if (const auto& l = p.lattice) {
    a.u = l->xDirection(lon);
    a.v = l->yDirection(lon);
    const double scale = l->planePerMetre(lat, rho);
    a.metresPerUnit = glm::dvec2((l->x1 - l->x0) / scale, (l->y1 - l->y0) / scale);
    return a;
  }
  a.metresPerUnit = glm::dvec2(p.extent.widthRadians() * rho * std::max(std::cos(lat), cosFloor),
                               p.extent.heightRadians() * rho);
  return a;
}

geo::Cartographic gridAxesAt(const VolumePlacement& p, double u, double v, double h) {
  if (p.lattice) return p.lattice->at(u, v, h);
  const geo::GeoExtent& e = p.extent;
  return geo::Cartographic{e.westRadians() + u * e.widthRadians(),
                           e.southRadians() + v * e.heightRadians(), h};
}

geo::Cartographic geographicAt(const VolumePlacement& p, double u, double v, double h) {
  return p.rotation.earthOf(gridAxesAt(p, u, v, h));
}

bool onGrid(const VolumePlacement& p, const geo::Cartographic& c) {
  if (!p.lattice) return p.extent.contains(c.longitudeRadians, c.latitudeRadians);
  const glm::dvec2 uv = gridAxesCoordinates(p, c.longitudeRadians, c.latitudeRadians);
  return uv.x >= 0.0 && uv.x <= 1.0 && uv.y >= 0.0 && uv.y <= 1.0;
}

geo::Camera inGridAxes(const geo::Camera& camera, const VolumePlacement& placement) {
  const geo::GridRotation& r = placement.rotation;
  if (r.isIdentity()) return camera;
  return geo::Camera::fromPose(r.gridOf(camera.positionMeters()), r.gridOf(camera.forward()),
                               r.gridOf(camera.up()), camera.widthPx(), camera.heightPx(),
                               camera.verticalFovRadians());
}

namespace {
// The hull of a grid on a cone's lattice: the top and bottom shells over a grid of the
// lattice's (u, v), the walls along its four edges. The lattice's lines are straight on the
// plane, curved on the globe: between two vertices a wall's chord strays from its line by at
// most a segment's sagitta on the sphere (L²/8R), so the outline is widened by that, and by
// half a cell at least (the march cuts at the lattice's own edges: insideWalls).
BoundingMesh latticeMesh(const VolumePlacement& p, double exaggeration) {
  const geo::Lattice& l = *p.lattice;
  BoundingMesh m;
  m.exaggeration = exaggeration;
  const double R = geo::kEarthRadiusMeters;
  const double finest = l.planePerMetreRange(R).first;  // the least plane metres per metre
  const double planeSegment = segmentRadians(p, exaggeration) * R * finest;
  const double width = l.x1 - l.x0, height = l.y1 - l.y0;
  m.lonSegments = std::clamp<std::size_t>(std::size_t(std::ceil(width / planeSegment)), 1,
                                          std::clamp<std::size_t>(p.nx - 1, 1, 1024));
  m.latSegments = std::clamp<std::size_t>(std::size_t(std::ceil(height / planeSegment)), 1,
                                          std::clamp<std::size_t>(p.ny - 1, 1, 1024));
  const std::size_t nl = m.lonSegments, nb = m.latSegments;
  const double longest = std::max(width / double(nl), height / double(nb)) / finest;  // ground
  const double stray = 1.5 * longest * longest / (8.0 * R) * (2.0 * finest);
  const double mu = std::max(0.5 / double(std::max<std::size_t>(p.nx - 1, 1)), stray / width);
  const double mv = std::max(0.5 / double(std::max<std::size_t>(p.ny - 1, 1)), stray / height);
  // The top's chords sag below its sphere by up to a cell's half-diagonal angle θ: the top
  // vertices stand at r/cos θ, θ over the cells as widened.
  const double theta = 0.5 * std::hypot((1.0 + 2.0 * mu) * width / double(nl),
                                        (1.0 + 2.0 * mv) * height / double(nb)) / (finest * R);
  const double rBottom = R + p.bottomMeters * exaggeration;
  const double rTop = (R + p.topMeters * exaggeration) / std::cos(theta);
  const auto normalAt = [&](double u, double v) {
    const geo::Cartographic c = l.at(u, v, 0.0);
    return geo::surfaceNormal(c.longitudeRadians, c.latitudeRadians);
  };
  m.originMeters = rBottom * normalAt(0.5, 0.5);
  std::vector<glm::dvec3> points;
  std::vector<std::uint32_t> top, bottom;
  const auto uAt = [&](double i) { return -mu + (1.0 + 2.0 * mu) * i / double(nl); };
  const auto vAt = [&](double j) { return -mv + (1.0 + 2.0 * mv) * j / double(nb); };
  for (std::size_t j = 0; j <= nb; ++j)
    for (std::size_t i = 0; i <= nl; ++i) {
      const glm::dvec3 n = normalAt(uAt(double(i)), vAt(double(j)));
      points.push_back(rTop * n);
      top.push_back(std::uint32_t(points.size() - 1));
      points.push_back(rBottom * n);
      bottom.push_back(std::uint32_t(points.size() - 1));
    }
  const auto idx = [&](const std::vector<std::uint32_t>& g, std::size_t i, std::size_t j) {
    return g[i + (nl + 1) * j];
  };
  Faces faces{points, m.indices};
  const auto centre = [&](std::uint32_t a, std::uint32_t c) { return 0.5 * (points[a] + points[c]); };
  for (std::size_t j = 0; j < nb; ++j)
    for (std::size_t i = 0; i < nl; ++i) {
      const auto t0 = idx(top, i, j), t1 = idx(top, i + 1, j), t2 = idx(top, i + 1, j + 1),
                 t3 = idx(top, i, j + 1);
      faces.quad(t0, t1, t2, t3, glm::normalize(centre(t0, t2)));
      const auto b0 = idx(bottom, i, j), b1 = idx(bottom, i + 1, j),
                 b2 = idx(bottom, i + 1, j + 1), b3 = idx(bottom, i, j + 1);
      faces.quad(b0, b1, b2, b3, -glm::normalize(centre(b0, b2)));
    }
  // A wall faces out of the lattice: along its axis across the wall, at the edge's middle (the
  // direction to the domain's middle would not do for a thin box, whose long walls it meets
  // almost along them).
  const auto wall = [&](std::size_t i0, std::size_t j0, std::size_t i1, std::size_t j1) {
    const auto b0 = idx(bottom, i0, j0), b1 = idx(bottom, i1, j1);
    const double i = 0.5 * double(i0 + i1), j = 0.5 * double(j0 + j1);
    const double di = i0 != i1 ? 0.0 : (i0 == 0 ? -0.25 : 0.25);
    const double dj = j0 != j1 ? 0.0 : (j0 == 0 ? -0.25 : 0.25);
    const glm::dvec3 outward = normalAt(uAt(i + di), vAt(j + dj)) - normalAt(uAt(i - di), vAt(j - dj));
    faces.quad(b0, b1, idx(top, i1, j1), idx(top, i0, j0), outward);
  };
  for (std::size_t i = 0; i < nl; ++i) {
    wall(i, 0, i + 1, 0);
    wall(i, nb, i + 1, nb);
  }
  for (std::size_t j = 0; j < nb; ++j) {
    wall(0, j, 0, j + 1);
    wall(nl, j, nl, j + 1);
  }
  m.positions.reserve(points.size());
  for (const auto& q : points) m.positions.push_back(glm::vec3(q - m.originMeters));
  return m;
}

// The hull of a lon/lat grid. Longer than a screen (93 lines) on purpose: the segment counts,
// the shells' radii, the equatorward edge rows and the faces all read the same few lambdas
// over one vertex grid, and the hull is only right when they agree; split, each part would
// take the whole grid again.
BoundingMesh lonLatMesh(const VolumePlacement& p, double exaggeration) {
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

}  // namespace

BoundingMesh BoundingMesh::build(const VolumePlacement& p, double exaggeration) {
  assert(exaggeration > 0.0);
  return p.lattice ? latticeMesh(p, exaggeration) : lonLatMesh(p, exaggeration);
}

VolumePlacement subPlacement(const VolumePlacement& p, const IndexBox& box) {
  assert(!box.empty() && box.x1 < p.nx && box.y1 < p.ny && box.z1 < p.nz);
  auto position = [&](int a, std::size_t i, std::size_t n) { return gridPosition(p, a, i, n); };
  const geo::GeoExtent& e = p.extent;
  VolumePlacement s;
  const double span = p.topMeters - p.bottomMeters;
  s.bottomMeters = p.bottomMeters + position(2, box.z0, p.nz) * span;
  s.topMeters = p.bottomMeters + position(2, box.z1, p.nz) * span;
  if (p.columns) {  // a level's height is its column's: the part spans the whole of them
    s.bottomMeters = p.bottomMeters;
    s.topMeters = p.topMeters;
  }
  const double south = e.southRadians() + position(1, box.y0, p.ny) * e.heightRadians();
  const double north = e.southRadians() + position(1, box.y1, p.ny) * e.heightRadians();
  double west = e.westRadians(), east = e.westRadians() + e.widthRadians();
  s.nx = p.nx;
  if (!p.wraps()) {
    west = e.westRadians() + position(0, box.x0, p.nx) * e.widthRadians();
    east = e.westRadians() + position(0, box.x1, p.nx) * e.widthRadians();
    s.nx = box.x1 - box.x0 + 1;
  }
  s.ny = box.y1 - box.y0 + 1;
  s.nz = box.z1 - box.z0 + 1;
  if (p.lattice) {
    geo::Lattice l = *p.lattice;
    const double w = l.x1 - l.x0, h = l.y1 - l.y0;
    l.x0 = p.lattice->x0 + position(0, box.x0, p.nx) * w;
    l.x1 = p.lattice->x0 + position(0, box.x1, p.nx) * w;
    l.y0 = p.lattice->y0 + position(1, box.y0, p.ny) * h;
    l.y1 = p.lattice->y0 + position(1, box.y1, p.ny) * h;
    s.nx = box.x1 - box.x0 + 1;
    s.lattice = l;
    s.extent = l.geographicBounds();
    return s;
  }
  s.extent = geo::GeoExtent::fromDegrees(geo::degrees(west), geo::degrees(south),
                                         geo::degrees(east), geo::degrees(north))
                 .value();
  return s;
}

}  // namespace atmo::volume
