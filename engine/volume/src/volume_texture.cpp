#include "atmoglobe/volume/volume_texture.hpp"

#include <algorithm>
#include <chrono>
#include <span>

namespace atmo::volume {

namespace {

// A step's texels as the texture stores them (value, validity), built without GL: on a worker
// for stage(), into @p reuse when it has the size (a 500×500×100 step is 200 MB: a fresh buffer
// costs most of the time in page faults), else into a new buffer, not zero-filled first.
std::unique_ptr<float[]> texelsOf(const PreparedVolume& v, TextureFormat format, ValueRange norm,
                                  std::unique_ptr<float[]> reuse = nullptr,
                                  std::size_t reuseFloats = 0) {
  const std::size_t n = v.values().size();
  std::unique_ptr<float[]> texels =
      reuse && reuseFloats == 2 * n ? std::move(reuse) : std::unique_ptr<float[]>(new float[2 * n]);
  const double range = std::max(norm.max - norm.min, 1e-30);
  const float* values = v.values().data();
  const float* validity = v.validity().data();
  for (std::size_t i = 0; i < n; ++i) {
    const float value = values[i];
    texels[2 * i] = format == TextureFormat::R8
                        ? float(std::clamp((double(value) - norm.min) / range, 0.0, 1.0))
                        : value;
    texels[2 * i + 1] = validity[i];
  }
  return texels;
}

// The texture for a step: a retired one of the same size and format from @p pool where there is
// one (making a 200 MB texture costs ~0.9 s on llvmpipe, filling one 16 ms), else a new one.
gl::Texture textureOf(const PreparedVolume& v, TextureFormat format, const float* texels,
                      bool wrapLongitude, std::vector<gl::Texture>& pool) {
  const gl::Format glFormat = format == TextureFormat::R32F   ? gl::Format::RG32F
                              : format == TextureFormat::R16F ? gl::Format::RG16F
                                                              : gl::Format::RG8;
  gl::Texture t;
  const auto fits = [&](const gl::Texture& x) {
    return x.format() == glFormat && x.width() == int(v.nx()) && x.height() == int(v.ny()) &&
           x.depth() == int(v.nz());
  };
  if (auto it = std::find_if(pool.begin(), pool.end(), fits); it != pool.end()) {
    t = std::move(*it);
    pool.erase(it);
  } else {
    t = gl::Texture::create3D(glFormat, int(v.nx()), int(v.ny()), int(v.nz()));
  }
  // The driver rounds to the stored format exactly as PreparedVolume::quantized() does.
  t.uploadFloat(std::span<const float>(texels, v.values().size() * 2), 2);
  t.setFilter(gl::Filter::Linear, gl::Filter::Linear);
  t.setWrap(gl::Wrap::ClampToEdge);
  if (wrapLongitude) t.setWrapS(gl::Wrap::Repeat);
  return t;
}

}  // namespace

bool VolumeTexture::Resident::holds(const PreparedVolume* v, TextureFormat f, ValueRange n,
                                    bool w) const {
  // R32F and R16F store the values as they are; R8 stores them over the normalisation.
  return texture.name() != 0 && source.get() == v && format == f && wrap == w &&
         (f != TextureFormat::R8 || (norm.min == n.min && norm.max == n.max));
}

VolumeTexture::Resident VolumeTexture::take(const std::shared_ptr<const PreparedVolume>& v,
                                            TextureFormat f, ValueRange n, bool w, Resident& a,
                                            Resident& b) {
  for (Resident* r : {&a, &b})
    if (r->holds(v.get(), f, n, w)) return std::move(*r);
  for (Resident& r : spare_)
    if (r.holds(v.get(), f, n, w)) return std::move(r);
  ++uploads_;
  return {v, f, n, w, textureOf(*v, f, texelsOf(*v, f, n).get(), w, pool_)};
}

void VolumeTexture::upload(const VolumeSteps& steps, TextureFormat format, bool wrapLongitude) {
  request_.reset();  // what is uploaded now wins over a staged request
  apply(steps, format, wrapLongitude);
  spare_.clear();
  pool_.clear();  // (a picture's upload: nothing follows it)
}

void VolumeTexture::apply(const VolumeSteps& steps, TextureFormat format, bool wrapLongitude) {
  shown_ = steps;
  format_ = format;
  const ValueRange norm = steps.normalization();
  normMin_ = norm.min;
  normMax_ = norm.max;
  Resident oldCurrent = std::move(current_), oldNext = std::move(next_);
  current_ = take(steps.current, format, norm, wrapLongitude, oldCurrent, oldNext);
  hasNext_ = steps.next != nullptr && steps.next != steps.current;  // (itself: no blend)
  fraction_ = hasNext_ ? steps.fraction : 0.0;
  next_ = hasNext_ ? take(steps.next, format, norm, wrapLongitude, oldCurrent, oldNext) : Resident{};
  // What is no longer shown is kept to be filled again (playback's next step), at most two.
  for (Resident* old : {&oldCurrent, &oldNext})
    if (old->texture.name() != 0 && pool_.size() < 2) pool_.push_back(std::move(old->texture));
}

bool VolumeTexture::resident(const PreparedVolume* v, TextureFormat f, ValueRange n, bool w) const {
  if (current_.holds(v, f, n, w) || next_.holds(v, f, n, w)) return true;
  for (const Resident& r : spare_)
    if (r.holds(v, f, n, w)) return true;
  return false;
}

void VolumeTexture::prefetch(const std::shared_ptr<const PreparedVolume>& step,
                             TextureFormat format, bool wrapLongitude) {
  if (!step || format == TextureFormat::R8 || request_ || job_.valid()) return;
  const ValueRange norm = step->validRange();  // (unused by R32F and R16F)
  if (resident(step.get(), format, norm, wrapLongitude)) return;
  startJob(step, format, norm, wrapLongitude);
}

void VolumeTexture::startJob(const std::shared_ptr<const PreparedVolume>& step,
                             TextureFormat format, ValueRange norm, bool wrapLongitude) {
  jobStep_ = {step, format, norm, wrapLongitude, {}};
  job_ = std::async(std::launch::async,
                    [step, format, norm, buffer = std::move(staging_), floats = stagingFloats_]() mutable {
                      return texelsOf(*step, format, norm, std::move(buffer), floats);
                    });
}

void VolumeTexture::reserveSpare() {
  if (!current_.source || !pool_.empty()) return;
  const PreparedVolume& v = *current_.source;
  pool_.push_back(gl::Texture::create3D(current_.texture.format(), int(v.nx()), int(v.ny()),
                                        int(v.nz())));
}

bool VolumeTexture::stage(const VolumeSteps& steps, TextureFormat format, bool wrapLongitude) {
  request_ = Request{steps, format, wrapLongitude};
  return pump();
}

bool VolumeTexture::pump() {
  // A finished worker's step becomes a spare texture (the one upload on this thread).
  if (job_.valid() && job_.wait_for(std::chrono::seconds(0)) == std::future_status::ready) {
    std::unique_ptr<float[]> texels = job_.get();
    ++uploads_;
    spare_.push_back({jobStep_.source, jobStep_.format, jobStep_.norm, jobStep_.wrap,
                      textureOf(*jobStep_.source, jobStep_.format, texels.get(), jobStep_.wrap, pool_)});
    staging_ = std::move(texels);  // the next job fills it again
    stagingFloats_ = jobStep_.source->values().size() * 2;
  }
  if (!request_) return false;
  const Request& r = *request_;
  const ValueRange norm = r.steps.normalization();
  const bool blend = r.steps.next && r.steps.next != r.steps.current;
  // Spares the request does not need (a step built ahead for a pair playback did not reach)
  // go back to the pool to be filled again: making a texture is what costs.
  std::erase_if(spare_, [&](Resident& x) {
    const bool needed = x.holds(r.steps.current.get(), r.format, norm, r.wrap) ||
                        (blend && x.holds(r.steps.next.get(), r.format, norm, r.wrap));
    if (!needed && pool_.size() < 2) pool_.push_back(std::move(x.texture));
    return !needed;
  });
  const std::shared_ptr<const PreparedVolume>* missing = nullptr;
  if (!resident(r.steps.current.get(), r.format, norm, r.wrap))
    missing = &r.steps.current;
  else if (blend && !resident(r.steps.next.get(), r.format, norm, r.wrap))
    missing = &r.steps.next;
  if (!missing) {
    apply(r.steps, r.format, r.wrap);
    spare_.clear();
    request_.reset();
    return true;
  }
  if (!job_.valid()) startJob(*missing, r.format, norm, r.wrap);
  return false;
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
