#include "atmoglobe/scene/renderer.hpp"

#include <glm/geometric.hpp>

namespace atmo::scene {

Result<std::unique_ptr<Renderer>> Renderer::create(gl::Device& device,
                                                   const gl::ShaderLibrary& shaders) {
  std::unique_ptr<Renderer> r(new Renderer(device));
  auto sphere = globe::SpherePass::create(shaders);
  if (!sphere) return sphere.error();
  r->sphere_ = std::move(sphere.value());
  auto rayCaster = volume::RayCaster::create(shaders);
  if (!rayCaster) return rayCaster.error();
  r->rayCaster_ = std::move(rayCaster.value());
  auto present = shaders.graphics("scene_fullscreen.vert", "scene_present.frag");
  if (!present) return present.error();
  r->present_ = std::move(present.value());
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

Status Renderer::render(const geo::Camera& camera, const FrameSettings& settings) {
  if (auto s = resize(camera.widthPx(), camera.heightPx()); !s) return s;
  timer_.beginFrame();

  timer_.beginPass("gbuffer");
  gbuffer_.bindAndClear(device_.state());
  const bool comparison = settings.comparisonScene();
  if (settings.layers.has(Layer::Globe) || comparison) {
    globe::SphereStyle style;
    style.graticule = settings.layers.has(Layer::Graticule);
    style.flat = comparison;
    style.flatColorLinear = glm::vec3(kComparisonSphereLinear[0], kComparisonSphereLinear[1],
                                      kComparisonSphereLinear[2]);
    sphere_.draw(device_, camera, style);
  }
  timer_.endPass();

  volumeDrawn_ = settings.layers.has(Layer::Volume) && volume_ && tf_;
  if (volumeDrawn_) {
    volume::VolumePlacement placement = settings.placement;
    placement.exaggeration = settings.exaggeration;
    rayCaster_.setPlacement(placement);
    if (auto s =
            rayCaster_.render(device_, timer_, camera, gbuffer_, volumeTexture_, settings.rayCast);
        !s)
      return s;
  }

  timer_.beginPass("present");
  device_.state().apply({});
  outputFramebuffer_.bind(width_, height_);
  present_.use();
  gbuffer_.color().bind(0);
  gbuffer_.position().bind(1);
  present_.set("uColor", 0);
  present_.set("uPosition", 1);
  present_.set("uSky", comparison ? glm::vec3(0.0f)
                                  : glm::vec3(kSkyLinear[0], kSkyLinear[1], kSkyLinear[2]));
  present_.set("uVolume", 2);
  present_.set("uHasVolume", volumeDrawn_ ? 1 : 0);
  if (volumeDrawn_) rayCaster_.output().bind(2);
  // The marker is drawn where the target projects, if the camera sees that side of the globe.
  const glm::dvec3 target = camera.targetMeters();
  const glm::dvec3 pixel = camera.projectToPixel(target);
  const bool facing = glm::dot(target - camera.positionMeters(), glm::normalize(target)) < 0.0;
  const bool marker = settings.layers.has(Layer::Marker) && facing && pixel.z > 0.0;
  present_.set("uMarker", marker ? 1 : 0);
  // GL's window y runs bottom to top.
  present_.set("uMarkerPx", glm::vec2(float(pixel.x), float(height_ - pixel.y)));
  device_.drawFullscreenTriangle();
  timer_.endPass();

  timer_.endFrame();
  return Ok{};
}

void Renderer::setVolume(const volume::VolumeSteps& steps, volume::TextureFormat format,
                         bool wrapLongitude) {
  volume_ = steps;
  volumeTexture_.upload(*volume_, format, wrapLongitude);
  if (tf_) volumeTexture_.updateSkipping(*volume_, *tf_);
}

void Renderer::setTransferFunction(const volume::TransferFunction& tf) {
  tf_ = tf;
  rayCaster_.setTransferFunction(tf);
  if (volume_) volumeTexture_.updateSkipping(*volume_, tf);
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
    }
  }
  s.meanSamples = s.coveredPixels > 0 ? total / double(s.coveredPixels) : 0.0;
  return s;
}

io::Image Renderer::readOutput() const { return outputFramebuffer_.readRgba8(0, width_, height_); }

void Renderer::presentToDefault() const { outputFramebuffer_.blitToDefault(width_, height_); }

const std::vector<gl::PassTime>& Renderer::passTimes(bool wait) {
  return wait ? timer_.waitLast() : timer_.latest();
}

}  // namespace atmo::scene
