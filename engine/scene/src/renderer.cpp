#include "atmoglobe/scene/renderer.hpp"

#include <fmt/format.h>
#include <spdlog/spdlog.h>
#include <algorithm>
#include <cmath>
#include <concepts>
#include <utility>

#include <glm/geometric.hpp>

#include "atmoglobe/core/shader_interface.hpp"
#include "atmoglobe/io/srgb.hpp"

namespace atmo::scene {

static_assert(std::equality_comparable<FrameSettings>, "every FrameSettings member compares");

namespace {

// The present pass's variants (scene_present.frag's #defines).
constexpr unsigned kPresentVolume = 1u << 0;
constexpr unsigned kPresentMarker = 1u << 1;
constexpr unsigned kPresentUpsample = 1u << 2;  // with kPresentVolume
constexpr unsigned kPresentLayers = 1u << 3;    // without kPresentVolume
// The marker's ring (radius 7 px) and halo reach 10.5 px from the target (scene_present.frag).
constexpr double kMarkerReachPx = 11.0;

}  // namespace

Result<std::unique_ptr<Renderer>> Renderer::create(gl::Device& device,
                                                   const gl::ShaderLibrary& shaders) {
  std::unique_ptr<Renderer> r(new Renderer(device));
  r->cameraBlock_ = frame::CameraBlock::create();
  r->peelCameraBlock_ = frame::CameraBlock::create();
  auto sphere = globe::SpherePass::create(shaders);
  if (!sphere) return sphere.error();
  r->sphere_ = std::move(sphere.value());
  auto terrain = globe::TerrainPass::create(shaders);
  if (!terrain) return terrain.error();
  r->terrain_ = std::move(terrain.value());
  auto lines = globe::LinePass::create(shaders);
  if (!lines) return lines.error();
  r->lines_ = std::move(lines.value());
  auto models = globe::ModelPass::create(shaders);
  if (!models) return models.error();
  r->models_ = std::move(models.value());
  r->shaders_ = shaders.root();
  auto labels = globe::LabelPass::create(shaders, globe::kDefaultFontPath);
  if (!labels) return labels.error();
  r->labels_ = std::move(labels.value());
  r->fontPath_ = globe::kDefaultFontPath;
  r->setOverlay(Overlay::Graticule, {{0.0,
                                      globe::graticuleLines(10.0)}});
  auto rayCaster = volume::RayCaster::create(shaders);
  if (!rayCaster) return rayCaster.error();
  r->rayCaster_ = std::move(rayCaster.value());
  for (unsigned variant = 0; variant < 16; ++variant) {
    if ((variant & kPresentUpsample) && !(variant & kPresentVolume)) continue;
    if ((variant & kPresentLayers) && (variant & kPresentVolume)) continue;
    std::vector<std::string> defines;
    if (variant & kPresentVolume) defines.push_back("VOLUME");
    if (variant & kPresentMarker) defines.push_back("MARKER");
    if (variant & kPresentUpsample) defines.push_back("UPSAMPLE");
    if (variant & kPresentLayers) defines.push_back("LAYERS");
    auto present = shaders.graphics("scene_fullscreen.vert", "scene_present.frag", defines);
    if (!present) return present.error();
    r->present_.emplace(variant, std::move(present.value()));
  }
  return r;
}

Status Renderer::resize(int width, int height) {
  if (auto s = gbuffer_.resize(width, height); !s) return s;
  if (width == width_ && height == height_) return Ok{};
  output_ = gl::Texture::create2D(gl::Format::RGBA8, width, height);
  outputFramebuffer_ = gl::Framebuffer::create();
  outputFramebuffer_.attachColor(0, output_);
  if (auto s = outputFramebuffer_.finalize(1); !s)
    return makeError("output target: " + s.error().message);
  width_ = width;
  height_ = height;
  return Ok{};
}

namespace {

// Whether two sets of surfaces skip the same bricks: the same values, the volume shown or not.
bool sameSkipping(const volume::IsoSettings& a, const volume::IsoSettings& b) {
  if (a.showVolume != b.showVolume || a.surfaces.size() != b.surfaces.size()) return false;
  for (std::size_t i = 0; i < a.surfaces.size(); ++i)
    if (a.surfaces[i].value != b.surfaces[i].value) return false;
  return true;
}

}  // namespace

Status Renderer::render(const geo::Camera& camera, const FrameSettings& settings) {
  if (auto s = resize(camera.widthPx(), camera.heightPx()); !s) return s;
  cameraBlock_.update(camera);
  timer_.beginFrame();
  const GlobeDrawn globe = drawGlobe(camera, settings);
  if (!globe.slice) return globe.slice;
  volumeDrawn_ = settings.layers.has(Layer::Volume) && hasVolume() && tf_;
  reduction_ = settings.cartesian ? 1 : settings.volumeReduction;
  if (auto s = drawTranslucent(camera, settings, globe); !s) return s;
  preintegratedDrawn_ = true;
  if (volumeDrawn_) {
    rayCaster_.setPlacement(settings.placement);
    // The skip flags follow the surfaces' values (a brick holding one is not empty), not
    // their colours.
    if (!sameSkipping(settings.rayCast.iso, skippingIso_)) {
      skippingIso_ = settings.rayCast.iso;
      updateSkipping();
    }
    volume::RayCastSettings rayCast = settings.rayCast;
    rayCast.surfaceAlpha = settings.globeOpacity;
    const Status s =
        settings.cartesian
            ? rayCaster_.renderCartesian(device_, timer_, camera, cameraBlock_, gbuffer_,
                                         volumeTexture_, *settings.cartesian, rayCast)
            : rayCaster_.render(device_, timer_, camera, cameraBlock_, gbuffer_, sampler(),
                                rayCast, settings.exaggeration, reduction_,
                                layersDrawn_ > 0 ? &layers_ : nullptr);
    if (!s) return s;
    preintegratedDrawn_ = !(rayCast.method == volume::Method::Adaptive && rayCast.preintegrated) ||
                          rayCaster_.preintegrationReady();
  }
  timer_.beginPass("present");
  present(camera, settings, globe);
  timer_.endPass();
  timer_.endFrame();
  return Ok{};
}

Renderer::GlobeDrawn Renderer::drawGlobe(const geo::Camera& camera, const FrameSettings& settings) {
  timer_.beginPass("gbuffer");
  gbuffer_.bindAndClear(device_.state());
  const bool comparison = settings.comparisonScene();
  // Tiles only when they have something to show: heights, or an image to drape. Otherwise
  // the exact sphere with its procedural colour.
  const bool heights = settings.layers.has(Layer::Terrain) && terrainModel_ &&
                       !terrainModel_->heightfield().empty();
  const bool image = settings.layers.has(Layer::Imagery) &&
                     (terrain_->hasImagery() || terrain_->imageryTiles() != nullptr);
  GlobeDrawn drawn;
  drawn.tiles = tiles_ && (heights || image);
  terrainStats_ = {};
  overlaySegments_ = 0;
  overlayCellsPending_ = 0;
  const glm::dvec3 light =
      settings.sunDirection
          ? *settings.sunDirection
          : glm::normalize(-camera.forward() + 0.6 * camera.up());  // a light above the camera
  drawn.light = light;
  if (drawn.tiles) {
    if (heights) drawn.contentTopMeters = std::max(terrainModel_->heightfield().maxMeters(), 0.0);
    globe::TerrainStyle style;
    style.heights = settings.layers.has(Layer::Terrain);
    style.imagery = settings.layers.has(Layer::Imagery);
    style.lightDirection = light;
    style.anisotropic = settings.anisotropicImagery;
    style.field = settings.field ? &field_ : nullptr;
    style.fieldStyle = settings.field.value_or(globe::FieldStyle{});
    terrainStats_ = terrain_->draw(device_, camera, cameraBlock_, *tiles_, settings.exaggeration,
                                   settings.terrain, style, settings.waitForTiles);
    // A raster that fails to read (a truncated file, a network drive gone) shows the image
    // under it there; said once.
    if (const auto* it = terrain_->imageryTiles(); it != nullptr && !imageryWarned_) {
      if (const std::string e = it->error(); !e.empty()) {
        spdlog::warn("imagery: {} (drawing the image under it there)", e);
        imageryWarned_ = true;
      }
    }
  } else if (settings.layers.has(Layer::Globe) || comparison) {
    globe::SphereStyle style;
    style.flat = comparison;
    style.flatColorLinear = glm::vec3(kComparisonSphereLinear[0], kComparisonSphereLinear[1],
                                      kComparisonSphereLinear[2]);
    style.lightDirection = light;
    style.writeDepth = !comparison || !models3d_.empty();  // for overlays or models
    style.field = settings.field ? &field_ : nullptr;
    style.fieldStyle = settings.field.value_or(globe::FieldStyle{});
    sphere_.draw(device_, camera, cameraBlock_, style);
  }
  drawModels(camera, settings, light, drawn.tiles && heights, drawn);
  if (!comparison) {
    const OverlayReach reach = drawOverlays(camera, settings, drawn.tiles);
    overlaySegments_ = reach.segments;
    drawn.contentTopMeters = std::max(drawn.contentTopMeters, reach.heightMeters);
    drawn.contentPx = reach.px;
  }
  // An opaque slice or curtain is one more surface of pass 1, depth-tested against the
  // terrain: it comes after the overlays, which do not write depth, so lines on the ground
  // below it are covered (drawn before it, their pull towards the camera would bring them
  // through it). A translucent one is peeled after pass 1 (drawTranslucent).
  const bool section = settings.section && settings.section->points.size() >= 2 && hasVolume();  // one: being picked
  if (section && !volume::isTranslucent(settings.section->opacity)) {
    rayCaster_.setPlacement(settings.placement);
    drawn.slice = rayCaster_.renderCurtain(device_, camera, cameraBlock_, sampler(),
                                           *settings.section, settings.exaggeration);
  }
  if (section) drawn.contentTopMeters = std::max(drawn.contentTopMeters, settings.placement.topMeters);
  if (settings.slice && hasVolume() && drawn.slice) {
    if (!volume::isTranslucent(settings.slice->opacity)) {
      rayCaster_.setPlacement(settings.placement);
      drawn.slice = rayCaster_.renderSlice(device_, camera, cameraBlock_, sampler(),
                                           *settings.slice, settings.exaggeration);
    }
    drawn.contentTopMeters = std::max(drawn.contentTopMeters, settings.slice->heightMeters);
  }
  timer_.endPass();
  return drawn;
}

// The translucent slice, curtain and BLEND models, peeled nearest first into layers_ (depth
// peeling: pass k keeps each pixel's nearest fragment behind pass k − 1's and in front of the
// G-buffer's surfaces), so that the march composites each where its ray crosses it. Every pass
// draws every translucent surface: a few full-screen or mesh passes, k of them.
Status Renderer::drawTranslucent(const geo::Camera& camera, const FrameSettings& settings,
                                 const GlobeDrawn& globe) {
  layersDrawn_ = 0;
  const bool curtain = hasVolume() && settings.section && settings.section->points.size() >= 2 &&
                       volume::isTranslucent(settings.section->opacity);
  const bool slice = hasVolume() && settings.slice && volume::isTranslucent(settings.slice->opacity);
  const bool models = globe::ModelPass::anyTranslucent(grounded_);
  if (!curtain && !slice && !models) return Ok{};
  const int count = settings.translucentLayers;
  if (count < 1 || count > frame::TranslucentLayers::kMaxLayers)
    return makeError(fmt::format("translucent layers: {} is outside 1..{}", count,
                                 frame::TranslucentLayers::kMaxLayers));
  // No more passes than a ray can cross surfaces: a slice's sphere twice, a curtain once a
  // segment (its plane); a slice above the ground or models any number of times. The rest
  // would be empty.
  int crossings = models ? count : 0;
  if (curtain) crossings += int(settings.section->points.size()) - 1;
  if (slice) crossings += settings.slice->groundMeters ? count : 2;
  const int passes = std::min(count, crossings);
  timer_.beginPass("translucent");
  if (auto s = layers_.resize(camera.widthPx(), camera.heightPx(), count); !s) return s;
  if (curtain || slice) rayCaster_.setPlacement(settings.placement);
  // While the camera moves the march runs at reduced resolution and reads one layer pixel a
  // ray: the layers are peeled at its resolution (1/r² of the pixels), through its frustum.
  layers_.setReduction(volumeDrawn_ ? reduction_ : 1);
  const frame::CameraBlock* block = &cameraBlock_;
  if (layers_.reduction() > 1) {
    peelCameraBlock_.update(camera, layers_.drawnWidth(), layers_.drawnHeight());
    block = &peelCameraBlock_;
  }
  for (int k = 0; k < count; ++k) {
    // Through a translucent globe the surfaces below it are layers too: no cut at the
    // G-buffer's surface (the march takes that surface as one more layer).
    layers_.beginPeel(device_.state(), k, settings.globeOpacity < 1.0 ? nullptr : &gbuffer_.position());
    if (k >= passes) continue;
    if (models)
      modelTriangles_ += models_->draw(device_, camera, *block, grounded_,
                                       settings.exaggeration, globe.light,
                                       !settings.comparisonScene(), k);
    if (curtain)
      if (auto s = rayCaster_.renderCurtain(device_, camera, *block, sampler(),
                                            *settings.section, settings.exaggeration, k); !s)
        return s;
    if (slice)
      if (auto s = rayCaster_.renderSlice(device_, camera, *block, sampler(),
                                          *settings.slice, settings.exaggeration, k); !s)
        return s;
  }
  device_.state().apply({});
  timer_.endPass();
  layersDrawn_ = count;
  return Ok{};
}

// Models stand on the ground like the terrain: into the G-buffer, depth written, before the
// lines (which they hide) and the volume (which stops at them).
// Each model measured from the ground stands on the terrain this frame draws (its DEM's value
// under it; none drawn, sea level), as the overlays do.
void Renderer::groundModels(bool heights) {
  grounded_ = models3d_;
  for (globe::PlacedModel& m : grounded_) {
    globe::ModelPlacement& p = m.placement;
    p.groundMeters = heights && p.height != globe::HeightReference::Sea
                         ? terrainModel_->heightfield().sample(geo::radians(p.longitudeDeg),
                                                               geo::radians(p.latitudeDeg))
                         : 0.0;
  }
}

void Renderer::drawModels(const geo::Camera& camera, const FrameSettings& settings,
                          const glm::dvec3& light, bool heights, GlobeDrawn& drawn) {
  modelTriangles_ = 0;
  groundModels(heights);
  if (grounded_.empty()) return;
  // Unlit in the comparison scene, as its sphere is flat (and the reference draws them).
  modelTriangles_ = models_->draw(device_, camera, cameraBlock_, grounded_, settings.exaggeration,
                                  light, !settings.comparisonScene());
  for (const auto& m : grounded_)
    if (m.visible && m.model)
      drawn.contentTopMeters =
          std::max(drawn.contentTopMeters,
                   globe::standingMeters(m.placement) +
                       m.placement.scale * glm::length(m.model->boundsMax - m.model->boundsMin));
}

void Renderer::present(const geo::Camera& camera, const FrameSettings& settings,
                       const GlobeDrawn& globe) {
  const bool comparison = settings.comparisonScene();
  outputFramebuffer_.bind(width_, height_);
  gbuffer_.color().bind(ATMO_PRESENT_COLOR);
  const bool upsample = volumeDrawn_ && reduction_ > 1;
  if (layersDrawn_ > 0) layers_.bind(ATMO_PRESENT_LAYER_COLOR, ATMO_PRESENT_LAYER_DISTANCE);
  if (upsample || layersDrawn_ > 0) gbuffer_.position().bind(ATMO_PRESENT_POSITION);
  if (volumeDrawn_) {
    rayCaster_.output().bind(ATMO_PRESENT_VOLUME);
    rayCaster_.statistics().bind(ATMO_PRESENT_VOLUME_STATS);
  }
  // The marker is drawn where the target projects, if the camera sees that side of the globe.
  const glm::dvec3 target = camera.targetMeters();
  const glm::dvec3 pixel = camera.projectToPixel(target);
  const bool facing = glm::dot(target - camera.positionMeters(), glm::normalize(target)) < 0.0;
  const bool marker = settings.layers.has(Layer::Marker) && facing && pixel.z > 0.0;
  // The sky's exact 8-bit code, for the clear and for the shader's sky pixels alike.
  glm::vec3 skySrgb(0.0f);
  for (int i = 0; i < 3 && !comparison; ++i) skySrgb[i] = float(io::srgbByte(double(kSkyLinear[i]))) / 255.0f;
  // The volume's image is empty outside the ray caster's footprint: there the variant without
  // it. Each pixel is written once.
  auto draw = [&](unsigned variant, const gl::Scissor& rect) {
    gl::PipelineState state;
    state.scissor = rect;
    device_.state().apply(state);
    const bool up = upsample && (variant & kPresentVolume);
    // Outside the ray cast's footprint (or with no volume) the layers are composited here.
    const bool layered = layersDrawn_ > 0 && !(variant & kPresentVolume);
    gl::Program& p = present_.at(variant | (marker ? kPresentMarker : 0u) |
                                 (up ? kPresentUpsample : 0u) | (layered ? kPresentLayers : 0u));
    p.use();
    if (layered) {
      p.set("uLayerCount", layersDrawn_);
      p.set("uLayerScale", glm::vec2(float(width_) / float(layers_.drawnWidth()),
                                     float(height_) / float(layers_.drawnHeight())));
    }
    if (up) p.set("uVolumeSize", glm::vec2(float(rayCaster_.width()), float(rayCaster_.height())));
    if (up) p.set("uFrameSize", glm::vec2(float(width_), float(height_)));
    p.set("uSkySrgb", skySrgb);
    p.set("uSky", comparison ? glm::vec3(0.0f)
                             : glm::vec3(kSkyLinear[0], kSkyLinear[1], kSkyLinear[2]));
    p.set("uGlobeAlpha", float(std::clamp(settings.globeOpacity, 0.0, 1.0)));
    // GL's window y runs bottom to top.
    if (marker) p.set("uMarkerPx", glm::vec2(float(pixel.x), float(height_ - pixel.y)));
    device_.drawFullscreenTriangle();
  };
  // Only the rectangle that can hold more than sky runs the pass; the rest is a clear to the
  // sky's exact code, which the shader also writes for its own sky pixels (no seam). The pass
  // is a fixed cost per pixel that the clear is not: at 320×240 on llvmpipe 0.8 → 0.4 ms for the
  // globe seen whole.
  const gl::Scissor whole{0, 0, width_, height_};
  gl::Scissor content = gl::widen(
      globe::sphereFootprint(camera, geo::kEarthRadiusMeters +
                                         globe.contentTopMeters * settings.exaggeration),
      int(std::ceil(globe.contentPx)), width_, height_);
  if (marker) {
    const double x = pixel.x, y = double(height_) - pixel.y;  // GL's y runs bottom to top
    const double r = kMarkerReachPx;
    content = gl::unite(content, gl::scissorAround(x - r, y - r, x + r, y + r, width_, height_));
  }
  const gl::Scissor footprint = volumeDrawn_ ? rayCaster_.frameFootprint() : gl::Scissor{};
  presentRect_ = gl::unite(content, footprint);
  if (!(presentRect_ == whole)) {
    device_.state().apply({});
    outputFramebuffer_.clearColor(0, glm::vec4(skySrgb, 1.0f));
  }
  if (volumeDrawn_) {
    for (const gl::Scissor& rect : gl::outside(content, footprint)) draw(0u, rect);
    draw(kPresentVolume, footprint);
  } else {
    draw(0u, content);
  }
  device_.state().apply({});
  labelsPlaced_ = 0;
  if (!comparison)
    labelsPlaced_ = labels_->draw(device_, camera, cameraBlock_, gbuffer_.position(),
                                  frameMarks(camera, settings, globe.tiles),
                                  volumeDrawn_ ? &rayCaster_.output() : nullptr);
}

Result<volume::BrickPool*> Renderer::brickPool(const volume::PageLayout& layout,
                                               volume::TextureFormat format, std::size_t slots) {
  const bool same = pool_ && pool_->format() == format && pool_->slots() == slots &&
                    pool_->layout().levels().size() == layout.levels().size() &&
                    pool_->layout().nz() == layout.nz() &&
                    pool_->layout().tableWidth() == layout.tableWidth() &&
                    pool_->layout().tableHeight() == layout.tableHeight();
  if (!same) {
    paged_ = false;
    auto pool = volume::BrickPool::create(layout, format, slots);
    if (!pool) return pool.error();
    pool_ = std::move(pool.value());
  }
  return pool_.get();
}

Result<volume::BrickPool*> Renderer::brickPoolFor(const volume::PageLayout& layout,
                                                  volume::TextureFormat format, std::size_t wanted,
                                                  std::size_t most) {
  wanted = std::max<std::size_t>(std::min(wanted, most), 1);
  const bool same = pool_ && pool_->format() == format &&
                    pool_->layout().levels().size() == layout.levels().size() &&
                    pool_->layout().nz() == layout.nz() &&
                    pool_->layout().tableWidth() == layout.tableWidth() &&
                    pool_->layout().tableHeight() == layout.tableHeight();
  if (!same) return brickPool(layout, format, wanted);
  if (pool_->slots() < wanted) {
    if (auto s = pool_->grow(wanted); !s) return s.error();
    ++generation_;  // other textures bound: drawn again
  }
  return pool_.get();
}

void Renderer::showPages(const volume::PageChoice& current, std::uint32_t step,
                         const volume::PageChoice* next, std::uint32_t nextStep, double fraction) {
  if (!pool_) return;
  ++generation_;
  pool_->show(current, step, next, nextStep, fraction);
  paged_ = true;
  updateSkipping();
}

void Renderer::dropPages(bool release) {
  if (paged_) ++generation_;
  paged_ = false;
  if (release) pool_.reset();
}

const volume::VolumeSampler& Renderer::sampler() const {
  if (paged_) return *pool_;
  return volumeTexture_;
}

void Renderer::updateSkipping() {
  if (!tf_) return;
  if (paged_)
    pool_->updateSkipping(*tf_, skippingIso_);
  else if (volume_)
    volumeTexture_.updateSkipping(*volume_, *tf_, skippingIso_);
}

void Renderer::setVolume(const volume::VolumeSteps& steps, volume::TextureFormat format,
                         bool wrapLongitude) {
  paged_ = false;
  volumeTexture_.upload(steps, format, wrapLongitude);
  volumeShown();
}

bool Renderer::stageVolume(const volume::VolumeSteps& steps, volume::TextureFormat format,
                           bool wrapLongitude) {
  if (!volume_) {
    setVolume(steps, format, wrapLongitude);
    return true;
  }
  if (!volumeTexture_.stage(steps, format, wrapLongitude)) return false;
  volumeShown();
  return true;
}

bool Renderer::pumpVolume() {
  if (!volumeTexture_.pump()) return false;
  volumeShown();
  return true;
}

void Renderer::volumeShown() {
  ++generation_;
  // The same steps at another blend fraction skip the same bricks.
  const volume::VolumeSteps& shown = volumeTexture_.shown();
  const bool sameSteps = volume_ && volume_->current == shown.current && volume_->next == shown.next;
  volume_ = shown;
  if (tf_ && !sameSteps) volumeTexture_.updateSkipping(*volume_, *tf_, skippingIso_);
}

void Renderer::setTerrain(std::shared_ptr<const globe::TerrainModel> model) {
  ++generation_;
  // Lines on the terrain take its heights: rebuild them on next use. First, so that a cell
  // being read on their worker with the old terrain ends before that terrain goes.
  for (auto& [kind, data] : overlays_) data.built.reset();
  tiles_.reset();
  terrainModel_ = model;
  if (model) tiles_ = std::make_unique<globe::TileCache>(std::move(model));
}

bool Renderer::loadLabelFont(const std::string& path) {
  ++generation_;
  if (path == fontPath_ && labels_->hasFont()) return true;  // baked already
  fontPath_ = path;
  auto labels = globe::LabelPass::create(gl::ShaderLibrary(shaders_), path);
  if (!labels) return false;
  labels_ = std::move(labels.value());  // without the font: dots only
  return labels_->hasFont();
}

void Renderer::setMarks(Overlay overlay, std::vector<OverlayMark> marks) {
  ++generation_;
  marks_[overlay] = std::move(marks);
}

std::vector<globe::Mark> Renderer::frameMarks(const geo::Camera& camera,
                                              const FrameSettings& settings, bool tiles) const {
  const globe::TerrainModel* terrain =
      tiles && settings.layers.has(Layer::Terrain) ? terrainModel_.get() : nullptr;
  const double k = settings.exaggeration;
  auto place = [&](double lonDeg, double latDeg, double altitude) {
    const double lon = geo::radians(lonDeg), lat = geo::radians(latDeg);
    const double h = std::isnan(altitude) ? (terrain ? terrain->elevation(lon, lat) : 0.0) : altitude;
    return geo::toCartesian({lon, lat, h}, k);
  };
  std::vector<globe::Mark> out;
  struct Source {
    Overlay overlay;
    std::optional<Layer> layer;
    glm::vec3 color;
  };
  const Source sources[] = {{Overlay::User, std::nullopt, {0.15f, 0.85f, 1.0f}},
                            {Overlay::Track, Layer::Track, {1.0f, 0.45f, 0.1f}},
                            {Overlay::Path, Layer::Path, {0.95f, 0.45f, 0.95f}}};
  for (const Source& src : sources) {
    if (src.layer && !settings.layers.has(*src.layer)) continue;
    auto it = marks_.find(src.overlay);
    if (it == marks_.end()) continue;
    for (const OverlayMark& m : it->second)
      out.push_back({place(m.longitudeDeg, m.latitudeDeg, m.altitudeMeters), m.text, src.color,
                     m.dot, m.priority});
  }
  if (settings.layers.has(Layer::Graticule)) {
    // Meridian labels along the parallel through the view's target, parallel labels along its
    // meridian, each at the nearest 10° crossing so they sit on the lines.
    const geo::Cartographic t = geo::toCartographic(camera.targetMeters(), k);
    const double tLon = geo::degrees(t.longitudeRadians), tLat = geo::degrees(t.latitudeRadians);
    const double alongLat = std::clamp(10.0 * std::round(tLat / 10.0), -80.0, 80.0);
    const double alongLon = 10.0 * std::round(tLon / 10.0);
    const glm::vec3 color(0.75f, 0.8f, 0.85f);
    for (int lon = -170; lon <= 180; lon += 10)
      out.push_back({place(double(lon), alongLat, 0.0), globe::graticuleLabel(lon, true), color,
                     false, -1, true});
    for (int lat = -80; lat <= 80; lat += 10)
      out.push_back({place(alongLon, double(lat), 0.0), globe::graticuleLabel(lat, false), color,
                     false, -1, true});
  }
  return out;
}

void Renderer::setOverlay(Overlay overlay, std::vector<OverlayLevel> levels) {
  ++generation_;
  OverlayData& d = overlays_[overlay];
  d.levels = std::move(levels);
  d.built.reset();
}

void Renderer::buildOverlay(OverlayData& d, const globe::TerrainModel* terrain) {
  d.built.emplace();
  for (const OverlayLevel& level : d.levels) {
    if (!level.cells) {
      d.built->add(level.toleranceMeters,
                   globe::LineSet::build(globe::tessellateLines(level.lines, terrain, 0.5)));
      continue;
    }
    // A streamed level: a cell's lines read when a frame first draws it; a read that fails
    // (a damaged file) draws nothing there and says so once.
    d.built->addStreamed(level.toleranceMeters, [read = level.cells, terrain](int cell) {
      auto lines = read(cell);
      if (!lines) {
        static bool said = false;
        if (!std::exchange(said, true)) spdlog::warn("overlay: {}", lines.error().message);
        return std::vector<globe::LineVertex>{};
      }
      return globe::tessellateLines(lines.value(), terrain, 0.5);
    });
  }
}

Renderer::OverlayReach Renderer::drawOverlays(const geo::Camera& camera,
                                              const FrameSettings& settings, bool tiles) {
  OverlayReach reach;
  struct Entry {
    Overlay overlay;
    std::optional<Layer> layer;  // empty: always (user overlays)
    globe::LineStyle style;
  };
  // Linear colours chosen to read on imagery and on the dark comparison globe alike.
  static const Entry entries[] = {
      {Overlay::Rivers, Layer::Rivers, {{0.20f, 0.50f, 0.95f}, 1.0f, 0.85f}},
      {Overlay::Coastlines, Layer::Coastlines, {{0.85f, 0.78f, 0.45f}, 1.5f, 0.9f}},
      {Overlay::Borders, Layer::Borders, {{0.80f, 0.35f, 0.35f}, 1.25f, 0.85f}},
      {Overlay::Graticule, Layer::Graticule, {{0.40f, 0.46f, 0.52f}, 1.0f, 0.6f}},
      {Overlay::Track, Layer::Track, {{1.0f, 0.30f, 0.04f}, 2.5f, 1.0f}},
      {Overlay::User, std::nullopt, {{0.15f, 0.85f, 1.0f}, 2.0f, 1.0f}},
      {Overlay::Path, Layer::Path, {{0.85f, 0.25f, 0.85f}, 2.0f, 1.0f}},
      {Overlay::Wind, std::nullopt, {{0.95f, 0.95f, 0.95f}, 1.5f, 1.0f}},
  };
  // Heights on tiles deviate from the heightfield by up to the screen-space error; the exact
  // sphere needs only a little.
  const double biasPx = tiles ? settings.terrain.maxScreenErrorPx + 1.5 : 0.75;
  const globe::TerrainModel* terrain =
      tiles && settings.layers.has(Layer::Terrain) ? terrainModel_.get() : nullptr;
  const double k = settings.exaggeration;
  // What hides lines beyond the horizon: the lowest ground drawn.
  const double lowest = terrain ? std::min(terrain->minMeters(), 0.0) : 0.0;
  const globe::ViewCuller culler(camera, geo::kEarthRadiusMeters + k * lowest);
  for (const Entry& e : entries) {
    if (e.layer && !settings.layers.has(*e.layer)) continue;
    auto it = overlays_.find(e.overlay);
    if (it == overlays_.end() || it->second.levels.empty()) continue;
    OverlayData& d = it->second;
    if (d.builtOn != terrain) {
      d.built.reset();
      d.builtOn = terrain;
    }
    if (!d.built) buildOverlay(d, terrain);
    const int drawn = lines_->draw(device_, cameraBlock_, camera, culler, *d.built, k, e.style,
                                   biasPx, &overlayLevels_[e.overlay], settings.waitForTiles);
    overlayCellsPending_ += d.built->pending();
    reach.segments += drawn;
    if (drawn == 0) continue;
    reach.heightMeters = std::max(reach.heightMeters, d.built->maxHeightMeters());
    reach.px = std::max(reach.px, globe::LinePass::reachPx(e.style));
  }
  return reach;
}

void Renderer::setModels(std::vector<globe::PlacedModel> models) {
  ++generation_;
  models3d_ = std::move(models);
}

void Renderer::setImagery(const io::Image& image) {
  ++generation_;
  terrain_->setImagery(image);
}

void Renderer::setImageryRaster(std::shared_ptr<const io::Raster> raster, bool isGlobalImagery) {
  ++generation_;
  if (!raster) {
    terrain_->setImageryTiles(nullptr);
    return;
  }
  // Over a global image of its own, tiles begin where they are finer than it; over another
  // image (or none), at the top: the raster is drawn wherever it has data.
  const int coarsest = isGlobalImagery && terrain_->imageryDegrees() > 0.0
                           ? globe::imageryLevelFor(terrain_->imageryDegrees()) + 1
                           : 0;
  terrain_->setImageryTiles(std::make_shared<globe::ImageryTiles>(std::move(raster), coarsest));
  imageryWarned_ = false;
}

Status Renderer::setField(const data::SurfaceGrid& grid, globe::FieldValues step,
                          globe::FieldValues next) {
  ++generation_;
  return field_.set(grid, std::move(step), std::move(next), device_.limits().maxTextureSize);
}

void Renderer::setFieldColours(const volume::TransferFunction& tf) {
  ++generation_;
  field_.setColours(tf.table(), tf.minValue(), tf.maxValue());
}

void Renderer::clearField() {
  ++generation_;
  field_.clear();
}

void Renderer::setTransferFunction(const volume::TransferFunction& tf, bool wait) {
  ++generation_;
  tf_ = tf;
  rayCaster_.setTransferFunction(tf, wait);
  updateSkipping();
}

VolumeSampleStats Renderer::volumeSampleStats() const {
  VolumeSampleStats s;
  if (!volumeDrawn_) return s;
  const std::vector<float> stats = rayCaster_.statistics().readRgbaFloat();
  double total = 0.0;
  for (std::size_t i = 0; i < stats.size(); i += 4) {
    if (stats[i] > 0.0f) {
      ++s.coveredPixels;
      total += double(stats[i]);
      s.maxSamples = std::max(s.maxSamples, double(stats[i]));
    }
  }
  s.meanSamples = s.coveredPixels > 0 ? total / double(s.coveredPixels) : 0.0;
  return s;
}

bool Renderer::lastFrameFinal() const {
  return terrainStats_.tilesPending == 0 && terrainStats_.imageryTilesPending == 0 &&
         overlayCellsPending_ == 0 && preintegratedDrawn_ && (!paged_ || pagesPending_ == 0);
}

io::Image Renderer::readOutput() const { return outputFramebuffer_.readRgba8(0, width_, height_); }

void Renderer::presentToDefault(int windowWidth, int windowHeight) const {
  outputFramebuffer_.blitToDefault(width_, height_, windowWidth, windowHeight);
}

std::size_t Renderer::gpuBytes() const {
  const std::size_t px = std::size_t(width_) * std::size_t(height_);
  std::size_t bytes = px * std::size_t(kFrameGpuBytesPerPixel);  // the frame's targets
  // Every volume texture held (the pair shown, one being filled, one retired), the skipping
  // table; and the pre-integration table.
  if (volume_) bytes += volumeTexture_.bytes() + std::size_t(256 * 256 * 16);
  if (pool_) bytes += pool_->bytes();
  bytes += field_.bytes();
  if (tiles_) bytes += tiles_->size() * (globe::kTileSegments + 1) * (globe::kTileSegments + 5) *
                       sizeof(globe::TileVertex);
  return bytes;
}

const std::vector<gl::PassTime>& Renderer::passTimes(bool wait) {
  return wait ? timer_.waitLast() : timer_.latest();
}

}  // namespace atmo::scene
