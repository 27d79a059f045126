// reference::Probe: values at points exactly as the renderers sample them.
#include <catch2/catch.hpp>

#include <unistd.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include "atmoglobe/data/isabel.hpp"
#include "atmoglobe/data/wrf.hpp"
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

TEST_CASE("between two steps of a moving nest, each shows where only it has data",
          "[reference][probe][wrf]") {
  // The Katrina nest (tests/data/wrf) moves between its steps: a union node that only step 0
  // covers holds step 0's value while step 0 weighs more (time 0.25), and nothing once step 1
  // does (0.75); a node both cover is the plain mix. Never a mix with the other step's fill.
  const std::string file = std::string(ATMO_WRF_DIR) + "/katrina_mercator_d02.nc";
  std::shared_ptr<const data::Dataset> d = data::openDataset(file).value();
  const data::Field a = d->readStep("QVAPOR", 0).value(), b = d->readStep("QVAPOR", 1).value();
  REQUIRE(a.heights);  // its terrain-following levels in their columns
  REQUIRE(b.heights);
  const std::size_t k = a.nz / 3, plane = a.nx * a.ny;
  std::size_t onlyA = plane, both = plane;
  for (std::size_t c = 0; c < plane && (onlyA == plane || both == plane); ++c) {
    const bool va = !std::isnan(a.values[c + plane * k]), vb = !std::isnan(b.values[c + plane * k]);
    if (va && !vb && onlyA == plane) onlyA = c;
    if (va && vb && both == plane) both = c;
  }
  REQUIRE(onlyA < plane);  // the nest moved
  REQUIRE(both < plane);
  const auto probeAtTime = [&](double time, std::size_t c) {
    volume::VolumeRequest request;
    request.variable = "QVAPOR";
    request.time = time;
    const auto loaded = volume::loadVolume(d, request).value();
    const reference::Probe probe(reference::sceneOf(loaded));
    // The node's own level: its column's heights, blended in time as the values are (a
    // column a step does not cover keeps the other's levels, engine/data/src/wrf_reader.cpp).
    const std::size_t at = c + plane * k;
    const double h = (1.0 - time) * double((*a.heights)[at]) + time * double((*b.heights)[at]);
    return probe.at(d->longitude().values[c % a.nx], d->latitude().values[c / a.nx], h);
  };
  // At a node the trilinear weight is 1 − O(1e-15): the node's value to far below float.
  const double tolerance = 1e-9 * 0.03;
  const auto early = probeAtTime(0.25, onlyA);
  REQUIRE(early.status == ProbeStatus::Value);
  CHECK(early.value == Approx(double(a.values[onlyA + plane * k])).margin(tolerance));
  CHECK(probeAtTime(0.75, onlyA).status != ProbeStatus::Value);
  const auto mixed = probeAtTime(0.25, both);
  REQUIRE(mixed.status == ProbeStatus::Value);
  CHECK(mixed.value == Approx(0.75 * double(a.values[both + plane * k]) +
                              0.25 * double(b.values[both + plane * k]))
                           .margin(tolerance));
}

namespace {

// The worst |probe − file| over nodes of step 0 of @p file's @p variable (every level, every
// @p stride-th column each way; a node at its own lon/lat from the projection, which
// tests/data/test_wrf.cpp holds to XLAT/XLONG, and its own height from PH + PHB), relative to
// the largest |value|, and the nodes probed.
struct NodeError {
  double worst = 0.0, relative = 0.0;
  std::size_t nodes = 0;
};
NodeError probeNodes(const std::string& file, const std::string& variable, bool resample,
                     std::size_t stride, std::optional<data::Dataset::Resampling>* bound) {
  data::OpenOptions options;
  options.resample = resample;
  std::shared_ptr<const data::Dataset> d = data::openDataset(file, options).value();
  if (bound) *bound = d->verticalResampling();
  const auto& w = dynamic_cast<const data::WrfDataset&>(*d);
  const data::Field q = w.readNative(variable, 0).value(), z = w.readNative("z", 0).value();
  volume::VolumeRequest request;
  request.variable = variable;
  const auto loaded = volume::loadVolume(d, request).value();
  const reference::Probe probe(reference::sceneOf(loaded));
  NodeError e;
  double largest = 0.0;
  for (std::size_t k = 0; k < q.nz; ++k)
    for (std::size_t j = 0; j < q.ny; j += stride)
      for (std::size_t i = 0; i < q.nx; i += stride) {
        const std::size_t at = i + q.nx * (j + q.ny * k);
        const auto ll = w.nodeLonLat(double(i), double(j), 0);
        const auto v = probe.at(ll.lon, ll.lat, double(z.values[at]));
        INFO(file << " node " << i << "," << j << "," << k);
        REQUIRE(v.status == ProbeStatus::Value);
        e.worst = std::max(e.worst, std::abs(v.value - double(q.values[at])));
        largest = std::max(largest, std::abs(double(q.values[at])));
        ++e.nodes;
      }
  e.relative = e.worst / largest;
  return e;
}

}  // namespace

