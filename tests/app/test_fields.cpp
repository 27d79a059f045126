// 2D fields on the globe from the command line (docs/USER_GUIDE.md, "2D fields"): a file of 2D
// fields only opens as a layer with its legend; --field drapes one beside a volume; the layer
// reads the same on the terrain's tiles as on the sphere; `info` lists them; every bad value is
// one line. Debian's COADS climatology (ferret-datasets, scripts/deps.sh): SST, air temperature
// and winds on 2° cells, 12 months, missing over land.
#include <catch2/catch.hpp>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>

#include "atmoglobe/io/image.hpp"
#include "cli.hpp"
#include "pixels.hpp"

namespace fs = std::filesystem;
using atmo::test::run;
using atmo::test::Run;
using atmo::test::scratch;

namespace {

const std::string kCoads = "/usr/share/ferret-vis/data/coads_climatology.cdf";
const std::string kVinth2p = "/usr/share/ncarg/data/cdf/vinth2p.nc";  // T on levels, PS 2D

atmo::io::Image rendered(const std::string& name, const std::string& args) {
  const fs::path png = scratch() / name;
  const Run r = run("render " + args + " --size 480x270 --log-level warn --out '" + png.string() + "'");
  INFO(args << "\n" << r.err);
  REQUIRE(r.code == 0);
  auto image = atmo::io::readImage(png);
  REQUIRE(image.ok());
  return std::move(image.value());
}

// The share of pixels where two pictures differ by more than 2 levels in a channel (beyond the
// rounding of two draws of one scene, which are identical here).
double differingShare(const atmo::io::Image& a, const atmo::io::Image& b) {
  return atmo::test::differingShare(a, b, 2);
}

// Of the pixels where @p a differs from @p base (the field's), the share where @p b differs
// from @p a.
double differingWhere(const atmo::io::Image& a, const atmo::io::Image& base, const atmo::io::Image& b) {
  std::size_t field = 0, n = 0;
  for (int y = 0; y < a.height; ++y)
    for (int x = 0; x < a.width; ++x)
      if (atmo::test::pixelDiffers(a, base, x, y, 2)) {
        ++field;
        n += atmo::test::pixelDiffers(a, b, x, y, 2) ? 1 : 0;
      }
  return field ? double(n) / double(field) : 1.0;
}

}  // namespace

TEST_CASE("a file of 2D fields only opens as a layer over the ground, with its legend",
          "[cli][field]") {
  REQUIRE(fs::is_regular_file(kCoads));  // scripts/deps.sh installs ferret-datasets
  const std::string view = kCoads + " --camera -30,0,12000";
  const auto drawn = rendered("coads.png", view);
  const auto ground = rendered("coads_ground.png", view + " --field-opacity 0");
  const auto bare = rendered("coads_bare.png", view + " --no-legend");
  // The oceans: measured 0.24 of the picture (the disc is 0.36 of it, two thirds of it sea).
  CHECK(differingShare(drawn, ground) > 0.15);
  // The legend: the bar and the date, bottom right and left, and nothing else.
  CHECK(differingShare(drawn, bare) > 0.01);
  CHECK(differingShare(drawn, bare) < 0.1);
  // --var names the field where --field does not; another month draws another picture.
  const auto airt = rendered("coads_airt.png", view + " --var AIRT --no-legend");
  CHECK(differingShare(airt, bare) > 0.1);
  const auto july = rendered("coads_july.png", view + " --time 6 --no-legend");
  CHECK(differingShare(july, bare) > 0.05);
  // --time by date works on the field's axis (the file's own first step).
  const Run log = run("render " + view + " --time 0000-01-16T06:00 --size 240x135 --out '" +
                      (scratch() / "coads_date.png").string() + "'");
  CHECK(log.code == 0);
  CHECK(log.err.find("2D fields are drawn over the ground") != std::string::npos);
}

