#pragma once
/** @file
 * The bounding mesh the ray caster rasterises for entry and exit positions: two spherical shells
 * (bottom and top altitude, at R + h·k) and four walls, with no east/west walls on a 360° extent
 * and no polar wall where the extent reaches a pole (the shells close there with triangles, not
 * slivers). It is rebuilt when k changes; the texture never is.
 *
 * It must enclose the volume, or rays would start late and end early. Flat triangles between
 * vertices on a sphere lie inside it, so the top shell's vertices are pushed out by 1/cos θ,
 * θ the largest angular radius of a shell triangle; the bottom shell's chords already lie below
 * the bottom. Meridian walls are exact (planes); parallel walls are cones whose chords stray by
 * the sagitta of a latitude circle, below 0.05 voxel of the Isabel grid.
 */
#include <cstdint>
#include <optional>
#include <vector>

#include <glm/vec2.hpp>
#include <glm/vec3.hpp>

#include "atmoglobe/geo/camera.hpp"
#include "atmoglobe/geo/extent.hpp"
#include "atmoglobe/geo/grid_rotation.hpp"
#include "atmoglobe/geo/lattice.hpp"
#include "atmoglobe/volume/axis_map.hpp"
#include "atmoglobe/volume/prepared_volume.hpp"

namespace atmo::volume {

/**
 * @brief Where a volume sits: its extent, altitude range and grid size. The scene's vertical
 * exaggeration is not here: it belongs to the frame (scene::FrameSettings::exaggeration) and is
 * passed to whatever draws at R + h·k.
 */
struct VolumePlacement {
  geo::GeoExtent extent = geo::GeoExtent::global();
  double bottomMeters = 0.0;
  double topMeters = 1.0;
  std::size_t nx = 2, ny = 2, nz = 2;
  /** @brief Non-uniform axes (lon, lat, vertical); empty maps mean evenly spaced. */
  AxisMap axes[3];
  /** @brief The axes the extent's longitude and latitude are counted in (a rotated pole's;
   * geo/grid_rotation.hpp): everything built from the placement (the meshes, the lattice of
   * the level choice, the page choice) lies in them, and a camera is taken into them
   * (inGridAxes) before it meets any of it. The identity for a geographic grid. */
  geo::GridRotation rotation;
  /** @brief Columns on a cone's lattice (geo/lattice.hpp): the normalised (u, v) are then the
   * lattice's, not the extent's longitude and latitude, and the extent is the geographic box
   * of its outline (what a camera frames). Empty for a lon/lat grid. */
  std::optional<geo::Lattice> lattice;
  /** @brief Each column has its own levels (data::Dataset::columnLevels()): a point's level
   * is found in its column from the step's heights (PreparedVolume::heights()); bottom and
   * top are then the lowest and highest any column reaches (the shells the rays are clipped
   * to), and the vertical has no axis map. */
  bool columns = false;
  /** @brief The grid's longitude wraps around (its last cell joins its first): a global
   * lon/lat grid. A lattice never does, though its geographic box may go round a pole it
   * holds. */
  bool wraps() const { return !lattice && extent.isGlobal(); }
  bool operator==(const VolumePlacement&) const = default;
};

/** @brief Normalised (u, v) on @p placement's grid of a geographic longitude and latitude
 * (radians): through the lattice's projection, or the grid's rotation and the extent. Outside
 * [0, 1] off the grid. Before the axis maps (as the shader's uvs). */
glm::dvec2 gridCoordinates(const VolumePlacement& placement, double lon, double lat);
/** @brief The same of a longitude and latitude already in the grid's axes (a rotated grid's
 * own; a lattice's are geographic): what the renderers' points, taken into them, meet. */
glm::dvec2 gridAxesCoordinates(const VolumePlacement& placement, double lon, double lat);
/**
 * @brief The grid's horizontal axes on the ground at a point of longitude @p lon and latitude
 * @p lat in the grid's axes and radius @p rho: the directions its +u and +v run, as (east,
 * north) components (east and north themselves on a lon/lat grid, turned by the meridians'
 * convergence on a lattice), and the metres one normalised unit spans along each (a lon/lat
 * grid's width takes cos φ no smaller than @p cosFloor, so that it stays finite at a pole).
 */
struct GroundAxes {
  glm::dvec2 u{1.0, 0.0}, v{0.0, 1.0};
  glm::dvec2 metresPerUnit{1.0};
};
GroundAxes groundAxes(const VolumePlacement& placement, double lon, double lat, double rho,
                      double cosFloor);
/** @brief The geographic point at normalised (u, v) of @p placement's grid, height @p h. */
geo::Cartographic geographicAt(const VolumePlacement& placement, double u, double v, double h);
/** @brief The same point in the grid's axes (inGridAxes; where the meshes are built): a
 * rotated grid's own longitude and latitude, a lattice's geographic ones. */
geo::Cartographic gridAxesAt(const VolumePlacement& placement, double u, double v, double h);
/** @brief Whether the column at @p c (longitude and latitude in the grid's axes) lies on the
 * grid: within the extent, or a lattice's (u, v) within [0, 1]². */
bool onGrid(const VolumePlacement& placement, const geo::Cartographic& c);

/** @brief @p camera in @p placement's grid axes: the same rays, turned with the grid (the
 * same camera where the grid is not rotated). Distances along a ray, pixels and heights are
 * the same in both. */
geo::Camera inGridAxes(const geo::Camera& camera, const VolumePlacement& placement);
/** @brief Where @p placement lies in geographic longitude and latitude (its extent, or the box
 * holding a rotated grid's outline: geo::geographicBounds): what a camera frames. */
inline geo::GeoExtent geographicExtent(const VolumePlacement& placement) {
  if (placement.lattice) return placement.extent;
  return geo::geographicBounds(placement.extent, placement.rotation);
}

/**
 * @brief Normalised coordinate 0…1 of grid point @p i of @p n along @p axis (0 lon, 1 lat,
 * 2 vertical): evenly spaced, or the axis map's position where it is non-uniform.
 */
inline double gridPosition(const VolumePlacement& p, int axis, std::size_t i, std::size_t n) {
  return p.axes[axis].empty() ? double(i) / double(n - 1) : p.axes[axis].positions()[i];
}

struct BoundingMesh {
  /** @brief Scene-space origin of the vertices (the extent's centre on the bottom shell). */
  glm::dvec3 originMeters{0.0};
  /** @brief Vertex positions relative to the origin, metres. */
  std::vector<glm::vec3> positions;
  /** @brief Triangles, counter-clockwise seen from outside the volume. */
  std::vector<std::uint32_t> indices;
  /** @brief Segments along longitude and latitude. */
  std::size_t lonSegments = 0, latSegments = 0;

  /** @brief The vertical exaggeration the shells were built at (R + h·k). */
  double exaggeration = 1.0;

  /**
   * @brief Builds the mesh at vertical exaggeration @p exaggeration (> 0): segments short enough
   * that a chord's sagitta stays under a quarter of an (exaggerated) voxel height, at most 2°,
   * never more than one per data cell.
   */
  static BoundingMesh build(const VolumePlacement& placement, double exaggeration);
};

/**
 * @brief Where the grid points @p box of @p placement lie: the extent and altitude range they
 * span, with uniform axes (the mesh needs no more). A 360° extent keeps its whole longitude
 * range, since a box's longitudes there may wrap. @p box must not be empty.
 */
VolumePlacement subPlacement(const VolumePlacement& placement, const IndexBox& box);

}  // namespace atmo::volume
