// The viewer's memory budget shared out (volume/memory_plan.hpp): the numbers of a full
// 500×500×100 Isabel step, where the plan must hold the pair a blend shows, read ahead as far
// as the rest allows, and refuse with one line where the pair does not fit.
#include <catch2/catch.hpp>

#include "atmoglobe/volume/memory_plan.hpp"

using namespace atmo;

namespace {

// A full Isabel step: 100 MB of values and a small validity box; llvmpipe (textures in CPU
// memory); 12 steps; the base measured on this machine (~225 MB).
volume::MemoryNeeds isabelStep(double budgetGb) {
  volume::MemoryNeeds n;
  n.budgetBytes = std::size_t(budgetGb * 1e9);
  n.baseBytes = 225'000'000;
  n.stepBytes = 105'000'000;
  n.textureBytes = 104'500'000;
  n.textureCount = 4;
  n.texturesInCpuMemory = true;
  n.stepCount = 12;
  n.what = "QCLOUD of /data/isabel";
  return n;
}

}  // namespace

TEST_CASE("the budget is shared out: the base, the texture reserve, steps held and read ahead",
          "[volume][memory]") {
  const auto p = volume::planMemory(isabelStep(1.5)).value();
  CHECK(p.textureReserveBytes == 4 * 104'500'000u);
  // 1.5 GB − 225 MB base − 418 MB textures − 105 MB on its way in − 105 MB let go, kept for the
  // next read − 120 MB headroom = 527 MB: 5 whole steps.
  CHECK(p.heldSteps == 5);
  CHECK(p.stepsBytes == 5 * 105'000'000u);
  CHECK(p.readAhead == 4);
  CHECK(p.plannedBytes() <= p.needs.budgetBytes);
  // A GPU holds the textures: the same budget holds 4 more steps, but never more than all 12.
  auto gpu = isabelStep(1.5);
  gpu.texturesInCpuMemory = false;
  CHECK(volume::planMemory(gpu).value().heldSteps == 9);
  gpu.budgetBytes = 64'000'000'000;
  const auto big = volume::planMemory(gpu).value();
  CHECK(big.heldSteps == 12);
  CHECK(big.readAhead == volume::kMostReadAhead);
  // Little room: the pair and one ahead at most.
  const auto tight = volume::planMemory(isabelStep(1.2)).value();
  CHECK(tight.heldSteps == 2);
  CHECK(tight.readAhead == 1);
}

TEST_CASE("a budget that cannot hold the pair shown is refused with one line",
          "[volume][memory]") {
  const auto r = volume::planMemory(isabelStep(0.8));
  REQUIRE_FALSE(r.ok());
  const std::string& m = r.error().message;
  CHECK(m.find("QCLOUD of /data/isabel") == 0);
  CHECK(m.find("0.80 GB") != std::string::npos);
  CHECK(m.find("--memory-budget") != std::string::npos);
  CHECK(m.find('\n') == std::string::npos);
  // A one-step dataset needs room for that step only.
  auto one = isabelStep(1.0);
  one.stepCount = 1;
  CHECK(volume::planMemory(one).value().heldSteps == 1);
  CHECK(volume::planMemory(one).value().readAhead == 0);
  // The textures beyond the free GPU memory the driver reports.
  auto gpu = isabelStep(4.0);
  gpu.texturesInCpuMemory = false;
  gpu.freeGpuBytes = 300'000'000;
  const auto g = volume::planMemory(gpu);
  REQUIRE_FALSE(g.ok());
  CHECK(g.error().message.find("GPU memory") != std::string::npos);
}
