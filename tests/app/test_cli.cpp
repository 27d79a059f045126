// The atmoglobe command as a user runs it: exit codes, one-line errors, files it writes.
#include <sys/wait.h>
#include <unistd.h>
#include <catch2/catch.hpp>
#include <array>
#include <algorithm>
#include <nlohmann/json.hpp>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <sstream>
#include <string>

#include "atmoglobe/geo/camera.hpp"
#include "atmoglobe/io/image.hpp"
#include "cli.hpp"
#include "ncdump.hpp"

namespace fs = std::filesystem;

namespace {

// The window tests fail without an X display (no check is skipped); scripts/test.sh starts Xvfb.
void requireDisplay() {
  const char* display = std::getenv("DISPLAY");
  if (display == nullptr || *display == '\0')
    FAIL("this test needs an X display; scripts/test.sh starts Xvfb for it");
}

using atmo::test::lineCount;
using atmo::test::run;
using atmo::test::Run;
using atmo::test::scratch;
using atmo::test::slurp;

bool isSky(const std::uint8_t* p) { return p[0] <= 12 && p[1] <= 14 && p[2] <= 26; }

// Pixels (every @p step-th each way) whose colour differs by more than 2/255 in a channel,
// inside [x0, x1) × [y0, y1).
int differingPixels(const atmo::io::Image& a, const atmo::io::Image& b, int x0, int x1, int y0,
                    int y1, int step = 2) {
  int n = 0;
  for (int y = y0; y < y1; y += step)
    for (int x = x0; x < x1; x += step) {
      bool d = false;
      for (int c = 0; c < 3; ++c) d = d || std::abs(int(a.at(x, y)[c]) - int(b.at(x, y)[c])) > 2;
      n += d ? 1 : 0;
    }
  return n;
}

}  // namespace

TEST_CASE("render writes the plain globe to a PNG", "[cli][render]") {
  const fs::path png = scratch() / "globe.png";
  const fs::path stats = scratch() / "stats.json";
  const Run r = run("render --size 320x240 --camera=-72.5,32.7,20000 --layers globe,graticule,marker --out '" + png.string() +
                    "' --stats '" + stats.string() + "' --log-level warn");
  INFO(r.err);
  REQUIRE(r.code == 0);
  REQUIRE(r.out == png.string() + "\n");
  auto img = atmo::io::readImage(png);
  REQUIRE(img.ok());
  REQUIRE(img->width == 320);
  REQUIRE(img->height == 240);
  REQUIRE_FALSE(isSky(img->at(160, 100)));
  REQUIRE(isSky(img->at(0, 0)));
  REQUIRE(isSky(img->at(319, 239)));
  const std::string json = slurp(stats);
  for (const char* key : {"\"renderer\"", "\"vendor\"", "\"version\"", "\"passes\"", "\"gbuffer\"",
                          "\"present\"", "\"gpu_ms\"", "\"total_ms\"", "\"width\": 320"})
    REQUIRE(json.find(key) != std::string::npos);
}

TEST_CASE("bad options: one line naming the option, exit 2", "[cli][errors]") {
  const fs::path png = scratch() / "never.png";
  struct Case {
    std::string args, mention;
  };
  const Case cases[] = {
      {"render --size 0x0 --out " + png.string(), "--size"},
      {"render --size 12 --out " + png.string(), "--size"},
      {"render --camera 0,95,100 --out " + png.string(), "latitude"},
      {"render --camera 0,45 --out " + png.string(), "--camera"},
      {"render --camera 0,45,-3 --out " + png.string(), "range"},
      {"render --layers globe,clouds --out " + png.string(), "clouds"},
      {"render --vscale -1 --out " + png.string(), "--vscale"},
      {"render --vscale abc --out " + png.string(), "--vscale"},
      {"render --out", "--out"},
      {"render --size 10x10", "--out"},
      {"render --bogus --out " + png.string(), "--bogus"},
      {"render --out /no/such/folder/x.png", "does not exist"},
      {"render --max-sse 0 --out " + png.string(), "--max-sse"},
      {"render --sun 0,100 --out " + png.string(), "--sun"},
      {"render --sun east --out " + png.string(), "--sun"},
      {"render --layers terrain,terrain --out " + png.string(), "twice"},
      {"view --screenshot x.png", "--frames"},
      {"view --frames 0", "--frames"},
      {"render --iso '' --out " + png.string(), "--iso"},
      {"render --iso 1,1 --out " + png.string(), "twice"},
      {"render --iso 1:pink --out " + png.string(), "pink"},
      {"render --iso 1:red:2 --out " + png.string(), "opacity"},
      {"render --iso 1,2,3,4,5 --out " + png.string(), "up to 4"},
      {"render --iso abc --out " + png.string(), "abc"},
      {"render --iso-only --out " + png.string(), "--iso-only"},
      {"render --iso 1 --method paper --out " + png.string(), "adaptive"},
      {"render --grid 20x20x5 --slice 30000 --out " + png.string(), "--slice 30000"},
      {"render --grid 20x20x5 --slice 5000 --slice-opacity 0 --out " + png.string(),
       "--slice-opacity"},
      {"render --slice-tf magma --out " + png.string(), "--slice"},
      {"render --grid 20x20x5 --section \"-80,30;-70,30\" --section-opacity 1.5 --out " + png.string(),
       "--section-opacity 1.5"},
      {"render --section-opacity 0.5 --out " + png.string(), "--section"},
      {"render --translucent-layers 0 --out " + png.string(), "--translucent-layers 0"},
      {"render --translucent-layers 9 --out " + png.string(), "--translucent-layers 9"},
      {"render --slice 5000 --slice-range 5,1 --out " + png.string(), "--slice-range"},
      {"render --grid 20x20x5 --slice 5000 --slice-tf nosuch --out " + png.string(), "--slice-tf"},
      {"render --grid 20x20x5 --slice-pressure 500 --out " + png.string(), "not pressure"},
      {"render --slice 5000 --slice-pressure 500 --out " + png.string(), "one of them"},
      {"render --slice 5000 --slice-agl 500 --out " + png.string(), "one of them"},
      {"render --slice-agl -5 --out " + png.string(), "--slice-agl -5"},
      {"render --grid 20x20x5 --slice-agl 30000 --out " + png.string(), "--slice-agl 30000"},
      {"render /usr/share/ncarg/data/nug/rectilinear_grid_3D.nc --var t --slice-agl 1000 --log-level error --out " +
           png.string(),
       "does not say where its ground is"},
  };
  for (const auto& c : cases) {
    const Run r = run(c.args);
    INFO(c.args << " -> " << r.code << ": " << r.err);
    REQUIRE(r.code == 2);
    REQUIRE(lineCount(r.err) == 1);
    REQUIRE(r.err.find(c.mention) != std::string::npos);
  }
  REQUIRE_FALSE(fs::exists(png));
}

TEST_CASE("failures: one line, exit 1", "[cli][errors]") {
  const Run data = run("render /no/such/data --out " + (scratch() / "d.png").string());
  REQUIRE(data.code == 1);
  REQUIRE(lineCount(data.err) == 1);
  REQUIRE(data.err.find("/no/such/data") != std::string::npos);
  REQUIRE_FALSE(fs::exists(scratch() / "d.png"));

  // Globe files named on the command line must be readable.
  const fs::path bad = scratch() / "bad.geojson";
  std::ofstream(bad) << "{\"type\": \"Point\"";
  const std::pair<std::string, std::string> globeFailures[] = {
      {"--terrain /no/such/relief.cdf", "/no/such/relief.cdf"},
      {"--terrain /usr/share/ncarg/data/nug/rectilinear_grid_3D.nc", "rectilinear_grid_3D.nc"},
      {"--imagery /no/such/earth.jpg", "/no/such/earth.jpg"},
      {"--overlay " + bad.string(), bad.string()},
  };
  for (const auto& [args, mention] : globeFailures) {
    const Run r = run("render --size 64x48 --layers globe,terrain,imagery " + args + " --out " +
                      (scratch() / "g.png").string());
    INFO(args << " -> " << r.err);
    REQUIRE(r.code == 1);
    REQUIRE(lineCount(r.err) == 1);
    REQUIRE(r.err.find(mention) != std::string::npos);
    REQUIRE_FALSE(fs::exists(scratch() / "g.png"));
  }

  const Run noDisplay = run("view --frames 1", "env -u DISPLAY -u WAYLAND_DISPLAY");
  REQUIRE(noDisplay.code == 1);
  REQUIRE(lineCount(noDisplay.err) == 1);
  REQUIRE(noDisplay.err.find("no display") != std::string::npos);
}

TEST_CASE("without the data packages the scene still renders, one warning each",
          "[cli][render][globe]") {
  // ATMOGLOBE_SYSTEM_DATA stands in for /usr/share: an empty folder is a machine without
  // ferret-datasets, xplanet-images, gmt-gshhg-low and fonts-dejavu-core.
  const fs::path empty = scratch() / "no_packages";
  fs::create_directories(empty);
  const fs::path png = scratch() / "bare.png";
  const Run r = run("render --size 160x120 --grid 40x40x10 --out " + png.string(),
                    "env ATMOGLOBE_SYSTEM_DATA=" + empty.string());
  INFO(r.err);
  REQUIRE(r.code == 0);
  REQUIRE(fs::exists(png));
  for (const char* package : {"ferret-datasets", "xplanet-images", "gmt-gshhg-low",
                              "fonts-dejavu-core"})
    CHECK(r.err.find(package) != std::string::npos);
  // One line per missing thing: terrain, imagery, coastlines, borders, font.
  std::size_t warnings = 0;
  for (std::size_t at = r.err.find("[warning]"); at != std::string::npos;
       at = r.err.find("[warning]", at + 1))
    ++warnings;
  CHECK(warnings == 5);
}

TEST_CASE("info --json describes the synthetic storm", "[cli][info]") {
  const Run r = run("info synthetic:isabel --grid 50x40x20 --var TC --json");
  INFO(r.err);
  REQUIRE(r.code == 0);
  for (const char* key :
       {"\"source\": \"synthetic:isabel\"", "\"west_deg\": -83.0", "\"north_deg\": 41.7",
        "\"crosses_antimeridian\": false", "\"count\": 50", "\"count\": 40", "\"kind\": \"height\"",
        "\"min_m\": 35.0", "\"max_m\": 19835.0", "\"count\": 48", "\"first\": \"hour 01\"",
        "\"name\": \"TC\"", "\"units\": \"degC\"", "\"missing_fraction\""})
    REQUIRE(r.out.find(key) != std::string::npos);
  const Run human = run("info synthetic:isabel --grid 50x40x20 --var QCLOUD");
  REQUIRE(human.code == 0);
  REQUIRE(human.out.find("QCLOUD") != std::string::npos);
  const Run bad = run("info synthetic:isabel --grid 8x8x4 --var NOPE");
  REQUIRE(bad.code == 1);
  REQUIRE(lineCount(bad.err) == 1);
  REQUIRE(bad.err.find("QCLOUD") != std::string::npos);
  const Run grid = run("info synthetic:isabel --grid 8x8");
  REQUIRE(grid.code == 2);
}


TEST_CASE("without --var a picture draws QCLOUD where the data has it, else its first 3D "
          "variable", "[cli][real]") {
  // ECHAM5 (Debian's libncarg-data) holds rhumidity, var3 and t, no QCLOUD: before, every
  // command without --var failed on it ("no variable 'QCLOUD'").
  const std::string echam = "/usr/share/ncarg/data/nug/rectilinear_grid_3D.nc";
  const fs::path stats = scratch() / "default_var.json";
  const Run r = run("render '" + echam + "' --size 64x36 --layers volume --out '" +
                    (scratch() / "default_var.png").string() + "' --stats '" + stats.string() + "'");
  INFO(r.err);
  REQUIRE(r.code == 0);
  CHECK(r.err.find("no QCLOUD; drawing rhumidity, its first 3D variable") != std::string::npos);
  CHECK(nlohmann::json::parse(slurp(stats)).at("volume").at("variable") == "rhumidity");
  const Run probe = run("probe '" + echam + "' --at 10,45,5000 --log-level warn");
  INFO(probe.err);
  CHECK(probe.code == 0);
  // The storm has QCLOUD: drawn as before, nothing said.
  const Run storm = run("render synthetic:isabel --grid 24x24x8 --size 48x27 --layers volume --out '" +
                        (scratch() / "default_storm.png").string() + "' --stats '" +
                        stats.string() + "'");
  REQUIRE(storm.code == 0);
  CHECK(storm.err.find("no QCLOUD") == std::string::npos);
  CHECK(nlohmann::json::parse(slurp(stats)).at("volume").at("variable") == "QCLOUD");
  // The help says the rule.
  CHECK(run("render --help").out.find("QCLOUD where the data has it, else its first 3D variable") !=
        std::string::npos);
}

TEST_CASE("the track is drawn where the data has a storm, said but not warned where not",
          "[cli][wrf][real]") {
  // The Lambert file's domain is the Tibetan Plateau: no storm (data/track.hpp). By default
  // the track layer is left out with a line of information; asked for, it is a warning.
  const std::string lambert = std::string(ATMO_SOURCE_DIR) + "/tests/data/wrf/lambert_d01_cropped.nc";
  const std::string out = " --size 48x27 --var QVAPOR --out '" + (scratch() / "track.png").string() + "'";
  const Run plain = run("render '" + lambert + "'" + out);
  INFO(plain.err);
  REQUIRE(plain.code == 0);
  CHECK(plain.err.find("[info] no storm track:") != std::string::npos);
  CHECK(plain.err.find("no storm in 'P'") != std::string::npos);
  CHECK(plain.err.find("[warning] track") == std::string::npos);
  const Run asked = run("render '" + lambert + "'" + out + " --layers globe,volume,track");
  REQUIRE(asked.code == 0);
  CHECK(asked.err.find("[warning] track: ") != std::string::npos);
}

