#include "atmoglobe/frame/translucent_layers.hpp"

#include <cassert>
#include <cstdint>
#include <string>
#include <vector>

#include "atmoglobe/core/shader_interface.hpp"

namespace atmo::frame {

Status TranslucentLayers::resize(int width, int height, int layers) {
  assert(width > 0 && height > 0 && layers >= 1 && layers <= kMaxLayers);
  if (width == width_ && height == height_ && layers == layers_) return Ok{};
  colors_ = gl::Texture::create2DArray(gl::Format::RGBA16F, width, height, layers);
  distances_ = gl::Texture::create2DArray(gl::Format::R32F, width, height, layers);
  for (gl::Texture& d : depth_) d = gl::Texture::create2D(gl::Format::Depth32F, width, height);
  // Read texel for texel: a filtered layer would mix a surface with the sky beside it.
  for (gl::Texture* t : {&colors_, &distances_, &depth_[0], &depth_[1]})
    t->setFilter(gl::Filter::Nearest, gl::Filter::Nearest);
  for (int k = 0; k < layers; ++k) {
    gl::Framebuffer& fb = framebuffers_[k];
    fb = gl::Framebuffer::create();
    fb.attachColorLayer(0, colors_, k);
    fb.attachColorLayer(1, distances_, k);
    fb.attachDepth(depth_[k % 2]);
    if (auto s = fb.finalize(2); !s)
      return makeError("translucent layers: " + s.error().message);
  }
  width_ = width;
  height_ = height;
  layers_ = layers;
  return Ok{};
}

void TranslucentLayers::beginPeel(gl::StateCache& state, int k, const gl::Texture* opaquePositions) {
  assert(k >= 0 && k < layers_);
  state.apply({gl::DepthTest::Off, true, gl::Blend::Off, gl::Cull::Off});
  const gl::Framebuffer& fb = framebuffers_[k];
  fb.bind(drawnWidth(), drawnHeight());
  for (unsigned i = 0; i < 2; ++i) fb.clearColor(i, glm::vec4(0.0f));
  fb.clearDepth(0.0f);
  if (!opaquePositions) {
    if (noSurface_.width() != width_ || noSurface_.height() != height_) {
      noSurface_ = gl::Texture::create2D(gl::Format::RGBA8, width_, height_);
      noSurface_.setFilter(gl::Filter::Nearest, gl::Filter::Nearest);
      noSurface_.uploadRgba8(std::vector<std::uint8_t>(std::size_t(width_) * std::size_t(height_) * 4u, 0));
    }
    opaquePositions = &noSurface_;
  }
  opaquePositions->bind(ATMO_PEEL_OPAQUE);
  // Pass 0 reads the other (cleared, far) buffer, which keeps everything; the shader skips it.
  depth_[(k + 1) % 2].bind(ATMO_PEEL_PREVIOUS);
}

void TranslucentLayers::setReduction(int reduction) {
  assert(reduction >= 1);
  reduction_ = reduction;
}

void TranslucentLayers::bind(unsigned colorUnit, unsigned distanceUnit) const {
  colors_.bind(colorUnit);
  distances_.bind(distanceUnit);
}

}  // namespace atmo::frame