TEST_CASE("the 2D field reads the same on the terrain's tiles as on the sphere", "[cli][field]") {
  // Unlit and opaque, the field is the picture wherever it is present, on the tiles (drawn at
  // the ocean's height 0 at k = 1, the imagery under the field) as on the sphere: the two differ
  // only at the coasts (the imagery beside the missing land) and by the tiles' flat facets.
  const std::string view = kCoads + " --camera -30,0,12000 --no-legend --layers ";
  const auto sphere = rendered("coads_sphere.png", view + "globe");
  const auto sphereOnly = rendered("coads_sphere_ground.png", view + "globe --field-opacity 0");
  const auto tiles = rendered("coads_tiles.png", view + "globe,terrain,imagery");
  const auto tilesOnly = rendered("coads_tiles_ground.png", view + "globe,terrain,imagery --field-opacity 0");
  CHECK(differingShare(tiles, tilesOnly) > 0.15);  // the field is on the tiles: measured 0.26
  // Where the sphere shows the field, the tiles show the same colours but along the coasts
  // (the field's edge against the imagery) and the limb's facets: measured 0.016.
  CHECK(differingWhere(sphere, sphereOnly, tiles) < 0.05);
}

TEST_CASE("a 2D field beside a volume (--field), with both colour bars", "[cli][field]") {
  REQUIRE(fs::is_regular_file(kVinth2p));
  const auto volume = rendered("vinth2p.png", kVinth2p);
  const auto both = rendered("vinth2p_ps.png", kVinth2p + " --field PS --field-opacity 0.8");
  CHECK(differingShare(both, volume) > 0.12);  // measured 0.19 (the disc is 0.25 of it)
  const Run info = run("info " + kVinth2p + " --log-level error");
  CHECK(info.code == 0);
  CHECK(info.out.find("2D fields, drawn over the ground with --field: PS (Pa)") != std::string::npos);
  const Run json = run("info " + kCoads + " --json --log-level error");
  CHECK(json.out.find("\"fields_only\": true") != std::string::npos);
}

TEST_CASE("WRF output's 2D fields are drawn as its volume is placed", "[cli][field][wrf]") {
  const std::string katrina = std::string(ATMO_SOURCE_DIR) + "/tests/data/wrf/katrina_mercator_d02.nc";
  const Run info = run("info '" + katrina + "' --log-level error");
  REQUIRE(info.code == 0);
  CHECK(info.out.find("2D fields, drawn over the ground with --field: Q2 (kg kg-1) T2 (K)") !=
        std::string::npos);
  const std::string view = "'" + katrina + "' --layers globe --no-legend";
  const auto t2 = rendered("katrina_t2.png", view + " --field T2");
  const auto none = rendered("katrina_none.png", view);
  CHECK(differingShare(t2, none) > 0.07);  // measured 0.13: the domain, an eighth of the picture
  // A 2D field asked for as the volume says where it belongs; a 3D one asked for as a field
  // says it is not 2D.
  const Run asVolume = run("render '" + katrina + "' --var T2 --size 64x64 --log-level error --out '" +
                           (scratch() / "k_bad.png").string() + "'");
  CHECK(asVolume.code != 0);
  CHECK(asVolume.err.find("is a 2D surface field") != std::string::npos);
  CHECK(asVolume.err.find("--field draws it") != std::string::npos);
  const Run asField = run("render '" + katrina + "' --field QVAPOR --size 64x64 --log-level error --out '" +
                          (scratch() / "k_bad.png").string() + "'");
  CHECK(asField.code == 2);
  CHECK(asField.err.find("has a vertical dimension") != std::string::npos);
}

