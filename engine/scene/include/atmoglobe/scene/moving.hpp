#pragma once
/** @file
 * How a frame is drawn while the camera moves (or the data time plays): the volume, the
 * frame's dearest pass by far, is ray cast at reduced resolution with a longer step that does
 * not stop at every cell face, and upsampled against the full-resolution G-buffer, so that the
 * terrain, the overlays and the labels keep their full resolution; the imagery is filtered
 * trilinearly rather than anisotropically (blurrier only where the view grazes the ground). The converged frame follows when the camera
 * stops. docs/BENCHMARKS.md measures the trade (the `moving` configuration of `atmoglobe
 * bench`); docs/DEVELOPING.md says why these settings.
 */
#include <algorithm>

#include "atmoglobe/scene/renderer.hpp"

namespace atmo::scene {

using volume::kMaxMovingReduction;
using volume::kMinMovingReduction;
using volume::MovingQuality;

/** @brief @p still as a moving frame draws it: the same scene, the volume at @p quality. The
 * paper method keeps its samples (its cost is per sample already) and is only reduced. */
inline FrameSettings whileMoving(FrameSettings still, const MovingQuality& quality = {}) {
  still.volumeReduction = quality.reduction;
  still.anisotropicImagery = false;
  if (still.rayCast.method == volume::Method::Adaptive) {
    still.rayCast.stepVoxels = std::max(still.rayCast.stepVoxels, quality.stepVoxels);
    // Isosurfaces are found between stops: they keep theirs.
    if (still.rayCast.iso.empty())
      still.rayCast.faceStops = still.rayCast.faceStops && quality.faceStops;
  }
  return still;
}

}  // namespace atmo::scene
