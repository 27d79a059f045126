#pragma once
/** @file
 * The viewer's memory budget, shared out (docs/DEVELOPING.md, "Memory"). The budget is for the
 * whole process. What is not the volume's (the window, GL, the globe's tiles and imagery, the
 * panel) is measured, not guessed: the base. The volume's textures take a reserve of
 * VolumeTexture::kMostStepTextures steps (GPU memory; counted against the budget too where the
 * GL is a software renderer such as llvmpipe, whose textures are CPU memory), one step is always
 * on its way in (read and prepared), kHeadroom of the budget is kept free (allocator slack,
 * driver buffers, tiles loaded after the base was measured), and the stream of prepared steps
 * gets the rest: as many whole steps as fit, read ahead up to kMostReadAhead. A budget that cannot hold the pair a
 * blend shows is refused with one line that says what it would take.
 */
#include <cstddef>
#include <string>

#include "atmoglobe/core/result.hpp"

namespace atmo::volume {

/** @brief The viewer's default budget: 1.5 GB (issue 16), or less where the machine's default
 * (data::StepCacheBase::defaultBudget: a quarter of memory, or $ATMOGLOBE_MEMORY_BUDGET_BYTES)
 * is less; $ATMOGLOBE_MEMORY_BUDGET_BYTES, when set, is the budget. */
std::size_t defaultViewerBudget();

/** @brief The share of the budget kept free: without it, playing a 12-step raw folder peaked
 * 2.5 % above its plan (docs/BENCHMARKS.md, "Session 13"). */
inline constexpr double kHeadroom = 0.05;

/** @brief Steps read ahead at most: playback at 2 steps/s needs two (docs/DEVELOPING.md). */
inline constexpr std::size_t kMostReadAhead = 4;

/** @brief What the plan is made from. */
struct MemoryNeeds {
  std::size_t budgetBytes = 0;   ///< the whole process
  std::size_t baseBytes = 0;     ///< measured: the process without its steps and volume textures
  std::size_t stepBytes = 0;     ///< one prepared step (PreparedVolume::bytes)
  std::size_t textureBytes = 0;  ///< one step's textures (VolumeTexture::stepBytes)
  std::size_t stagingBytes = 0;  ///< CPU buffer a step's texels are built in (0 for r32f, r16f)
  std::size_t textureCount = 4;  ///< textures of a step's size held at most
  bool texturesInCpuMemory = false;  ///< a software GL
  std::size_t freeGpuBytes = 0;  ///< free video memory the driver reports; 0: unknown
  std::size_t stepCount = 1;     ///< steps of the dataset
  std::string what;              ///< names the data in errors, e.g. "QCLOUD of DIR"
};

/** @brief The budget shared out. */
struct MemoryPlan {
  MemoryNeeds needs;
  std::size_t textureReserveBytes = 0;  ///< textureCount × textureBytes
  std::size_t stepsBytes = 0;           ///< the stream's budget: heldSteps × stepBytes
  std::size_t heldSteps = 0;            ///< prepared steps the stream may hold (≥ 2)
  std::size_t readAhead = 0;            ///< of them, read ahead of the current step
  /** @brief Bytes the plan expects the process to hold at most (≤ the budget). */
  std::size_t plannedBytes() const;
};

/**
 * @brief Shares @p needs.budgetBytes out. Fails (one line naming the data, what it needs and the
 * budget, and what to do) where the pair of steps a blend shows does not fit beside the base,
 * the texture reserve and a step on its way in, or where the reserve exceeds the free GPU
 * memory the driver reports.
 */
Result<MemoryPlan> planMemory(const MemoryNeeds& needs);

}  // namespace atmo::volume
