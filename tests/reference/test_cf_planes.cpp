// CF files on a projection's plane (lambert_conformal_conic, polar_stereographic, mercator with
// projection_x/y axes and 2D lat/lon): read on their own lattice, checked against their own
// coordinates, and probed at their own nodes. The files are written by
// tests/support/cf_plane_file.hpp, whose projection formulas are Snyder's, written there
// independently of geo::MapProjection.
#include <catch2/catch.hpp>

#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <string>

#include "atmoglobe/data/dataset.hpp"
#include "atmoglobe/geo/earth.hpp"
#include "atmoglobe/reference/reference_renderer.hpp"
#include "atmoglobe/volume/volume_source.hpp"
#include "cf_plane_file.hpp"

using namespace atmo;
namespace fs = std::filesystem;

namespace {

fs::path written(const std::string& name, const test::CfPlaneGrid& g) {
  const fs::path p = fs::temp_directory_path() / ("atmo_cf_" + name + "_" + std::to_string(::getpid()) + ".nc");
  REQUIRE(test::writeCfPlane(p.string(), g));
  return p;
}

// The error opening @p g gives (it must fail).
std::string refusal(const std::string& name, const test::CfPlaneGrid& g) {
  const fs::path p = written(name, g);
  auto d = data::openDataset(p.string());
  fs::remove(p);
  REQUIRE_FALSE(d.ok());
  return d.error().message;
}

// The worst |probe − value| over every node of step 0 (each at its own lon/lat, as the file's
// 2D coordinates give it, and its own height), relative to the largest |value|.
double probeEveryNode(const std::shared_ptr<const data::Dataset>& d, const test::CfPlaneGrid& g) {
  volume::VolumeRequest request;
  request.variable = "ta";
  const auto loaded = volume::loadVolume(d, request).value();
  const reference::Probe probe(reference::sceneOf(loaded));
  double worst = 0.0, largest = 0.0;
  for (std::size_t k = 0; k < g.heights.size(); ++k)
    for (std::size_t j = 0; j < g.y.size(); ++j)
      for (std::size_t i = 0; i < g.x.size(); ++i) {
        const auto [lon, lat] = test::cfNodeLonLat(g, i, j);
        const auto v = probe.at(geo::radians(lon), geo::radians(lat), g.heights[k]);
        INFO("node " << i << ", " << j << ", " << k << " at " << lon << " E " << lat << " N");
        REQUIRE(v.status == reference::ProbeValue::Status::Value);
        const double want = double(float(g.value(i, j, k, 0)));
        worst = std::max(worst, std::abs(v.value - want));
        largest = std::max(largest, std::abs(want));
      }
  return worst / largest;
}

}  // namespace

TEST_CASE("CF grids on a projection's plane are read on their own nodes", "[reference][probe][cf]") {
  struct Case {
    const char* name;
    test::CfPlaneGrid grid;
    bool lattice;  // a cone: served as its lattice; Mercator: as the lon/lat grid it is
  };
  for (const Case& c : {Case{"lambert", test::lambertAcross60N(), true},
                        Case{"polar", test::polarOverThePole(), true},
                        Case{"mercator", test::mercatorAcross180(), false}}) {
    INFO(c.name);
    const fs::path p = written(c.name, c.grid);
    std::shared_ptr<const data::Dataset> d = data::openDataset(p.string()).value();
    // The file's grid, no resampling: its nodes are the served axes' (memory per step is the
    // file's, info --json's step bytes).
    CHECK(d->longitude().size() == c.grid.x.size());
    CHECK(d->latitude().size() == c.grid.y.size());
    CHECK(d->lattice().has_value() == c.lattice);
    // Placed where the file's own 2D lat/lon put its nodes: the two sets of formulas agree to
    // double rounding (measured ≤ 1e-9 cell); a quarter of a cell would be refused.
    REQUIRE(d->mapGrid());
    CHECK(d->mapGrid()->checked);
    CHECK(d->mapGrid()->coordinates == "'lat'/'lon'");
    CHECK(d->mapGrid()->worstCells < 1e-6);
    WARN(c.name << ": nodes within " << d->mapGrid()->worstCells << " cells of their lat/lon");
    // At each node (its lat/lon, its height) the probe is the file's value to float precision
    // (issue #37's bar, 1e-6 relative: the node's weights are 1 to rounding).
    const double relative = probeEveryNode(d, c.grid);
    CHECK(relative <= 1e-6);
    WARN(c.name << ": probe at every node within " << relative << " of the values (relative)");
    fs::remove(p);
  }
}

