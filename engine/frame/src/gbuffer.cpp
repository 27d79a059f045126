#include "atmoglobe/frame/gbuffer.hpp"

#include <cassert>

namespace atmo::frame {

Status GBuffer::resize(int width, int height) {
  assert(width > 0 && height > 0);
  if (width == width_ && height == height_) return Ok{};
  color_ = gl::Texture::create2D(gl::Format::RGBA16F, width, height);
  position_ = gl::Texture::create2D(gl::Format::RGBA32F, width, height);
  depth_ = gl::Texture::create2D(gl::Format::Depth32F, width, height);
  // Later passes read these texel for texel; filtering would mix surface and sky.
  for (gl::Texture* t : {&color_, &position_, &depth_})
    t->setFilter(gl::Filter::Nearest, gl::Filter::Nearest);
  framebuffer_ = gl::Framebuffer::create();
  framebuffer_.attachColor(0, color_);
  framebuffer_.attachColor(1, position_);
  framebuffer_.attachDepth(depth_);
  if (auto s = framebuffer_.finalize(2); !s) return makeError("G-buffer: " + s.error().message);
  width_ = width;
  height_ = height;
  return Ok{};
}

void GBuffer::bindAndClear(gl::StateCache& state) const {
  // Clears obey the depth mask: a previous pass that turned depth writes off would otherwise
  // leave last frame's depth in place.
  state.apply({gl::DepthTest::Off, true, gl::Blend::Off, gl::Cull::Off});
  framebuffer_.bind(width_, height_);
  for (unsigned i = 0; i < 2; ++i) framebuffer_.clearColor(i, glm::vec4(0.0f));
  framebuffer_.clearDepth(0.0f);
}

}  // namespace atmo::frame
