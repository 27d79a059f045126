#pragma once
/** @file
 * A 2D field on the globe (a layer draped over the terrain or the sphere, under the volume):
 * its grid's nodes as the file gives them, and the one sampling rule the GPU layer
 * (globe::FieldLayer, shaders/common_field.glsl) and the CPU share. A point's value is the
 * bilinear mean of the four nodes around it over the valid ones only (each value weighted by
 * its bilinear weight, divided by the valid weight), missing where the valid nodes weigh less
 * than half: a coastline of a field that is missing over land runs half-way between a valid
 * node and a missing one. Half a cell beyond the edge nodes the edge's values hold (a node
 * stands for its cell); beyond that there is no field. A wrapping longitude has no edge.
 */
#include <cstddef>
#include <span>
#include <vector>

#include "atmoglobe/data/dataset.hpp"

namespace atmo::data {

/** @brief The nodes of a 2D field's grid, degrees, each axis strictly ascending. */
struct SurfaceGrid {
  std::vector<double> lonDeg, latDeg;
  /** @brief The longitudes go round the globe: the last node's cell ends at the first + 360. */
  bool wraps = false;
  /** @brief The axes' own turn (a rotated pole's: lonDeg and latDeg are the grid's); points are
   * given geographic and taken into the grid's axes first. */
  geo::GridRotation rotation;
  std::size_t nx() const { return lonDeg.size(); }
  std::size_t ny() const { return latDeg.size(); }
  /** @brief The grid @p dataset serves (its longitude and latitude axes). */
  static SurfaceGrid of(const Dataset& dataset);
  bool operator==(const SurfaceGrid&) const = default;
};

/** @brief The fractional node index of a longitude (any, in degrees), or NaN outside the grid
 * (more than half a cell beyond an edge node). A wrapping axis gives [0, nx). */
double surfaceLonIndex(const SurfaceGrid& grid, double lonDeg);
/** @brief The fractional node index of a latitude, or NaN outside the grid. */
double surfaceLatIndex(const SurfaceGrid& grid, double latDeg);

/** @brief The field @p values (nx·ny, x fastest, NaN missing) at a geographic point by the
 * rule above (in the grid's own axes where it is rotated); NaN where it is missing or outside
 * the grid. */
double sampleSurface(const SurfaceGrid& grid, std::span<const float> values, double lonDeg,
                     double latDeg);

/** @brief Entries of the GPU's axis tables (surfaceAxisTable). */
inline constexpr int kSurfaceTableSize = 4096;

/**
 * @brief The GPU's map from a position along an axis to its fractional node index:
 * kSurfaceTableSize entries at evenly spaced positions x = i / (size − 1) across the axis'
 * span (the first node to the last, or to the first + 360 where it wraps), each the index at x
 * divided by the cells (n − 1, or n where it wraps), interpolated between entries in full
 * precision (shaders/common_field.glsl reads them with texelFetch). Exact for a uniform axis; a non-uniform one (Gaussian latitudes) is off by the table's linear
 * interpolation of the index between entries (tests/data/test_surface_grid.cpp bounds it).
 */
std::vector<float> surfaceAxisTable(const std::vector<double>& nodesDeg, bool wraps);

}  // namespace atmo::data