TEST_CASE("bad 2D field options are one line each", "[cli][field]") {
  const std::string out = " --size 64x64 --log-level error --out '" + (scratch() / "bad_field.png").string() + "'";
  struct Case {
    std::string args, expected;
    int code;
  };
  for (const Case& c : {
           Case{kCoads + " --field NOPE", "--field: ", 2},
           Case{kCoads + " --field-opacity 2", "--field-opacity 2: expected 0 .. 1", 2},
           Case{kCoads + " --field-range 5,1", "--field-range '5,1': expected MIN < MAX", 2},
           Case{kCoads + " --field-tf rainbow", "--field-tf", 2},
           Case{kCoads + " --time 12", "--time 12: ", 2},
           Case{kCoads + " --slice 1000", "holds 2D fields only; --slice and --section expected a 3D variable", 2},
           Case{kVinth2p + " --field T", "--field: ", 2},
       }) {
    const Run r = run("render " + c.args + out);
    INFO(c.args << "\n" << r.err);
    CHECK(r.code == c.code);
    CHECK(atmo::test::lineCount(r.err) == 1);
    CHECK(r.err.find(c.expected) != std::string::npos);
  }
  CHECK_FALSE(fs::exists(scratch() / "bad_field.png"));
}

TEST_CASE("record moves a 2D field with each frame's data time", "[cli][field][record]") {
  // Two frames a month apart (COADS' steps are months): the sea's colours change between them,
  // and so does the legend's date.
  const fs::path path = scratch() / "field_path.json";
  std::ofstream(path) << R"({"format": "atmoglobe camera path", "version": 1,
    "film": {"fps": 1, "size": "320x180"},
    "keys": [
      {"time_s": 0, "camera": {"lon_deg": -30, "lat_deg": 0, "range_km": 12000}, "data_time": 0},
      {"time_s": 1, "camera": {"lon_deg": -30, "lat_deg": 0, "range_km": 12000}, "data_time": 6}]})";
  const fs::path dir = scratch() / "field_frames";
  fs::remove_all(dir);
  const Run r = run("record '" + path.string() + "' " + kCoads + " --log-level warn --out '" +
                    dir.string() + "'");
  INFO(r.err);
  REQUIRE(r.code == 0);
  const auto f0 = atmo::io::readImage(dir / "frame_000000.png"), f1 = atmo::io::readImage(dir / "frame_000001.png");
  REQUIRE(f0.ok());
  REQUIRE(f1.ok());
  // January against July: measured 0.20 of the picture (the disc is about a third of it; the
  // colour bar's range is January's, fixed over the recording).
  CHECK(differingShare(f0.value(), f1.value()) > 0.1);
}

TEST_CASE("the viewer keeps its 2D field in a state file, and render draws it from there",
          "[cli][field][window][state]") {
  const char* display = std::getenv("DISPLAY");  // scripts/test.sh starts Xvfb; no skip
  if (display == nullptr || *display == '\0') FAIL("this test needs an X display");
  const fs::path state = scratch() / "field_state.json";
  fs::remove(state);
  const std::string field = " --field SST --field-opacity 0.7 --field-range 0,30 --field-tf magma";
  const Run saved = run("view " + kCoads + field + " --camera -30,0,12000 --size 640x360 "
                        "--frames 2 --log-level warn --save-state '" + state.string() + "'");
  INFO(saved.err);
  REQUIRE(saved.code == 0);
  const std::string text = atmo::test::slurp(state);
  CHECK(text.find("\"field\"") != std::string::npos);
  CHECK(text.find("\"variable\": \"SST\"") != std::string::npos);
  CHECK(text.find("\"colormap\": \"magma\"") != std::string::npos);
  // From the state alone, render draws what the options draw.
  const auto fromState = rendered("field_from_state.png", "--state '" + state.string() + "'");
  const auto direct = rendered("field_direct.png", kCoads + field + " --camera -30,0,12000");
  CHECK(differingShare(fromState, direct) < 0.001);
  const auto without = rendered("field_without.png", kCoads + " --field-opacity 0 --camera -30,0,12000");
  CHECK(differingShare(fromState, without) > 0.1);
}
