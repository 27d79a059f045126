// glTF models from the command line (--model): drawn into the G-buffer, so the volume stops at
// an opaque model exactly (a box above the storm's top hides the cloud behind it, pixel for
// pixel; one under the cloud shows through it), and bad models and options are one line each.
#include <catch2/catch.hpp>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "atmoglobe/io/image.hpp"
#include "cli.hpp"
#include "gltf.hpp"

namespace fs = std::filesystem;
using atmo::test::run;
using atmo::test::Run;
using atmo::test::scratch;

namespace {

// A 60 × 60 km box, 2 km tall, red.
fs::path box() {
  atmo::test::BoxGltf b;
  b.halfX = b.halfZ = 30000.0;
  b.height = 2000.0;
  return atmo::test::writeBox(scratch() / "models", "box", b);
}

bool red(const std::uint8_t* p) { return p[0] > p[1] + 40 && p[0] > p[2] + 40; }

// The largest channel difference over the pixels where @p mask is red, and how many there are.
std::pair<int, int> differenceOverBox(const atmo::io::Image& mask, const atmo::io::Image& a,
                                      const atmo::io::Image& b) {
  int worst = 0, count = 0;
  for (int y = 0; y < mask.height; ++y)
    for (int x = 0; x < mask.width; ++x) {
      if (!red(mask.at(x, y))) continue;
      ++count;
      for (int c = 0; c < 3; ++c) worst = std::max(worst, std::abs(int(a.at(x, y)[c]) - int(b.at(x, y)[c])));
    }
  return {worst, count};
}

atmo::io::Image render(const std::string& model, const std::string& layers, const std::string& name) {
  const fs::path png = scratch() / (name + ".png");
  const Run r = run("render synthetic:isabel --camera=-70,26,900,0,-90 --size 320x180 --vscale 5 "
                    "--no-legend --log-level warn --layers " + layers + " --model '" + model +
                    "' --out '" + png.string() + "'");
  INFO(r.err);
  REQUIRE(r.code == 0);
  return atmo::io::readImage(png).value();
}

}  // namespace

TEST_CASE("the volume stops at an opaque model: hidden above the storm, seen through under it",
          "[cli][render][model]") {
  const std::string file = box().string();
  // Above the storm's top (the synthetic storm ends below 20 km; at k = 5 the box stands at
  // 150 km, far above the volume's 100 km): the pixels it covers are the box's alone, with or
  // without the volume. Tolerance 0: nothing of the volume may reach them.
  const std::string high = file + "@-70,26,30000";
  const auto highMask = render(high, "globe", "high_mask");
  const auto highWith = render(high, "globe,volume", "high_with");
  const auto [highDiff, highCount] = differenceOverBox(highMask, highMask, highWith);
  CHECK(highCount > 100);
  CHECK(highDiff == 0);
  // At sea level under the cloud: the cloud in front of it changes its pixels (by more than 30
  // levels somewhere: the eyewall's cloud is thick).
  const std::string low = file + "@-70,26,0";
  const auto lowMask = render(low, "globe", "low_mask");
  const auto lowWith = render(low, "globe,volume", "low_with");
  const auto [lowDiff, lowCount] = differenceOverBox(lowMask, lowMask, lowWith);
  CHECK(lowCount > 100);
  CHECK(lowDiff > 30);
}

TEST_CASE("bad models and --model options are one line each", "[cli][model]") {
  const std::string out = " --size 64x36 --log-level warn --out '" + (scratch() / "bad_model.png").string() + "'";
  struct Case {
    std::string model, expected;
    int code;
  };
  const std::string broken = "/usr/share/assimp/models/glTF2/";
  for (const Case& c : {Case{(scratch() / "absent.glb").string() + "@0,0,0", "no such file", 1},
                        Case{broken + "RecursiveNodes/RecursiveNodes.gltf@0,0,0", "cycle", 1},
                        Case{broken + "BoxWithInfinites-glTF-Binary/BoxWithInfinites.glb@0,0,0", "not finite", 1},
                        Case{broken + "MissingBin/BoxTextured.gltf@0,0,0", "File not found", 1},
                        Case{box().string(), "expected FILE@LON,LAT,ALT_M", 2},
                        Case{box().string() + "@0,100,0", "expected FILE@LON,LAT,ALT_M", 2}}) {
    const Run r = run("render --model '" + c.model + "'" + out);
    INFO(c.model << ": " << r.err);
    CHECK(r.code == c.code);
    CHECK(r.err.find(c.expected) != std::string::npos);
    CHECK(atmo::test::lineCount(r.err) == 1);
    CHECK_FALSE(fs::exists(scratch() / "bad_model.png"));
  }
  const Run r = run("render --model-min-px 5000" + out);
  CHECK(r.code == 2);
  CHECK(r.err.find("--model-min-px 5000: expected pixels from 0 to 1000") != std::string::npos);
}

