// render --level bricks (volume/bricks.hpp, app/commands/headless.cpp applyPages): the picture
// drawn from the brick pool, against the same drawn from the whole grid, across a wrapping
// longitude's seam and past a lowered texture limit; what it says; what it refuses.
#include <catch2/catch.hpp>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>

#include "atmoglobe/io/image.hpp"
#include "cli.hpp"
#include "pixels.hpp"

namespace fs = std::filesystem;
using atmo::test::lineCount;
using atmo::test::Run;
using atmo::test::run;
using atmo::test::scratch;
using atmo::test::slurp;

namespace {

const fs::path& globalFile() {
  static const fs::path file = [] {
    const fs::path f = scratch() / "bricks_global.nc";
    fs::remove(f);
    REQUIRE(run("make-global --out '" + f.string() + "' --grid 120x60x10 --steps 1-2 --vars T").code == 0);
    return f;
  }();
  return file;
}

}  // namespace

TEST_CASE("render --level bricks draws the file's grid from bricks, over the seam and past the "
          "texture limit",
          "[cli][bricks]") {
  const fs::path& file = globalFile();
  // 1500 km above 180°: the file's own points (level 0) over the seam, where brick 3 of the
  // 120-column ring ends at column 120 = 0.
  const std::string view =
      " --camera 180,5,1500,0,-90 --layers volume --var T --range 200,300 --size 160x90";
  const fs::path paged = scratch() / "bricks.png", whole = scratch() / "bricks_whole.png";
  const Run b = run("render '" + file.string() + "'" + view + " --level bricks --out '" +
                        paged.string() + "'",
                    "ATMOGLOBE_MAX_3D_TEXTURE_SIZE=64 ATMOGLOBE_CACHE_DIR=off");
  INFO(b.err);
  REQUIRE(b.code == 0);
  CHECK(b.err.find("drawn from bricks of 32x32 cells, levels 0 .. ") != std::string::npos);
  CHECK(b.err.find("bricks: ") != std::string::npos);
  CHECK(b.err.find("at levels 0 .. ") != std::string::npos);
  // (--polar-gap: the whole grid as the pages sample it, without the polar caps' rows.)
  const Run w = run("render '" + file.string() + "'" + view + " --polar-gap --out '" +
                        whole.string() + "'",
                    "ATMOGLOBE_CACHE_DIR=off");
  REQUIRE(w.code == 0);
  auto a = atmo::io::readImage(paged);
  auto c = atmo::io::readImage(whole);
  REQUIRE(a.ok());
  REQUIRE(c.ok());
  int drawn = 0;
  for (int y = 0; y < 90; ++y)
    for (int x = 0; x < 160; ++x) drawn += c->at(x, y)[0] > 0 || c->at(x, y)[1] > 0;
  CHECK(drawn > 1000);
  // The same points at the same indices (tests/volume/test_bricks_render.cpp: the same picture
  // to a level); one level allowed for the two textures' coordinate rounding.
  CHECK(atmo::test::differingShare(*a, *c, 1) == 0.0);
  // With no --range, the transfer function's defaults come from the finest level within 64 MB
  // a step (here the file's own grid), not from the coarsest level's narrower averages: the
  // picture is the whole grid's default picture.
  const std::string plain = " --camera 180,5,1500,0,-90 --layers volume --var T --size 160x90";
  const fs::path dp = scratch() / "bricks_default.png", dw = scratch() / "bricks_default_whole.png";
  REQUIRE(run("render '" + file.string() + "'" + plain + " --level bricks --out '" + dp.string() + "'",
              "ATMOGLOBE_CACHE_DIR=off").code == 0);
  REQUIRE(run("render '" + file.string() + "'" + plain + " --polar-gap --out '" + dw.string() + "'",
              "ATMOGLOBE_CACHE_DIR=off").code == 0);
  auto pd = atmo::io::readImage(dp);
  auto wd = atmo::io::readImage(dw);
  REQUIRE(pd.ok());
  REQUIRE(wd.ok());
  CHECK(atmo::test::differingShare(*pd, *wd, 1) == 0.0);
  // Between two steps: both steps' bricks, blended as the whole grid blends them.
  const fs::path half = scratch() / "bricks_half.png", halfWhole = scratch() / "bricks_half_whole.png";
  const Run h = run("render '" + file.string() + "'" + view + " --time 0.5 --level bricks --out '" +
                        half.string() + "'",
                    "ATMOGLOBE_CACHE_DIR=off");
  INFO(h.err);
  REQUIRE(h.code == 0);
  REQUIRE(run("render '" + file.string() + "'" + view + " --time 0.5 --polar-gap --out '" +
              halfWhole.string() + "'", "ATMOGLOBE_CACHE_DIR=off").code == 0);
  auto m = atmo::io::readImage(half);
  auto mw = atmo::io::readImage(halfWhole);
  REQUIRE(m.ok());
  REQUIRE(mw.ok());
  CHECK(atmo::test::differingShare(*m, *mw, 1) == 0.0);
  CHECK(atmo::test::differingShare(*m, *a, 1) > 0.0);  // not step 0's picture
}