TEST_CASE("every transfer-function option's help lists the presets --tf's error lists",
          "[cli]") {
  // The error's list: "'nope': unknown preset; expected cloud, ... or a .json file".
  const Run bad = run("render synthetic:isabel --grid 8x8x4 --tf nope --out '" +
                      (scratch() / "never.png").string() + "'");
  REQUIRE(bad.code == 2);
  const std::size_t from = bad.err.find("expected ") + 9, to = bad.err.find(" or a .json");
  REQUIRE(to != std::string::npos);
  const std::string list = bad.err.substr(from, to - from);
  CHECK(std::count(list.begin(), list.end(), ',') >= 4);  // five presets
  for (const char* command : {"render", "view", "record", "section", "bench"}) {
    const std::string help = run(std::string(command) + " --help").out;
    INFO(command);
    CHECK(help.find("a preset (" + list + ") or FILE.json") != std::string::npos);
  }
  // And DATA is said one way everywhere: files, folders and the synthetic data alike.
  for (const char* command : {"render", "view", "record", "section", "probe", "info", "bench",
                              "cache", "make-isabel", "trace"}) {
    const std::string help = run(std::string(command) + " --help").out;
    INFO(command);
    if (help.find("DATA") == std::string::npos) continue;  // (make-isabel takes none)
    CHECK(help.find("A NetCDF file (CF or WRF output), a folder of Isabel") != std::string::npos);
  }
}

TEST_CASE("info --json agrees with ncdump on the real files", "[cli][info][real]") {
  struct RealFile {
    std::string path, lon, lat, vertical, time, kind;
    bool depth;
  };
  const RealFile files[] = {
      {"/usr/share/ncarg/data/nug/rectilinear_grid_3D.nc", "lon", "lat", "lev", "time",
       "pressure", false},
      {"/usr/share/ferret-vis/data/ocean_atlas_subset.nc", "XAX_SUBSET", "YAX_SUBSET",
       "ZAXLEVIT19", "TIME", "depth", true},
  };
  for (const auto& f : files) {
    INFO(f.path);
    const Run info = run("info '" + f.path + "' --json --log-level off");
    REQUIRE(info.code == 0);
    const auto j = nlohmann::json::parse(info.out);
    const std::string header = atmo::test::shellOutput("ncdump -h '" + f.path + "'");
    // Counts: ncdump's dimension lengths (ocean_atlas's longitudes do not repeat a column).
    CHECK(j["axes"]["lon"]["count"].get<std::size_t>() == atmo::test::ncdumpDim(header, f.lon));
    CHECK(j["axes"]["lat"]["count"].get<std::size_t>() == atmo::test::ncdumpDim(header, f.lat));
    CHECK(j["axes"]["vertical"]["count"].get<std::size_t>() == atmo::test::ncdumpDim(header, f.vertical));
    CHECK(j["axes"]["time"]["count"].get<std::size_t>() == atmo::test::ncdumpDim(header, f.time));
    CHECK(j["axes"]["vertical"]["kind"] == f.kind);
    // Latitudes: the extremes of ncdump's values (to the 1e-9° the conversions keep).
    const auto lat = atmo::test::ncdumpValues(f.path, f.lat);
    CHECK(j["axes"]["lat"]["min_deg"].get<double>() ==
          Approx(*std::min_element(lat.begin(), lat.end())).margin(1e-9));
    CHECK(j["axes"]["lat"]["max_deg"].get<double>() ==
          Approx(*std::max_element(lat.begin(), lat.end())).margin(1e-9));
    if (f.depth) {
      // Depths positive down become negative altitudes.
      const auto z = atmo::test::ncdumpValues(f.path, f.vertical);
      CHECK(j["axes"]["vertical"]["min_m"].get<double>() ==
            Approx(-*std::max_element(z.begin(), z.end())).margin(1e-9));
    }
    // Every variable info lists is one ncdump shows, with ncdump's units.
    for (const auto& v : j["variables"]) {
      const std::string name = v["name"].get<std::string>();
      CHECK(header.find(" " + name + "(") != std::string::npos);
      if (!v["units"].get<std::string>().empty())
        CHECK(header.find(name + ":units = \"" + v["units"].get<std::string>() + "\"") !=
              std::string::npos);
    }
  }
}

TEST_CASE("make-isabel writes raw bricks that info reads back", "[cli][make-isabel]") {
  const fs::path dir = scratch() / "isabel_raw";
  fs::remove_all(dir);
  const Run w = run("make-isabel --out '" + dir.string() +
                    "' --format raw --steps 2-3 --vars QCLOUD,W --grid 30x20x10");
  INFO(w.err);
  REQUIRE(w.code == 0);
  REQUIRE(fs::file_size(dir / "QCLOUDf02.bin") == 30 * 20 * 10 * 4);
  REQUIRE(fs::exists(dir / "Wf03.bin"));
  REQUIRE_FALSE(fs::exists(dir / "QCLOUDf01.bin"));
  REQUIRE(w.err.find("4/4 steps written") != std::string::npos);  // progress
  const Run i = run("info '" + dir.string() + "' --json");
  REQUIRE(i.code == 0);
  REQUIRE(i.out.find("\"first\": \"hour 02\"") != std::string::npos);
  REQUIRE(i.out.find("\"name\": \"W\"") != std::string::npos);
  for (const char* bad :
       {"--steps 0-3", "--steps 5-2", "--steps 1-49", "--vars QCLOUD,NOPE", "--format tiff"}) {
    const Run b = run("make-isabel --out '" + (scratch() / "never").string() + "' " + bad);
    INFO(bad << ": " << b.err);
    REQUIRE(b.code == 2);
    REQUIRE(lineCount(b.err) == 1);
  }
  REQUIRE_FALSE(fs::exists(scratch() / "never"));
}

TEST_CASE("make-global writes a chunked global file that info and render read back, at a level",
          "[cli][make-global][levels]") {
  const fs::path file = scratch() / "global.nc";
  fs::remove(file);
  const Run w = run("make-global --out '" + file.string() + "' --grid 120x60x10 --steps 2-3");
  INFO(w.err);
  REQUIRE(w.code == 0);
  REQUIRE(w.err.find("2/2 steps written") != std::string::npos);  // progress, by slabs
  const Run i = run("info '" + file.string() + "' --json");
  REQUIRE(i.code == 0);
  REQUIRE(i.out.find("\"name\": \"QCLOUD\"") != std::string::npos);
  REQUIRE(i.out.find("120") != std::string::npos);
  // Small enough to draw whole; its coarsest level is where 59 row cells become one.
  const auto levels = nlohmann::json::parse(i.out).at("levels");
  CHECK(levels.at("viewer") == 0);
  CHECK(levels.at("picture") == 0);
  CHECK(levels.at("coarsest") == 6);
  // The file read back through a level: 120 around becomes 60, 59 row cells become 30 (31
  // rows), the 10 levels kept.
  const fs::path png = scratch() / "global_l1.png", stats = scratch() / "global_l1.json";
  const Run r = run("render '" + file.string() + "' --level 1 --size 160x90 --out '" +
                    png.string() + "' --stats '" + stats.string() + "'");
  INFO(r.err);
  REQUIRE(r.code == 0);
  const auto j = nlohmann::json::parse(slurp(stats));
  CHECK(j.at("level").at("level") == 1);
  CHECK(j.at("level").at("grid") == nlohmann::json::array({60, 31, 10}));
  for (const char* bad : {"--steps 0-3", "--steps 1-9", "--vars NOPE", "--grid 1x10x10"}) {
    const Run b = run("make-global --out '" + (scratch() / "never.nc").string() + "' " + bad);
    INFO(bad << ": " << b.err);
    CHECK(b.code == 2);
    CHECK(lineCount(b.err) == 1);
  }
  const Run notNc = run("make-global --out '" + (scratch() / "never.png").string() + "'");
  CHECK(notNc.code == 2);
  CHECK_FALSE(fs::exists(scratch() / "never.nc"));

  // Its levels built ahead into a cache folder: every level from 1, once; then kept.
  const fs::path cache = scratch() / "level_cache";
  fs::remove_all(cache);
  const std::string env = "ATMOGLOBE_CACHE_DIR=" + cache.string();
  const Run c = run("cache '" + file.string() + "' --from-level 1 --steps 0:1", env);
  INFO(c.err);
  REQUIRE(c.code == 0);
  CHECK(c.out.find("levels 1 and coarser: 6 built, 0 already kept") != std::string::npos);
  std::size_t kept = 0;
  for (const auto& e : fs::recursive_directory_iterator(cache)) kept += e.path().extension() == ".lvl";
  CHECK(kept == 6);  // QCLOUD levels 1 to 6 of one step (59 row cells are 1 at level 6)
  const Run again = run("cache '" + file.string() + "' --from-level 1 --steps 0:1", env);
  CHECK(again.out.find("0 built, 6 already kept") != std::string::npos);
  for (const char* bad : {"--steps 1:9", "--shard 2/2", "--from-level 0", "--var NOPE"}) {
    const Run b = run("cache '" + file.string() + "' " + bad, env);
    INFO(bad << ": " << b.err);
    CHECK(b.code == 2);
    CHECK(lineCount(b.err) == 1);
  }
  const Run synthetic = run("cache synthetic:isabel", env);
  CHECK(synthetic.code == 1);
  CHECK(synthetic.err.find("not a data file whose levels can be kept") != std::string::npos);
}

TEST_CASE("the viewer draws a still view from the detail it wants, the level while moving",
          "[cli][levels][window][view]") {
  requireDisplay();
  // The texture limit lowered to 64: the 120-column global file is drawn at level 1 (60×31).
  // Held still 1500 km above 180°, the window reads the few columns in view at level 0 and
  // shows them: the screenshot is render's picture of that view (from the file's points), not
  // level 1's.
  const fs::path file = scratch() / "global_detail.nc";
  fs::remove(file);
  REQUIRE(run("make-global --out '" + file.string() + "' --grid 120x60x10 --steps 1-1").code == 0);
  const std::string view =
      " --camera 180,5,1500,0,-90 --layers volume --range 0,0.001 --size 960x540 --log-level warn";
  const std::string env = "ATMOGLOBE_MAX_3D_TEXTURE_SIZE=64 ATMOGLOBE_CACHE_DIR=off";
  const fs::path shot = scratch() / "detail_view.png", part = scratch() / "detail_render.png";
  const fs::path level1 = scratch() / "detail_level1.png";
  const fs::path stats = scratch() / "detail_view.json";
  const Run v = run("view '" + file.string() + "'" + view + " --frames 20 --screenshot '" +
                        shot.string() + "' --stats '" + stats.string() + "'",
                    env);
  INFO(v.err);
  REQUIRE(v.code == 0);
  const auto j = nlohmann::json::parse(slurp(stats));
  CHECK(j.at("level").at("level") == 1);
  REQUIRE(j.contains("detail"));
  CHECK(j.at("detail").at("level") == 0);
  CHECK(j.at("detail").contains("window"));
  CHECK(j.at("memory_peak").at("within_budget") == true);
  REQUIRE(run("render '" + file.string() + "'" + view + " --out '" + part.string() + "'", env)
              .code == 0);
  REQUIRE(run("render '" + file.string() + "'" + view + " --level 1 --out '" + level1.string() +
                  "'",
              env)
              .code == 0);
  auto a = atmo::io::readImage(shot);
  auto b = atmo::io::readImage(part);
  auto c = atmo::io::readImage(level1);
  REQUIRE(a.ok());
  REQUIRE(b.ok());
  REQUIRE(c.ok());
  // Right of the panel, above the colour bar; 2 levels for the window's GL against EGL's.
  CHECK(differingPixels(*a, *b, 470, 960, 0, 460, 1) == 0);
  // Level 1's picture is another one: the test can tell them apart.
  CHECK(differingPixels(*a, *c, 470, 960, 0, 460, 1) > 1000 / 3);
  // Flying a path, the view never holds still: the level is drawn, no detail read.
  const fs::path path = scratch() / "detail_path.json";
  std::ofstream(path) << R"({"format": "atmoglobe camera path", "version": 1,
    "film": {"fps": 10, "size": "960x540"},
    "keys": [
      {"time_s": 0, "camera": {"lon_deg": 178, "lat_deg": 5, "range_km": 1500, "heading_deg": 0, "pitch_deg": -90}},
      {"time_s": 20, "camera": {"lon_deg": -178, "lat_deg": 5, "range_km": 1500, "heading_deg": 0, "pitch_deg": -90}}]})";
  const Run flying = run("view '" + file.string() + "'" + view + " --path '" + path.string() +
                             "' --play-path --frames 15 --stats '" + stats.string() + "'",
                         env);
  INFO(flying.err);
  REQUIRE(flying.code == 0);
  CHECK_FALSE(nlohmann::json::parse(slurp(stats)).contains("detail"));
}

