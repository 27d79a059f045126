#include "atmoglobe/globe/terrain.hpp"

#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>
#include <deque>
#include <limits>
#include <glm/geometric.hpp>

#include "atmoglobe/geo/earth.hpp"
#include "atmoglobe/globe/culling.hpp"

namespace atmo::globe {

namespace {

constexpr int kN = kTileSegments;
constexpr int kMaxPyramidLevel = 6;

int tilesX(int level) { return 1 << (level + 1); }
int tilesY(int level) { return 1 << level; }

// Spacing of a level's mesh in latitude, radians.
double meshSpacing(int level) { return geo::kPi / double(1 << level) / kN; }

double sagitta(int level) {
  return geo::kEarthRadiusMeters * (1.0 - std::cos(0.5 * meshSpacing(level)));
}

// The tile mesh's bilinear height at fractional mesh coordinates (u, v) in 0…kN.
double meshHeight(const std::vector<double>& grid, double u, double v) {
  const int i = std::min(int(u), kN - 1), j = std::min(int(v), kN - 1);
  const double tu = u - i, tv = v - j;
  auto h = [&](int a, int b) { return grid[std::size_t(a + (kN + 1) * b)]; };
  return (1.0 - tv) * ((1.0 - tu) * h(i, j) + tu * h(i + 1, j)) +
         tv * ((1.0 - tu) * h(i, j + 1) + tu * h(i + 1, j + 1));
}

}  // namespace

bool TileKey::within(const TileKey& ancestor) const {
  if (level < ancestor.level) return false;
  const int shift = level - ancestor.level;
  return (x >> shift) == ancestor.x && (y >> shift) == ancestor.y;
}

TileBounds tileBounds(const TileKey& key) {
  const double size = geo::kPi / double(1 << key.level);
  const double west = -geo::kPi + key.x * size, south = -0.5 * geo::kPi + key.y * size;
  return {west, south, west + size, south + size};
}

double lowestEyeHeight(const TerrainModel* terrain, double lonRad, double latRad,
                       double exaggeration) {
  const double ground = terrain ? std::max(terrain->elevation(lonRad, latRad), 0.0) : 0.0;
  return ground * exaggeration + kEyeClearanceMeters;
}

double TerrainModel::elevation(double lonRad, double latRad) const {
  const double h = heightfield_.sample(lonRad, latRad);
  return seaFloor_ ? h : std::max(h, 0.0);
}

std::shared_ptr<const TerrainModel> TerrainModel::build(Heightfield heightfield, bool seaFloor) {
  std::shared_ptr<TerrainModel> m(new TerrainModel());
  m->heightfield_ = std::move(heightfield);
  m->seaFloor_ = seaFloor;
  m->minMeters_ = seaFloor ? std::min(m->heightfield_.minMeters(), 0.0) : 0.0;
  if (m->heightfield_.empty()) return m;  // flat: every error is 0
  int finest = 0;
  while (finest < kMaxPyramidLevel && meshSpacing(finest) > m->heightfield_.cellRadians()) ++finest;
  m->pyramid_.resize(std::size_t(finest + 1));
  for (int level = finest; level >= 0; --level) {
    const int nx = tilesX(level), ny = tilesY(level);
    auto& infos = m->pyramid_[std::size_t(level)];
    infos.resize(std::size_t(nx * ny));
    tbb::parallel_for(0, nx * ny, [&](int t) {
      const TileKey key{level, t % nx, t / nx};
      const TileBounds b = tileBounds(key);
      std::vector<double> grid(std::size_t((kN + 1) * (kN + 1)));
      for (int j = 0; j <= kN; ++j)
        for (int i = 0; i <= kN; ++i)
          grid[std::size_t(i + (kN + 1) * j)] =
              m->elevation(b.west + (b.east - b.west) * i / kN, b.south + (b.north - b.south) * j / kN);
      // The finest level compares with the heightfield at twice the mesh resolution; a parent
      // compares with its children's meshes at their vertices (twice its resolution too) and
      // adds their own error.
      double error = 0.0, lo = grid[0], hi = grid[0];
      if (level < finest) {
        for (int c = 0; c < 4; ++c) {
          const TileInfo& ci = m->pyramid_[std::size_t(level + 1)][std::size_t(
              key.child(c).x + tilesX(level + 1) * key.child(c).y)];
          error = std::max(error, double(ci.errorMeters));
          lo = std::min(lo, double(ci.minMeters));
          hi = std::max(hi, double(ci.maxMeters));
        }
      }
      double deviation = 0.0;
      for (int j = 0; j <= 2 * kN; ++j) {
        for (int i = 0; i <= 2 * kN; ++i) {
          const double h = m->elevation(b.west + (b.east - b.west) * i / (2 * kN),
                                        b.south + (b.north - b.south) * j / (2 * kN));
          deviation = std::max(deviation, std::abs(h - meshHeight(grid, 0.5 * i, 0.5 * j)));
          lo = std::min(lo, h);
          hi = std::max(hi, h);
        }
      }
      infos[std::size_t(t)] = {float(lo), float(hi), float(error + deviation)};
    });
  }
  return m;
}

TileInfo TerrainModel::info(const TileKey& key) const {
  if (pyramid_.empty()) return {};
  TileKey k = key;
  double scale = 1.0;
  while (k.level >= int(pyramid_.size())) {
    k = k.parent();
    scale *= 0.25;
  }
  TileInfo i = pyramid_[std::size_t(k.level)][std::size_t(k.x + tilesX(k.level) * k.y)];
  if (k.level == key.level) return i;
  // Below the pyramid the ancestor's height range would be far too wide (a 600 m tile would
  // span a whole mountain range's heights). The range is sampled on a 5 × 5 grid instead, with
  // the error of a mesh of that spacing (two levels up) as margin.
  const double ancestorError = double(i.errorMeters);
  i.errorMeters = float(ancestorError * scale);
  const double margin = ancestorError * scale * 16.0;
  const TileBounds b = tileBounds(key);
  double lo = std::numeric_limits<double>::infinity(), hi = -lo;
  for (int j = 0; j <= 4; ++j)
    for (int q = 0; q <= 4; ++q) {
      const double h = elevation(b.west + (b.east - b.west) * q / 4.0, b.south + (b.north - b.south) * j / 4.0);
      lo = std::min(lo, h);
      hi = std::max(hi, h);
    }
  i.minMeters = float(std::max(lo - margin, double(i.minMeters)));
  i.maxMeters = float(std::min(hi + margin, double(i.maxMeters)));
  return i;
}

double tileGeometricError(const TerrainModel& model, const TileKey& key, double exaggeration) {
  return exaggeration * double(model.info(key).errorMeters) + sagitta(key.level);
}

namespace {

SurfaceBound tileBound(const TerrainModel& model, const TileKey& key, double k) {
  const TileBounds b = tileBounds(key);
  const TileInfo info = model.info(key);
  const double rLo = geo::kEarthRadiusMeters + k * double(info.minMeters);
  const double rHi = geo::kEarthRadiusMeters + k * double(info.maxMeters);
  const double midLon = 0.5 * (b.west + b.east), midLat = 0.5 * (b.south + b.north);
  SurfaceBound out;
  out.direction = geo::surfaceNormal(midLon, midLat);
  out.angularRadius = 0.0;
  // The points of a lon/lat rectangle farthest from its centre lie on its edges; 5 samples per
  // edge bound them to well under a percent for the levels that are ever culled (≥ 2).
  std::vector<glm::dvec3> dirs;
  for (int i = 0; i <= 4; ++i) {
    const double t = i / 4.0;
    const double lon = b.west + t * (b.east - b.west), lat = b.south + t * (b.north - b.south);
    dirs.push_back(geo::surfaceNormal(lon, b.south));
    dirs.push_back(geo::surfaceNormal(lon, b.north));
    dirs.push_back(geo::surfaceNormal(b.west, lat));
    dirs.push_back(geo::surfaceNormal(b.east, lat));
  }
  for (const auto& d : dirs)
    out.angularRadius =
        std::max(out.angularRadius, std::acos(std::clamp(glm::dot(d, out.direction), -1.0, 1.0)));
  // Between edge samples the true edge bulges by at most the chord's sagitta.
  const double step = (b.north - b.south) / 4.0;
  const double bulge = geo::kEarthRadiusMeters * (1.0 - std::cos(0.5 * step)) + 1.0;
  out.angularRadius = out.angularRadius * 1.01 + step * 0.01;
  glm::dvec3 mean(0.0);
  for (const auto& d : dirs) mean += d * (0.5 * (rLo + rHi));
  out.centre = mean / double(dirs.size());
  out.radius = 0.0;
  for (const auto& d : dirs)
    for (double r : {rLo, rHi}) out.radius = std::max(out.radius, glm::length(d * r - out.centre));
  // The cap's middle rises above its edges' plane.
  out.radius = std::max(out.radius, glm::length(out.direction * rHi - out.centre));
  out.radius = out.radius * 1.01 + bulge;
  out.maxRadius = rHi;
  return out;
}

}  // namespace

TileSelection selectTiles(const TerrainModel& model, const geo::Camera& camera,
                          double exaggeration, const TerrainOptions& options) {
  TileSelection sel;
  const glm::dvec3 cam = camera.positionMeters();
  const double occluder = geo::kEarthRadiusMeters + exaggeration * model.minMeters();
  const double tanY = std::tan(0.5 * camera.verticalFovRadians());
  const double pixelsPerRadian = 0.5 * camera.heightPx() / tanY;
  const ViewCuller culler(camera, occluder);
  std::deque<TileKey> queue = {{0, 0, 0}, {0, 1, 0}};
  std::vector<TileKey> done;
  while (!queue.empty()) {
    const TileKey key = queue.front();
    queue.pop_front();
    bool refine = key.level < 2;  // level 0 and 1 tiles are too large to bound usefully
    if (!refine) {
      const SurfaceBound b = tileBound(model, key, exaggeration);
      const Culled culled = culler.test(b);
      if (culled == Culled::Frustum) {
        ++sel.culledFrustum;
        continue;
      }
      if (culled == Culled::Horizon) {
        ++sel.culledHorizon;
        continue;
      }
      const glm::dvec3 rel = b.centre - cam;
      const double distance = glm::length(rel) - b.radius;
      const double error = tileGeometricError(model, key, exaggeration);
      refine = key.level < options.maxLevel &&
               (distance <= 0.0 || error / distance * pixelsPerRadian > options.maxScreenErrorPx);
    }
    if (refine && done.size() + queue.size() + 4 > options.maxTiles) {
      refine = false;
      sel.hitTileLimit = true;
    }
    if (refine) {
      for (int c = 0; c < 4; ++c) queue.push_back(key.child(c));
    } else {
      done.push_back(key);
      sel.deepestLevel = std::max(sel.deepestLevel, key.level);
    }
  }
  sel.tiles = std::move(done);
  return sel;
}

double TileMesh::skirtMeters(double exaggeration) const {
  // A neighbour may sit at any coarser level; both meshes stay within their own error of the
  // heightfield, and a coarser neighbour's error is bounded by this tile's parent's. The
  // skirts hang twice that below, plus a small fraction of the tile's width.
  const double width = geo::kEarthRadiusMeters * geo::kPi / double(1 << key.level);
  const double parentError = 4.0 * double(info.errorMeters) * exaggeration + 4.0 * sagitta(std::max(key.level - 1, 0));
  return 2.0 * parentError + 0.002 * width + 1.0;
}

TileMesh buildTileMesh(const TerrainModel& model, const TileKey& key) {
  TileMesh mesh;
  mesh.key = key;
  mesh.info = model.info(key);
  const TileBounds b = tileBounds(key);
  mesh.centre = geo::kEarthRadiusMeters *
                geo::surfaceNormal(0.5 * (b.west + b.east), 0.5 * (b.south + b.north));
  const Heightfield& hf = model.heightfield();
  // A DEM finer than its copy in memory is read again for the tile, at half the mesh spacing
  // (where the tile needs it), with an apron for the slopes; the copy stands in elsewhere.
  const double spacing = meshSpacing(key.level);
  const double apron = spacing;
  const auto detail = hf.detail(b.west - apron, std::max(b.south - apron, -0.5 * geo::kPi),
                                b.east + apron, std::min(b.north + apron, 0.5 * geo::kPi),
                                0.5 * spacing);
  auto raw = [&](double lon, double lat) {
    if (detail) {
      const double h = detail->sampleCovered(lon, lat);
      if (std::isfinite(h)) return h;
    }
    return hf.sample(lon, lat);
  };
  auto drawn = [&](double lon, double lat) {
    const double h = raw(lon, lat);
    return model.seaFloor() ? h : std::max(h, 0.0);
  };
  // Slopes from central differences at the larger of the mesh and heightfield spacings.
  const double ds =
      0.5 * std::max(spacing, detail ? std::min(detail->cellRadians(), hf.cellRadians()) : hf.cellRadians());
  auto vertex = [&](int i, int j, float skirt) {
    const double lon = b.west + (b.east - b.west) * i / kN;
    const double lat = b.south + (b.north - b.south) * j / kN;
    const glm::dvec3 up = geo::surfaceNormal(lon, lat);
    TileVertex v{};
    v.offset = glm::vec3(geo::kEarthRadiusMeters * up - mesh.centre);
    v.up = glm::vec3(up);
    v.height = float(drawn(lon, lat));
    v.rawHeight = float(raw(lon, lat));
    v.uv = glm::vec2(float((lon + geo::kPi) / geo::kTwoPi), float((0.5 * geo::kPi - lat) / geo::kPi));
    const double cosLat = std::cos(lat);
    if (!hf.empty() && cosLat > 1e-6) {
      const double dE = 2.0 * ds * geo::kEarthRadiusMeters * cosLat;
      const double dN = 2.0 * ds * geo::kEarthRadiusMeters;
      v.slope = glm::vec2(float((drawn(lon + ds, lat) - drawn(lon - ds, lat)) / dE),
                          float((drawn(lon, std::min(lat + ds, 0.5 * geo::kPi)) -
                                 drawn(lon, std::max(lat - ds, -0.5 * geo::kPi))) / dN));
    }
    v.skirt = skirt;
    return v;
  };
  mesh.vertices.reserve(std::size_t((kN + 1) * (kN + 1) + 4 * (kN + 1)));
  for (int j = 0; j <= kN; ++j)
    for (int i = 0; i <= kN; ++i) mesh.vertices.push_back(vertex(i, j, 0.0f));
  // Skirts: south, north, west, east edges, each kN + 1 vertices, in tileIndices() order.
  for (int i = 0; i <= kN; ++i) mesh.vertices.push_back(vertex(i, 0, 1.0f));
  for (int i = 0; i <= kN; ++i) mesh.vertices.push_back(vertex(i, kN, 1.0f));
  for (int j = 0; j <= kN; ++j) mesh.vertices.push_back(vertex(0, j, 1.0f));
  for (int j = 0; j <= kN; ++j) mesh.vertices.push_back(vertex(kN, j, 1.0f));
  return mesh;
}

const std::vector<std::uint32_t>& tileIndices() {
  static const std::vector<std::uint32_t> indices = [] {
    std::vector<std::uint32_t> idx;
    auto surface = [](int i, int j) { return std::uint32_t(i + (kN + 1) * j); };
    const std::uint32_t skirtBase = std::uint32_t((kN + 1) * (kN + 1));
    auto skirt = [&](int edge, int t) { return skirtBase + std::uint32_t(edge * (kN + 1) + t); };
    for (int j = 0; j < kN; ++j) {
      for (int i = 0; i < kN; ++i) {
        // East is +i, north is +j: (i,j) → (i+1,j) → (i+1,j+1) turns counter-clockwise seen
        // from above the surface.
        idx.insert(idx.end(), {surface(i, j), surface(i + 1, j), surface(i + 1, j + 1),
                               surface(i, j), surface(i + 1, j + 1), surface(i, j + 1)});
      }
    }
    for (int t = 0; t < kN; ++t) {
      const std::uint32_t edges[4][4] = {
          {surface(t, 0), surface(t + 1, 0), skirt(0, t), skirt(0, t + 1)},
          {surface(t, kN), surface(t + 1, kN), skirt(1, t), skirt(1, t + 1)},
          {surface(0, t), surface(0, t + 1), skirt(2, t), skirt(2, t + 1)},
          {surface(kN, t), surface(kN, t + 1), skirt(3, t), skirt(3, t + 1)},
      };
      for (const auto& e : edges) idx.insert(idx.end(), {e[0], e[2], e[1], e[1], e[2], e[3]});
    }
    return idx;
  }();
  return indices;
}

}  // namespace atmo::globe