TEST_CASE("the polar stereographic grid over the pole holds it, and its nodes lie where the "
          "file says",
          "[reference][probe][cf]") {
  const test::CfPlaneGrid g = test::polarOverThePole();
  const fs::path p = written("polar_extent", g);
  std::shared_ptr<const data::Dataset> d = data::openDataset(p.string()).value();
  // The pole is node (15, 15); the extent reaches it, and the mapping's missing earth shape is
  // said (GRIB 2's sphere taken).
  CHECK(geo::degrees(d->extent().northRadians()) == Approx(90.0));
  bool said = false;
  for (const auto& w : d->warnings()) said |= w.find("no earth shape") != std::string::npos;
  CHECK(said);
  // The file's y runs north to south: served ascending, so its first row is served last.
  const data::Field f = d->readStep("ta", 0).value();
  CHECK(f.values[0] == Approx(g.value(0, g.y.size() - 1, 0, 0)));
  fs::remove(p);
}

TEST_CASE("CF plane grids that cannot be placed are refused, naming what is wrong",
          "[data][cf][errors]") {
  // An ellipsoidal earth: spherical formulas would misplace it by kilometres.
  test::CfPlaneGrid g = test::lambertAcross60N();
  g.attributes.erase("earth_radius");
  g.attributes["semi_major_axis"] = {6378137.0};
  g.attributes["inverse_flattening"] = {298.257223563};
  CHECK(refusal("ellipsoid", g).find("ellipsoidal earth") != std::string::npos);
  // No standard parallel.
  g = test::lambertAcross60N();
  g.attributes.erase("standard_parallel");
  g.writeCoordinates = false;
  CHECK(refusal("no_parallel", g).find("standard_parallel") != std::string::npos);
  // Attributes that contradict the coordinates: the central meridian 1° off (the nodes move
  // by ~60 km, 2.4 cells) while lat/lon keep the true one.
  g = test::lambertAcross60N();
  g.perturb = [](double& lon, double&) { lon -= 1.0; };
  const std::string off = refusal("off", g);
  CHECK(off.find("fit no lattice") != std::string::npos);
  CHECK(off.find("'lat'/'lon'") != std::string::npos);
  // A polar stereographic origin off the pole.
  g = test::polarOverThePole();
  g.attributes["latitude_of_projection_origin"] = {60.0};
  CHECK(refusal("polar_origin", g).find("centred on a pole") != std::string::npos);
  // A standard parallel in the other hemisphere than the pole.
  g = test::polarOverThePole();
  g.attributes["standard_parallel"] = {-70.0};
  g.writeCoordinates = false;
  CHECK(refusal("polar_parallel", g).find("other hemisphere") != std::string::npos);
  // Axes that are no lattice.
  g = test::lambertAcross60N();
  g.x[7] += 5.0;
  g.writeCoordinates = false;
  CHECK(refusal("uneven", g).find("not evenly spaced") != std::string::npos);
  // Axes of no size (denormal metres: found by fuzzing, tests/fuzz) or wider than the Earth.
  g = test::lambertAcross60N();
  for (double& x : g.x) x *= 1e-310;
  g.writeCoordinates = false;
  CHECK(refusal("tiny", g).find("expected cells of at least 1 m") != std::string::npos);
  g = test::lambertAcross60N();
  for (double& y : g.y) y *= 1000.0;
  g.writeCoordinates = false;
  CHECK(refusal("huge", g).find("over at most 40000 km") != std::string::npos);
  // A Mercator plane reaching the pole.
  g = test::mercatorAcross180();
  for (double& y : g.y) y += 9.0 * 0.9 * 6371000.0;  // 9 plane radii north: 89.98° N and more
  g.writeCoordinates = false;
  const std::string pole = refusal("mercator_pole", g);
  INFO(pole);
  CHECK(pole.find("within 89.5° of the equator") != std::string::npos);
  // A plane this reader does not know.
  g = test::lambertAcross60N();
  g.kind = "transverse_mercator";
  CHECK(refusal("tm", g).find("map projection's plane") != std::string::npos);
}