TEST_CASE("a picture of a grid too large to draw whole draws the part in view from the file's "
          "own points",
          "[cli][levels][window]") {
  // The texture limit lowered to 64 (the environment, as in tests/bad_inputs): the 120-column
  // global file no longer fits whole. A camera 1500 km above 180° sees a few of its 3° columns,
  // across the seam: that part is read from the file at level 0, and drawn as the whole grid
  // draws there.
  const fs::path file = scratch() / "global_window.nc";
  fs::remove(file);
  REQUIRE(run("make-global --out '" + file.string() + "' --grid 120x60x10 --steps 1-1 --vars T").code == 0);
  const std::string view =
      " --camera 180,5,1500,0,-90 --layers volume --var T --range 200,300 --size 160x90";
  const fs::path part = scratch() / "window.png", whole = scratch() / "window_whole.png";
  const fs::path stats = scratch() / "window.json";
  const Run w = run("render '" + file.string() + "'" + view + " --out '" + part.string() +
                        "' --stats '" + stats.string() + "'",
                    "ATMOGLOBE_MAX_3D_TEXTURE_SIZE=64 ATMOGLOBE_CACHE_DIR=off");
  INFO(w.err);
  REQUIRE(w.code == 0);
  CHECK(w.err.find("of its columns in view") != std::string::npos);  // said, with its size
  const auto j = nlohmann::json::parse(slurp(stats)).at("level");
  CHECK(j.at("level") == 0);
  REQUIRE(j.contains("window"));
  const auto window = j.at("window");  // first column, first row, columns, rows
  CHECK(window.at(2).get<int>() <= 64);
  CHECK(window.at(0).get<int>() + window.at(2).get<int>() > 120);  // over the seam
  const Run h = run("render '" + file.string() + "'" + view + " --out '" + whole.string() + "'",
                    "ATMOGLOBE_CACHE_DIR=off");
  REQUIRE(h.code == 0);
  auto a = atmo::io::readImage(part);
  auto b = atmo::io::readImage(whole);
  REQUIRE(a.ok());
  REQUIRE(b.ok());
  // The same picture: the two textures hold the same points, and a point's coordinate in each
  // differs by float rounding only (a fraction of a cell's 1e-7), which can move a channel by
  // one level where the transfer function is steep; 2 allows for the driver.
  int drawn = 0;
  for (int y = 0; y < 90; ++y)
    for (int x = 0; x < 160; ++x)
      drawn += b->at(x, y)[3] > 0 && (b->at(x, y)[0] > 0 || b->at(x, y)[1] > 0);
  CHECK(drawn > 1000);  // the volume fills the view
  CHECK(differingPixels(*a, *b, 0, 160, 0, 90, 1) == 0);
  // Asked for the file's level (--level 0), past the texture limit as a whole: drawn over the
  // part in view, the same picture.
  const fs::path forced = scratch() / "window_forced.png";
  const Run f = run("render '" + file.string() + "'" + view + " --level 0 --out '" +
                        forced.string() + "' --stats '" + stats.string() + "'",
                    "ATMOGLOBE_MAX_3D_TEXTURE_SIZE=64 ATMOGLOBE_CACHE_DIR=off");
  INFO(f.err);
  REQUIRE(f.code == 0);
  CHECK(nlohmann::json::parse(slurp(stats)).at("level").contains("window"));
  auto asked = atmo::io::readImage(forced);
  REQUIRE(asked.ok());
  CHECK(differingPixels(*asked, *b, 0, 160, 0, 90, 1) == 0);

  // A path's frames (record) share one choice: the part any frame sees, here a flight over
  // the seam, drawn from the file's points as the whole grid draws every frame.
  const fs::path path = scratch() / "seam_path.json";
  std::ofstream(path) << R"({"format": "atmoglobe camera path", "version": 1,
    "film": {"fps": 3, "size": "96x54"},
    "keys": [
      {"time_s": 0, "camera": {"lon_deg": 177, "lat_deg": 5, "range_km": 1500, "heading_deg": 0, "pitch_deg": -90}},
      {"time_s": 1, "camera": {"lon_deg": -177, "lat_deg": 8, "range_km": 1200, "heading_deg": 30, "pitch_deg": -70}}]})";
  const std::string film = "record '" + path.string() + "' '" + file.string() +
                           "' --layers volume --var T --range 200,300 --out ";
  const fs::path framesPart = scratch() / "seam_part", framesWhole = scratch() / "seam_whole";
  fs::remove_all(framesPart);
  fs::remove_all(framesWhole);
  const Run rp = run(film + "'" + framesPart.string() + "'",
                     "ATMOGLOBE_MAX_3D_TEXTURE_SIZE=64 ATMOGLOBE_CACHE_DIR=off");
  INFO(rp.err);
  REQUIRE(rp.code == 0);
  CHECK(rp.err.find("of its columns in view") != std::string::npos);
  REQUIRE(run(film + "'" + framesWhole.string() + "'", "ATMOGLOBE_CACHE_DIR=off").code == 0);
  for (const char* frameName : {"frame_000000.png", "frame_000001.png", "frame_000002.png",
                                "frame_000003.png"}) {
    INFO(frameName);
    auto fa = atmo::io::readImage(framesPart / frameName);
    auto fb = atmo::io::readImage(framesWhole / frameName);
    REQUIRE(fa.ok());
    REQUIRE(fb.ok());
    CHECK(differingPixels(*fa, *fb, 0, 96, 0, 54, 1) == 0);
  }
}

// A CSV file as rows of cells by column name (the header's), so that a test names the columns
// it reads; the header itself too.
struct Csv {
  std::vector<std::string> header;
  std::vector<std::map<std::string, std::string>> rows;
};
Csv readCsv(const std::string& text) {
  auto split = [](const std::string& line) {
    std::vector<std::string> cells;
    std::stringstream row(line);
    for (std::string cell; std::getline(row, cell, ',');) cells.push_back(cell);
    if (!line.empty() && line.back() == ',') cells.push_back("");
    return cells;
  };
  std::istringstream in(text);
  Csv csv;
  std::string line;
  std::getline(in, line);
  csv.header = split(line);
  while (std::getline(in, line)) {
    const auto cells = split(line);
    REQUIRE(cells.size() == csv.header.size());
    std::map<std::string, std::string> row;
    for (std::size_t i = 0; i < cells.size(); ++i) row[csv.header[i]] = cells[i];
    csv.rows.push_back(row);
  }
  return csv;
}

TEST_CASE("bench --quick writes the results table with finite errors", "[cli][bench]") {
  const fs::path dir = scratch() / "bench";
  fs::remove_all(dir);
  const Run r = run("bench --out '" + dir.string() +
                    "' --quick --grid 40x40x16 --size 64x48 --log-level warn");
  INFO(r.err);
  REQUIRE(r.code == 0);
  const Csv results = readCsv(slurp(dir / "results.csv"));
  // The columns documented in docs/BENCHMARKS.md, in their order: the first seventeen as
  // before the workloads, then the workload's and the covered errors.
  const std::vector<std::string> columns = {
      "method",        "setting",    "format",       "distance_km",  "vscale",
      "width",         "height",     "gpu_ms_median", "gpu_ms_min",  "gpu_ms_max",
      "covered_pixels", "samples_per_pixel", "rmse",  "max_err",     "psnr",
      "renderer",      "configuration", "suite",     "workload",     "view",
      "heading_deg",   "pitch_deg",  "rmse_covered", "p99_err",      "max_err_covered",
      "covered_fraction", "covered_enough"};
  REQUIRE(results.header == columns);
  int paper128 = 0, adaptive05 = 0, cartesian = 0, sharpCovered = 0;
  std::map<std::string, int> isoRows;  // the isosurface suite's configurations
  for (const auto& row : results.rows) {
    if (row.at("suite") == "iso") {
      isoRows[row.at("configuration")] += 1;
      REQUIRE(row.at("workload") == "iso-storm");
    }
    const bool fig13 = row.at("suite") == "fig13";
    paper128 += fig13 && row.at("method") == "paper" && row.at("setting") == "128";
    adaptive05 += fig13 && row.at("method") == "adaptive" && row.at("setting") == "0.5";
    cartesian += row.at("method") == "cartesian";
    // The label names the configuration that ran: the codec reads back what it wrote.
    if (row.at("method") == "adaptive") REQUIRE(row.at("configuration") == "adaptive/0.5");
    if (row.at("method") == "adaptive-iso") REQUIRE(row.at("configuration") == "adaptive/0.5/iso");
    if (row.at("method") == "adaptive-isoonly")
      REQUIRE(row.at("configuration") == "adaptive/0.5/iso-only");
    for (const char* c : {"rmse", "max_err", "rmse_covered", "p99_err", "max_err_covered",
                          "covered_fraction"})
      REQUIRE(std::isfinite(std::stod(row.at(c))));
    // Covered errors never exceed the whole picture's largest error.
    REQUIRE(std::stod(row.at("max_err_covered")) <= std::stod(row.at("max_err")));
    REQUIRE(std::stod(row.at("p99_err")) <= std::stod(row.at("max_err_covered")));
    // A GPU time was measured (its value is not asserted).
    REQUIRE(std::stod(row.at("gpu_ms_median")) > 0.0);
    // The oblique view with the sharp transfer function, where methods differ, has pixels
    // to measure over.
    if (row.at("workload") == "explore-storm-sharp") {
      REQUIRE(row.at("suite") == "explore");
      REQUIRE(std::stod(row.at("pitch_deg")) == Approx(-50.0));
      sharpCovered += row.at("covered_enough") == "1";
    }
  }
  // Quick mode still runs paper/128 and the default adaptive setting at every fig13 view
  // (2 × 2), and both on the oblique sharp view.
  REQUIRE(paper128 == 4);
  REQUIRE(adaptive05 == 4);
  REQUIRE(cartesian == 4);
  REQUIRE(sharpCovered == 2);
  // The isosurface suite: the volume alone, with its surface, and the surface alone, once
  // each at its one quick view.
  CHECK(isoRows == std::map<std::string, int>{
                       {"adaptive/0.5", 1}, {"adaptive/0.5/iso", 1}, {"adaptive/0.5/iso-only", 1}});
  const std::string summary = slurp(dir / "summary.md");
  for (const char* part : {"Cartesian-resampling baseline", "time ratio", "## Workload fig13",
                           "## Workload explore-storm-sharp", "## Workload iso-storm",
                           "rmse_covered"})
    REQUIRE(summary.find(part) != std::string::npos);
  // The Pareto front of each workload: at least one is on it, and one on it is never both
  // slower and less accurate than another of its workload.
  const Csv pareto = readCsv(slurp(dir / "pareto.csv"));
  REQUIRE(pareto.header == std::vector<std::string>{"configuration", "gpu_ms_median",
                                                    "rmse_median", "on_front", "workload",
                                                    "rmse_covered_median", "p99_err_median",
                                                    "error"});
  std::map<std::string, std::vector<std::array<double, 3>>> points;
  for (const auto& row : pareto.rows)
    points[row.at("workload")].push_back({std::stod(row.at("gpu_ms_median")),
                                          std::stod(row.at("error")),
                                          std::stod(row.at("on_front"))});
  REQUIRE(points["fig13"].size() == 3);  // paper/128, adaptive/0.5, the Cartesian baseline
  REQUIRE(points["explore-storm-sharp"].size() == 2);
  for (const auto& [workload, front] : points) {
    for (const auto& a : front)
      for (const auto& b : front)
        if (a[2] == 1.0)
          REQUIRE_FALSE((b[0] <= a[0] && b[1] <= a[1] && (b[0] < a[0] || b[1] < a[1])));
    REQUIRE(std::any_of(front.begin(), front.end(), [](const auto& p) { return p[2] == 1.0; }));
  }
  // fig13's three, the sharp view's two, the isosurface suite's three.
  REQUIRE(readCsv(slurp(dir / "curves.csv")).rows.size() == 8);
}

TEST_CASE("bench --only runs the configurations named, and rejects others", "[cli][bench]") {
  const fs::path dir = scratch() / "bench-only";
  fs::remove_all(dir);
  const Run r = run("bench --out '" + dir.string() +
                    "' --only paper/32,adaptive/1/no-preint,adaptive/1/whole-mesh,"
                    "adaptive/1/no-early-stop,adaptive/1/half,adaptive/1/no-faces --suite fig13 "
                    "--distances 5000 "
                    "--vscales 10 "
                    "--grid 40x40x16 --size 48x36 --log-level warn");
  INFO(r.err);
  REQUIRE(r.code == 0);
  const std::string csv = slurp(dir / "results.csv");
  REQUIRE(csv.find("\npaper,32,r32f,5000,10,") != std::string::npos);
  REQUIRE(csv.find("\nadaptive-nopreint,1,r32f,5000,10,") != std::string::npos);
  REQUIRE(csv.find("\nadaptive-wholemesh,1,r32f,5000,10,") != std::string::npos);
  REQUIRE(csv.find("\nadaptive-noearlystop,1,r32f,5000,10,") != std::string::npos);
  // The half-size frame is scaled up and compared at the full size.
  REQUIRE(csv.find("\nadaptive-half,1,r32f,5000,10,48,36,") != std::string::npos);
  REQUIRE(csv.find("\nadaptive-nofaces,1,r32f,5000,10,") != std::string::npos);
  REQUIRE(std::count(csv.begin(), csv.end(), '\n') == 7);  // the header and six rows
  // Where the time went, per pass.
  REQUIRE(slurp(dir / "passes.csv").find("paper/32,5000,10,raycast,") != std::string::npos);
  // Not --quick: the reference's own error at the (one) view.
  const std::string summary = slurp(dir / "summary.md");
  REQUIRE(summary.find("## The reference's own error") != std::string::npos);
  REQUIRE(summary.find("| fig13 | 5000 km | 10 |") != std::string::npos);
  for (const char* bad : {"--only adaptive/0", "--only paper/12.5", "--only sideways/2",
                          "--only adaptive/1/r12", "--only adaptive/1/whole", "--distances 0",
                          "--vscales -1", "--suite fig14", "--frames 0"}) {
    const Run b = run("bench --out '" + (scratch() / "never").string() + "' " + bad);
    INFO(bad << ": " << b.err);
    REQUIRE(b.code == 2);
    REQUIRE(lineCount(b.err) == 1);
  }
  REQUIRE_FALSE(fs::exists(scratch() / "never"));
}

