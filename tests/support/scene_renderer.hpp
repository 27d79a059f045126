#pragma once
// One scene::Renderer per test process on the headless context (headless.hpp), made on first
// use. Tests set what they draw (volume, transfer function, terrain) before each frame.
#include <catch2/catch.hpp>
#include <memory>

#include "atmoglobe/scene/renderer.hpp"
#include "headless.hpp"

namespace atmo::test {

inline scene::Renderer& renderer() {
  static std::unique_ptr<scene::Renderer> r = [] {
    auto made = scene::Renderer::create(device(), shaders());
    if (!made) FAIL(made.error().message);
    return std::move(made.value());
  }();
  return *r;
}

}  // namespace atmo::test