TEST_CASE("render --level bricks: a far view from coarse bricks, what it refuses", "[cli][bricks]") {
  const fs::path& file = globalFile();
  const fs::path out = scratch() / "bricks_far.png";
  fs::remove(out);
  // 13 600 km from the nearest data at 90 px high a pixel is 125 km: the file's 333 km cells
  // span 2.7 px; within 8 px the far view needs nothing of the file's own points (by the pixel
  // rule alone: the detail rule may take bricks three levels finer, test_bricks_render.cpp).
  const Run far = run("render '" + file.string() + "' --camera 0,0,20000,0,-90 --var T --level "
                      "bricks --pixel-error 8 --brick-rule pixels --size 160x90 --out '" + out.string() + "'",
                      "ATMOGLOBE_CACHE_DIR=off");
  INFO(far.err);
  REQUIRE(far.code == 0);
  CHECK(far.err.find("at levels 0 .. ") == std::string::npos);  // nothing at the file's points
  CHECK(far.err.find("bricks: ") != std::string::npos);
  CHECK(fs::exists(out));
  const std::string args = "render '" + file.string() +
                           "' --var T --layers volume --level bricks --log-level warn";
  const fs::path never = scratch() / "bricks_never.png";
  struct Case {
    std::string what, extra, env, message;
  } cases[] = {
      {"r8", " --size 64x36 --format r8", "", "--level bricks: --format r8 is not paged"},
      {"the reference", " --size 64x36 --renderer reference", "",
       "--renderer reference draws the file's own grid"},
      // (A brick of 33 x 33 x 10 points is 54 KB with its validity; the pool may take three
      // quarters of the budget.)
      {"a budget for no brick", " --size 8x8", "ATMOGLOBE_MEMORY_BUDGET_BYTES=60000",
       "even its coarsest level needs"},
  };
  for (const Case& k : cases) {
    INFO(k.what);
    const Run r = run(args + k.extra + " --out '" + never.string() + "'", k.env);
    CHECK(r.code != 0);
    CHECK(lineCount(r.err) == 1);
    CHECK(r.err.find(k.message) != std::string::npos);
    CHECK_FALSE(fs::exists(never));
  }
}