TEST_CASE("a probe at a WRF file's own nodes returns their values: exactly where sampled as "
          "written, within the stated error where resampled", "[reference][probe][wrf]") {
  // Both real files, sampled as the model wrote them (the Mercator nest's lattice, the Lambert
  // lattice, every column's own terrain-following levels): a node at its own lon/lat and
  // height is the file's value to float precision: 1e-6 of the field's largest value, the
  // issue's bar (measured 1.7e-14 and 3.5e-14: the node's trilinear weight is 1 to rounding,
  // and its level is found in its own column at its own height). Where the projection puts a
  // node against XLAT/XLONG is tests/data/test_wrf.cpp's.
  const std::string dir = ATMO_WRF_DIR;
  for (const char* file : {"/katrina_mercator_d02.nc", "/lambert_d01_cropped.nc"}) {
    const NodeError native = probeNodes(dir + file, "QVAPOR", false, 1, nullptr);
    INFO(file << ": worst " << native.worst << ", relative " << native.relative << " over "
              << native.nodes << " nodes");
    CHECK(native.relative <= 1e-6);
    CHECK(native.nodes >= 2000);
    WARN("probe at the nodes of " << file << ": relative " << native.relative);
  }
  // --resample serves the levels on fixed heights (docs/DATA.md, "WRF output"): at the
  // nodes the probe is within the round trip the reader reports, and the bound is tight (the
  // worst node reaches most of it).
  std::optional<data::Dataset::Resampling> bound;
  const NodeError resampled = probeNodes(dir + "/katrina_mercator_d02.nc", "QVAPOR", true, 5, &bound);
  REQUIRE(bound);
  INFO("worst " << resampled.worst << " of the reported " << bound->max);
  // The served values are float: 1e-7 relative of the field's 0.025 on top of the bound.
  CHECK(resampled.worst <= bound->max + 1e-8);
  CHECK(resampled.worst >= 0.25 * bound->max);  // the nodes include the error's worst region
  CHECK(resampled.nodes > 1000);
}

namespace {

// The real ECHAM5 file (libncarg-data, scripts/deps.sh): global, Gaussian latitudes ±88.5722°,
// 96 rows 1.8653° apart at the edges, so each pole lies within one cell of the edge row.
constexpr const char* kEcham = "/usr/share/ncarg/data/nug/rectilinear_grid_3D.nc";

}  // namespace

TEST_CASE("a global grid whose edge rows stop short of the poles is closed to them",
          "[reference][probe][polar]") {
  std::shared_ptr<const data::Dataset> d = data::openDataset(kEcham).value();
  const volume::PolarCaps caps = volume::polarCapsFor(*d);
  CHECK(caps.south);
  CHECK(caps.north);
  // Not global: no caps; rows on the poles, or a gap wider than a cell: none either.
  CHECK(volume::polarCapsFor(*d, geo::GeoExtent::fromDegrees(-170, -88.5722, 170, 88.5722).value())
            .count() == 0);
  CHECK(volume::polarCapsFor(*d, geo::GeoExtent::fromDegrees(-180, -90, 180, 90).value())
            .count() == 0);
  CHECK(volume::polarCapsFor(*d, geo::GeoExtent::fromDegrees(-180, -80, 180, 80).value())
            .count() == 0);
  const auto isabel = data::isabel::openSynthetic(data::GridSize{30, 24, 8});
  CHECK(volume::polarCapsFor(*isabel).count() == 0);

  // The placement reaches the poles with one more row at each, the file's rows where they were.
  const volume::VolumePlacement p = volume::placementFor(*d, std::nullopt, caps);
  CHECK(p.extent.isGlobal());
  CHECK(p.extent.southRadians() == Approx(-0.5 * geo::kPi).margin(1e-12));
  CHECK(p.extent.northRadians() == Approx(0.5 * geo::kPi).margin(1e-12));
  REQUIRE(p.ny == d->latitude().size() + 2);
  const auto& positions = p.axes[1].positions();
  REQUIRE(positions.size() == p.ny);
  CHECK(positions.front() == 0.0);
  CHECK(positions.back() == 1.0);
  for (std::size_t j = 0; j < d->latitude().size(); ++j)
    CHECK(positions[j + 1] * geo::kPi - 0.5 * geo::kPi ==
          Approx(d->latitude().values[j]).margin(1e-12));
}

