#include "atmoglobe/volume/volume_texture.hpp"

#include <algorithm>
#include <chrono>
#include <span>

#include "atmoglobe/core/large_buffer.hpp"
#include "atmoglobe/core/shader_interface.hpp"
#include "atmoglobe/volume/axis_map.hpp"

namespace atmo::volume {

namespace {

gl::Format glFormatOf(TextureFormat format) {
  switch (format) {
    case TextureFormat::R32F:
      return gl::Format::R32F;
    case TextureFormat::R16F:
      return gl::Format::R16F;
    case TextureFormat::R8:
      return gl::Format::R8;
  }
  return gl::Format::R32F;
}

// The step's values are the texels as they are: R32F and R16F (the driver rounds to half
// exactly as PreparedVolume::quantized() does).
bool direct(TextureFormat format) { return format != TextureFormat::R8; }

// A step's R8 texels, normalised over @p norm, built without GL: on a worker for stage(), into
// @p reuse when it has the size (a fresh 100 MB buffer costs most of the time in page faults).
std::unique_ptr<float[]> texelsOf(const PreparedVolume& v, ValueRange norm,
                                  std::unique_ptr<float[]> reuse = nullptr,
                                  std::size_t reuseFloats = 0) {
  const std::size_t n = v.values().size();
  std::unique_ptr<float[]> texels =
      reuse && reuseFloats == n ? std::move(reuse) : uninitialisedFloats(n);
  const double range = std::max(norm.max - norm.min, 1e-30);
  const float* values = v.values().data();
  for (std::size_t i = 0; i < n; ++i)
    texels[i] = float(std::clamp((double(values[i]) - norm.min) / range, 0.0, 1.0));
  return texels;
}

// The values' texture for a step, not filled: a retired one of the same size and format from
// @p pool where there is one (making a 200 MB RG32F texture cost 0.9 s on llvmpipe, filling it
// 16 ms, session 12), else a new one.
gl::Texture textureFor(const PreparedVolume& v, TextureFormat format, bool wrapLongitude,
                       std::vector<gl::Texture>& pool) {
  const gl::Format glFormat = glFormatOf(format);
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
  t.setFilter(gl::Filter::Linear, gl::Filter::Linear);
  t.setWrap(gl::Wrap::ClampToEdge);
  if (wrapLongitude) t.setWrapS(gl::Wrap::Repeat);
  return t;
}

// The step's validity over its box (0 or 1), filtered as the values are; none where every voxel
// is valid. A box of the whole width wraps with the values. R16F, not R8: llvmpipe filters R8 in
// 8-bit fixed point, and its interpolated validity then crosses ½ where the reference's does
// not (tests/volume/test_wrf_render.cpp's grazing view: max error 16 with R8, 8 with R16F).
gl::Texture validityTexture(const PreparedVolume& v, bool wrapLongitude) {
  if (v.allValid()) return {};
  const IndexBox& b = v.validityBox();
  gl::Texture t = gl::Texture::create3D(gl::Format::R16F, int(b.x1 - b.x0 + 1),
                                        int(b.y1 - b.y0 + 1), int(b.z1 - b.z0 + 1));
  t.uploadUnorm8(v.boxValidity());
  t.setFilter(gl::Filter::Linear, gl::Filter::Linear);
  t.setWrap(gl::Wrap::ClampToEdge);
  if (wrapLongitude && b.x0 == 0 && b.x1 + 1 == v.nx()) t.setWrapS(gl::Wrap::Repeat);
  return t;
}

// The step's column heights (R32F, nearest: the column search weighs them in float), none
// where its levels are the placement's. Uploaded whole with the step's first slab: a
// regional grid's (column levels are not bricked, BrickSource::open).
gl::Texture heightsTexture(const PreparedVolume& v) {
  if (!v.heights()) return {};
  gl::Texture t = gl::Texture::create3D(gl::Format::R32F, int(v.nx()), int(v.ny()), int(v.nz()));
  t.uploadFloat(*v.heights(), 1);
  t.setFilter(gl::Filter::Nearest, gl::Filter::Nearest);
  t.setWrap(gl::Wrap::ClampToEdge);
  return t;
}

// Texels of the share → level guess: at share i / (n − 1), the fractional level (over the
// cells) where the step's mean shares (PreparedVolume::levelSpans) pass it, linear between
// (the lookup of a non-uniform axis whose positions are the shares, volume/axis_map.hpp).
constexpr int kLevelShareTexels = 256;
std::vector<float> levelShareTexels(const std::vector<PreparedVolume::LevelSpan>& spans) {
  std::vector<double> shares;
  for (const auto& l : spans) shares.push_back(l.meanShare);
  const AxisMap map(std::move(shares), false);
  std::vector<float> texels(kLevelShareTexels);
  for (int i = 0; i < kLevelShareTexels; ++i)
    texels[std::size_t(i)] =
        float(map.index(double(i) / double(kLevelShareTexels - 1)) / map.cells());
  return texels;
}

}  // namespace

std::size_t VolumeTexture::stepBytes(const PreparedVolume& v, TextureFormat format) {
  return v.values().size() * std::size_t(gl::bytesPerTexel(glFormatOf(format))) +
         v.boxValidity().size() * 2 +  // (R16F)
         (v.heights() ? v.heights()->size() * sizeof(float) : 0);
}

std::size_t VolumeTexture::stagingBytes(const PreparedVolume& v, TextureFormat format) {
  return direct(format) ? 0 : v.values().size() * sizeof(float);
}

std::size_t VolumeTexture::heldTextures() const {
  // (A spare taken by apply() is an empty entry until the spares are cleared.)
  const auto count = [](const Resident& r) { return std::size_t(r.texture.name() != 0); };
  std::size_t n = count(current_) + count(next_) + pool_.size() + std::size_t(fill_.has_value());
  for (const Resident& r : spare_) n += count(r);
  return n;
}

std::size_t VolumeTexture::bytes() const {
  const auto of = [](const Resident& r) {
    return r.texture.bytes() + r.validity.bytes() + r.heights.bytes();
  };
  std::size_t b = of(current_) + of(next_) + nearestVisible_.bytes() + levelSpans_.bytes() +
                  levelShares_.bytes();
  for (const Resident& r : spare_) b += of(r);
  for (const gl::Texture& t : pool_) b += t.bytes();
  if (fill_) b += of(fill_->step);
  return b;
}

void VolumeTexture::bind() const {
  const Resident& next = hasNext_ ? next_ : current_;
  current_.texture.bind(ATMO_RAYCAST_VOLUME);
  next.texture.bind(ATMO_RAYCAST_VOLUME_NEXT);
  current_.validity.bind(ATMO_RAYCAST_VALIDITY);
  next.validity.bind(ATMO_RAYCAST_VALIDITY_NEXT);
  if (current_.heights.name() == 0) return;
  current_.heights.bind(ATMO_RAYCAST_HEIGHTS);
  next.heights.bind(ATMO_RAYCAST_HEIGHTS_NEXT);
  levelSpans_.bind(ATMO_RAYCAST_LEVEL_SPANS);
  levelShares_.bind(ATMO_RAYCAST_LEVEL_SHARES);
}

void VolumeTexture::buildLevelTables() {
  const PreparedVolume* cur = current_.source.get();
  if (!cur || cur->levelSpans().empty()) {
    levelSpans_ = {};
    levelShares_ = {};
    return;
  }
  const PreparedVolume* nxt = hasNext_ ? next_.source.get() : nullptr;
  const auto& a = cur->levelSpans();
  std::vector<float> spans;
  for (std::size_t k = 0; k < a.size(); ++k) {
    float lo = a[k].lowest, hi = a[k].highest;
    if (nxt && nxt->levelSpans().size() == a.size()) {
      lo = std::min(lo, nxt->levelSpans()[k].lowest);
      hi = std::max(hi, nxt->levelSpans()[k].highest);
    }
    spans.insert(spans.end(), {lo, hi});
  }
  levelSpans_ = gl::Texture::create1D(gl::Format::RG32F, int(a.size()));
  levelSpans_.setFilter(gl::Filter::Nearest, gl::Filter::Nearest);
  levelSpans_.uploadFloat(spans, 2);
  levelShares_ = gl::Texture::create1D(gl::Format::R32F, kLevelShareTexels);
  levelShares_.setFilter(gl::Filter::Linear, gl::Filter::Linear);
  levelShares_.setWrap(gl::Wrap::ClampToEdge);
  levelShares_.uploadFloat(levelShareTexels(a), 1);
}

std::array<glm::vec4, 2> VolumeTexture::validityBox(int which) const {
  const Resident& r = which == 1 && hasNext_ ? next_ : current_;
  if (!r.source || r.validity.name() == 0) return {glm::vec4(0.0f), glm::vec4(1.0f)};
  const IndexBox& b = r.source->validityBox();
  return {glm::vec4(float(b.x0), float(b.y0), float(b.z0), 1.0f),
          glm::vec4(float(b.x1 - b.x0 + 1), float(b.y1 - b.y0 + 1), float(b.z1 - b.z0 + 1), 0.0f)};
}

void VolumeTexture::retire(gl::Texture texture) {
  if (texture.name() != 0 && heldTextures() < kMostStepTextures - 1)
    pool_.push_back(std::move(texture));
}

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
  Resident r{v, f, n, w, textureFor(*v, f, w, pool_), validityTexture(*v, w), heightsTexture(*v)};
  if (direct(f)) {
    r.texture.uploadFloat(v->values(), 1);
  } else {
    const std::unique_ptr<float[]> texels = texelsOf(*v, n);
    r.texture.uploadFloat(std::span<const float>(texels.get(), v->values().size()), 1);
  }
  return r;
}