TEST_CASE("bench --suite scale: each grid drawn as render draws it, against its own points",
          "[cli][bench]") {
  // Two grids of the same region, one within the texture limit (lowered to 64 by the
  // environment) and one past it, at the three distances and 1 px (--quick). The timings are
  // the benchmark's to report; here the rows hold together.
  const fs::path dir = scratch() / "bench-scale", data = scratch() / "scale-data";
  fs::remove_all(dir);
  fs::remove_all(data);
  for (const char* grid : {"48x48x10", "160x160x10"})
    REQUIRE(run("make-isabel --format nc --steps 1-1 --vars QCLOUD --grid " + std::string(grid) +
                " --out '" + (data / grid).string() + "'")
                .code == 0);
  const std::string files = (data / "48x48x10" / "isabel.nc").string() + "," +
                            (data / "160x160x10" / "isabel.nc").string();
  const std::string env = "ATMOGLOBE_MAX_3D_TEXTURE_SIZE=64 ATMOGLOBE_CACHE_DIR=off";
  // (The distances in any order: the views are named far to near.)
  const Run r = run("bench --suite scale --quick --scale-data '" + files + "' --out '" +
                        dir.string() + "' --size 96x72 --distances 150,3000,800 --log-level warn "
                        "--scale-drawings levels,bricks,bricks-pixels",
                    env);
  INFO(r.err);
  REQUIRE(r.code == 0);
  const Csv csv = readCsv(slurp(dir / "scale.csv"));
  REQUIRE(csv.rows.size() == 18);  // two grids, three views, 1 px, levels and two brick rules
  std::map<std::string, const std::map<std::string, std::string>*> large, bricks, byPixels;
  for (const auto& row : csv.rows) {
    INFO(row.at("data") << " " << row.at("view") << " " << row.at("drawing"));
    if (row.at("drawing").starts_with("bricks")) {
      // Bricks of the file's grid, whatever the texture limit (a pool's slots are 33 texels).
      CHECK(std::stoul(row.at("drawn_nx")) == std::stoul(row.at("nx")));
      CHECK(std::stoul(row.at("bricks")) > 0);
      CHECK(std::stod(row.at("bricks_pixel_error")) == 1.0);
      if (row.at("nx") == "160")
        (row.at("drawing") == "bricks" ? bricks : byPixels)[row.at("view").substr(0, row.at("view").find(' '))] = &row;
      continue;
    }
    REQUIRE(row.at("drawing") == "levels");
    CHECK(std::stod(row.at("pixel_error")) == 1.0);
    CHECK(std::stod(row.at("seconds_to_picture")) > 0.0);
    CHECK(std::stod(row.at("frame_ms")) >= std::stod(row.at("gpu_ms")) * 0.5);
    CHECK(std::stoull(row.at("resident_bytes")) > 0);
    CHECK(std::isfinite(std::stod(row.at("rmse"))));
    CHECK(std::isfinite(std::stod(row.at("filtered_rmse_covered"))));
    // Drawn within the texture limit; the reference from the file's own points over the
    // part in view, more of them than a coarser level's picture holds.
    CHECK(std::stoul(row.at("drawn_nx")) <= 64);
    CHECK(std::stoul(row.at("drawn_ny")) <= 64);
    if (row.at("level") != "0")
      CHECK(std::stoull(row.at("reference_points")) > std::stoull(row.at("drawn_points")));
    if (row.at("nx") == "160") large[row.at("view").substr(0, row.at("view").find(' '))] = &row;
  }
  REQUIRE(large.size() == 3);
  // The large grid: the far view from a coarse level, the near one from the file's points over
  // the part in view; the far picture reads the level built from the whole file, the near one
  // a window of it only.
  CHECK(large.at("far")->at("level") != "0");
  CHECK(large.at("near")->at("level") == "0");
  CHECK(large.at("near")->at("window") == "1");
  CHECK(std::stoull(large.at("near")->at("bytes_read")) < 160ull * 160 * 10 * 4);
  CHECK(std::stoull(large.at("near")->at("bytes_read")) > 0);
  // Drawn from the file's points, the near view differs from the reference by the march's
  // own error alone: on this coarse grid up close (10 levels 2 km apart at k = 5, 12 km cells)
  // measured at a covered RMSE of 1.0, and 0.7 on the small grid drawn whole; 2 allows for
  // the driver. A window that missed columns in view is off by tens of levels
  // (tests/reference/test_window.cpp), the far view's coarse level by 8.
  REQUIRE(std::stoul(large.at("near")->at("covered_pixels")) >= 100);
  CHECK(std::stod(large.at("near")->at("rmse_covered")) <= 2.0);
  // Both pictures pixel-filtered (--quick: 2x2 rays), the coarse level's picture is nearer the
  // file's points than one ray a pixel shows: the sub-pixel detail it averages away is what
  // the one-ray reference aliases.
  CHECK(std::stod(large.at("far")->at("filtered_rmse_covered")) <
        std::stod(large.at("far")->at("rmse_covered")));
  // From bricks: the near view at the file's points, the far one coarser by the pixel rule
  // alone, both within the same bound as the levels' near view (the same march over the same
  // values up close). Refined where the cloud function shows detail (the default), the far
  // view takes the file's points under the cloud and is nearer the reference than the pixel
  // rule's (volume/page_refinement.hpp).
  REQUIRE(bricks.size() == 3);
  REQUIRE(byPixels.size() == 3);
  CHECK(bricks.at("near")->at("level") == "0");
  CHECK(byPixels.at("far")->at("level") != "0");
  CHECK(bricks.at("far")->at("level") == "0");
  CHECK(std::stod(bricks.at("far")->at("rmse_covered")) < std::stod(byPixels.at("far")->at("rmse_covered")));
  REQUIRE(std::stoul(bricks.at("near")->at("covered_pixels")) >= 100);
  CHECK(std::stod(bricks.at("near")->at("rmse_covered")) <= 2.0);
  const std::string md = slurp(dir / "scale.md");
  CHECK(md.find("Far view at 1 px, levels: the 160x160 grid's frame") != std::string::npos);
  CHECK(md.find("Far view at 1 px, bricks: the 160x160 grid's frame") != std::string::npos);
  const Run drawing = run("bench --suite scale --scale-data '" + files + "' --scale-drawings "
                          "levels,tiles --out '" + (scratch() / "never").string() + "'");
  CHECK(drawing.code == 2);
  CHECK(drawing.err.find("--scale-drawings 'tiles': expected levels, bricks and/or bricks-pixels") !=
        std::string::npos);
  // No grids, or grids for another suite: refused before anything is drawn.
  const Run none = run("bench --suite scale --out '" + (scratch() / "never").string() + "'");
  CHECK(none.code == 2);
  CHECK(lineCount(none.err) == 1);
  CHECK(none.err.find("--scale-data") != std::string::npos);
  const Run other = run("bench --suite fig13 --scale-data '" + files + "' --out '" +
                        (scratch() / "never").string() + "'");
  CHECK(other.code == 2);
  CHECK(other.err.find("--scale-data: only for --suite scale") != std::string::npos);
  const Run missing = run("bench --suite scale --scale-data /nonexistent.nc --out '" +
                          (scratch() / "never").string() + "' --log-level warn");
  CHECK(missing.code != 0);
  CHECK(missing.err.find("/nonexistent.nc") != std::string::npos);
  CHECK_FALSE(fs::exists(scratch() / "never"));
}

TEST_CASE("bench --suite stability sweeps the global fields and the storm over the pole",
          "[cli][bench]") {
  // --quick: k = 200 only, the five views on each of the three fields (docs/BENCHMARKS.md).
  const fs::path dir = scratch() / "bench-stability";
  fs::remove_all(dir);
  const Run r = run("bench --out '" + dir.string() +
                    "' --quick --suite stability --size 48x36 --log-level warn");
  INFO(r.err);
  REQUIRE(r.code == 0);
  const Csv results = readCsv(slurp(dir / "results.csv"));
  std::map<std::string, int> rows;
  for (const auto& row : results.rows) {
    REQUIRE(row.at("suite") == "stability");
    REQUIRE(std::stod(row.at("vscale")) == 200.0);
    ++rows[row.at("workload")];
  }
  // adaptive/0.5 and paper/128 at five views of each field.
  CHECK(rows == std::map<std::string, int>{{"stability-echam5", 10},
                                          {"stability-global", 10},
                                          {"stability-storm-over-pole", 10}});
  CHECK(slurp(dir / "summary.md").find("## Workload stability-echam5") != std::string::npos);
}

TEST_CASE("WRF files: info, render and probe on both real files", "[cli][wrf][real]") {
  struct WrfFile {
    std::string name, projection;
    bool lattice;  // kept on a cone's lattice (neither is resampled horizontally any more)
    std::string altitude;  // inside the data's heights: Katrina's halved levels end at 5.6 km,
                           // the Tibetan Plateau's start at 4.5 km
  };
  const WrfFile files[] = {{"katrina_mercator_d02.nc", "Mercator (MAP_PROJ 3)", false, "3000"},
                           {"lambert_d01_cropped.nc", "Lambert conformal (MAP_PROJ 1)", true, "8000"}};
  for (const auto& f : files) {
    const std::string path = std::string(ATMO_SOURCE_DIR) + "/tests/data/wrf/" + f.name;
    INFO(path);
    const Run info = run("info '" + path + "' --json --log-level off");
    INFO(info.err);
    REQUIRE(info.code == 0);
    const auto j = nlohmann::json::parse(info.out);
    CHECK(j["map_grid"]["projection"].get<std::string>().rfind(f.projection, 0) == 0);
    CHECK(j["map_grid"]["worst_node_cells"].get<double>() < 0.01);
    CHECK(j["axes"]["vertical"]["kind"] == "terrain-following");
    // Each column's own levels, the file's nodes and no more (and --resample's fixed heights
    // with their error, below).
    CHECK(j["axes"]["vertical"]["sampled"] == "in each column");
    CHECK_FALSE(j["axes"]["vertical"].contains("resampling"));
    if (f.lattice) {  // (the Katrina nest moves: its steps are served on their union)
      CHECK(j["step"]["points"] == j["step"]["file_points"]);
      CHECK(j["step"]["served_as_the_file"] == true);
    }
    CHECK(j["axes"]["vertical"]["columns"]["lowest_m"].get<double>() <
          j["axes"]["vertical"]["min_m"].get<double>());
    const Run fixed = run("info '" + path + "' --json --resample --log-level off");
    REQUIRE(fixed.code == 0);
    const auto jf = nlohmann::json::parse(fixed.out);
    CHECK(jf["axes"]["vertical"]["sampled"] == "resampled");
    CHECK(jf["axes"]["vertical"].contains("resampling"));
    CHECK(jf["step"]["points"].get<double>() > 1.5 * j["step"]["points"].get<double>());
    CHECK_FALSE(j["axes"].contains("horizontal_resampling"));
    CHECK(j["lattice"].is_null() == !f.lattice);
    const std::string header = atmo::test::shellOutput("ncdump -h '" + path + "'");
    CHECK(j["axes"]["time"]["count"].get<std::size_t>() == atmo::test::ncdumpDim(header, "Time"));
    CHECK(j["axes"]["vertical"]["count"].get<std::size_t>() ==
          atmo::test::ncdumpDim(header, "bottom_top"));
    std::map<std::string, std::string> units;
    for (const auto& v : j["variables"]) units[v["name"]] = v["units"];
    for (const auto& [name, unit] : std::map<std::string, std::string>{
             {"tk", "K"}, {"tc", "degC"}, {"theta", "K"}, {"pressure", "hPa"}, {"z", "m"},
             {"ua", "m s-1"}, {"va", "m s-1"}, {"wa", "m s-1"}, {"wspd", "m s-1"}, {"rh", "%"}})
      CHECK(units[name] == unit);
    // A picture of the domain at k = 20, and values at its first node and off it.
    const auto lat = atmo::test::ncdumpValues(path, "XLAT", 1), lon = atmo::test::ncdumpValues(path, "XLONG", 1);
    const fs::path png = scratch() / (f.name + ".png");
    const Run r = run("render '" + path + "' --var QVAPOR --vscale 20 --size 160x90 --camera " +
                      std::to_string(lon[0] + 1.0) + "," + std::to_string(lat[0] + 1.0) +
                      ",900,0,-60 --layers globe,volume --out '" + png.string() + "' --log-level off");
    INFO(r.err);
    REQUIRE(r.code == 0);
    const auto image = atmo::io::readImage(png).value();
    CHECK(image.width == 160);
    const std::string at = std::to_string(lon[0] + 0.5) + "," + std::to_string(lat[0] + 0.5);
    const Run p = run("probe '" + path + "' --var tk --time 1 --at " + at + "," + f.altitude + " --at 0,0,0 --log-level off");
    INFO(p.err);
    REQUIRE(p.code == 0);
    std::istringstream rows(p.out);
    std::string inside, outside;
    std::getline(rows, inside);
    std::getline(rows, outside);
    INFO("probe printed: " << p.out);
    REQUIRE(inside.rfind(",") != std::string::npos);
    const double tk = std::stod(inside.substr(inside.rfind(',') + 1));
    CHECK(tk > 230.0);  // a temperature at 3 or 8 km, in kelvin
    CHECK(tk < 300.0);
    CHECK(outside == "0,0,0,outside");
    // An unknown variable: one line listing the valid ones, a usage error (exit 2).
    const Run bad = run("render '" + path + "' --var nosuch --out '" + (scratch() / "x.png").string() +
                        "' --log-level off");
    CHECK(bad.code == 2);
    CHECK(lineCount(bad.err) == 1);
    CHECK(bad.err.find("valid: ") != std::string::npos);
    CHECK_FALSE(fs::exists(scratch() / "x.png"));
  }
}

TEST_CASE("real files as scientists have them: info, render, probe and view on each class",
          "[cli][window][real]") {
  requireDisplay();
  // The two shared WRF files, and a small file of each class that used to fail (made from
  // tests/data/netcdf/*.cdl by ncgen): netCDF-4 string attributes, CAM's legacy hybrid
  // levels, non-CF time units, CF hybrid height and SLEVE levels. Each is opened by info, drawn by render, sampled by probe at
  // the middle of what info reports, and shown by the viewer, as a user would in turn.
  struct File {
    std::string path, var;
  };
  const std::string src = ATMO_SOURCE_DIR;
  const auto fromCdl = [&](const std::string& name, const std::string& kind) {
    const fs::path out = scratch() / (name + ".nc");
    REQUIRE(std::system(("ncgen -k " + kind + " -o '" + out.string() + "' '" + src +
                         "/tests/data/netcdf/" + name + ".cdl'").c_str()) == 0);
    return out.string();
  };
  const File files[] = {{src + "/tests/data/wrf/katrina_mercator_d02.nc", "QVAPOR"},
                        {src + "/tests/data/wrf/lambert_d01_cropped.nc", "tk"},
                        {fromCdl("string_attributes", "nc4"), "t"},
                        {fromCdl("hybrid_cam_legacy", "nc4"), "T"},
                        {fromCdl("hybrid_height", "nc4"), "theta"},
                        {fromCdl("sleve", "classic"), "theta"},
                        {fromCdl("noncf_time", "classic"), "t"}};
  for (const File& f : files) {
    INFO(f.path);
    const Run info = run("info '" + f.path + "' --json --log-level off");
    INFO(info.err);
    REQUIRE(info.code == 0);
    const auto j = nlohmann::json::parse(info.out);
    const auto& e = j.at("extent");
    const double lon = 0.5 * (e.at("west_deg").get<double>() + e.at("east_deg").get<double>());
    const double lat = 0.5 * (e.at("south_deg").get<double>() + e.at("north_deg").get<double>());
    const auto& v = j.at("axes").at("vertical");
    const double alt = 0.5 * (v.at("min_m").get<double>() + v.at("max_m").get<double>());
    CHECK(v.at("min_m").get<double>() >= -1.0);  // never drawn underground
    const fs::path png = scratch() / "class.png";
    fs::remove(png);
    const std::string camera = std::to_string(lon) + "," + std::to_string(lat) + ",3000,0,-70";
    const Run r = run("render '" + f.path + "' --var " + f.var + " --vscale 20 --size 96x54 --camera " +
                      camera + " --out '" + png.string() + "' --log-level off");
    INFO(r.err);
    REQUIRE(r.code == 0);
    CHECK(atmo::io::readImage(png).value().width == 96);
    const Run p = run("probe '" + f.path + "' --var " + f.var + " --at " + std::to_string(lon) + "," +
                      std::to_string(lat) + "," + std::to_string(alt) + " --log-level off");
    INFO(p.err << p.out);
    REQUIRE(p.code == 0);
    const std::string value = p.out.substr(p.out.rfind(',') + 1);
    CHECK(value.find("outside") == std::string::npos);
    CHECK(std::isfinite(std::stod(value)));
    const Run w = run("view '" + f.path + "' --var " + f.var + " --camera " + camera +
                      " --size 160x90 --frames 3 --log-level off");
    INFO(w.err);
    CHECK(w.code == 0);
  }
}

