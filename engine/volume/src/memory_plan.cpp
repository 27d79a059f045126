#include "atmoglobe/volume/memory_plan.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cstdlib>

#include "atmoglobe/data/step_cache.hpp"

namespace atmo::volume {

namespace {
double gb(std::size_t bytes) { return double(bytes) / 1e9; }
double mb(std::size_t bytes) { return double(bytes) / 1e6; }
}  // namespace

std::size_t defaultViewerBudget() {
  const std::size_t machine = data::StepCacheBase::defaultBudget();
  if (std::getenv("ATMOGLOBE_MEMORY_BUDGET_BYTES") != nullptr) return machine;
  return std::min<std::size_t>(1'500'000'000, machine);
}

namespace {
// Steps' buffers besides those held: one on its way in and, where the stream lets steps go, the
// one it let go that the next read reuses.
std::size_t transientSteps(const MemoryNeeds& n) { return n.stepCount > 1 ? 2 : 1; }
}  // namespace

std::size_t MemoryPlan::plannedBytes() const {
  return needs.baseBytes + (needs.texturesInCpuMemory ? textureReserveBytes : 0) +
         needs.stagingBytes + stepsBytes + transientSteps(needs) * needs.stepBytes +
         std::size_t(kHeadroom * double(needs.budgetBytes));
}

Result<MemoryPlan> planMemory(const MemoryNeeds& n) {
  MemoryPlan p;
  p.needs = n;
  p.textureReserveBytes = n.textureCount * n.textureBytes;
  const std::size_t step = std::max<std::size_t>(n.stepBytes, 1);
  // Beside the base, the reserve, the staging buffer and the headroom: the steps held, one on
  // its way in, and the buffer of a step let go that the next read reuses (core/large_buffer.hpp
  // keeps one; the two are held together while a read starts as a step leaves: the full grid
  // played at 320×180 peaked 2 % over the budget without it). A one-step dataset lets none go.
  const auto headroom = std::size_t(kHeadroom * double(n.budgetBytes));
  const std::size_t fixed = n.baseBytes + (n.texturesInCpuMemory ? p.textureReserveBytes : 0) +
                            n.stagingBytes + transientSteps(n) * step + headroom;
  const std::size_t held = n.budgetBytes > fixed ? (n.budgetBytes - fixed) / step : 0;
  const std::size_t least = std::min<std::size_t>(2, std::max<std::size_t>(n.stepCount, 1));
  if (held < least)
    return makeError(fmt::format(
        "{}: a step of {:.0f} MB needs {:.2f} GB with the steps shown, its textures ({} of "
        "{:.0f} MB{}) and the rest of the viewer ({:.2f} GB), more than the memory budget of "
        "{:.2f} GB: raise --memory-budget, or draw it as r16f (--format)",
        n.what, mb(n.stepBytes), gb(fixed + least * step), n.textureCount, mb(n.textureBytes),
        n.texturesInCpuMemory ? ", in CPU memory with this software GL" : "", gb(n.baseBytes),
        gb(n.budgetBytes)));
  if (!n.texturesInCpuMemory && n.freeGpuBytes > 0 && p.textureReserveBytes > n.freeGpuBytes)
    return makeError(fmt::format(
        "{}: its textures ({} of {:.0f} MB) need {:.2f} GB of GPU memory, {:.2f} GB is free: "
        "draw it as r16f (--format)",
        n.what, n.textureCount, mb(n.textureBytes), gb(p.textureReserveBytes), gb(n.freeGpuBytes)));
  p.heldSteps = std::min(held, std::max<std::size_t>(n.stepCount, 1));
  p.stepsBytes = p.heldSteps * step;
  p.readAhead = std::min({kMostReadAhead, p.heldSteps - 1, n.stepCount > 0 ? n.stepCount - 1 : 0});
  return p;
}

}  // namespace atmo::volume
