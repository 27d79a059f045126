#pragma once
/** @file
 * Pass 1's targets: every globe object writes colour and camera-relative position, with
 * reversed-Z float depth. The volume pass reads position to find where rays must stop. There is
 * no normal target: lighting is done as each surface is drawn, and nothing later reads one.
 */
#include "atmoglobe/core/result.hpp"
#include "atmoglobe/gl/objects.hpp"
#include "atmoglobe/gl/state.hpp"

namespace atmo::frame {

/** @brief Colour (RGBA16F, linear, alpha 1 on surfaces), position (RGBA32F, metres from the
 * camera, w = 1 on surfaces and 0 for sky) and Depth32F. */
class GBuffer {
 public:
  /** @brief (Re)allocates the targets when the size changes; no-op otherwise. */
  Status resize(int width, int height);
  /** @brief Binds for drawing and clears: colour and position to 0, depth to 0 (far). */
  void bindAndClear(gl::StateCache& state) const;

  const gl::Texture& color() const { return color_; }
  const gl::Texture& position() const { return position_; }
  const gl::Texture& depth() const { return depth_; }
  int width() const { return width_; }
  int height() const { return height_; }

 private:
  int width_ = 0, height_ = 0;
  gl::Texture color_, position_, depth_;
  gl::Framebuffer framebuffer_;
};

}  // namespace atmo::frame