TEST_CASE("the viewer keeps its models in a state file, and render draws them from there",
          "[cli][model][window][state]") {
  const char* display = std::getenv("DISPLAY");  // scripts/test.sh starts Xvfb; no skip
  if (display == nullptr || *display == '\0') FAIL("this test needs an X display");
  const fs::path state = scratch() / "model_state.json";
  fs::remove(state);
  const std::string model = box().string() + "@-70,26,30000,15,0,0,1.5";
  const Run saved = run("view synthetic:isabel --camera=-70,26,900,0,-90 --size 320x180 --vscale 5 "
                        "--layers globe --frames 2 --log-level warn --model '" + model +
                        "' --save-state '" + state.string() + "'");
  INFO(saved.err);
  REQUIRE(saved.code == 0);
  const std::string text = atmo::test::slurp(state);
  INFO(text);
  CHECK(text.find("\"models\"") != std::string::npos);
  CHECK(text.find("box.gltf@-70,26,30000,15,0,0,1.5") != std::string::npos);
  // From the state alone, render draws the box where the option puts it.
  const fs::path a = scratch() / "model_from_state.png", b = scratch() / "model_direct.png";
  const std::string common = " --size 320x180 --no-legend --log-level warn ";
  REQUIRE(run("render --state '" + state.string() + "'" + common + "--out '" + a.string() + "'").code == 0);
  REQUIRE(run("render synthetic:isabel --camera=-70,26,900,0,-90 --vscale 5 --layers globe --model '" +
              model + "'" + common + "--out '" + b.string() + "'").code == 0);
  const auto fromState = atmo::io::readImage(a).value(), direct = atmo::io::readImage(b).value();
  const auto [diff, count] = differenceOverBox(direct, direct, fromState);
  CHECK(count > 100);
  CHECK(diff == 0);
}

TEST_CASE("render --renderer reference draws the models too: a textured Khronos box in the storm",
          "[cli][render][model][reference]") {
  // Debian's assimp-testmodels BoxTextured.glb (1 m about its centre, scaled to 60 km: from
  // −10 to 50 km at 1 km·k, k = 20) in the comparison scene (--layers volume), seen from straight
  // above so that its top face spans about 230 pixels of its 211-texel image: magnified, where
  // the GPU's mipmapped texture samples the full-size image as the reference's bilinear does
  // (minified, the two filters differ: docs/GLOBE.md, Models). The hard cases' RMSE over the
  // covered pixels (≤ 0.5; measured 0.09, max 1), and the p99 ≤ 8 rather than the max: a pixel
  // centre within GL's sub-pixel snapping of the box's edge may fall the other side of it
  // (tests/volume/test_translucent.cpp leaves those out).
  const std::string model = "/usr/share/assimp/models/glTF2/BoxTextured-glTF-Binary/BoxTextured.glb";
  REQUIRE(fs::exists(model));
  const std::string view = " synthetic:isabel --grid 100x100x40 --time 24 --size 320x240 --vscale 20"
                           " --camera=-75.5,29.9,125,20,-90 --layers volume --no-legend --model '" +
                           model + "@-75.5,29.9,1000,20,0,0,60000'";
  const fs::path ref = scratch() / "model_ref.png", gpu = scratch() / "model_gpu.png";
  const Run r = run("render" + view + " --renderer reference --out '" + ref.string() + "'");
  INFO(r.err);
  REQUIRE(r.code == 0);
  const Run g = run("render" + view + " --out '" + gpu.string() + "' --compare '" + ref.string() + "'");
  INFO(g.out << g.err);
  REQUIRE(g.code == 0);
  const auto c = atmo::test::coveredOf(g.out + g.err);
  REQUIRE(c);
  CHECK(c->share > 10.0);
  CHECK(c->rmse <= 0.5);
  CHECK(c->p99 <= 8.0);
  // The box is there, textured: of the file's two colours (a white ground, a blue and green
  // logo) some pixels are each.
  const atmo::io::Image image = atmo::io::readImage(gpu).value();
  int white = 0, blue = 0;
  for (int y = 0; y < image.height; ++y)
    for (int x = 0; x < image.width; ++x) {
      const std::uint8_t* p = image.at(x, y);
      white += p[0] > 200 && p[1] > 200 && p[2] > 200 ? 1 : 0;
      blue += p[2] > p[0] + 60 ? 1 : 0;
    }
  CHECK(white > 200);
  CHECK(blue > 200);
}

