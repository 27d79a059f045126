#pragma once
/** @file
 * How the viewer gets a pair of steps to the screen without stalling a frame: staged slab by
 * slab when it lies on the grid already shown, uploaded whole when the grid, the variable or
 * the format is new (scene::Renderer::stageVolume and setVolume), and which step goes to the GPU
 * ahead while playing. The decisions only; the viewer (app/viewer/session.cpp) acts on them.
 */
#include <cstddef>

#include "atmoglobe/volume/bounding_mesh.hpp"
#include "atmoglobe/volume/prepared_volume.hpp"

namespace atmo::volume {

/** @brief How a pair of steps reaches the screen. */
enum class StepDelivery {
  None,    ///< it is the pair shown, in the format shown
  Stage,   ///< on the grid shown: staged, shown once whole, the shown pair on screen meanwhile
  Upload,  ///< a new grid, variable or format: uploaded whole at once
};

/** @brief Whether @p ready is another pair than @p shown, or another blend of it. */
bool differs(const VolumeSteps& shown, const VolumeSteps& ready);

/**
 * @brief How @p ready reaches the screen after @p shown (its current null: nothing shown yet),
 * drawn on @p shownGrid. Staged when a pair is shown on a grid of @p ready's size and neither
 * @p newVariable (its transfer function is reset) nor @p newFormat asks for a whole upload;
 * uploaded whole when it differs otherwise, or the format is new; else nothing.
 */
StepDelivery deliveryOf(const VolumeSteps& shown, const VolumePlacement& shownGrid,
                        const VolumeSteps& ready, bool newVariable, bool newFormat);

/** @brief The step to send to the GPU ahead while playing the pair at @p time of @p steps: the
 * one after the pair (wrapping), so the next pair is shown without a frame's wait. */
std::size_t stepAfterPair(double time, std::size_t steps);

}  // namespace atmo::volume
