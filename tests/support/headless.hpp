#pragma once
// One headless GL context per test process, made on first use. A context that cannot be made is
// a failed test, never a skipped one: CI must notice when EGL breaks.
#include <catch2/catch.hpp>
#include <memory>

#include "atmoglobe/gl/headless_context.hpp"
#include "atmoglobe/gl/shader.hpp"

namespace atmo::test {

inline gl::Device& device() {
  static std::unique_ptr<gl::HeadlessContext> context = [] {
    auto c = gl::HeadlessContext::create(/*debug=*/true);
    if (!c) FAIL("headless context: " << c.error().message);
    return std::move(c.value());
  }();
  return context->device();
}

inline gl::ShaderLibrary shaders() { return gl::ShaderLibrary(gl::ShaderLibrary::defaultRoot()); }

}  // namespace atmo::test