void VolumeTexture::upload(const VolumeSteps& steps, TextureFormat format, bool wrapLongitude) {
  request_.reset();  // what is uploaded now wins over a staged request
  fill_.reset();
  prefetched_.reset();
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
  buildLevelTables();
  // What is no longer shown is kept to be filled again (playback's next step).
  retire(std::move(oldCurrent.texture));
  retire(std::move(oldNext.texture));
}

bool VolumeTexture::resident(const PreparedVolume* v, TextureFormat f, ValueRange n, bool w) const {
  if (current_.holds(v, f, n, w) || next_.holds(v, f, n, w)) return true;
  for (const Resident& r : spare_)
    if (r.holds(v, f, n, w)) return true;
  return false;
}

void VolumeTexture::prefetch(const std::shared_ptr<const PreparedVolume>& step,
                             TextureFormat format, bool wrapLongitude) {
  if (!step || format == TextureFormat::R8 || request_ || job_.valid() || fill_) return;
  const ValueRange norm = step->validRange();  // (unused by R32F and R16F)
  prefetched_ = step;
  if (resident(step.get(), format, norm, wrapLongitude)) return;
  startJob(step, format, norm, wrapLongitude);
}

void VolumeTexture::startJob(const std::shared_ptr<const PreparedVolume>& step,
                             TextureFormat format, ValueRange norm, bool wrapLongitude) {
  Resident r{step, format, norm, wrapLongitude, {}, {}, {}};
  if (direct(format)) {
    beginFill(std::move(r), step->values().data(), nullptr);
    return;
  }
  jobStep_ = std::move(r);
  job_ = std::async(std::launch::async,
                    [step, format, norm, buffer = std::move(staging_), floats = stagingFloats_]() mutable {
                      return texelsOf(*step, norm, std::move(buffer), floats);
                    });
}