TEST_CASE("probe: values at points, missing below the terrain, outside off the data",
          "[cli][probe]") {
  const std::string base = "probe synthetic:isabel --grid 20x20x6 --time 24 --log-level warn ";
  // Over the storm at 3 km; over the Appalachians at 100 m (below the terrain); off the data.
  const Run r = run(base + "--at -74.5,30.5,3000 --at -80,37.5,100 --at 0,0,0");
  INFO(r.err);
  REQUIRE(r.code == 0);
  std::istringstream lines(r.out);
  std::vector<std::string> rows;
  for (std::string line; std::getline(lines, line);) rows.push_back(line);
  REQUIRE(rows.size() == 3);
  CHECK(rows[0].rfind("-74.5,30.5,3000,", 0) == 0);
  const double value = std::stod(rows[0].substr(rows[0].rfind(',') + 1));
  CHECK(value > 0.0);
  CHECK(value <= 0.00332);  // QCLOUD's range
  CHECK(rows[1] == "-80,37.5,100,missing");
  CHECK(rows[2] == "0,0,0,outside");
  // The same points from a file (header, comment and blank line skipped), as JSON.
  const fs::path points = scratch() / "points.csv";
  std::ofstream(points) << "lon,lat,alt_m\n# storm, ridge, away\n-74.5,30.5,3000\n\n"
                           "-80,37.5,100\n0,0,0\n";
  const Run j = run(base + "--points '" + points.string() + "' --json");
  INFO(j.err);
  REQUIRE(j.code == 0);
  const auto json = nlohmann::json::parse(j.out);
  CHECK(json.at("variable") == "QCLOUD");
  CHECK(json.at("units") == "kg/kg");
  REQUIRE(json.at("points").size() == 3);
  CHECK(json.at("points")[0].at("status") == "value");
  CHECK(json.at("points")[0].at("value").get<double>() == Approx(value).epsilon(1e-8));
  CHECK(json.at("points")[1].at("status") == "missing");
  CHECK(json.at("points")[1].at("value").is_null());
  CHECK(json.at("points")[2].at("status") == "outside");
  // Several variables at once (issue 39): each column the variable's own probe gives, in order.
  const Run many = run(base + "--var QCLOUD,TC,U --at -74.5,30.5,3000 --at 0,0,0");
  INFO(many.err);
  REQUIRE(many.code == 0);
  std::istringstream mlines(many.out);
  std::string first, second;
  std::getline(mlines, first);
  std::getline(mlines, second);
  CHECK(first.rfind(rows[0] + ",", 0) == 0);  // QCLOUD's value first, as asked alone
  const Run tc = run(base + "--var TC --at -74.5,30.5,3000");
  const Run u = run(base + "--var U --at -74.5,30.5,3000");
  const auto last = [](const std::string& line) { return line.substr(line.rfind(',') + 1); };
  CHECK(first == rows[0] + "," + last(tc.out.substr(0, tc.out.find('\n'))) + "," + last(u.out.substr(0, u.out.find('\n'))));
  CHECK(second == "0,0,0,outside,outside,outside");
  const Run mj = run(base + "--var QCLOUD,TC --at -74.5,30.5,3000 --json");
  REQUIRE(mj.code == 0);
  const auto mjson = nlohmann::json::parse(mj.out);
  CHECK(mjson.at("variables") == nlohmann::json::array({"QCLOUD", "TC"}));
  CHECK(mjson.at("points")[0].at("values").at("TC").get<double>() == Approx(std::stod(last(tc.out))));
  CHECK(mjson.at("points")[0].at("status").at("QCLOUD") == "value");
  const Run badVar = run(base + "--var QCLOUD,NOPE --at -74.5,30.5,3000");
  CHECK(badVar.code == 2);
  CHECK(badVar.err.find("NOPE") != std::string::npos);
  CHECK(lineCount(badVar.err) == 1);
}

TEST_CASE("help on every command", "[cli][help]") {
  // Each command with an option only it has: its help must be its own, not the top level's.
  const std::vector<std::pair<std::string, std::string>> commands = {
      {"view", "--screenshot"}, {"render", "--renderer"}, {"info", "--json"},
      {"make-isabel", "--format"}, {"bench", "--suite"}, {"probe", "--at"},
      {"section", "--points"}, {"record", "--supersample"}, {"make-global", "--vars"},
      {"cache", "--from-level"}, {"trace", "--pathlines"}};
  const Run top = run("--help");
  REQUIRE(top.code == 0);
  std::size_t listed = 0;  // the top help's subcommands: every one must be in the table above
  const std::size_t at = top.out.find("Subcommands:");
  REQUIRE(at != std::string::npos);
  std::istringstream lines(top.out.substr(at));
  for (std::string line; std::getline(lines, line);) listed += line.starts_with("  ") ? 1 : 0;
  CHECK(listed == commands.size());
  for (const auto& [command, option] : commands) {
    INFO(command);
    CHECK(top.out.find("\n  " + command + " ") != std::string::npos);
    const Run r = run(command + " --help");
    REQUIRE(r.code == 0);
    CHECK(r.out.find("Usage:") != std::string::npos);
    CHECK(r.out.find(" " + command + " ") != std::string::npos);
    CHECK(r.out.find(option) != std::string::npos);
  }
}

TEST_CASE("view under X: the data framed in the part of the window the panel leaves",
          "[cli][window]") {
  requireDisplay();
  // Two window sizes; the UI map gives the panel's rectangle and where the data's centre is
  // drawn. It lands in the middle of the free columns (right of the panel and a 2 % margin),
  // within 2 % of the width (the framing converges within a pixel: tests/geo/test_camera.cpp;
  // the panel's width may still change by a few pixels after the framing settles).
  for (const auto& [w, h] : {std::pair{960, 540}, std::pair{1280, 720}}) {
    const fs::path map = scratch() / "framing_map.json";
    fs::remove(map);
    const Run v = run("view --grid 48x48x16 --size " + std::to_string(w) + "x" + std::to_string(h) +
                          " --frames 5 --log-level warn",
                      "ATMOGLOBE_UI_MAP='" + map.string() + "'");
    INFO(v.err);
    REQUIRE(v.code == 0);
    const auto m = nlohmann::json::parse(slurp(map));
    const auto panel = m.at("state").at("panel");
    const auto centre = m.at("state").at("data_centre_px");
    const double panelRight = panel.at(2).get<double>();
    const double middle = 0.5 * (panelRight + 0.02 * w + w);
    INFO(w << "x" << h << ": panel right " << panelRight << ", data centre at " << centre.dump());
    CHECK(m.at("state").at("panel_folded") == false);
    CHECK(centre.at(0).get<double>() > panelRight);
    CHECK(std::abs(centre.at(0).get<double>() - middle) <= 0.02 * w);
    CHECK(centre.at(1).get<double>() > 0.25 * h);
    CHECK(centre.at(1).get<double>() < 0.75 * h);
  }
}

TEST_CASE("view under X: a screenshot with the globe and the panel", "[cli][window]") {
  requireDisplay();
  const fs::path shot = scratch() / "shot.png";
  const fs::path ref = scratch() / "ref.png";
  const Run v =
      run("view --size 640x480 --camera=-72.5,32.7,4000 --frames 30 --screenshot '" + shot.string() +
          "' --log-level warn");
  INFO(v.err);
  REQUIRE(v.code == 0);
  // (One camera for both: without --camera the window frames the data beside its panel.)
  const Run h = run("render --size 640x480 --camera=-72.5,32.7,4000 --out '" + ref.string() +
                    "' --log-level warn");
  REQUIRE(h.code == 0);
  auto a = atmo::io::readImage(shot);
  auto b = atmo::io::readImage(ref);
  REQUIRE(a.ok());
  REQUIRE(b.ok());
  REQUIRE(a->width == 640);
  REQUIRE(a->height == 480);
  // Away from the panel (top-left) the window shows exactly the headless picture: same engine,
  // same camera. Tolerance 2/255 per channel for driver rounding differences between contexts.
  int differ = 0;
  // (Right of the panel, above the colour bar.)
  for (int y = 0; y < 400; y += 3)
    for (int x = 460; x < 640; x += 3)
      for (int c = 0; c < 3; ++c) differ += std::abs(int(a->at(x, y)[c]) - int(b->at(x, y)[c])) > 2;
  REQUIRE(differ == 0);
  // The panel covers the top-left: there the two pictures differ.
  int panel = 0;
  for (int y = 15; y < 120; y += 2)
    for (int x = 15; x < 250; x += 2)
      panel += (std::abs(int(a->at(x, y)[0]) - int(b->at(x, y)[0])) +
                std::abs(int(a->at(x, y)[2]) - int(b->at(x, y)[2]))) > 20;
  REQUIRE(panel > 500);
}

namespace {

atmo::io::Image image(const fs::path& p) {
  auto i = atmo::io::readImage(p);
  if (!i) FAIL(i.error().message);
  return std::move(i.value());
}

}  // namespace

TEST_CASE("view state files: saved by the viewer, the same picture in view and render",
          "[cli][window][state]") {
  requireDisplay();
  const fs::path state = scratch() / "state.json";
  const std::string common = "--size 960x540 --grid 64x64x16 --log-level warn";
  // The viewer writes the state of the view it opened with (a camera, a time, k, the preset
  // transfer function) when it closes.
  const Run saved = run("view " + common + " --time 30 --vscale 4 --camera=-76,33,2500,20,-60 "
                        "--frames 2 --save-state " + state.string());
  INFO(saved.err);
  REQUIRE(saved.code == 0);
  REQUIRE(fs::exists(state));

  const fs::path shot = scratch() / "state_view.png", pic = scratch() / "state_render.png";
  const Run v = run("view --state " + state.string() + " --size 960x540 --frames 3 --screenshot " +
                    shot.string() + " --log-level warn");
  INFO(v.err);
  REQUIRE(v.code == 0);
  const Run r = run("render --state " + state.string() + " --size 960x540 --out " + pic.string() +
                    " --log-level warn");
  INFO(r.err);
  REQUIRE(r.code == 0);
  // Right of the panel and above the colour bar the two pictures are the same frame: same
  // engine, same state. 2/255 per channel for rounding differences between the contexts.
  const auto a = image(shot), b = image(pic);
  CHECK(differingPixels(a, b, 480, 960, 0, 440) == 0);

  // The transfer function came back from the state file exactly: the state's picture is the
  // picture of the options it was saved from.
  const fs::path direct = scratch() / "direct.png";
  REQUIRE(run("render " + common + " --time 30 --vscale 4 --camera=-76,33,2500,20,-60 --out " +
              direct.string()).code == 0);
  CHECK(differingPixels(b, image(direct), 0, 960, 0, 540) == 0);

  // In the viewer too: another exaggeration, another picture; steps 0 and 47 differ (right of
  // the panel, above the colour bar).
  const fs::path vk20 = scratch() / "view_k20.png", v0 = scratch() / "view_t0.png",
                 v47 = scratch() / "view_t47.png";
  for (const auto& [extra, png] : {std::pair{std::string("--vscale 20"), vk20},
                                   std::pair{std::string("--time 0"), v0},
                                   std::pair{std::string("--time 47"), v47}}) {
    const Run shotRun = run("view --state " + state.string() + " --size 960x540 " + extra +
                            " --frames 2 --screenshot " + png.string() + " --log-level warn");
    INFO(extra << ": " << shotRun.err);
    REQUIRE(shotRun.code == 0);
  }
  CHECK(differingPixels(a, image(vk20), 480, 960, 0, 440) > 300);
  CHECK(differingPixels(image(v0), image(v47), 480, 960, 0, 440) > 300);

  // Command-line options win over the state: another exaggeration, another picture …
  const fs::path k20 = scratch() / "k20.png";
  REQUIRE(run("render --state " + state.string() + " --size 960x540 --vscale 20 --out " +
              k20.string() + " --log-level warn").code == 0);
  CHECK(differingPixels(b, image(k20), 0, 960, 0, 540) > 500);
  // … and steps 0 and 47 of the storm differ.
  const fs::path t0 = scratch() / "t0.png", t47 = scratch() / "t47.png";
  REQUIRE(run("render --state " + state.string() + " --size 960x540 --time 0 --out " + t0.string() +
              " --log-level warn").code == 0);
  REQUIRE(run("render --state " + state.string() + " --size 960x540 --time 47 --out " +
              t47.string() + " --log-level warn").code == 0);
  CHECK(differingPixels(image(t0), image(t47), 0, 960, 0, 540) > 500);
}

TEST_CASE("isosurfaces from the command line and from a state file", "[cli][iso]") {
  const std::string common =
      "--grid 64x64x16 --size 320x180 --time 24 --vscale 20 --camera=-74.5,30.5,1200,-20,-50 "
      "--log-level warn";
  const fs::path volume = scratch() / "iso_none.png", both = scratch() / "iso_both.png",
                 alone = scratch() / "iso_alone.png", fromState = scratch() / "iso_state.png";
  REQUIRE(run("render " + common + " --out " + volume.string()).code == 0);
  const Run r = run("render " + common + " --iso 0.0001:orange:0.6 --out " + both.string());
  INFO(r.err);
  REQUIRE(r.code == 0);
  REQUIRE(run("render " + common + " --iso 0.0001:orange:0.6 --iso-only --out " + alone.string())
              .code == 0);
  // The surface changes the picture, and drawn alone it is another picture again.
  CHECK(differingPixels(image(volume), image(both), 0, 320, 0, 180) > 500);
  CHECK(differingPixels(image(both), image(alone), 0, 320, 0, 180) > 500);
  // A state file holds the surfaces in --iso's words: the same picture.
  const fs::path state = scratch() / "iso_state.json";
  std::ofstream(state) << R"({"format": "atmoglobe view state", "version": 1,
    "data": "synthetic:isabel", "grid": "64x64x16", "time": 24, "vscale": 20,
    "camera": {"lon_deg": -74.5, "lat_deg": 30.5, "range_km": 1200, "heading_deg": -20,
               "pitch_deg": -50},
    "isosurfaces": {"surfaces": "0.0001:orange:0.6", "only": true}})";
  const Run s = run("render --state " + state.string() + " --size 320x180 --out " +
                    fromState.string() + " --log-level warn");
  INFO(s.err);
  REQUIRE(s.code == 0);
  CHECK(differingPixels(image(alone), image(fromState), 0, 320, 0, 180) == 0);
  // A bad surface in the file is the file's error, naming it.
  std::ofstream(state) << R"({"format": "atmoglobe view state", "version": 1,
    "camera": {"lon_deg": -74.5, "lat_deg": 30.5, "range_km": 1200},
    "isosurfaces": {"surfaces": "0.0001:mauve"}})";
  const Run bad = run("render --state " + state.string() + " --out " +
                      (scratch() / "never_iso.png").string());
  INFO(bad.err);
  CHECK(bad.code != 0);
  CHECK(lineCount(bad.err) == 1);
  CHECK(bad.err.find(state.string()) != std::string::npos);
  CHECK(bad.err.find("mauve") != std::string::npos);
  CHECK_FALSE(fs::exists(scratch() / "never_iso.png"));
}

