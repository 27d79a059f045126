#pragma once
/** @file
 * How rays are marched, and the limits of every quality setting. The limits are defined here
 * once: the command line, state files, the viewer's panel and the benchmark's labels all check
 * against them (no GL here, so the CPU side can validate a request before any context exists).
 */
#include <string>

#include "atmoglobe/core/parse.hpp"
#include "atmoglobe/core/result.hpp"
#include "atmoglobe/volume/isosurface.hpp"

namespace atmo::volume {

/** @brief The two ray-casting methods. */
enum class Method { Paper, Adaptive };
const char* toString(Method method);
Result<Method> parseMethod(const std::string& text);

/** @brief Samples per ray of the paper's method. */
inline constexpr Limits<int> kSampleLimits{1, 4096};
/** @brief Step of the adaptive method, in voxel lengths. */
inline constexpr Limits<double> kStepVoxelLimits{0.01, 8.0};

/** @brief Reduction of the volume pass: the march on 1/r of the frame's width and height,
 * upsampled against the full-resolution G-buffer (scene::FrameSettings::volumeReduction). */
inline constexpr Limits<int> kReductionLimits{1, 8};

/**
 * @brief The volume while the camera moves (scene/moving.hpp applies it to a frame): cast at
 * reduced resolution, in adaptive steps of up to stepVoxels cells without stops at levels and
 * faces (faceStops off): 2.8–3.9× cheaper per ray than the default's 0.5 with stops on the
 * storm's cloud transfer function (docs/BENCHMARKS.md, `/no-faces`).
 */
struct MovingQuality {
  /** @brief The starting reduction; the viewer adapts it to its frame budget between
   * kMinMovingReduction and kMaxMovingReduction. */
  int reduction = 3;
  double stepVoxels = 1.0;
  bool faceStops = false;
};
inline constexpr int kMinMovingReduction = 2;
inline constexpr int kMaxMovingReduction = 6;

/** @brief How rays are marched. */
struct RayCastSettings {
  Method method = Method::Adaptive;
  /** @brief Samples per ray for the paper method (kSampleLimits). */
  int samples = 128;
  /** @brief Step in voxel lengths along the ray for the adaptive method (kStepVoxelLimits). */
  double stepVoxels = 0.5;
  bool emptySpaceSkipping = true;
  /**
   * @brief Adaptive method with skipping: entry and exit from a mesh around the grid points
   * that can show anything (VolumeTexture::visibleBox()), not the whole volume's.
   */
  bool visibleBounds = true;
  bool earlyTermination = true;
  /**
   * @brief Adaptive method: each step's segment from the pre-integrated table (front and back
   * values), rather than the transfer function at the segment's mean value.
   */
  bool preintegrated = true;
  /**
   * @brief Adaptive method: stop at every level and cell face the ray crosses (segments the
   * data's interpolation is smooth along). Off (an experiment, `/no-faces` in the benchmark):
   * visible layers are marched in steps of stepVoxels cells in every direction, levels and
   * faces not sought; invisible ones are still jumped over. docs/BENCHMARKS.md measures it.
   */
  bool faceStops = true;
  /**
   * @brief Opacity of the G-buffer surface. 1: opaque, rays stop at it (the paper's depth
   * cases). Below 1: a translucent globe, composited where the ray crosses it.
   */
  double surfaceAlpha = 1.0;
  /** @brief Isosurfaces found in the adaptive march (none: the volume alone). */
  IsoSettings iso;

  /** @brief Checks samples and step against their limits (errors name --samples or --step),
   * and that isosurfaces come with the adaptive method (--iso). */
  Status validate() const;
  bool operator==(const RayCastSettings&) const = default;
};

}  // namespace atmo::volume
