// The legend on `render` and `record` pictures (app/commands/legend.hpp): the colour bar bottom
// right, the data's date bottom left, the title top left; --no-legend takes them off; never
// over the data's middle, none on the comparison scene.
#include <catch2/catch.hpp>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>

#include "atmoglobe/io/image.hpp"
#include "cli.hpp"

namespace fs = std::filesystem;
using atmo::test::run;
using atmo::test::Run;
using atmo::test::scratch;

namespace {

struct Box {
  int x0, x1, y0, y1;
};

// Pixels inside @p b where the two pictures differ by more than 2 levels in a channel.
int differing(const atmo::io::Image& a, const atmo::io::Image& b, Box box) {
  int n = 0;
  for (int y = box.y0; y < box.y1; ++y)
    for (int x = box.x0; x < box.x1; ++x)
      for (int c = 0; c < 3; ++c)
        if (std::abs(int(a.at(x, y)[c]) - int(b.at(x, y)[c])) > 2) {
          ++n;
          break;
        }
  return n;
}

// Pixels inside @p b within @p tolerance levels of @p rgb in every channel.
int near(const atmo::io::Image& a, Box box, std::array<int, 3> rgb, int tolerance) {
  int n = 0;
  for (int y = box.y0; y < box.y1; ++y)
    for (int x = box.x0; x < box.x1; ++x) {
      bool all = true;
      for (int c = 0; c < 3; ++c) all = all && std::abs(int(a.at(x, y)[c]) - rgb[std::size_t(c)]) <= tolerance;
      n += all ? 1 : 0;
    }
  return n;
}

atmo::io::Image rendered(const std::string& name, const std::string& options,
                         const std::string& camera = "-72.5,30,15000") {
  const fs::path png = scratch() / name;
  // The storm from far away: the globe in the middle, the corners sky (no imagery, lines or
  // track, so that nothing else there is yellow or changes with the time).
  const Run r = run("render synthetic:isabel --grid 100x100x40 --camera=" + camera +
                    " --layers globe,volume --tf viridis --range 0,0.002 --log-level warn --out '" +
                    png.string() + "' " + options);
  INFO(r.err);
  REQUIRE(r.code == 0);
  auto image = atmo::io::readImage(png);
  REQUIRE(image.ok());
  return std::move(image.value());
}

}  // namespace

TEST_CASE("render draws a legend: the colour bar, the date, the title, and --no-legend removes them",
          "[cli][render][legend]") {
  const int w = 640, h = 360;
  const std::string size = "--size 640x360 ";
  const auto with = rendered("legend.png", size + "--title Isabel");
  const auto without = rendered("no_legend.png", size + "--no-legend");
  const auto later = rendered("legend_t5.png", size + "--title Isabel --time 5");
  const Box bottomRight{w / 2, w, h * 3 / 4, h}, bottomLeft{0, w / 4, h * 3 / 4, h},
      topLeft{0, w / 4, 0, h / 8}, middle{w / 4, 3 * w / 4, h / 8, 3 * h / 4};
  // The colour bar: viridis' last colour (sRGB 253, 231, 37) at its right end, where the
  // function is most opaque (the bar shows each colour by its opacity); 25 levels for the box's
  // blend and the colour table's steps. The sky and the sphere are nowhere near yellow.
  CHECK(near(with, bottomRight, {253, 231, 37}, 25) >= 20);
  CHECK(near(without, bottomRight, {253, 231, 37}, 25) == 0);
  CHECK(differing(with, without, bottomRight) > 500);
  // The date ("hour 01") bottom left, the title top left; the data's middle untouched.
  CHECK(differing(with, without, bottomLeft) > 50);
  CHECK(differing(with, without, topLeft) > 50);
  CHECK(differing(with, without, middle) == 0);
  // Another step: the date's text changes, the colour bar (a fixed --range) does not.
  CHECK(differing(with, later, bottomLeft) > 20);
  CHECK(differing(with, later, Box{w * 2 / 3, w, h * 7 / 8, h}) == 0);
}