TEST_CASE("a slice from the command line and from a state file", "[cli][slice]") {
  const std::string common =
      "--grid 64x64x16 --size 320x180 --time 24 --vscale 15 --camera=-74.3,32.0,1000,-10,-32 "
      "--layers globe,coastlines --log-level warn";
  const fs::path none = scratch() / "slice_none.png", cli = scratch() / "slice_cli.png",
                 fromState = scratch() / "slice_state.png";
  REQUIRE(run("render " + common + " --out " + none.string()).code == 0);
  const Run r = run("render " + common +
                    " --slice 5000 --slice-tf magma --slice-range 0,0.002 --slice-opacity 0.8 --out " +
                    cli.string());
  INFO(r.err);
  REQUIRE(r.code == 0);
  // Without the volume layer the slice is drawn alone, over the globe.
  CHECK(differingPixels(image(none), image(cli), 0, 320, 0, 180) > 2000);
  const fs::path state = scratch() / "slice_state.json";
  std::ofstream(state) << R"({"format": "atmoglobe view state", "version": 1,
    "data": "synthetic:isabel", "grid": "64x64x16", "time": 24, "vscale": 15,
    "layers": "globe,coastlines",
    "camera": {"lon_deg": -74.3, "lat_deg": 32.0, "range_km": 1000, "heading_deg": -10,
               "pitch_deg": -32},
    "slice": {"height_m": 5000, "opacity": 0.8, "colormap": "magma", "range": "0,0.002"}})";
  const Run s = run("render --state " + state.string() + " --size 320x180 --out " +
                    fromState.string() + " --log-level warn");
  INFO(s.err);
  REQUIRE(s.code == 0);
  CHECK(differingPixels(image(cli), image(fromState), 0, 320, 0, 180) == 0);
}

TEST_CASE("the viewer saves its isosurfaces, slice and section in the state file", "[cli][window][state]") {
  requireDisplay();
  const fs::path state = scratch() / "viewer_iso_slice.json";
  const Run r = run("view --grid 40x40x10 --size 320x180 --iso 0.0001:orange:0.5 --iso-only "
                    "--slice 5000 --slice-tf magma --slice-range 0,0.002 --slice-opacity 0.7 "
                    "--section '-79,30.5;-70,35.5' --section-tf thermal --section-range 0,0.003 "
                    "--frames 2 --save-state " + state.string() + " --log-level warn");
  const fs::path agl = scratch() / "viewer_agl.json";
  const Run a = run("view --grid 40x40x10 --size 320x180 --slice-agl 1500 --frames 2 "
                    "--save-state " + agl.string() + " --log-level warn");
  INFO(a.err);
  REQUIRE(a.code == 0);
  const auto ja = nlohmann::json::parse(slurp(agl));
  CHECK(ja.at("slice").at("height_m").get<double>() == 1500.0);
  CHECK(ja.at("slice").at("above_ground").get<bool>());
  INFO(r.err);
  REQUIRE(r.code == 0);
  const auto j = nlohmann::json::parse(slurp(state));
  CHECK(j.at("isosurfaces").at("surfaces").get<std::string>() == "0.0001:#f28e2b:0.5");
  CHECK(j.at("isosurfaces").at("only").get<bool>());
  const auto& slice = j.at("slice");
  CHECK(slice.at("height_m").get<double>() == 5000.0);
  CHECK(slice.at("opacity").get<double>() == Approx(0.7));
  CHECK(slice.at("colormap").get<std::string>() == "magma");
  CHECK(slice.at("range").get<std::string>() == "0,0.002");
  const auto& section = j.at("section");
  CHECK(section.at("points").get<std::string>() == "-79,30.5;-70,35.5");
  CHECK(section.at("colormap").get<std::string>() == "thermal");
  CHECK(section.at("range").get<std::string>() == "0,0.003");
}

TEST_CASE("the user guide's shipped state renders", "[cli][state]") {
  const fs::path png = scratch() / "guide.png";
  const Run r = run("render --state " + std::string(ATMO_SOURCE_DIR) +
                    "/assets/states/eyewall_k15.json --grid 100x100x25 --size 320x180 --out " +
                    png.string() + " --log-level warn");
  INFO(r.err);
  REQUIRE(r.code == 0);
  REQUIRE(fs::exists(png));
}

TEST_CASE("playback in the window waits on no step once prefetch is warm", "[cli][window][play]") {
  requireDisplay();
  const fs::path stats = scratch() / "play.json";
  const Run r = run("view --grid 40x40x10 --size 320x180 --play --frames 120 --stats " +
                    stats.string() + " --log-level warn");
  INFO(r.err);
  REQUIRE(r.code == 0);
  const auto j = nlohmann::json::parse(slurp(stats));
  const auto& p = j.at("playback");
  // It played (several steps in 120 frames at 2 steps per second) …
  CHECK(p.at("last_time").get<double>() - p.at("first_time").get<double>() >= 2.0);
  // … and waited only while prefetch warmed up: the first frames of play need step 1, which
  // is asked for when play starts (reading and preparing it takes a frame or two). After that
  // every step was read and prepared ahead.
  CHECK(p.at("waited_frames").get<std::size_t>() <= 3);
  // The memory series the soak reads (scripts/soak.sh): every 25th frame, frames 1, 26, …
  const auto& m = j.at("memory");
  REQUIRE(m.size() == 5);
  CHECK(m.at(1).at("frame") == 26);
  CHECK(m.at(4).at("resident_bytes").get<double>() > 10.0e6);  // a viewer holds megabytes
  CHECK(m.at(4).at("gpu_bytes").get<double>() > 0.0);
  // --play-speed: 12 steps/s plays about six times as far in the same frames as the default 2.
  const fs::path fast = scratch() / "play_fast.json";
  const Run f = run("view --grid 40x40x10 --size 320x180 --play --play-speed 12 --frames 120 "
                    "--stats " + fast.string() + " --log-level warn");
  INFO(f.err);
  REQUIRE(f.code == 0);
  // Data time at frame 26 (before any wrap at 48 steps): frame rates differ between runs, so
  // only "clearly faster" is checked, not six times.
  const auto q = nlohmann::json::parse(slurp(fast)).at("memory");
  CHECK(q.at(1).at("data_time").get<double>() > 2.0 * m.at(1).at("data_time").get<double>());
  const Run bad = run("view --play-speed 50 --frames 1 --grid 40x40x10");
  CHECK(bad.code == 2);
}

TEST_CASE("bad state files are one line, exit 1", "[cli][state]") {
  const fs::path bad = scratch() / "bad_state.json";
  std::ofstream(bad) << "{\"format\": \"something else\"}";
  for (const std::string& path : {bad.string(), std::string("/no/such/state.json")}) {
    const Run r = run("render --state " + path + " --out " + (scratch() / "s.png").string());
    INFO(r.err);
    REQUIRE(r.code == 1);
    REQUIRE(lineCount(r.err) == 1);
    REQUIRE(r.err.find(path) != std::string::npos);
  }
}

TEST_CASE("section: the picture, CSV and NetCDF, every value probe's", "[cli][section]") {
  const std::string path = "-79,30.5;-74.43,32.33;-70,35.5";
  const fs::path png = scratch() / "section.png", csv = scratch() / "section.csv",
                 nc = scratch() / "section.nc";
  const std::string data = "synthetic:isabel --grid 40x40x10 --time 24 --log-level warn ";
  const Run r = run("section " + data + "--points '" + path + "' --tf magma --range 0,0.002 "
                    "--size 480x240 --out " + png.string() + " --out " + csv.string() +
                    " --out " + nc.string());
  INFO(r.err);
  REQUIRE(r.code == 0);
  CHECK(r.out == png.string() + "\n" + csv.string() + "\n" + nc.string() + "\n");
  // The picture: its size, and the plot holds the section's colours (the eyewall's bright
  // columns among many shades), not one flat fill.
  const auto img = image(png);
  REQUIRE(img.width == 480);
  REQUIRE(img.height == 240);
  std::set<std::array<std::uint8_t, 3>> colours;
  for (int y = 80; y < 180; ++y)
    for (int x = 80; x < 380; ++x)
      colours.insert({img.at(x, y)[0], img.at(x, y)[1], img.at(x, y)[2]});
  CHECK(colours.size() > 50);
  // The CSV: every sample at every level, distance growing along the path.
  std::istringstream in(slurp(csv));
  std::string line;
  std::getline(in, line);
  CHECK(line == "distance_km,lon_deg,lat_deg,alt_m,QCLOUD");
  std::vector<std::vector<std::string>> rows;
  while (std::getline(in, line)) {
    std::vector<std::string> f;
    std::stringstream ss(line);
    for (std::string part; std::getline(ss, part, ',');) f.push_back(part);
    REQUIRE(f.size() == 5);
    rows.push_back(f);
  }
  REQUIRE(rows.size() % 10 == 0);  // 10 levels per sample
  const std::size_t samples = rows.size() / 10;
  CHECK(samples >= 30);  // ~1 000 km at a 40-point grid's ~50 km cells, at least one a cell
  for (std::size_t i = 10; i < rows.size(); i += 10)
    CHECK(std::stod(rows[i][0]) > std::stod(rows[i - 10][0]));
  CHECK(std::stod(rows.back()[0]) == Approx(1018.6).margin(0.1));  // the path's length
  // probe at the CSV's own points gives the CSV's values, as text (17 digits round-trip).
  const fs::path points = scratch() / "section_points.csv";
  {
    std::ofstream out(points);
    for (const auto& f : rows) out << f[1] << ',' << f[2] << ',' << f[3] << '\n';
  }
  const Run p = run("probe " + data + "--points '" + points.string() + "'");
  INFO(p.err);
  REQUIRE(p.code == 0);
  std::istringstream probed(p.out);
  std::size_t same = 0, valued = 0;
  for (const auto& f : rows) {
    REQUIRE(std::getline(probed, line));
    same += line.substr(line.rfind(',') + 1) == f[4];
    valued += f[4] != "missing" && f[4] != "outside";
  }
  CHECK(same == rows.size());
  CHECK(valued == rows.size());  // over the ocean: every point on valid data
  // The NetCDF file: the same values, level by level (ncdump prints 7 digits: 1e-6 relative),
  // with its axes.
  const auto values = atmo::test::ncdumpValues(nc.string(), "QCLOUD");
  REQUIRE(values.size() == rows.size());
  for (std::size_t k = 0; k < 10; ++k)
    for (std::size_t i = 0; i < samples; ++i)
      CHECK(values[k * samples + i] == Approx(std::stod(rows[i * 10 + k][4])).epsilon(1e-6).margin(1e-30));
  const std::string header = atmo::test::shellOutput("ncdump -h '" + nc.string() + "'");
  CHECK(atmo::test::ncdumpDim(header, "distance") == samples);
  CHECK(atmo::test::ncdumpDim(header, "altitude") == 10);
  CHECK(header.find("QCLOUD(altitude, distance)") != std::string::npos);
  CHECK(header.find(":section_path = ") != std::string::npos);
}

TEST_CASE("section: bad paths and outputs, one line, nothing written", "[cli][section][errors]") {
  const fs::path png = scratch() / "never_section.png";
  const std::string base = "section synthetic:isabel --grid 20x20x5 --log-level warn ";
  const std::string ok = "--points '-79,30;-70,35' ";
  struct Case {
    std::string args, mention;
    int code;
  };
  const Case cases[] = {
      {base + "--out " + png.string(), "--points", 2},
      {base + ok, "--out", 2},
      {base + ok + "--out x.txt", "--out 'x.txt'", 2},
      {base + ok + "--out a.png --out b.png", "one file of each kind", 2},
      {base + ok + "--size 100x50 --out " + png.string(), "--size", 2},
      {base + ok + "--size 0x0 --out " + png.string(), "--size", 2},
      {base + "--points '-79,30' --out " + png.string(), "--points", 2},
      {base + "--points '-79,30;-79,30' --out " + png.string(), "the same place", 2},
      {base + "--points '10,10;12,11' --out " + png.string(), "does not cross", 2},
      {base + ok + "--range 5,1 --out " + png.string(), "--range '5,1'", 2},
      {base + ok + "--tf nosuch --out " + png.string(), "--tf", 2},
      {base + ok + "--out /no/such/folder/s.png", "does not exist", 2},
      {"section /no/such/file.nc " + ok + "--out " + png.string(), "/no/such/file.nc", 1},
      {base + ok + "--var NOSUCH --out " + png.string(), "NOSUCH", 2},
  };
  for (const auto& c : cases) {
    const Run r = run(c.args);
    INFO(c.args << "\n" << r.err);
    CHECK(r.code == c.code);
    CHECK(lineCount(r.err) == 1);
    CHECK(r.err.find(c.mention) != std::string::npos);
  }
  CHECK_FALSE(fs::exists(png));
}

TEST_CASE("a curtain from the command line and from a state file", "[cli][section]") {
  const std::string common =
      "--grid 64x64x16 --size 320x180 --time 24 --vscale 15 --camera=-74.0,29.0,1300,-15,-30 "
      "--layers globe,coastlines --log-level warn";
  const fs::path none = scratch() / "curtain_none.png", cli = scratch() / "curtain_cli.png",
                 fromState = scratch() / "curtain_state.png";
  REQUIRE(run("render " + common + " --out " + none.string()).code == 0);
  const Run r = run("render " + common +
                    " --section '-79,32.33;-69.8,32.33' --section-tf magma "
                    "--section-range 0,0.002 --out " + cli.string());
  INFO(r.err);
  REQUIRE(r.code == 0);
  // Without the volume layer the curtain is drawn alone, over the globe.
  CHECK(differingPixels(image(none), image(cli), 0, 320, 0, 180) > 800);
  const fs::path state = scratch() / "curtain_state.json";
  std::ofstream(state) << R"({"format": "atmoglobe view state", "version": 1,
    "data": "synthetic:isabel", "grid": "64x64x16", "time": 24, "vscale": 15,
    "layers": "globe,coastlines",
    "camera": {"lon_deg": -74.0, "lat_deg": 29.0, "range_km": 1300, "heading_deg": -15,
               "pitch_deg": -30},
    "section": {"points": "-79,32.33;-69.8,32.33", "colormap": "magma", "range": "0,0.002"}})";
  const Run s = run("render --state " + state.string() + " --size 320x180 --out " +
                    fromState.string() + " --log-level warn");
  INFO(s.err);
  REQUIRE(s.code == 0);
  CHECK(differingPixels(image(cli), image(fromState), 0, 320, 0, 180) == 0);
}