TEST_CASE("record and the viewer move a path's model along its track, each frame as render draws it there",
          "[cli][record][model][window]") {
  // A path whose camera holds still over the storm while BoxTextured (scaled to 30 km) flies
  // from 76°W 30°N at 2 km to 72°W 31°N at 4 km in 1 s, heading along its way; 1 frame a
  // second. Each frame is bit for bit `render --model` at the track's place then (the same
  // camera, the same transfer function range).
  const std::string model = "/usr/share/assimp/models/glTF2/BoxTextured-glTF-Binary/BoxTextured.glb";
  const fs::path dir = scratch() / "model_track";
  fs::create_directories(dir);
  const fs::path path = dir / "track.json";
  auto writePath = [&](const std::string& file) {
    std::ofstream(path) << R"({"format": "atmoglobe camera path", "version": 1,
      "film": {"fps": 1, "size": "320x180"},
      "keys": [{"time_s": 0, "camera": {"lon_deg": -74, "lat_deg": 30, "range_km": 600,
                "heading_deg": 0, "pitch_deg": -60}, "vscale": 5, "data_time": 24},
               {"time_s": 1, "camera": {"lon_deg": -74, "lat_deg": 30, "range_km": 600,
                "heading_deg": 0, "pitch_deg": -60}}],
      "models": [{"file": ")" + file + R"(", "scale": 30000, "keys": [
        {"time_s": 0, "lon_deg": -76, "lat_deg": 30, "alt_m": 2000},
        {"time_s": 1, "lon_deg": -72, "lat_deg": 31, "alt_m": 4000}]}]})";
  };
  writePath(model);
  const std::string common = " --no-legend --log-level warn --range 0,0.0008";
  const Run r = run("record '" + path.string() + "' --out '" + (dir / "frames").string() + "'" + common);
  INFO(r.err);
  REQUIRE(r.code == 0);
  // Heading along the way at each end: atan2(Δlon·cos φ, Δlat), φ the latitude there.
  const double pi = std::acos(-1.0);
  const auto heading = [&](double lat) { return std::atan2(4.0 * std::cos(lat * pi / 180.0), 1.0) * 180.0 / pi; };
  const struct {
    const char* frame;
    std::string place;
  } frames[] = {{"frame_000000.png", fmt::format("-76,30,2000,{:.17g},0,0,30000", heading(30.0))},
                {"frame_000001.png", fmt::format("-72,31,4000,{:.17g},0,0,30000", heading(31.0))}};
  for (const auto& f : frames) {
    const fs::path png = dir / (std::string("render_") + f.frame);
    const Run g = run("render --camera=-74,30,600,0,-60 --vscale 5 --time 24 --size 320x180" + common +
                      " --model '" + model + "@" + f.place + "' --out '" + png.string() + "'");
    INFO(g.err);
    REQUIRE(g.code == 0);
    const atmo::io::Image a = atmo::io::readImage(png).value();
    const atmo::io::Image b = atmo::io::readImage(dir / "frames" / f.frame).value();
    INFO(f.frame);
    CHECK(a.rgba == b.rgba);
  }
  // The viewer playing the path moves it too: 2 scripted frames at the path's 1 frame a
  // second end at film time 1 s, the track's last key.
  const char* display = std::getenv("DISPLAY");  // scripts/test.sh starts Xvfb; no skip
  if (display == nullptr || *display == '\0') FAIL("this test needs an X display");
  const fs::path map = dir / "ui.json";
  const Run v = run("view --path '" + path.string() + "' --play-path --frames 2 --size 320x180 --log-level warn",
                    "ATMOGLOBE_UI_MAP='" + map.string() + "'");
  INFO(v.err);
  REQUIRE(v.code == 0);
  const auto m = nlohmann::json::parse(std::ifstream(map));
  INFO(m.at("state").dump());
  CHECK(m.at("state").at("film_s").get<double>() == Approx(1.0));
  CHECK(m.at("state").at("track_models") == nlohmann::json::array({{-72.0, 31.0, 4000.0}}));
  // A track whose file is missing: one line naming the track, nothing recorded.
  writePath("nowhere.glb");
  const Run bad = run("record '" + path.string() + "' --out '" + (dir / "bad").string() + "'" + common);
  CHECK(bad.code == 1);
  CHECK(bad.err.find("models[0]") != std::string::npos);
  CHECK(bad.err.find("nowhere.glb") != std::string::npos);
  CHECK(atmo::test::lineCount(bad.err) == 1);
  CHECK_FALSE(fs::exists(dir / "bad"));
  const Run badView = run("view --path '" + path.string() + "' --play-path --frames 1 --size 320x180");
  CHECK(badView.code == 1);
  CHECK(badView.err.find("models[0]") != std::string::npos);
}
