#include <catch2/catch.hpp>
#include <chrono>
#include <type_traits>
#include <vector>

#include "atmoglobe/gl/debug.hpp"
#include "atmoglobe/gl/objects.hpp"
#include "atmoglobe/gl/timer.hpp"
#include "headless.hpp"

using namespace atmo;

static_assert(!std::is_copy_constructible_v<gl::Texture>);
static_assert(!std::is_copy_assignable_v<gl::Buffer>);
static_assert(std::is_nothrow_move_constructible_v<gl::Object<gl::TextureTraits>>);

TEST_CASE("moving a GL object transfers the name and zeroes the source", "[gl][objects]") {
  test::device();
  gl::Texture a = gl::Texture::create2D(gl::Format::RGBA8, 4, 4);
  const unsigned name = a.name();
  REQUIRE(name != 0);
  gl::Texture b = std::move(a);
  REQUIRE(b.name() == name);
  REQUIRE(a.name() == 0);  // NOLINT(bugprone-use-after-move): the point of the test
  b = gl::Texture::create2D(gl::Format::RGBA8, 2, 2);
  REQUIRE(b.name() != 0);
  REQUIRE(gl::debugErrorCount() == 0);
}

TEST_CASE("framebuffer clear and read back, rows top first", "[gl][objects]") {
  gl::Device& d = test::device();
  gl::Texture color = gl::Texture::create2D(gl::Format::RGBA8, 3, 2);
  // Upload: GL's first row is the bottom one. Bottom row red, top row blue.
  std::vector<std::uint8_t> texels = {255, 0, 0,   255, 255, 0, 0,   255, 255, 0, 0,   255,
                                      0,   0, 255, 255, 0,   0, 255, 255, 0,   0, 255, 255};
  color.uploadRgba8(texels);
  gl::Framebuffer fb = gl::Framebuffer::create();
  fb.attachColor(0, color);
  REQUIRE(fb.finalize(1).ok());
  const io::Image img = fb.readRgba8(0, 3, 2);
  REQUIRE(img.at(0, 0)[2] == 255);  // top row: blue
  REQUIRE(img.at(0, 1)[0] == 255);  // bottom row: red
  fb.clearColor(0, glm::vec4(0.0f, 1.0f, 0.0f, 1.0f));
  REQUIRE(fb.readRgba8(0, 3, 2).at(2, 1)[1] == 255);
  d.finish();
  REQUIRE(gl::debugErrorCount() == 0);
}

TEST_CASE("pass timer reports non-negative times for named passes", "[gl][timer]") {
  gl::Device& d = test::device();
  gl::PassTimer timer;
  gl::Texture color = gl::Texture::create2D(gl::Format::RGBA8, 64, 64);
  gl::Framebuffer fb = gl::Framebuffer::create();
  fb.attachColor(0, color);
  REQUIRE(fb.finalize(1).ok());
  const auto wallStart = std::chrono::steady_clock::now();
  for (int frame = 0; frame < 6; ++frame) {
    timer.beginFrame();
    timer.beginPass("clear");
    fb.clearColor(0, glm::vec4(1.0f));
    timer.endPass();
    timer.beginPass("second");
    fb.clearColor(0, glm::vec4(0.5f));
    timer.endPass();
    timer.endFrame();
  }
  const auto& times = timer.waitLast();
  REQUIRE(times.size() == 2);
  REQUIRE(times[0].pass == "clear");
  REQUIRE(times[1].pass == "second");
  // A GPU time is a part of the wall time the frames took (a timer that read an unfinished
  // query, or the wrong one, would give 0 for both or an absurd number); both clears did work.
  const double wallMs =
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - wallStart).count();
  for (const auto& t : times) {
    REQUIRE(t.milliseconds >= 0.0);
    REQUIRE(t.milliseconds <= wallMs);
  }
  REQUIRE(times[0].milliseconds + times[1].milliseconds > 0.0);
  d.finish();
  REQUIRE(gl::debugErrorCount() == 0);
}