TEST_CASE("a pole row is the ring mean of the edge row, missing where half of it is",
          "[reference][probe][polar]") {
  // 4 columns, 3 rows, 2 levels; the north pole only.
  data::Field f{4, 3, 2, {}};
  f.values = {0, 1, 2, 3,  10, 11, 12, 13,  20, 21, 22, 27,   // level 0: rows 0..2
              0, 1, 2, 3,  10, 11, 12, 13,  NAN, NAN, NAN, 5};  // level 1: 3 of 4 missing
  const data::Field c = volume::closePoles(f, {false, true});
  REQUIRE(c.nx == 4);
  REQUIRE(c.ny == 4);
  REQUIRE(c.nz == 2);
  for (std::size_t i = 0; i < 4; ++i) {
    CHECK(c.values[i + 4 * 3] == 22.5f);                 // (20 + 21 + 22 + 27) / 4
    CHECK(std::isnan(c.values[i + 4 * (3 + 4)]));        // fewer than half valid
    CHECK(c.values[i + 4 * 2] == f.values[i + 4 * 2]);   // the file's rows unchanged
    CHECK(c.values[i + 4 * (0 + 4)] == f.values[i + 4 * (0 + 3)]);
  }
  // Both poles: the south row goes first, the file's rows shift up by one.
  const data::Field both = volume::closePoles(f, {true, true});
  REQUIRE(both.ny == 5);
  CHECK(both.values[0] == 1.5f);  // (0 + 1 + 2 + 3) / 4
  CHECK(both.values[4 * 1 + 2] == 2.0f);
  // Exactly half valid is valid (the renderers' rule: validity ≥ ½).
  data::Field half{2, 1, 1, {4.0f, NAN}};
  CHECK(volume::closePoles(half, {false, true}).values[2] == 4.0f);
}

TEST_CASE("the polar gap holds data when closed and nothing with --polar-gap",
          "[reference][probe][polar]") {
  std::shared_ptr<const data::Dataset> d = data::openDataset(kEcham).value();
  volume::VolumeRequest request;
  request.variable = "t";
  const volume::LoadedVolume closed = volume::loadVolume(d, request).value();
  request.closePoles = false;
  const volume::LoadedVolume gap = volume::loadVolume(d, request).value();
  const reference::Probe inCap(reference::sceneOf(closed)), inGap(reference::sceneOf(gap));
  // 89.5°N, 5 km: between the edge row (88.57°) and the pole.
  const double lat = geo::radians(89.5), lon = geo::radians(10.0), h = 5000.0;
  CHECK(inGap.at(lon, lat, h).status == ProbeStatus::Outside);
  const reference::ProbeValue v = inCap.at(lon, lat, h);
  REQUIRE(v.status == ProbeStatus::Value);
  // Between the edge row's values at that height and their ring mean: the interpolation.
  double lo = 1e30, hi = -1e30;
  for (int i = 0; i < 192; ++i) {
    const reference::ProbeValue e = inGap.at(geo::radians(-180.0 + 1.875 * i),
                                             d->latitude().values.back() - 1e-9, h);
    if (e.status != ProbeStatus::Value) continue;
    lo = std::min(lo, e.value);
    hi = std::max(hi, e.value);
  }
  CHECK(v.value >= lo);
  CHECK(v.value <= hi);
  // At the pole itself every longitude gives the one ring-mean value.
  const double a = inCap.at(geo::radians(0.0), 0.5 * geo::kPi, h).value;
  const double b = inCap.at(geo::radians(123.0), 0.5 * geo::kPi, h).value;
  CHECK(a == Approx(b).epsilon(1e-6));
}

namespace {

// The numbers of `NAME = a, b, ... ;` in a CDL file's data section.
std::vector<double> cdlValues(const std::string& cdl, const std::string& name) {
  const auto start = cdl.find("\n  " + name + " = ");
  REQUIRE(start != std::string::npos);
  const auto from = cdl.find('=', start) + 1, to = cdl.find(';', from);
  std::vector<double> out;
  std::stringstream values(cdl.substr(from, to - from));
  for (std::string item; std::getline(values, item, ',');) out.push_back(std::stod(item));
  return out;
}

}  // namespace