void VolumeTexture::beginFill(Resident step, const float* texels, std::unique_ptr<float[]> buffer) {
  step.texture = textureFor(*step.source, step.format, step.wrap, pool_);
  step.validity = validityTexture(*step.source, step.wrap);  // (small: the ground's box)
  step.heights = heightsTexture(*step.source);
  fill_ = Fill{std::move(step), texels, std::move(buffer), 0};
}

void VolumeTexture::keepStaging(Fill& f) {
  if (!f.buffer) return;
  staging_ = std::move(f.buffer);  // the next job fills it again
  stagingFloats_ = f.step.source->values().size();
}

void VolumeTexture::continueFill() {
  Fill& f = *fill_;
  const PreparedVolume& v = *f.step.source;
  const std::size_t layerFloats = v.nx() * v.ny();
  const int depth = int(v.nz());
  const int count = std::clamp(int(kUploadBytesPerPump / (layerFloats * sizeof(float))), 1,
                               depth - f.nextLayer);
  f.step.texture.uploadFloatLayers(
      f.nextLayer, count,
      std::span<const float>(f.texels + std::size_t(f.nextLayer) * layerFloats,
                             std::size_t(count) * layerFloats),
      1);
  f.nextLayer += count;
  if (f.nextLayer < depth) return;
  ++uploads_;
  keepStaging(f);
  spare_.push_back(std::move(f.step));
  fill_.reset();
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
  // A finished worker's texels start filling a texture; a fill goes on by one slab.
  if (!fill_ && job_.valid() && job_.wait_for(std::chrono::seconds(0)) == std::future_status::ready) {
    std::unique_ptr<float[]> texels = job_.get();
    const float* data = texels.get();
    beginFill(std::move(jobStep_), data, std::move(texels));
  }
  if (fill_) continueFill();
  if (!request_) return false;
  const Request& r = *request_;
  const ValueRange norm = r.steps.normalization();
  const bool blend = r.steps.next && r.steps.next != r.steps.current;
  const auto needed = [&](const Resident& x) {
    return x.holds(r.steps.current.get(), r.format, norm, r.wrap) ||
           (blend && x.holds(r.steps.next.get(), r.format, norm, r.wrap));
  };
  // The step built ahead (prefetch) is kept for the pair playback reaches next.
  const auto ahead = [&](const Resident& x) {
    return prefetched_ && x.source == prefetched_ && x.format == r.format && x.wrap == r.wrap;
  };
  // What neither the request nor the step ahead needs goes back to the pool to be filled
  // again: making a texture is what costs.
  const auto dropSpares = [&](bool keepAhead) {
    for (auto it = spare_.begin(); it != spare_.end();) {
      if (it->texture.name() != 0 && (needed(*it) || (keepAhead && ahead(*it)))) {
        ++it;
        continue;
      }
      gl::Texture t = std::move(it->texture);
      it = spare_.erase(it);
      retire(std::move(t));
    }
  };
  dropSpares(true);
  if (fill_ && !needed(fill_->step) && !ahead(fill_->step)) {
    keepStaging(*fill_);
    gl::Texture t = std::move(fill_->step.texture);
    fill_.reset();
    retire(std::move(t));
  }
  const std::shared_ptr<const PreparedVolume>* missing = nullptr;
  if (!resident(r.steps.current.get(), r.format, norm, r.wrap))
    missing = &r.steps.current;
  else if (blend && !resident(r.steps.next.get(), r.format, norm, r.wrap))
    missing = &r.steps.next;
  if (!missing) {
    apply(r.steps, r.format, r.wrap);
    dropSpares(true);  // (the entries apply() took from)
    request_.reset();
    return true;
  }
  if (job_.valid() || fill_) return false;
  // A request that needs a new step (a jump) before the one ahead: that one's texture serves.
  if (pool_.empty()) {
    dropSpares(false);
    prefetched_.reset();
  }
  startJob(*missing, r.format, norm, r.wrap);
  return false;
}

void VolumeTexture::updateSkipping(const VolumeSteps& steps, const TransferFunction& tf,
                                   const IsoSettings& iso) {
  const PreparedVolume& v = *steps.current;
  // Each step's bricks that meet a range shown, OR-ed into masks (empty: the first sets them).
  std::vector<std::uint32_t> masks;
  for (const ValueRange& r : shownValueRanges(tf, iso))
    for (const PreparedVolume* step : {steps.current.get(), steps.next.get()}) {
      if (!step) continue;
      const std::vector<std::uint32_t> m = step->layerMasks(r.min, r.max);
      if (masks.empty()) masks.assign(m.size(), 0u);
      for (std::size_t i = 0; i < m.size(); ++i) masks[i] |= m[i];
    }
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