TEST_CASE("record --level bricks: each frame's bricks, the frames the whole grid draws",
          "[cli][bricks][record]") {
  const fs::path& file = globalFile();
  // From over Africa to over the seam and down, across the two steps: the bricks each frame
  // needs change (and those resident stay in the pool).
  const fs::path path = scratch() / "bricks_path.json";
  std::ofstream(path) << R"({"format": "atmoglobe camera path", "version": 1,
    "film": {"fps": 2, "size": "96x54"},
    "keys": [
      {"time_s": 0, "data_time": 0, "camera": {"lon_deg": 20, "lat_deg": 0, "range_km": 12000, "heading_deg": 0, "pitch_deg": -90}},
      {"time_s": 1.5, "data_time": 1, "camera": {"lon_deg": 178, "lat_deg": 5, "range_km": 1500, "heading_deg": 0, "pitch_deg": -90}}]})";
  const std::string film = "record '" + path.string() + "' '" + file.string() +
                           "' --layers volume --var T --range 200,300 --out ";
  const fs::path paged = scratch() / "bricks_frames", whole = scratch() / "bricks_frames_whole";
  fs::remove_all(paged);
  fs::remove_all(whole);
  const Run rp = run(film + "'" + paged.string() + "' --level bricks",
                     "ATMOGLOBE_MAX_3D_TEXTURE_SIZE=64 ATMOGLOBE_CACHE_DIR=off");
  INFO(rp.err);
  REQUIRE(rp.code == 0);
  const Run rw = run(film + "'" + whole.string() + "' --polar-gap", "ATMOGLOBE_CACHE_DIR=off");
  REQUIRE(rw.code == 0);
  int frames = 0;
  for (const auto& entry : fs::directory_iterator(whole)) {
    if (entry.path().extension() != ".png") continue;
    ++frames;
    INFO(entry.path().filename());
    auto a = atmo::io::readImage(paged / entry.path().filename());
    auto b = atmo::io::readImage(entry.path());
    REQUIRE(a.ok());
    REQUIRE(b.ok());
    CHECK(atmo::test::differingShare(*a, *b, 1) == 0.0);
  }
  CHECK(frames == 4);
}

TEST_CASE("view --level bricks: the window's converged frame is render's picture from bricks",
          "[cli][bricks][window]") {
  const char* display = std::getenv("DISPLAY");
  if (display == nullptr || *display == '\0')
    FAIL("this test needs an X display; scripts/test.sh starts Xvfb for it");
  const fs::path& file = globalFile();
  const std::string view = " --camera 178,5,4000,30,-50 --layers volume --var T --range 220,300";
  const fs::path shot = scratch() / "bricks_view.png", ref = scratch() / "bricks_view_ref.png";
  const fs::path stats = scratch() / "bricks_view.json";
  fs::remove(shot);
  // The last scripted frame reads every brick it wants; the frames before show what arrived.
  const Run v = run("view '" + file.string() + "'" + view + " --level bricks --size 960x540 "
                    "--frames 20 --screenshot '" + shot.string() + "' --stats '" + stats.string() +
                    "' --log-level warn",
                    "ATMOGLOBE_MAX_3D_TEXTURE_SIZE=64 ATMOGLOBE_CACHE_DIR=off");
  INFO(v.err);
  REQUIRE(v.code == 0);
  const Run r = run("render '" + file.string() + "'" + view + " --level bricks --size 960x540 "
                    "--no-legend --out '" + ref.string() + "' --log-level warn",
                    "ATMOGLOBE_MAX_3D_TEXTURE_SIZE=64 ATMOGLOBE_CACHE_DIR=off");
  REQUIRE(r.code == 0);
  auto a = atmo::io::readImage(shot);
  auto b = atmo::io::readImage(ref);
  REQUIRE(a.ok());
  REQUIRE(b.ok());
  // Right of the panel and above the colour bar the window is the headless picture: 2/255 for
  // the two contexts.
  int differ = 0, drawn = 0;
  for (int y = 0; y < 420; y += 3)
    for (int x = 560; x < 960; x += 3) {
      differ += atmo::test::pixelDiffers(*a, *b, x, y, 2) ? 1 : 0;
      drawn += b->at(x, y)[0] > 0 || b->at(x, y)[1] > 0;
    }
  CHECK(drawn > 4000);
  CHECK(differ == 0);
  // Within the memory budget at every sample.
  const auto j = nlohmann::json::parse(slurp(stats));
  CHECK(j.at("memory_peak").at("resident_bytes").get<double>() < 1.5e9);
  // When the first frame, and the first final one, were on the screen: after the process
  // started, the final one not before the first (the last scripted frame is final).
  const double first = j.at("first_frame_s").get<double>(), final = j.at("first_final_frame_s").get<double>();
  CHECK(first > 0.0);
  CHECK(first < 120.0);
  CHECK(final >= first);
}