namespace {

fs::path frameFile(const fs::path& dir, int frame) {
  char name[32];
  std::snprintf(name, sizeof(name), "frame_%06d.png", frame);
  return dir / name;
}

// A short camera path over the storm: 2 s, three keys, the data time and k changing.
fs::path shortPath() {
  const fs::path p = scratch() / "short_path.json";
  std::ofstream(p) << R"({"format": "atmoglobe camera path", "version": 1,
    "film": {"fps": 3, "size": "64x36"},
    "keys": [
      {"time_s": 0, "camera": {"lon_deg": -72, "lat_deg": 29, "range_km": 3000, "heading_deg": 350, "pitch_deg": -80},
       "data_time": 20, "vscale": 10, "easing": "ease-in"},
      {"time_s": 1, "camera": {"lon_deg": -74, "lat_deg": 31, "range_km": 1500, "heading_deg": 10, "pitch_deg": -50},
       "data_time": 22.5},
      {"time_s": 2, "camera": {"lon_deg": -74.5, "lat_deg": 32, "range_km": 900, "heading_deg": 60, "pitch_deg": -35},
       "data_time": 24, "vscale": 15}]})";
  return p;
}

}  // namespace

TEST_CASE("record: frames of a path, deterministic, resumable, in shards", "[cli][record]") {
  const fs::path path = shortPath();
  const std::string common = "record '" + path.string() +
                             "' synthetic:isabel --grid 24x24x8 --layers globe,coastlines,volume "
                             "--log-level warn ";
  // The cameras alone: one row per frame (2 s at 3 fps: 7 frames), the keys' data times.
  const fs::path cams = scratch() / "record_cams.csv";
  const Run c = run(common + "--cameras " + cams.string());
  INFO(c.err);
  REQUIRE(c.code == 0);
  CHECK(lineCount(slurp(cams)) == 8);
  CHECK(slurp(cams).find("\n0,0.000000,") != std::string::npos);
  CHECK(slurp(cams).find(",24.000000,15.000000\n") != std::string::npos);  // the last frame
  // The whole film.
  const fs::path all = scratch() / "record_all";
  fs::remove_all(all);
  const Run r = run(common + "--out " + all.string());
  INFO(r.err);
  REQUIRE(r.code == 0);
  for (int f = 0; f < 7; ++f) REQUIRE(fs::exists(frameFile(all, f)));
  CHECK_FALSE(fs::exists(all / "frame_000007.png"));
  const auto manifest = nlohmann::json::parse(slurp(all / "manifest.json"));
  CHECK(manifest.at("frames_total") == 7);
  CHECK(manifest.at("size") == "64x36");
  // Frames differ along the path (the camera moves).
  CHECK(differingPixels(image(all / "frame_000000.png"), image(all / "frame_000006.png"), 0, 64, 0, 36) > 200);
  // Frame 4 alone equals frame 4 of the whole run, pixel for pixel.
  const fs::path alone = scratch() / "record_alone";
  fs::remove_all(alone);
  REQUIRE(run(common + "--frames 4:5 --out " + alone.string()).code == 0);
  CHECK_FALSE(fs::exists(alone / "frame_000003.png"));
  CHECK(differingPixels(image(alone / "frame_000004.png"), image(all / "frame_000004.png"), 0, 64, 0, 36) == 0);
  // Resumed: a frame removed and one cut short are made again, the same; the rest are kept.
  const fs::path resumed = scratch() / "record_resumed";
  fs::remove_all(resumed);
  fs::copy(all, resumed);
  fs::remove(resumed / "frame_000002.png");
  fs::resize_file(resumed / "frame_000005.png", 100);
  const Run again = run(common + "--out " + resumed.string());
  INFO(again.err);
  REQUIRE(again.code == 0);
  CHECK(nlohmann::json::parse(slurp(resumed / "manifest.json")).at("frames_kept") == 5);
  for (int f : {2, 5})
    CHECK(differingPixels(image(frameFile(resumed, f)), image(frameFile(all, f)), 0, 64, 0, 36) == 0);
  // Supersampled: the film's size, smoother than the plain frame (it differs), and a factor
  // beyond 4 refused.
  const fs::path ss = scratch() / "record_ss";
  fs::remove_all(ss);
  REQUIRE(run(common + "--supersample 2 --frames 3:4 --out " + ss.string()).code == 0);
  const auto smooth = image(frameFile(ss, 3));
  CHECK(smooth.width == 64);
  CHECK(smooth.height == 36);
  CHECK(differingPixels(smooth, image(frameFile(all, 3)), 0, 64, 0, 36) > 0);
  const Run tooMuch = run(common + "--supersample 9 --out " + ss.string());
  CHECK(tooMuch.code == 2);
  CHECK(tooMuch.err.find("--supersample 9") != std::string::npos);
  // Two shards into one folder make the whole film.
  const fs::path shards = scratch() / "record_shards";
  fs::remove_all(shards);
  REQUIRE(run(common + "--shard 0/2 --out " + shards.string()).code == 0);
  REQUIRE(run(common + "--shard 1/2 --out " + shards.string()).code == 0);
  for (int f = 0; f < 7; ++f)
    CHECK(differingPixels(image(frameFile(shards, f)), image(frameFile(all, f)), 0, 64, 0, 36) == 0);
}

TEST_CASE("record: bad path files and options, one line, nothing written", "[cli][record][errors]") {
  const fs::path out = scratch() / "record_never";
  fs::remove_all(out);
  const fs::path bad = scratch() / "bad_path.json";
  struct Case {
    std::string pathText, args, mention;
  };
  const std::string two = R"({"time_s": 0, "camera": {"lon_deg": 0, "lat_deg": 0, "range_km": 100}},
                             {"time_s": 1, "camera": {"lon_deg": 1, "lat_deg": 0, "range_km": 100}})";
  auto pathOf = [](const std::string& keys) {
    return R"({"format": "atmoglobe camera path", "version": 1, "keys": [)" + keys + "]}";
  };
  const Case cases[] = {
      {"not json", "", "not valid JSON"},
      {pathOf(R"({"time_s": 0, "camera": {"lon_deg": 0, "lat_deg": 0, "range_km": 100}})"), "", "at least 2"},
      {pathOf(R"({"time_s": 1, "camera": {"lon_deg": 0, "lat_deg": 0, "range_km": 100}},
                 {"time_s": 1, "camera": {"lon_deg": 1, "lat_deg": 0, "range_km": 100}})"), "", "keys[1].time_s"},
      {pathOf(R"({"time_s": 0, "camera": {"lon_deg": 0, "lat_deg": 0, "range_km": 100}, "easing": "wobble"},
                 {"time_s": 1, "camera": {"lon_deg": 1, "lat_deg": 0, "range_km": 100}})"), "", "keys[0].easing"},
      {pathOf(two), "--frames 5:2", "--frames"},
      {pathOf(two), "--shard 2/2", "--shard"},
      {pathOf(two), "--fps 1000", "--fps"},
  };
  for (const auto& c : cases) {
    std::ofstream(bad) << c.pathText;
    const Run r = run("record '" + bad.string() + "' --grid 20x20x5 --out " + out.string() + " " +
                      c.args + " --log-level warn");
    INFO(c.pathText << " " << c.args << "\n" << r.err);
    CHECK(r.code == 2);
    CHECK(lineCount(r.err) == 1);
    CHECK(r.err.find(c.mention) != std::string::npos);
    CHECK_FALSE(fs::exists(out));
  }
}

TEST_CASE("interrupted, a command leaves no temporary file and no encoder behind",
          "[cli][record][interrupt]") {
  // SIGTERM (a batch system's) while record pipes frames to ffmpeg, and SIGINT (Ctrl-C) while
  // make-isabel writes its NetCDF file: the process ends by the signal, its temporary files are
  // gone, and no ffmpeg is left writing one (it would finish its file on a plain SIGTERM).
  struct Interrupted {
    std::string what, args, temporary, signal;
    int status;  // the shell's $? for a process ended by that signal: 128 + its number
  };
  const fs::path dir = scratch() / "interrupted";
  fs::remove_all(dir);
  fs::create_directories(dir);
  const Interrupted cases[] = {
      {"record to MP4",
       "record '" + std::string(ATMO_SOURCE_DIR) + "/assets/paths/isabel_eye.json' --out '" +
           (dir / "film.mp4").string() + "' --size 320x180 --fps 4 --grid 30x30x8",
       ".film.mp4.tmp.*.mp4", "TERM", 143},
      {"make-isabel to NetCDF",
       "make-isabel --out '" + (dir / "nc").string() + "' --format nc --grid 200x200x40",
       "nc/.isabel.nc.tmp.*", "INT", 130},
  };
  for (const auto& c : cases) {
    INFO(c.what);
    // Start it, wait (up to 20 s) for its temporary file, then send the signal.
    const std::string script =
        "cd '" + dir.string() + "' && ('" ATMOGLOBE_EXE "' " + c.args +
        " --log-level error 2>/dev/null & p=$!; for i in $(seq 400); do ls " + c.temporary +
        " >/dev/null 2>&1 && break; sleep 0.05; done; kill -" + c.signal +
        " $p; wait $p; echo $?)";
    const std::string out = atmo::test::shellOutput(script);
    CHECK(std::stoi(out) == c.status);
    // Nothing of it is left: no temporary file (hidden names start with '.'), no film.
    std::vector<std::string> left;
    for (const auto& e : fs::recursive_directory_iterator(dir)) left.push_back(e.path().filename().string());
    for (const auto& name : left) {
      INFO("left: " << name);
      CHECK(name.find(".tmp.") == std::string::npos);
      CHECK(name != "film.mp4");
    }
  }
  // No ffmpeg of ours is still running (pgrep exits 1 when it finds none; "ffmpe[g]" keeps the
  // shell that runs pgrep, whose command line holds the pattern, from matching it).
  CHECK(std::system(("pgrep -f 'ffmpe[g].*" + (dir / ".film.mp4").string() + "' >/dev/null").c_str()) != 0);
}

TEST_CASE("record: an MP4 of the film, and one joined from a folder of frames",
          "[cli][record][mp4]") {
  const fs::path path = shortPath();
  const std::string common = "record '" + path.string() +
                             "' synthetic:isabel --grid 24x24x8 --layers globe,coastlines,volume "
                             "--log-level warn ";
  auto probe = [](const fs::path& mp4) {
    return atmo::test::shellOutput(
        "ffprobe -v error -select_streams v:0 -count_frames -show_entries "
        "stream=codec_name,width,height,r_frame_rate,nb_read_frames,pix_fmt -of default=nw=1 '" +
        mp4.string() + "'");
  };
  // Streamed to the encoder: 7 frames of 64×36 at 3 fps, H.264 yuv420p.
  const fs::path film = scratch() / "record_film.mp4";
  const Run r = run(common + "--out " + film.string());
  INFO(r.err);
  REQUIRE(r.code == 0);
  const std::string p = probe(film);
  INFO(p);
  CHECK(p.find("codec_name=h264") != std::string::npos);
  CHECK(p.find("width=64\nheight=36") != std::string::npos);
  CHECK(p.find("r_frame_rate=3/1") != std::string::npos);
  CHECK(p.find("pix_fmt=yuv420p") != std::string::npos);
  CHECK(p.find("nb_read_frames=7") != std::string::npos);
  // Frames from two shards joined: the same count and rate (from the shards' manifests).
  const fs::path shards = scratch() / "record_mp4_shards";
  fs::remove_all(shards);
  REQUIRE(run(common + "--shard 0/2 --out " + shards.string()).code == 0);
  REQUIRE(run(common + "--shard 1/2 --out " + shards.string()).code == 0);
  const fs::path joined = scratch() / "record_joined.mp4";
  const Run j = run("record --encode " + shards.string() + " --out " + joined.string());
  INFO(j.err);
  REQUIRE(j.code == 0);
  const std::string q = probe(joined);
  CHECK(q.find("nb_read_frames=7") != std::string::npos);
  CHECK(q.find("r_frame_rate=3/1") != std::string::npos);
  // Refused: an odd size, a shard of an MP4, a folder with a frame missing.
  const fs::path never = scratch() / "record_never.mp4";
  const Run odd = run(common + "--size 65x36 --out " + never.string());
  CHECK(odd.code == 2);
  CHECK(odd.err.find("even") != std::string::npos);
  const Run shard = run(common + "--shard 0/2 --out " + never.string());
  CHECK(shard.code == 2);
  CHECK(shard.err.find("whole film") != std::string::npos);
  fs::remove(frameFile(shards, 3));
  const Run gap = run("record --encode " + shards.string() + " --out " + never.string());
  CHECK(gap.code == 1);
  CHECK(gap.err.find("frame_000003.png missing") != std::string::npos);
  CHECK(lineCount(gap.err) == 1);
  CHECK_FALSE(fs::exists(never));
}

TEST_CASE("record: the bundled path's cameras, without rendering", "[cli][record]") {
  const fs::path cams = scratch() / "isabel_eye_cams.csv";
  const Run r = run("record " + std::string(ATMO_SOURCE_DIR) + "/assets/paths/isabel_eye.json --cameras " +
                    cams.string() + " --log-level warn");
  INFO(r.err);
  REQUIRE(r.code == 0);
  CHECK(lineCount(slurp(cams)) == 1 + 16 * 30 + 1);  // the header, 16 s at 30 fps and the last
  // It ends on its last key: hour 30 (step 29) at k = 15.
  CHECK(slurp(cams).find(",29.000000,15.000000\n") != std::string::npos);
}

TEST_CASE("record: the camera is kept above the terrain drawn", "[cli][record]") {
  // Low over the Appalachians (about 1 km at 80.5° W 37.5° N) at k = 10: the keys' eyes lie
  // under 1 km, the terrain is drawn some 10 km high there; every frame's eye is lifted above it.
  const fs::path path = scratch() / "low_path.json";
  std::ofstream(path) << R"({"format": "atmoglobe camera path", "version": 1, "film": {"fps": 4},
    "keys": [
      {"time_s": 0, "camera": {"lon_deg": -80.5, "lat_deg": 37.5, "range_km": 5, "heading_deg": 40, "pitch_deg": -10}, "vscale": 10},
      {"time_s": 1, "camera": {"lon_deg": -80.0, "lat_deg": 38.0, "range_km": 5, "heading_deg": 40, "pitch_deg": -10}}]})";
  const fs::path cams = scratch() / "low_cams.csv";
  const Run r = run("record '" + path.string() + "' --layers globe,terrain --cameras " +
                    cams.string() + " --log-level warn");
  INFO(r.err);
  REQUIRE(r.code == 0);
  std::istringstream in(slurp(cams));
  std::string line;
  std::getline(in, line);
  int rows = 0;
  while (std::getline(in, line)) {
    std::vector<std::string> f;
    std::stringstream ss(line);
    for (std::string part; std::getline(ss, part, ',');) f.push_back(part);
    REQUIRE(f.size() == 11);
    CHECK(std::stod(f[4]) > 3000.0);  // the eye's height: lifted from under 1 km
    ++rows;
  }
  CHECK(rows == 5);
}

