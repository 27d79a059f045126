#pragma once
/** @file
 * A horizontal slice of the volume: the variable at a constant height above sea level, drawn
 * at R + H·k (or at a height above the data's ground, R + (g + H)·k) into the G-buffer
 * (volume::RayCaster::renderSlice) with its own transfer function, so terrain, overlays and
 * the volume merge with it by depth. Plain data, no GL: the command
 * line, the panel and the CPU reference share it. docs/RENDERING.md, "Slices".
 */
#include <cstdint>
#include <memory>
#include <optional>
#include <vector>

#include <glm/vec3.hpp>

#include <algorithm>

#include "atmoglobe/core/parse.hpp"
#include "atmoglobe/volume/bounding_mesh.hpp"
#include "atmoglobe/volume/transfer_function.hpp"

namespace atmo::volume {

/** @brief The opacity a slice (or a curtain) may have; below 1 it is a translucent surface,
 * composited with the volume in depth order (frame::TranslucentLayers). */
inline constexpr Limits<double> kSliceOpacityLimits{0.05, 1.0};
/** @brief @p opacity within kSliceOpacityLimits. */
inline double surfaceOpacity(double opacity) {
  return std::clamp(opacity, kSliceOpacityLimits.min, kSliceOpacityLimits.max);
}
/** @brief Whether a surface of @p opacity is translucent: peeled and composited in depth order
 * rather than drawn into the G-buffer. */
inline bool isTranslucent(double opacity) { return surfaceOpacity(opacity) < 1.0; }

struct Slice {
  /** @brief Above sea level, not exaggerated; above ground where groundMeters is set. */
  double heightMeters = 5000.0;
  double opacity = 1.0;          ///< below 1: translucent, in depth order with the volume
  TransferFunction transfer;     ///< its colours and value range (opacity unused)
  /** @brief Set where the slice was asked for at a pressure level (hPa; for its label). */
  std::optional<double> pressureHpa;
  /**
   * @brief Set: the slice stands heightMeters above this ground (metres above sea level at
   * each column of the placed grid, nx·ny, x fastest), at R + (g + H)·k. Between columns the
   * ground is bilinear in the grid's index space.
   */
  std::shared_ptr<const std::vector<float>> groundMeters;
  bool operator==(const Slice&) const = default;  ///< (the same ground: the same pointer)
};

/** @brief The ground under a slice above ground at fractional grid index (@p fx, @p fy) of a
 * grid @p nx × @p ny (bilinear; @p wrap: the last column joins the first). */
double groundAt(const std::vector<float>& ground, std::size_t nx, std::size_t ny, bool wrap,
                double fx, double fy);

/** @brief Columns a side of a slice above ground's mesh may have (a finer grid is strided). */
inline constexpr std::size_t kGroundMeshSide = 512;

/** @brief The GPU's surface of a slice above ground: a grid of triangles over the placed
 * extent, vertex (i, j) at R + (g(i, j) + H)·k, relative to an origin; origin and vertices in
 * the grid's axes (VolumePlacement::rotation), which the vertex shader turns back. */
struct GroundMesh {
  glm::dvec3 originMeters{0.0};  ///< scene space: the extent's centre at radius R
  std::vector<glm::vec3> positions;
  std::vector<std::uint32_t> indices;  ///< triangles
  double exaggeration = 1.0, heightMeters = 0.0;
};

/**
 * @brief The mesh over @p placement's grid columns (every one up to kGroundMeshSide a side,
 * strided beyond, the last always), closed across the antimeridian for a global grid. The
 * fragments find the exact surface's values (volume_slice.frag, ABOVE_GROUND); the mesh only
 * places them, within its tessellation of the bilinear ground.
 */
GroundMesh buildGroundMesh(const VolumePlacement& placement, const std::vector<float>& ground,
                           double heightMeters, double exaggeration);

}  // namespace atmo::volume