TEST_CASE("view --level bricks: the window refines by detail once still, as render does",
          "[cli][bricks][window]") {
  const char* display = std::getenv("DISPLAY");
  if (display == nullptr || *display == '\0')
    FAIL("this test needs an X display; scripts/test.sh starts Xvfb for it");
  // A 256 x 256 x 30 storm from 15 000 km: the pixel rule takes level 1, the cloud's edges
  // want the file's points (volume/page_refinement.hpp). The window's converged frame must be
  // render's refined picture, which differs from the pixel rule's: the window refined.
  const fs::path dir = scratch() / "bricks_detail";
  fs::remove_all(dir);
  REQUIRE(run("make-isabel --format nc --steps 24-24 --vars QCLOUD --grid 256x256x30 --out '" +
              dir.string() + "'").code == 0);
  const std::string file = (dir / "isabel.nc").string();
  const std::string view = " --camera -110,28,15000,0,-60 --vscale 5 --layers volume --level bricks";
  const fs::path shot = dir / "view.png", detail = dir / "detail.png", pixels = dir / "pixels.png";
  const Run v = run("view '" + file + "'" + view + " --size 960x540 --frames 20 --screenshot '" +
                    shot.string() + "' --log-level warn", "ATMOGLOBE_CACHE_DIR=off");
  INFO(v.err);
  REQUIRE(v.code == 0);
  const Run d = run("render '" + file + "'" + view + " --size 960x540 --no-legend --out '" +
                    detail.string() + "'", "ATMOGLOBE_CACHE_DIR=off");
  REQUIRE(d.code == 0);
  CHECK(d.err.find("finer where the transfer function shows detail") != std::string::npos);
  const Run p = run("render '" + file + "'" + view + " --brick-rule pixels --size 960x540 "
                    "--no-legend --out '" + pixels.string() + "' --log-level warn", "ATMOGLOBE_CACHE_DIR=off");
  REQUIRE(p.code == 0);
  auto a = atmo::io::readImage(shot);
  auto b = atmo::io::readImage(detail);
  auto c = atmo::io::readImage(pixels);
  REQUIRE(a.ok());
  REQUIRE(b.ok());
  REQUIRE(c.ok());
  // Right of the panel (the storm lies there): the window is render's refined picture within
  // 2/255 for the two contexts; the pixel rule's is not (measured: 97 of its pixels differ by
  // more than 1 %).
  int differ = 0, byRule = 0;
  for (int y = 0; y < 420; ++y)
    for (int x = 560; x < 960; ++x) {
      differ += atmo::test::pixelDiffers(*a, *b, x, y, 2) ? 1 : 0;
      byRule += atmo::test::pixelDiffers(*c, *b, x, y, 2) ? 1 : 0;
    }
  CHECK(differ == 0);
  CHECK(byRule >= 30);
}

TEST_CASE("view --level bricks --play: the steps follow the time, no frame waits, it is counted",
          "[cli][bricks][window]") {
  const char* display = std::getenv("DISPLAY");
  if (display == nullptr || *display == '\0')
    FAIL("this test needs an X display; scripts/test.sh starts Xvfb for it");
  const fs::path& file = globalFile();
  const fs::path stats = scratch() / "bricks_play.json";
  // Two steps looped at 4 steps a second: the step after those shown is read ahead while the
  // frames go on; playback never holds still for a brick (coarser ones stand in).
  const Run v = run("view '" + file.string() + "' --camera 178,5,4000,30,-50 --layers volume "
                    "--var T --range 220,300 --level bricks --size 320x180 --play --play-speed 4 "
                    "--frames 60 --stats '" + stats.string() + "' --log-level warn",
                    "ATMOGLOBE_MAX_3D_TEXTURE_SIZE=64 ATMOGLOBE_CACHE_DIR=off");
  INFO(v.err);
  REQUIRE(v.code == 0);
  const auto p = nlohmann::json::parse(slurp(stats)).at("playback");
  const double seconds = p.at("playing_seconds").get<double>();
  CHECK(seconds > 0.0);
  CHECK(p.at("waited_frames").get<int>() == 0);
  // Nothing waited: the steps played are the speed times the time played (to rounding).
  CHECK(p.at("steps_played").get<double>() == Approx(4.0 * seconds).epsilon(1e-6));
}