TEST_CASE("view --path --play-path: the window flies the path as record draws it",
          "[cli][window][record]") {
  requireDisplay();
  // One data time throughout (the window streams steps; the camera is what is compared).
  const fs::path path = scratch() / "window_path.json";
  std::ofstream(path) << R"({"format": "atmoglobe camera path", "version": 1, "film": {"fps": 4},
    "keys": [
      {"time_s": 0, "camera": {"lon_deg": -70, "lat_deg": 28, "range_km": 4000, "heading_deg": 0, "pitch_deg": -85},
       "data_time": 24, "vscale": 10, "easing": "ease-in-out"},
      {"time_s": 2, "camera": {"lon_deg": -74, "lat_deg": 31, "range_km": 1500, "heading_deg": 30, "pitch_deg": -50}}]})";
  const std::string common = " --grid 32x32x8 --layers globe,coastlines,graticule --size 640x480 --log-level warn";
  // --frames 6: the last window frame shows film time 5/4 s, record's frame 5.
  const fs::path shot = scratch() / "window_path.png";
  const Run v = run("view --path " + path.string() + " --play-path --frames 6 --screenshot " +
                    shot.string() + common);
  INFO(v.err);
  REQUIRE(v.code == 0);
  const fs::path frames = scratch() / "window_path_frames";
  fs::remove_all(frames);
  const Run r = run("record " + path.string() + " --frames 5:6 --out " + frames.string() + common);
  INFO(r.err);
  REQUIRE(r.code == 0);
  const auto a = image(shot), b = image(frameFile(frames, 5));
  // Right of the panel the window shows record's frame (2/255 for the contexts' rounding);
  // the first frame, far from it, does not.
  CHECK(differingPixels(a, b, 460, 640, 0, 400) == 0);
  const fs::path first = scratch() / "window_path_first";
  fs::remove_all(first);
  REQUIRE(run("record " + path.string() + " --frames 0:1 --out " + first.string() + common).code == 0);
  CHECK(differingPixels(a, image(frameFile(first, 0)), 460, 640, 0, 400) > 500);
  // Loaded without flying it, the path is shown on the globe (the path layer turns on).
  const fs::path state = scratch() / "window_path_state.json";
  const Run shown = run("view --path " + path.string() + " --frames 2 --save-state " +
                        state.string() + common);
  INFO(shown.err);
  REQUIRE(shown.code == 0);
  CHECK(nlohmann::json::parse(slurp(state)).at("layers").get<std::string>().find("path") !=
        std::string::npos);
  // A --play-path without --path, and a bad path file: one line, exit 2.
  const Run alone = run("view --play-path --frames 1" + common);
  CHECK(alone.code == 2);
  CHECK(alone.err.find("--path") != std::string::npos);
  std::ofstream(scratch() / "bad_window_path.json") << "{}";
  const Run bad = run("view --path " + (scratch() / "bad_window_path.json").string() + " --frames 1" + common);
  CHECK(bad.code == 2);
  CHECK(lineCount(bad.err) == 1);
}

TEST_CASE("view --stats: moving frames at reduced volume, then one converged frame, then reuse",
          "[cli][window][moving]") {
  requireDisplay();
  const std::string common = " --grid 32x32x8 --size 320x180 --log-level warn";
  // Flying a path: every frame but the scripted last one is a moving frame, its volume cast
  // at a reduction the budget keeps within scene::kMinMovingReduction..kMaxMovingReduction.
  const fs::path path = scratch() / "moving_path.json";
  std::ofstream(path) << R"({"format": "atmoglobe camera path", "version": 1, "film": {"fps": 10},
    "keys": [
      {"time_s": 0, "camera": {"lon_deg": -70, "lat_deg": 28, "range_km": 4000, "heading_deg": 0, "pitch_deg": -85},
       "data_time": 24, "vscale": 10},
      {"time_s": 2, "camera": {"lon_deg": -74, "lat_deg": 31, "range_km": 1500, "heading_deg": 30, "pitch_deg": -50}}]})";
  const fs::path moving = scratch() / "moving.json";
  const Run m = run("view --path " + path.string() + " --play-path --frames 12 --stats " +
                    moving.string() + common);
  INFO(m.err);
  REQUIRE(m.code == 0);
  const auto mj = nlohmann::json::parse(slurp(moving));
  const auto& each = mj.at("frame_times").at("each");
  REQUIRE(each.size() == 12);
  for (std::size_t i = 0; i + 1 < each.size(); ++i) {
    INFO("frame " << i);
    CHECK(each[i].at("kind") == "moving");
    CHECK(each[i].at("reduction").get<int>() >= 2);
    CHECK(each[i].at("reduction").get<int>() <= 6);
  }
  CHECK(each.back().at("kind") == "converged");  // the screenshot-ready last frame
  CHECK(each.back().at("reduction") == 1);
  for (const char* k : {"all", "moving", "converged", "reused"})
    CHECK(mj.at("frame_times").contains(k));
  CHECK(mj.at("memory_peak").at("resident_bytes").get<double>() > 10.0e6);
  // Holding still: the first frame is drawn, later ones show it again (nothing changed)
  // until the scripted last frame, drawn afresh.
  const fs::path still = scratch() / "still.json";
  const Run s = run("view --frames 10 --stats " + still.string() + common);
  INFO(s.err);
  REQUIRE(s.code == 0);
  const auto sj = nlohmann::json::parse(slurp(still));
  std::size_t reused = 0;
  for (const auto& f : sj.at("frame_times").at("each")) reused += f.at("kind") == "reused" ? 1 : 0;
  CHECK(reused >= 6);  // 10 frames: the first one or two drawn (tiles may still arrive), the last
  CHECK(sj.at("frame_times").at("each").back().at("kind") == "converged");
}

TEST_CASE("the window opens a grid larger than its budget at the finest level within it",
          "[cli][window][memory][levels]") {
  requireDisplay();
  // 400×400×100 is 16 M points; at the viewer's 32 bytes a point, ¾ of 0.6 GB holds 14 M:
  // level 1 (201×201×100, 4 M) is drawn, within the budget at every sample.
  const fs::path stats = scratch() / "level_view.json";
  const Run r = run("view --frames 10 --memory-budget 0.6 --grid 400x400x100 --size 320x180 "
                    "--log-level warn --play --stats " +
                    stats.string());
  INFO(r.err);
  REQUIRE(r.code == 0);
  const auto j = nlohmann::json::parse(slurp(stats));
  CHECK(j.at("level").at("level") == 1);
  CHECK(j.at("level").at("grid") == nlohmann::json::array({201, 201, 100}));
  CHECK(j.at("level").at("wanted") == -1);  // the viewer's level is not chosen by a view
  CHECK(j.at("memory_peak").at("within_budget") == true);
}

TEST_CASE("view --stats: the memory budget, how it was shared out, and a budget too small",
          "[cli][window][memory]") {
  requireDisplay();
  const std::string common = " --grid 64x64x16 --size 320x180 --log-level warn --play";
  const fs::path stats = scratch() / "memory.json";
  const Run r = run("view --frames 20 --memory-budget 2 --stats " + stats.string() + common);
  INFO(r.err);
  REQUIRE(r.code == 0);
  const auto j = nlohmann::json::parse(slurp(stats));
  const auto& b = j.at("memory_budget");
  CHECK(b.at("budget_bytes").get<double>() == 2e9);
  CHECK(b.at("base_bytes").get<double>() > 10e6);  // measured: the window, GL, the globe
  // 48 steps of 64×64×16 fit many times over: all held, read ahead as far as the plan goes.
  CHECK(b.at("held_steps") == 48);
  CHECK(b.at("read_ahead") == 4);
  CHECK(b.at("planned_bytes").get<double>() <= 2e9);
  CHECK(b.at("texture_count") == 4);
  CHECK(j.at("memory_peak").at("within_budget") == true);
  for (const auto& m : j.at("memory")) CHECK(m.contains("steps_bytes"));
  // Too small for the rest of the viewer alone: refused with one line, nothing written.
  const fs::path none = scratch() / "none.json";
  const Run small = run("view --frames 5 --memory-budget 0.05 --stats " + none.string() + common);
  CHECK(small.code == 1);
  CHECK(small.err.find("more than the memory budget of 0.05 GB") != std::string::npos);
  CHECK(std::count(small.err.begin(), small.err.end(), '\n') == 1);
  CHECK_FALSE(fs::exists(none));
}

TEST_CASE("bench --suite interactive: each scenario's window statistics, gathered",
          "[cli][window][bench]") {
  // The statistics are produced and hold together; the times are the benchmark's to report
  // (docs/BENCHMARKS.md), not a test's to check.
  requireDisplay();
  const fs::path out = scratch() / "interactive";
  const Run r = run("bench --suite interactive --quick --grid 32x32x8 --out " + out.string());
  INFO(r.err);
  REQUIRE(r.code == 0);
  const std::string csv = slurp(out / "interactive.csv");
  CHECK(lineCount(csv) == 6);  // the header and 5 scenarios (--quick: 640x360 only)
  for (const char* s : {"path 640x360,path", "still 640x360,still", "play synthetic 640x360,play",
                        "play raw 640x360,play", "play netcdf 640x360,play"})
    CHECK(csv.find(s) != std::string::npos);
  for (const char* name : {"path_640x360", "still_640x360", "play_raw_640x360", "play_netcdf_640x360"}) {
    INFO(name);
    const auto j = nlohmann::json::parse(slurp(out / "interactive" / (std::string(name) + ".json")));
    CHECK(j.at("frames").get<int>() > 0);
    CHECK(j.at("memory_peak").at("resident_bytes").get<double>() > 10e6);
    CHECK(j.at("memory_budget").contains("held_steps"));
  }
  for (const char* name : {"play_raw_640x360", "play_netcdf_640x360"}) {
    INFO(name);
    const auto play = nlohmann::json::parse(slurp(out / "interactive" / (std::string(name) + ".json")));
    CHECK(play.at("playback").at("steps_played").get<double>() > 0.0);
    CHECK(play.at("playback").at("step_reads").get<int>() > 0);
    CHECK(play.at("playback").at("read_cpu_ms_mean").get<double>() > 0.0);
  }
  const std::string md = slurp(out / "interactive.md");
  CHECK(md.find("| play raw 640x360 | raw folder (4 steps) |") != std::string::npos);
  CHECK(md.find("Targets (issue 16") != std::string::npos);
  CHECK_FALSE(fs::exists(out / "interactive" / "raw"));  // the folders it made, removed
  CHECK_FALSE(fs::exists(out / "interactive" / "netcdf"));
  // Without a display: refused at once, nothing made.
  const fs::path none = scratch() / "interactive_none";
  const Run n = run("bench --suite interactive --quick --out " + none.string(),
                    "env -u DISPLAY -u WAYLAND_DISPLAY");
  CHECK(n.code == 2);
  CHECK(n.err.find("needs a display") != std::string::npos);
  CHECK_FALSE(fs::exists(none));
  const Run raw = run("bench --raw /nonexistent --out " + none.string() + " --quick");
  CHECK(raw.code == 2);
  CHECK(raw.err.find("--raw: only for --suite interactive") != std::string::npos);
  const Run nc = run("bench --netcdf /nonexistent.nc --out " + none.string() + " --quick");
  CHECK(nc.code == 2);
  CHECK(nc.err.find("--netcdf: only for --suite interactive") != std::string::npos);
  const Run missing = run("bench --suite interactive --quick --netcdf /nonexistent.nc --raw " +
                          (out / "nowhere").string() + " --out " + none.string());
  CHECK(missing.code == 2);
  CHECK_FALSE(fs::exists(none));
}

TEST_CASE("a WRF file's terrain-following levels at a coarser level match the reference there",
          "[cli][wrf][levels]") {
  // Level 1 of Katrina's nest: each node's height averaged with its value under the level's
  // tents (engine/data/src/levels.cpp), the columns' own levels kept. The GPU against the
  // reference of the same level, the hard cases' bar over the covered pixels: RMSE ≤ 0.5,
  // max ≤ 8 (measured 0.27, 2).
  const std::string file = std::string(ATMO_SOURCE_DIR) + "/tests/data/wrf/katrina_mercator_d02.nc";
  const std::string view = " --level 1 --size 320x240 --vscale 20 --layers volume";
  const fs::path ref = scratch() / "wrf_level1_ref.png", gpu = scratch() / "wrf_level1.png";
  const Run r = run("render '" + file + "'" + view + " --renderer reference --out '" + ref.string() + "'",
                    "ATMOGLOBE_CACHE_DIR=off");
  INFO(r.err);
  REQUIRE(r.code == 0);
  CHECK(r.err.find("drawn at level 1") != std::string::npos);
  const Run g = run("render '" + file + "'" + view + " --out '" + gpu.string() + "' --compare '" +
                        ref.string() + "'",
                    "ATMOGLOBE_CACHE_DIR=off");
  INFO(g.out << g.err);
  REQUIRE(g.code == 0);
  const auto c = atmo::test::coveredOf(g.out + g.err);
  REQUIRE(c);
  CHECK(c->share > 1.0);  // the cloud is in the picture
  CHECK(c->rmse <= 0.5);
  CHECK(c->max <= 8.0);
}