TEST_CASE("the legend is sized to the picture, and left off where it would not fit",
          "[cli][render][legend]") {
  // 320×180, the smallest the issue asks to read: the bar still there, inside the bottom-right
  // quarter; at 1920×1080 it grows with the picture (text a 36th of the height).
  const auto small = rendered("legend_small.png", "--size 320x180");
  const auto smallOff = rendered("legend_small_off.png", "--size 320x180 --no-legend");
  CHECK(differing(small, smallOff, Box{160, 320, 135, 180}) > 200);
  CHECK(differing(small, smallOff, Box{100, 220, 0, 120}) == 0);
  // Below 240×135 none (it would cover the data).
  const auto tiny = rendered("legend_tiny.png", "--size 200x112");
  const auto tinyOff = rendered("legend_tiny_off.png", "--size 200x112 --no-legend");
  CHECK(differing(tiny, tinyOff, Box{0, 200, 0, 112}) == 0);
  // The comparison scene is a measurement: no legend.
  const fs::path a = scratch() / "cmp_legend.png", b = scratch() / "cmp_nolegend.png";
  for (const auto& [png, extra] : {std::pair{a, std::string()}, std::pair{b, std::string("--no-legend")}}) {
    const Run r = run("render synthetic:isabel --grid 48x48x16 --layers volume --size 320x180 "
                      "--log-level warn --out '" + png.string() + "' " + extra);
    REQUIRE(r.code == 0);
  }
  const auto ca = atmo::io::readImage(a), cb = atmo::io::readImage(b);
  REQUIRE(ca.ok());
  REQUIRE(cb.ok());
  CHECK(differing(ca.value(), cb.value(), Box{0, 320, 0, 180}) == 0);
}

TEST_CASE("record's frames carry the legend with each frame's date", "[cli][record][legend]") {
  const fs::path path = scratch() / "legend_path.json";
  std::ofstream(path) << R"({"format": "atmoglobe camera path", "version": 1,
    "film": {"fps": 1, "size": "320x180"},
    "keys": [
      {"time_s": 0, "camera": {"lon_deg": -72.5, "lat_deg": 30, "range_km": 15000}, "data_time": 0},
      {"time_s": 1, "camera": {"lon_deg": -72.5, "lat_deg": 30, "range_km": 15000}, "data_time": 6}]})";
  const fs::path dir = scratch() / "legend_frames", off = scratch() / "legend_frames_off";
  fs::remove_all(dir);
  fs::remove_all(off);
  const std::string common = "record '" + path.string() +
                             "' synthetic:isabel --grid 48x48x16 --layers globe,volume --tf viridis "
                             "--range 0,0.002 --log-level warn --out ";
  REQUIRE(run(common + "'" + dir.string() + "'").code == 0);
  REQUIRE(run(common + "'" + off.string() + "' --no-legend").code == 0);
  auto read = [](const fs::path& p) { return atmo::io::readImage(p).value(); };
  const auto f0 = read(dir / "frame_000000.png"), f1 = read(dir / "frame_000001.png");
  const auto o0 = read(off / "frame_000000.png");
  CHECK(differing(f0, o0, Box{160, 320, 135, 180}) > 200);  // the colour bar
  CHECK(differing(f0, o0, Box{0, 80, 135, 180}) > 20);      // "hour 01"
  CHECK(differing(f0, f1, Box{0, 80, 135, 180}) > 10);      // "hour 07": the frame's own date
}

TEST_CASE("the scale bar: a round length at the ground's scale, none off the globe",
          "[cli][render][legend]") {
  // Straight down from 1000 km at 640x360: the ground's scale at the centre is
  // 2 * 1000 km * tan(22.5 deg) / 360 px = 2.30 km/px, at the bar's row (85 % down) up to 5 %
  // more; the bar picks 200 km (8..20 % of the width: 51..128 px), so 82.8..86.9 px of white,
  // 81..89 with the bar's ends. No scale bar where the bottom of the picture is sky.
  const auto bar = rendered("scale_bar.png", "--size 640x360 --scale-bar", "-72.5,30,1000");
  int longest = 0;
  for (int y = 300; y < 360; ++y) {
    int run = 0;
    for (int x = 160; x < 480; ++x) {
      const auto* p = bar.at(x, y);
      run = (p[0] > 225 && p[1] > 225 && p[2] > 225) ? run + 1 : 0;
      longest = std::max(longest, run);
    }
  }
  INFO("the longest white run along the bottom centre: " << longest << " px");
  CHECK(longest >= 81);
  CHECK(longest <= 89);
  const auto far = rendered("scale_bar_far.png", "--size 640x360 --scale-bar", "-72.5,30,30000");
  const auto farOff = rendered("scale_bar_far_off.png", "--size 640x360", "-72.5,30,30000");
  CHECK(differing(far, farOff, Box{160, 480, 270, 360}) == 0);
}
