#pragma once
/** @file
 * The CPU double-precision reference renderer of the comparison scene: the volume over a plain
 * opaque sphere of one colour under a black sky. It shares the scene definition (camera,
 * placement, transfer function, stored values) with the GPU path and none of its code:
 * ray–shell intersections are exact, wall crossings are found by bisection to 1e-9 of a step,
 * samples are at most 1/8 voxel apart, trilinear in index space with the same missing rule.
 */
#include <glm/vec3.hpp>

#include "atmoglobe/geo/camera.hpp"
#include "atmoglobe/io/image.hpp"
#include "atmoglobe/volume/bounding_mesh.hpp"
#include "atmoglobe/volume/prepared_volume.hpp"
#include "atmoglobe/volume/transfer_function.hpp"

namespace atmo::reference {

struct ReferenceScene {
  volume::VolumePlacement placement;
  volume::VolumeSteps steps;
  /** @brief The stored format: the reference samples the values the GPU texture holds. */
  volume::TextureFormat format = volume::TextureFormat::R32F;
  const volume::TransferFunction* transfer = nullptr;
  glm::dvec3 sphereLinear{0.05};
  glm::dvec3 skyLinear{0.0};
};

struct ReferenceOptions {
  /** @brief Step as a fraction of the local voxel length along the ray (≤ 1/8). */
  double stepVoxels = 0.125;
};

/**
 * @brief Renders the camera's viewport on all cores, every layer at R + h·@p exaggeration (the
 * frame's k: the scene definition itself holds none).
 */
io::Image render(const geo::Camera& camera, const ReferenceScene& scene, double exaggeration,
                 const ReferenceOptions& options = {});

/** @brief Error between two images of the same size, RGB, in 8-bit units. */
struct ImageError {
  double rmse = 0.0;
  double maxError = 0.0;
  double psnr = 0.0;  ///< dB; infinite for identical images
};
Result<ImageError> compare(const io::Image& a, const io::Image& b);

}  // namespace atmo::reference
