#include "atmoglobe/volume/volume_texture.hpp"

#include <algorithm>

namespace atmo::volume {

void VolumeTexture::upload(const PreparedVolume& v, TextureFormat format, bool wrapLongitude) {
  format_ = format;
  normMin_ = v.validMin();
  normMax_ = v.validMax();
  const gl::Format glFormat = format == TextureFormat::R32F   ? gl::Format::RG32F
                              : format == TextureFormat::R16F ? gl::Format::RG16F
                                                              : gl::Format::RG8;
  values_ = gl::Texture::create3D(glFormat, int(v.nx()), int(v.ny()), int(v.nz()));
  std::vector<float> texels(v.values().size() * 2);
  const double range = std::max(normMax_ - normMin_, 1e-30);
  for (std::size_t i = 0; i < v.values().size(); ++i) {
    const float value = v.values()[i];
    texels[2 * i] = format == TextureFormat::R8
                        ? float(std::clamp((double(value) - normMin_) / range, 0.0, 1.0))
                        : value;
    texels[2 * i + 1] = v.validity()[i];
  }
  // The driver rounds to the stored format exactly as PreparedVolume::quantized() does.
  values_.uploadFloat(texels, 2);
  values_.setFilter(gl::Filter::Linear, gl::Filter::Linear);
  values_.setWrap(gl::Wrap::ClampToEdge);
  if (wrapLongitude) values_.setWrapS(gl::Wrap::Repeat);
}

void VolumeTexture::updateSkipping(const PreparedVolume& v, const TransferFunction& tf) {
  const auto range = tf.visibleRange();
  const std::vector<std::uint8_t> skip = v.skippableBricks(range[0], range[1]);
  std::vector<float> texels(skip.begin(), skip.end());
  if (bricks_.name() == 0 || bricks_.width() != int(v.bricksX()) ||
      bricks_.height() != int(v.bricksY()) || bricks_.depth() != int(v.bricksZ()))
    bricks_ =
        gl::Texture::create3D(gl::Format::R8, int(v.bricksX()), int(v.bricksY()), int(v.bricksZ()));
  bricks_.uploadFloat(texels, 1);
  bricks_.setFilter(gl::Filter::Nearest, gl::Filter::Nearest);
}

}  // namespace atmo::volume
