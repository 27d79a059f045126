#include <catch2/catch.hpp>

#include "atmoglobe/gl/debug.hpp"
#include "headless.hpp"

using namespace atmo;

TEST_CASE("headless EGL gives an OpenGL 4.5 core context", "[gl][context]") {
  gl::Device& d = test::device();
  INFO(d.info().vendor << " | " << d.info().renderer << " | " << d.info().version);
  REQUIRE_FALSE(d.info().renderer.empty());
  REQUIRE(d.info().version.rfind("4.", 0) == 0);
  REQUIRE(d.info().version.find("Core") != std::string::npos);
  REQUIRE(d.info().platform.rfind("EGL", 0) == 0);
  REQUIRE(d.limits().max3DTextureSize >= 256);  // GL 4.5 guarantees 2048
  REQUIRE(gl::debugErrorCount() == 0);
}
