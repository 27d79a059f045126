// reference::Probe: values at points exactly as the renderers sample them.
#include <catch2/catch.hpp>

#include <cmath>

#include "atmoglobe/data/isabel.hpp"
#include "atmoglobe/reference/reference_renderer.hpp"
#include "atmoglobe/volume/volume_source.hpp"

using namespace atmo;
using ProbeStatus = reference::ProbeValue::Status;

namespace {

struct Probed {
  std::shared_ptr<const data::Dataset> dataset;
  volume::LoadedVolume loaded;
  std::unique_ptr<reference::Probe> probe;
};

Probed probeAt(double time) {
  Probed p;
  p.dataset = data::isabel::openSynthetic(data::GridSize{30, 24, 8});
  volume::VolumeRequest request;
  request.variable = "QCLOUD";
  request.time = time;
  p.loaded = volume::loadVolume(p.dataset, request).value();
  p.probe = std::make_unique<reference::Probe>(reference::sceneOf(p.loaded));
  return p;
}

}  // namespace

TEST_CASE("a probe at a grid node returns the node's value, and missing where it is missing",
          "[reference][probe]") {
  const Probed p = probeAt(24.0);
  const data::Field f = p.dataset->readStep("QCLOUD", 24).value();
  const auto& lon = p.dataset->longitude().values;
  const auto& lat = p.dataset->latitude().values;
  const auto& z = p.dataset->vertical().values;
  // The node's index comes back from its coordinates through the axes in double precision: a
  // weight of 1 − O(1e-15) on the node, so the value is the node's to far below float precision.
  const double tolerance = 1e-9 * 0.00332;
  std::size_t values = 0, missing = 0;
  for (std::size_t k = 0; k < f.nz; ++k)
    for (std::size_t j = 0; j < f.ny; j += 3)
      for (std::size_t i = 0; i < f.nx; i += 3) {
        const float node = f.values[i + f.nx * (j + f.ny * k)];
        const auto v = p.probe->at(lon[i], lat[j], z[k]);
        INFO("node " << i << "," << j << "," << k);
        if (std::isnan(node)) {
          CHECK(v.status == ProbeStatus::Missing);
          ++missing;
        } else {
          REQUIRE(v.status == ProbeStatus::Value);
          CHECK(v.value == Approx(double(node)).margin(tolerance));
          ++values;
        }
      }
  CHECK(values > 100);
  CHECK(missing > 0);  // the terrain
  // Half way between two valid nodes along a uniform axis: their mean (trilinear).
  const std::size_t i = 14, j = 12, k = 3;
  const double a = f.values[i + f.nx * (j + f.ny * k)], b = f.values[i + 1 + f.nx * (j + f.ny * k)];
  REQUIRE(std::isfinite(a));
  REQUIRE(std::isfinite(b));
  const auto mid = p.probe->at(0.5 * (lon[i] + lon[i + 1]), lat[j], z[k]);
  REQUIRE(mid.status == ProbeStatus::Value);
  CHECK(mid.value == Approx(0.5 * (a + b)).margin(tolerance));
  // Outside the extent and the altitude range.
  CHECK(p.probe->at(lon.front() - 0.01, lat[j], z[k]).status == ProbeStatus::Outside);
  CHECK(p.probe->at(lon[i], lat.back() + 0.01, z[k]).status == ProbeStatus::Outside);
  CHECK(p.probe->at(lon[i], lat[j], z.back() + 1.0).status == ProbeStatus::Outside);
  CHECK(p.probe->at(lon[i], lat[j], z.front() - 1.0).status == ProbeStatus::Outside);
}

TEST_CASE("a probe between two steps blends them as the renderers do", "[reference][probe]") {
  const Probed p = probeAt(24.25);
  const data::Field f24 = p.dataset->readStep("QCLOUD", 24).value();
  const data::Field f25 = p.dataset->readStep("QCLOUD", 25).value();
  const std::size_t i = 15, j = 12, k = 3, at = i + f24.nx * (j + f24.ny * k);
  REQUIRE(std::isfinite(f24.values[at]));
  const auto v = p.probe->at(p.dataset->longitude().values[i], p.dataset->latitude().values[j],
                             p.dataset->vertical().values[k]);
  REQUIRE(v.status == ProbeStatus::Value);
  const double expected =
      double(f24.values[at]) + 0.25 * (double(f25.values[at]) - double(f24.values[at]));
  CHECK(v.value == Approx(expected).margin(1e-9 * 0.00332));
}
