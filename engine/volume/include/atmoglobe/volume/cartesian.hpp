#pragma once
/** @file
 * The baseline the paper argues against: the spherical grid resampled into a Cartesian box (a
 * local east/north/up frame at the extent's centre) at a chosen voxel size, to be ray-cast as a
 * box. It must be redone whenever k changes, and it costs memory; `bench` measures both.
 */
#include <cstddef>
#include <memory>

#include <glm/mat3x3.hpp>
#include <glm/vec3.hpp>

#include "atmoglobe/core/result.hpp"
#include "atmoglobe/volume/bounding_mesh.hpp"
#include "atmoglobe/volume/prepared_volume.hpp"

namespace atmo::volume {

/** @brief Where the box sits: a corner and axes in scene space, its size and voxels. */
struct CartesianBox {
  glm::dvec3 cornerMeters{0.0};  ///< the box's (0, 0, 0) corner, scene space
  glm::dmat3 axes{1.0};          ///< columns: the box's x, y, z (east, north, up at the centre)
  glm::dvec3 sizeMeters{0.0};
  glm::dvec3 voxelMeters{0.0};
  std::size_t nx = 0, ny = 0, nz = 0;
  bool operator==(const CartesianBox&) const = default;
};

struct CartesianVolume {
  CartesianBox box;
  std::shared_ptr<const PreparedVolume> volume;
  double seconds = 0.0;  ///< resampling time on the CPU
};

/**
 * @brief Resamples @p volume, placed by @p placement at vertical exaggeration @p exaggeration,
 * into a box whose voxels are @p voxelScale times the data's cells at the extent's centre (east, north,
 * and k times the level spacing up). Voxels outside the data are missing. Refuses more than
 * @p maxVoxels voxels. Uniform axes only.
 */
Result<CartesianVolume> resampleCartesian(const PreparedVolume& volume,
                                          const VolumePlacement& placement, double exaggeration,
                                          double voxelScale, std::size_t maxVoxels);

}  // namespace atmo::volume
