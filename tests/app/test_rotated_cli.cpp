// A storm on a rotated-pole grid, as a user has one (CORDEX's layout, written by make-isabel
// --rotated-pole): `info` says where it lies and about which pole, `render` draws it there
// (whole and from bricks) as the CPU reference does, and what cannot be written is refused.
#include <catch2/catch.hpp>

#include <cstdio>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>

#include "cli.hpp"

namespace fs = std::filesystem;
using atmo::test::Run;
using atmo::test::run;
using atmo::test::scratch;
using atmo::test::slurp;

namespace {

const fs::path& rotatedStorm() {
  static const fs::path file = [] {
    const fs::path dir = scratch() / "rotated_storm";
    fs::remove_all(dir);
    const Run r = run("make-isabel --out '" + dir.string() +
                      "' --format nc --grid 160x160x20 --steps 1-1 --vars QCLOUD "
                      "--rotated-pole -162,39.25");
    INFO(r.err);
    REQUIRE(r.code == 0);
    return dir / "isabel.nc";
  }();
  return file;
}

}  // namespace

TEST_CASE("info on a rotated-pole file: where it lies, about which pole, its own extent",
          "[cli][rotated]") {
  const fs::path& file = rotatedStorm();
  const Run text = run("info '" + file.string() + "'");
  REQUIRE(text.code == 0);
  CHECK(text.out.find("grid pole at 162° W, 39.25° N") != std::string::npos);
  CHECK(text.out.find("sampled natively") != std::string::npos);
  const Run j = run("info '" + file.string() + "' --json");
  REQUIRE(j.code == 0);
  const auto info = nlohmann::json::parse(j.out);
  // Over Europe (grid (0, 0) at 18° E, 50.75° N), not off West Africa where the grid's own
  // degrees would put it.
  CHECK(info["extent"]["west_deg"].get<double>() == Approx(-2.07).margin(0.05));
  CHECK(info["extent"]["east_deg"].get<double>() == Approx(38.07).margin(0.05));
  CHECK(info["extent"]["south_deg"].get<double>() == Approx(40.75).margin(0.05));
  CHECK(info["grid_rotation"]["pole_lon_deg"].get<double>() == Approx(-162.0));
  CHECK(info["grid_rotation"]["pole_lat_deg"].get<double>() == Approx(39.25));
  CHECK(info["grid_rotation"]["grid_extent"]["west_deg"].get<double>() == Approx(-10.5).margin(0.01));
  // A step costs the file's own points (160 × 160 × 20), nothing resampled; so does WRF's
  // Lambert test file (its 10 × 8 columns on its lattice, each with its own 27 levels), and
  // with --resample, onto lon/lat and fixed heights, 7.9 times its 10 × 8 × 27.
  CHECK(info["step"]["points"].get<long long>() == 160 * 160 * 20);
  CHECK(info["step"]["file_points"].get<long long>() == 160 * 160 * 20);
  CHECK(info["step"]["served_as_the_file"].get<bool>());
  const Run lambert = run("info '" ATMO_SOURCE_DIR "/tests/data/wrf/lambert_d01_cropped.nc' --json");
  REQUIRE(lambert.code == 0);
  const auto l = nlohmann::json::parse(lambert.out);
  CHECK(l["step"]["file_points"].get<long long>() == 10 * 8 * 27);
  CHECK(l["lattice"]["projection"].get<std::string>() == "Lambert conformal");
  CHECK(l["lattice"]["dx_m"].get<double>() == Approx(30000.0));
  // Its lattice and its columns' own levels: the file's points, and their heights beside.
  CHECK(l["step"]["points"].get<long long>() == 10 * 8 * 27);
  CHECK(l["step"]["column_heights_bytes_float32"].get<long long>() == 4 * 10 * 8 * 27);
  CHECK(l["step"]["served_as_the_file"].get<bool>());
  const Run resampled =
      run("info '" ATMO_SOURCE_DIR "/tests/data/wrf/lambert_d01_cropped.nc' --json --resample");
  REQUIRE(resampled.code == 0);
  const auto r = nlohmann::json::parse(resampled.out);
  CHECK(r["lattice"].is_null());
  CHECK(r["step"]["points"].get<long long>() > 4 * 10 * 8 * 27);
}

TEST_CASE("render draws a rotated-pole grid where it lies, whole and from bricks, as the "
          "reference does",
          "[cli][rotated][bricks]") {
  const fs::path& file = rotatedStorm();
  // Near the storm over Hungary, oblique at k = 20: the grid's cells cross the meridians at an
  // angle here. The hard cases' bar over the covered pixels: RMSE ≤ 0.5, max ≤ 8.
  const std::string view = " --size 160x120 --camera 19,47,1200,20,-50 --vscale 20 --layers volume";
  const fs::path ref = scratch() / "rotated_ref.png";
  const Run r = run("render '" + file.string() + "'" + view + " --renderer reference --out '" +
                    ref.string() + "'");
  INFO(r.err);
  REQUIRE(r.code == 0);
  for (const std::string level : {"", " --level bricks"}) {
    INFO(level);
    const fs::path out = scratch() / "rotated_gpu.png";
    const Run g = run("render '" + file.string() + "'" + view + level + " --out '" + out.string() +
                          "' --compare '" + ref.string() + "'",
                      level.empty() ? "ATMOGLOBE_CACHE_DIR=off"
                                    : "ATMOGLOBE_MAX_3D_TEXTURE_SIZE=64 ATMOGLOBE_CACHE_DIR=off");
    INFO(g.err);
    REQUIRE(g.code == 0);
    const auto c = atmo::test::coveredOf(g.out + g.err);
    REQUIRE(c);
    CHECK(c->rmse <= 0.5);
    CHECK(c->max <= 8.0);
  }
  // Bricks were drawn (several of them: 160 columns are five bricks a side).
  const Run b = run("render '" + file.string() + "'" + view + " --level bricks --out '" +
                        (scratch() / "rotated_b.png").string() + "'",
                    "ATMOGLOBE_CACHE_DIR=off");
  CHECK(b.err.find("drawn from bricks") != std::string::npos);
}

TEST_CASE("make-isabel --rotated-pole refuses what it cannot write", "[cli][rotated][errors]") {
  const fs::path dir = scratch() / "rotated_bad";
  const Run raw = run("make-isabel --out '" + dir.string() + "' --grid 20x20x4 --steps 1-1 "
                      "--rotated-pole -162,39.25");
  CHECK(raw.code != 0);
  CHECK(raw.err.find("--format nc") != std::string::npos);
  const Run south = run("make-isabel --out '" + dir.string() + "' --format nc --grid 20x20x4 "
                        "--steps 1-1 --rotated-pole 0,-90");
  CHECK(south.code != 0);
  CHECK(south.err.find("--rotated-pole") != std::string::npos);
  const Run words = run("make-isabel --out '" + dir.string() + "' --format nc --grid 20x20x4 "
                        "--steps 1-1 --rotated-pole north");
  CHECK(words.code != 0);
  CHECK(words.err.find("--rotated-pole") != std::string::npos);
  CHECK_FALSE(fs::exists(dir / "isabel.nc"));  // nothing half-written
}
