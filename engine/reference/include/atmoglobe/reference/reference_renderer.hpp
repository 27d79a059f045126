#pragma once
/** @file
 * The CPU double-precision reference renderer of the comparison scene: the volume over a plain
 * opaque sphere of one colour under a black sky. It shares the scene definition (camera,
 * placement, transfer function, stored values) with the GPU path and none of its code:
 * ray–shell intersections are exact, wall crossings are found by bisection to 1e-9 of a step,
 * samples are at most 1/8 voxel apart and at most half a transfer-function table entry apart in
 * value (so a narrow opacity band is resolved however steep the data), trilinear in index space
 * with the same missing rule.
 */
#include <cstddef>
#include <limits>
#include <memory>
#include <optional>
#include <vector>

#include <glm/vec3.hpp>

#include "atmoglobe/geo/camera.hpp"
#include "atmoglobe/globe/model.hpp"
#include "atmoglobe/io/image.hpp"
#include "atmoglobe/volume/bounding_mesh.hpp"
#include "atmoglobe/volume/isosurface.hpp"
#include "atmoglobe/volume/section.hpp"
#include "atmoglobe/volume/slice.hpp"
#include "atmoglobe/volume/prepared_volume.hpp"
#include "atmoglobe/volume/transfer_function.hpp"
#include "atmoglobe/volume/volume_source.hpp"
#include "atmoglobe/reference/compare.hpp"
#include "atmoglobe/reference/probe.hpp"

namespace atmo::reference {

struct ReferenceScene {
  volume::VolumePlacement placement;
  volume::VolumeSteps steps;
  /** @brief The stored format: the reference samples the values the GPU texture holds. */
  volume::TextureFormat format = volume::TextureFormat::R32F;
  const volume::TransferFunction* transfer = nullptr;
  /** @brief Isosurfaces, found by root finding on the trilinear field (and whether the volume
   * is drawn with them). */
  volume::IsoSettings iso;
  /** @brief A horizontal slice at R + H·k coloured by its transfer function where the data is
   * valid: opaque, the surface the volume is drawn in front of; translucent, composited with
   * the volume at each crossing, in order. */
  std::optional<volume::Slice> slice;
  /** @brief A vertical section, a curtain from the bottom to the top of the data at R + h·k,
   * met by an exact ray-plane test per segment, coloured where the data is valid; opaque or
   * translucent as the slice. */
  std::optional<volume::Section> section;
  glm::dvec3 sphereLinear{0.05};
  glm::dvec3 skyLinear{0.0};
  /** @brief glTF models as triangles (exact ray–triangle tests in double, unlit: base colour
   * times texture, as the comparison scene draws them): OPAQUE and MASK end the ray, BLEND is
   * one more translucent layer at its distance. Placed as the GPU places them
   * (globe::modelToView, at the frame's k). Every triangle is tested on every ray its model's
   * box meets: for test scenes, not for a model of millions of triangles. */
  std::vector<globe::PlacedModel> models;
  /** @brief Below 1: the sphere is one more translucent layer on the ray (the GPU's
   * `--globe-opacity`), what lies beyond it (data below sea level) composited behind it. */
  double globeOpacity = 1.0;
};

/** @brief The scene of a loaded volume: its placement, steps and stored format, drawn with
 * @p transfer (null: values only, enough for a Probe). Sphere and sky keep their defaults. */
ReferenceScene sceneOf(const volume::LoadedVolume& volume,
                       const volume::TransferFunction* transfer = nullptr);

/** @brief The reference's step, voxels: fine enough to be the reference (at most 1/8), coarse
 * enough to finish (at least 1/64). */
inline constexpr Limits<double> kStepVoxelLimits{1.0 / 64.0, 0.125};

struct ReferenceOptions {
  /** @brief Step as a fraction of the local voxel length along the ray (kStepVoxelLimits). */
  double stepVoxels = 0.125;
};

/**
 * @brief Renders the camera's viewport on all cores, every layer at R + h·@p exaggeration (the
 * frame's k: the scene definition itself holds none).
 */
io::Image render(const geo::Camera& camera, const ReferenceScene& scene, double exaggeration,
                 const ReferenceOptions& options = {});

/** @brief A ray's first isosurface hit. */
struct IsoHit {
  double distance = 0.0;  ///< metres from the camera along the ray; 0: no hit
  glm::dvec3 normal{0.0};  ///< unit, scene axes, facing the camera
  int surface = -1;        ///< index into ReferenceScene::iso.surfaces
  /** @brief The least distance, scene metres, by which the ray passes an isosurface it grazes
   * (the value turning back near the surface's between the march's samples), crossing it or
   * not; infinite where it grazes none. Within float's precision of a position on the Earth
   * (2⁻²³·R ≈ 0.8 m) a single-precision renderer may decide either way. */
  double grazeMeters = std::numeric_limits<double>::infinity();
};

/**
 * @brief Per pixel (row 0 at the top, as the camera's pixel rows), the first isosurface the
 * reference's ray meets (before it is opaque), on all cores.
 */
std::vector<IsoHit> firstIsoHits(const geo::Camera& camera, const ReferenceScene& scene,
                                 double exaggeration, const ReferenceOptions& options = {});

/**
 * @brief The same view without the volume: the sphere and the sky only. Where the reference
 * differs from it, the volume contributes (compare()'s covered pixels).
 */
io::Image renderBackground(const geo::Camera& camera, const ReferenceScene& scene);

}  // namespace atmo::reference
