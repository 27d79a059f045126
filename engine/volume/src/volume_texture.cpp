#include "atmoglobe/volume/volume_texture.hpp"

#include <algorithm>

namespace atmo::volume {

namespace {

gl::Texture uploadOne(const PreparedVolume& v, TextureFormat format, ValueRange norm,
                      bool wrapLongitude) {
  const gl::Format glFormat = format == TextureFormat::R32F   ? gl::Format::RG32F
                              : format == TextureFormat::R16F ? gl::Format::RG16F
                                                              : gl::Format::RG8;
  gl::Texture t = gl::Texture::create3D(glFormat, int(v.nx()), int(v.ny()), int(v.nz()));
  std::vector<float> texels(v.values().size() * 2);
  const double range = std::max(norm.max - norm.min, 1e-30);
  for (std::size_t i = 0; i < v.values().size(); ++i) {
    const float value = v.values()[i];
    texels[2 * i] = format == TextureFormat::R8
                        ? float(std::clamp((double(value) - norm.min) / range, 0.0, 1.0))
                        : value;
    texels[2 * i + 1] = v.validity()[i];
  }
  // The driver rounds to the stored format exactly as PreparedVolume::quantized() does.
  t.uploadFloat(texels, 2);
  t.setFilter(gl::Filter::Linear, gl::Filter::Linear);
  t.setWrap(gl::Wrap::ClampToEdge);
  if (wrapLongitude) t.setWrapS(gl::Wrap::Repeat);
  return t;
}

}  // namespace

void VolumeTexture::upload(const VolumeSteps& steps, TextureFormat format, bool wrapLongitude) {
  format_ = format;
  const ValueRange norm = steps.normalization();
  normMin_ = norm.min;
  normMax_ = norm.max;
  values_ = uploadOne(*steps.current, format, norm, wrapLongitude);
  hasNext_ = steps.next != nullptr;
  fraction_ = hasNext_ ? steps.fraction : 0.0;
  if (hasNext_)
    next_ = uploadOne(*steps.next, format, norm, wrapLongitude);
  else
    next_.reset();
}

void VolumeTexture::updateSkipping(const VolumeSteps& steps, const TransferFunction& tf,
                                   const IsoSettings& iso) {
  const auto range = tf.visibleRange();
  const PreparedVolume& v = *steps.current;
  // Each step's bricks that meet [lo, hi], OR-ed into masks (empty: the first sets them).
  std::vector<std::uint32_t> masks;
  const auto add = [&](double lo, double hi) {
    for (const PreparedVolume* step : {steps.current.get(), steps.next.get()}) {
      if (!step) continue;
      const std::vector<std::uint32_t> m = step->layerMasks(lo, hi);
      if (masks.empty()) masks.assign(m.size(), 0u);
      for (std::size_t i = 0; i < m.size(); ++i) masks[i] |= m[i];
    }
  };
  if (iso.showVolume || iso.empty()) add(range[0], range[1]);
  for (const IsoSurface& s : iso.surfaces) add(s.value, s.value);
  visibleBox_ = volume::visibleBox(masks, v);
  const std::vector<std::uint16_t> nearest =
      nearestVisibleLayers(masks, v.bricksX() * v.bricksY(), v.layers());
  if (nearestVisible_.name() == 0 || nearestVisible_.width() != int(v.bricksX()) ||
      nearestVisible_.height() != int(v.bricksY()) || nearestVisible_.depth() != int(v.layers()))
    nearestVisible_ = gl::Texture::create3D(gl::Format::RG16UI, int(v.bricksX()),
                                            int(v.bricksY()), int(v.layers()));
  nearestVisible_.uploadUint16(nearest);
  nearestVisible_.setFilter(gl::Filter::Nearest, gl::Filter::Nearest);
}

}  // namespace atmo::volume