TEST_CASE("a probe on a rotated-pole grid finds each node at the geographic place the file "
          "gives it",
          "[reference][probe][rotated]") {
  namespace fs = std::filesystem;
  const fs::path cdlPath = fs::path(ATMO_NETCDF_CDL_DIR) / "rotated_pole.cdl";
  const fs::path nc = fs::temp_directory_path() / ("atmo_probe_rp_" + std::to_string(::getpid()) + ".nc");
  REQUIRE(std::system(("ncgen -k classic -o '" + nc.string() + "' '" + cdlPath.string() + "'").c_str()) == 0);
  std::ifstream in(cdlPath);
  std::stringstream text;
  text << in.rdbuf();
  // The file's own 2D lat/lon (the CF formulas at each node, 6 decimals) and its axes.
  const auto lat = cdlValues(text.str(), "lat"), lon = cdlValues(text.str(), "lon");
  const auto rlat = cdlValues(text.str(), "rlat"), rlon = cdlValues(text.str(), "rlon");
  const auto heights = cdlValues(text.str(), "height");
  REQUIRE(lat.size() == rlat.size() * rlon.size());
  std::shared_ptr<const data::Dataset> d = data::openDataset(nc.string()).value();
  volume::VolumeRequest request;
  request.variable = "ta";
  const volume::LoadedVolume v = volume::loadVolume(d, request).value();
  const reference::Probe probe(reference::sceneOf(v));
  // ta = rlon + 2 rlat + 0.01 h. A node's lat/lon are rounded to 1e-6°, so the probe lands
  // within 1e-6° of the node: ta changes by at most 3e-6 there (its gradient is ≤ 2 per grid
  // degree, √5 across); float storage adds ~5e-6 on values up to 46. Interior nodes only (an
  // edge node rounded outward lies outside the grid).
  for (std::size_t j = 1; j + 1 < rlat.size(); ++j)
    for (std::size_t i = 1; i + 1 < rlon.size(); ++i)
      for (double h : heights) {
        const std::size_t n = i + rlon.size() * j;
        const auto value = probe.at(geo::radians(lon[n]), geo::radians(lat[n]), h);
        INFO(rlon[i] << ", " << rlat[j] << " at " << lon[n] << "E " << lat[n] << "N, " << h << " m");
        REQUIRE(value.status == ProbeStatus::Value);
        CHECK(value.value == Approx(rlon[i] + 2.0 * rlat[j] + 0.01 * h).margin(1e-5));
      }
  // The geographic point the axes would name if they were taken as geographic (-2° E, 0° N,
  // off West Africa) holds nothing.
  CHECK(probe.at(geo::radians(-2.0), 0.0, 1000.0).status != ProbeStatus::Value);
  fs::remove(nc);
}

TEST_CASE("a probe at the nodes of CF hybrid height and SLEVE levels returns their values",
          "[reference][probe][hybrid]") {
  // tests/data/netcdf/hybrid_height.cdl and sleve.cdl: levels over a 3 km ridge, each node at
  // a + b·orog (or SLEVE's sum); a node at its own lon/lat and height is its value to float
  // precision (issue #37's bar, 1e-6 relative), both steps.
  namespace fs = std::filesystem;
  for (const char* name : {"hybrid_height", "sleve"}) {
    INFO(name);
    const fs::path cdlPath = fs::path(ATMO_NETCDF_CDL_DIR) / (std::string(name) + ".cdl");
    const fs::path nc = fs::temp_directory_path() /
                        ("atmo_probe_" + std::string(name) + std::to_string(::getpid()) + ".nc");
    REQUIRE(std::system(("ncgen -k nc4 -o '" + nc.string() + "' '" + cdlPath.string() + "'").c_str()) == 0);
    std::shared_ptr<const data::Dataset> d = data::openDataset(nc.string()).value();
    REQUIRE(d->columnLevels());
    for (double step : {0.0, 1.0}) {
      volume::VolumeRequest request;
      request.variable = "theta";
      request.time = step;
      const volume::LoadedVolume v = volume::loadVolume(d, request).value();
      const reference::Probe probe(reference::sceneOf(v));
      const data::Field f = d->readStep("theta", std::size_t(step)).value();
      double worst = 0.0;
      for (std::size_t k = 0; k < f.nz; ++k)
        for (std::size_t j = 0; j < f.ny; ++j)
          for (std::size_t i = 0; i < f.nx; ++i) {
            const std::size_t at = i + f.nx * (j + f.ny * k);
            const auto value = probe.at(d->longitude().values[i], d->latitude().values[j],
                                        double((*f.heights)[at]));
            INFO("node " << i << ", " << j << ", " << k << " at " << (*f.heights)[at] << " m");
            REQUIRE(value.status == ProbeStatus::Value);
            worst = std::max(worst, std::abs(value.value - double(f.values[at])) / double(f.values[at]));
          }
      CHECK(worst <= 1e-6);
    }
    fs::remove(nc);
  }
}
