// CF files on a projection's plane as a user has them (tests/support/cf_plane_file.hpp):
// `info` says what the grid is and how well it fits the file's own lat/lon, memory per step is
// the file's grid, and `render` draws the polar stereographic grid over the pole as the CPU
// reference does (whose values at the file's nodes tests/reference/test_cf_planes.cpp holds
// to the file's).
#include <catch2/catch.hpp>

#include <cmath>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>

#include "cf_plane_file.hpp"
#include "cli.hpp"

namespace fs = std::filesystem;
using atmo::test::Run;
using atmo::test::run;
using atmo::test::scratch;

namespace {

// A cloud over the pole: a ring 600 km across, 2..8 km up, in 0..1 (a field with edges the
// march must place right on the lattice).
atmo::test::CfPlaneGrid polarCloud() {
  atmo::test::CfPlaneGrid g = atmo::test::polarOverThePole();
  g.heights = {0.0, 1000.0, 2000.0, 3000.0, 4000.0, 5000.0, 6000.0, 7000.0, 8000.0, 9000.0};
  g.value = [g](std::size_t i, std::size_t j, std::size_t k, std::size_t) {
    const double r = std::hypot(g.x[i], g.y[j]) / 1000.0;  // km from the pole
    const double ring = std::exp(-std::pow((r - 600.0) / 250.0, 2.0));
    const double h = g.heights[k];
    return ring * (h >= 2000.0 && h <= 8000.0 ? 1.0 : 0.0) * (0.5 + 0.5 * std::cos(0.2 * double(i)));
  };
  return g;
}

fs::path cfFile(const std::string& name, const atmo::test::CfPlaneGrid& g) {
  const fs::path p = scratch() / (name + ".nc");
  REQUIRE(atmo::test::writeCfPlane(p.string(), g));
  return p;
}

}  // namespace

TEST_CASE("info on a CF Lambert file: its lattice, its fit to its lat/lon, the file's memory",
          "[cli][cf]") {
  const fs::path file = cfFile("cf_lambert", atmo::test::lambertAcross60N());
  const Run text = run("info '" + file.string() + "'");
  INFO(text.err);
  REQUIRE(text.code == 0);
  CHECK(text.out.find("CF lambert_conformal_conic 'crs'") != std::string::npos);
  CHECK(text.out.find("'lat'/'lon' within") != std::string::npos);
  CHECK(text.out.find("sampled natively") != std::string::npos);
  const Run j = run("info '" + file.string() + "' --json");
  REQUIRE(j.code == 0);
  const auto info = nlohmann::json::parse(j.out);
  CHECK(info["map_grid"]["checked_against"] == "'lat'/'lon'");
  CHECK(info["map_grid"]["worst_node_cells"].get<double>() < 1e-6);
  CHECK(info["map_grid"]["dx_m"].get<double>() == Approx(25000.0));
  CHECK_FALSE(info["lattice"].is_null());
  // One step is the file's 41 x 31 x 3 points as float, nothing resampled.
  CHECK(info["step"]["points"] == 41 * 31 * 3);
  CHECK(info["step"]["bytes_float32"] == 41 * 31 * 3 * 4);
  CHECK(info["step"]["served_as_the_file"] == true);
}

TEST_CASE("render of a CF polar stereographic grid over the pole matches the reference",
          "[cli][cf]") {
  const fs::path file = cfFile("cf_polar", polarCloud());
  // Oblique over the pole at k = 20: the lattice's rows cross every meridian here. The hard
  // cases' bar over the covered pixels: RMSE ≤ 0.5, max ≤ 8.
  const std::string view = " --var ta --size 160x120 --camera -45,84,2500,0,-55 --vscale 20 --layers volume";
  const fs::path ref = scratch() / "cf_polar_ref.png";
  const Run r = run("render '" + file.string() + "'" + view + " --renderer reference --out '" +
                    ref.string() + "'");
  INFO(r.err);
  REQUIRE(r.code == 0);
  const fs::path out = scratch() / "cf_polar_gpu.png";
  const Run g = run("render '" + file.string() + "'" + view + " --out '" + out.string() +
                        "' --compare '" + ref.string() + "'",
                    "ATMOGLOBE_CACHE_DIR=off");
  INFO(g.out << g.err);
  REQUIRE(g.code == 0);
  const auto c = atmo::test::coveredOf(g.out + g.err);
  REQUIRE(c);
  CHECK(c->rmse <= 0.5);
  CHECK(c->max <= 8.0);
  CHECK(c->share > 5.0);  // the cloud is in the picture (a check an empty frame fails)
}
