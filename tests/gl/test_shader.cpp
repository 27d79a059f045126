#include <catch2/catch.hpp>

#include "atmoglobe/gl/shader.hpp"
#include "headless.hpp"

using namespace atmo;

namespace {
const std::filesystem::path kData = ATMO_TEST_DATA_DIR;
}

TEST_CASE("preprocessor expands includes once and inserts defines after #version", "[gl][shader]") {
  auto src = gl::preprocessShader(kData, "good.frag", {"VALUE=0.25", "FLAG"});
  REQUIRE(src.ok());
  REQUIRE(src->files.size() == 3);
  REQUIRE(src->files[0] == "good.frag");
  REQUIRE(src->files[1] == "lib/util.glsl");
  REQUIRE(src->files[2] == "lib/util_inner.glsl");
  REQUIRE(src->text.rfind("#version 450 core\n#define VALUE 0.25\n#define FLAG\n", 0) == 0);
  REQUIRE(src->text.find("float inner()") != std::string::npos);
}

TEST_CASE("preprocessor errors name the file and line", "[gl][shader]") {
  auto missing = gl::preprocessShader(kData, "nope.frag");
  REQUIRE_FALSE(missing.ok());
  REQUIRE(missing.error().message.find("nope.frag") != std::string::npos);
  auto cycle = gl::preprocessShader(kData, "cycle.frag");
  REQUIRE_FALSE(cycle.ok());
  REQUIRE(cycle.error().message.find("cycle") != std::string::npos);
}

TEST_CASE("compile errors point at the real file and line", "[gl][shader]") {
  test::device();
  gl::ShaderLibrary lib(kData);
  auto good = lib.graphics("pass.vert", "good.frag", {"VALUE=0.25"});
  INFO((good.ok() ? std::string("ok") : good.error().message));
  REQUIRE(good.ok());
  auto bad = lib.graphics("pass.vert", "bad.frag");
  REQUIRE_FALSE(bad.ok());
  INFO(bad.error().message);
  // The undefined identifier sits on line 4 of lib/broken.glsl.
  REQUIRE(bad.error().message.find("lib/broken.glsl:4") != std::string::npos);
  REQUIRE(bad.error().message.find('\n') == std::string::npos);
}

TEST_CASE("log mapping understands Mesa and NVIDIA formats", "[gl][shader]") {
  const std::vector<std::string> files = {"main.frag", "common.glsl"};
  REQUIRE(gl::mapShaderLog("1:12(5): error: x\n", files) == "common.glsl:12:5: error: x\n");
  REQUIRE(gl::mapShaderLog("0(7) : error C0000: y\n", files) == "main.frag:7 : error C0000: y\n");
}

TEST_CASE("every project shader compiles", "[gl][shader]") {
  test::device();
  const gl::ShaderLibrary lib = test::shaders();
  for (const char* frag : {"globe_sphere.frag", "scene_present.frag"}) {
    auto p = lib.graphics("scene_fullscreen.vert", frag);
    INFO(frag << ": " << (p.ok() ? std::string("ok") : p.error().message));
    REQUIRE(p.ok());
  }
}

TEST_CASE("a uniform no shader declares is caught, a declared one optimised out is not",
          "[gl][shader]") {
  test::device();
  gl::ShaderLibrary lib(kData);
  auto program = lib.graphics("pass.vert", "uniforms.frag");
  REQUIRE(program.ok());
  const bool fatal = gl::setUnknownUniformsFatal(false);  // debug builds would assert otherwise
  const std::size_t before = gl::unknownUniforms().size();
  program->set("uUsed", 1.0f);
  program->set("uUnused", 1.0f);  // declared, but the compiler dropped it: fine
  CHECK(gl::unknownUniforms().size() == before);
  program->set("uUsd", 1.0f);  // a typo
  const auto unknown = gl::unknownUniforms();
  REQUIRE(unknown.size() == before + 1);
  CHECK(unknown.back() == "uUsd");
  gl::setUnknownUniformsFatal(fatal);
}
