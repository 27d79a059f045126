#pragma once
/** @file
 * Terrain tiles without GL: a quadtree of longitude/latitude tiles over the globe, an error
 * pyramid measured from the heightfield, selection by screen-space error, and tile meshes
 * (vertices relative to the tile centre, skirts so no crack shows between levels).
 *
 * Level 0 has two tiles of 180° × 180° (west and east of the antimeridian's opposite); level L
 * has 2^(L+1) × 2^L tiles. x counts eastward from −180°, y northward from −90°.
 */
#include <compare>
#include <cstdint>
#include <memory>
#include <vector>

#include <glm/vec2.hpp>
#include <glm/vec3.hpp>

#include "atmoglobe/geo/camera.hpp"
#include "atmoglobe/globe/heightfield.hpp"

namespace atmo::globe {

/** @brief Segments per tile side (the mesh has (kTileSegments + 1)² surface vertices). */
inline constexpr int kTileSegments = 32;

/** @brief One tile of the quadtree. */
struct TileKey {
  int level = 0;
  int x = 0;  ///< 0 … 2^(level+1) − 1, eastward from −180°
  int y = 0;  ///< 0 … 2^level − 1, northward from −90°
  auto operator<=>(const TileKey&) const = default;
  TileKey parent() const { return {level - 1, x / 2, y / 2}; }
  TileKey child(int i) const { return {level + 1, 2 * x + (i & 1), 2 * y + (i >> 1)}; }
  /** @brief True when this tile lies inside (or is) @p ancestor. */
  bool within(const TileKey& ancestor) const;
};

/** @brief A tile's bounds in radians. */
struct TileBounds {
  double west, south, east, north;
};
TileBounds tileBounds(const TileKey& key);

/** @brief What the error pyramid knows of a tile; heights in metres (sea-floor rule applied). */
struct TileInfo {
  float minMeters = 0.0f;
  float maxMeters = 0.0f;
  /** @brief Largest height difference between the tile's mesh and the heightfield. */
  float errorMeters = 0.0f;
};

/** @brief Terrain settings a scene chooses. */
struct TerrainOptions {
  /** @brief Largest screen-space error a tile may show, pixels. */
  double maxScreenErrorPx = 2.0;
  /** @brief Deepest level (level 19 tiles are about 38 m across). */
  int maxLevel = 19;
  /** @brief Most tiles one frame may draw; refinement stops breadth-first beyond it. */
  std::size_t maxTiles = 1500;
  bool operator==(const TerrainOptions&) const = default;
};

/**
 * @brief The heightfield with its error pyramid. The pyramid is measured down to the level whose
 * mesh spacing first reaches the heightfield's cell (at most level 6): there by sampling each
 * tile at twice its mesh resolution, and upward exactly (a parent's error is bounded by its
 * children's error plus its difference from them at their vertices). Deeper tiles take a
 * quarter of their parent's error (bilinear meshes converge with the square of the spacing).
 */
class TerrainModel {
 public:
  /** @brief @p seaFloor draws ocean depths; otherwise the sea is flat at 0 m. */
  static std::shared_ptr<const TerrainModel> build(Heightfield heightfield, bool seaFloor);

  const Heightfield& heightfield() const { return heightfield_; }
  bool seaFloor() const { return seaFloor_; }
  /** @brief The drawn elevation (ocean depths clamped to 0 m unless seaFloor). */
  double elevation(double lonRad, double latRad) const;
  TileInfo info(const TileKey& key) const;
  int pyramidLevels() const { return int(pyramid_.size()); }
  /** @brief Lowest drawn elevation anywhere, metres. */
  double minMeters() const { return minMeters_; }

 private:
  TerrainModel() = default;
  Heightfield heightfield_;
  bool seaFloor_ = false;
  double minMeters_ = 0.0;
  std::vector<std::vector<TileInfo>> pyramid_;  // [level][x + nx * y]
};

/** @brief The clearance every camera keeps above the drawn ground (viewer, paths, recordings). */
inline constexpr double kEyeClearanceMeters = 20.0;

/**
 * @brief The lowest height, metres, an eye above (lon, lat) may have: the drawn ground at
 * exaggeration @p exaggeration (sea level where the ground is below it, and everywhere when
 * @p terrain is null: no terrain drawn) plus kEyeClearanceMeters.
 */
double lowestEyeHeight(const TerrainModel* terrain, double lonRad, double latRad,
                       double exaggeration);

/** @brief Tiles chosen for one view and what selection did. */
struct TileSelection {
  std::vector<TileKey> tiles;
  std::size_t culledFrustum = 0;
  std::size_t culledHorizon = 0;
  bool hitTileLimit = false;
  int deepestLevel = 0;
};

/** @brief World-space error of a tile at exaggeration k: k·height error + curvature sagitta. */
double tileGeometricError(const TerrainModel& model, const TileKey& key, double exaggeration);

/**
 * @brief Chooses tiles for @p camera: refine breadth-first while the projected geometric error
 * exceeds options.maxScreenErrorPx; cull by frustum and horizon.
 */
TileSelection selectTiles(const TerrainModel& model, const geo::Camera& camera,
                          double exaggeration, const TerrainOptions& options);

/** @brief One vertex: 48 bytes, every field float. */
struct TileVertex {
  glm::vec3 offset;  ///< sphere point (radius R) minus the tile centre, metres
  glm::vec3 up;      ///< unit normal of the sphere
  float height;      ///< drawn elevation, metres (drawn at R + height·k)
  float rawHeight;   ///< heightfield elevation before the sea-floor rule (colour ramp)
  glm::vec2 uv;      ///< equirectangular imagery coordinate, v = 0 at the north pole
  glm::vec2 slope;   ///< d height / d east, d height / d north (m/m), for normals at any k
  float skirt;       ///< 1 on skirt vertices (drawn lowered), 0 on the surface
  float pad;
};
static_assert(sizeof(TileVertex) == 14 * sizeof(float));

/** @brief A built tile. */
struct TileMesh {
  TileKey key;
  glm::dvec3 centre;  ///< the sphere point at the tile's centre, metres
  std::vector<TileVertex> vertices;
  TileInfo info;
  /** @brief How far skirts hang below the surface at exaggeration k, metres. */
  double skirtMeters(double exaggeration) const;
};

/** @brief Builds a tile's vertices (any thread). */
TileMesh buildTileMesh(const TerrainModel& model, const TileKey& key);
/** @brief The index list every tile shares (surface then skirts), counter-clockwise from outside. */
const std::vector<std::uint32_t>& tileIndices();

}  // namespace atmo::globe
