#include "atmoglobe/volume/ray_caster.hpp"

#include <fmt/format.h>
#include <algorithm>
#include <cmath>
#include <glm/geometric.hpp>
#include <glm/mat3x3.hpp>

#include "atmoglobe/globe/sphere_pass.hpp"

namespace atmo::volume {

namespace {
// Lookup texels per non-uniform axis: the piecewise-linear index map is exact at each texel
// and off by at most 1/4096 of a kink's slope change in between.
constexpr int kLookupSize = 4096;
}  // namespace

const char* toString(Method method) { return method == Method::Paper ? "paper" : "adaptive"; }

Result<Method> parseMethod(const std::string& text) {
  if (text == "paper") return Method::Paper;
  if (text == "adaptive") return Method::Adaptive;
  return makeError(fmt::format("--method '{}': expected paper or adaptive", text));
}

bool cameraInside(const geo::Camera& camera, const VolumePlacement& p) {
  const geo::Cartographic c = geo::toCartographic(camera.positionMeters(), p.exaggeration);
  return c.heightMeters >= p.bottomMeters && c.heightMeters <= p.topMeters &&
         p.extent.contains(c.longitudeRadians, c.latitudeRadians);
}

Result<RayCaster> RayCaster::create(const gl::ShaderLibrary& shaders) {
  RayCaster r;
  auto bounds = shaders.graphics("volume_bounds.vert", "volume_bounds.frag");
  if (!bounds) return bounds.error();
  auto raycast = shaders.graphics("scene_fullscreen.vert", "volume_raycast.frag");
  if (!raycast) return raycast.error();
  auto cartesian = shaders.graphics("scene_fullscreen.vert", "volume_cartesian.frag");
  if (!cartesian) return cartesian.error();
  r.cartesian_ = std::move(cartesian.value());
  r.bounds_ = std::move(bounds.value());
  r.raycast_ = std::move(raycast.value());
  r.transfer_ = gl::Texture::create1D(gl::Format::RGBA32F, TransferFunction::kEntries);
  return r;
}

void RayCaster::setPlacement(const VolumePlacement& p) {
  const bool same =
      hasPlacement_ && p.exaggeration == placement_.exaggeration &&
      p.bottomMeters == placement_.bottomMeters && p.topMeters == placement_.topMeters &&
      p.extent.westRadians() == placement_.extent.westRadians() &&
      p.extent.widthRadians() == placement_.extent.widthRadians() &&
      p.extent.southRadians() == placement_.extent.southRadians() &&
      p.extent.northRadians() == placement_.extent.northRadians() && p.nx == placement_.nx &&
      p.ny == placement_.ny && p.nz == placement_.nz && p.axes[0] == placement_.axes[0] &&
      p.axes[1] == placement_.axes[1] && p.axes[2] == placement_.axes[2];
  if (same) return;
  placement_ = p;
  hasPlacement_ = true;
  mesh_ = BoundingMesh::build(p);
  vertices_ =
      gl::Buffer::create(mesh_.positions.size() * sizeof(glm::vec3), mesh_.positions.data());
  indices_ = gl::Buffer::create(mesh_.indices.size() * sizeof(std::uint32_t), mesh_.indices.data());
  vao_ = gl::VertexArray::create();
  vao_.setVertexBuffer(0, vertices_, sizeof(glm::vec3));
  vao_.setFloatAttribute(0, 0, 3, 0);
  vao_.setIndexBuffer(indices_);
  for (int a = 0; a < 3; ++a) {
    axisLookup_[a] = gl::Texture::create1D(gl::Format::RG32F, p.axes[a].empty() ? 2 : kLookupSize);
    if (p.axes[a].empty()) {
      axisLookup_[a].uploadFloat(std::vector<float>{0.0f, 0.0f, 1.0f, 0.0f}, 2);
      continue;
    }
    std::vector<float> texels(2 * kLookupSize);
    for (int i = 0; i < kLookupSize; ++i) {
      const double x = double(i) / double(kLookupSize - 1);
      texels[std::size_t(2 * i)] = float(p.axes[a].index(x) / p.axes[a].cells());
      texels[std::size_t(2 * i + 1)] = float(p.axes[a].cellSize(x));
    }
    axisLookup_[a].uploadFloat(texels, 2);
  }
}

void RayCaster::setTransferFunction(const TransferFunction& tf) {
  tf_ = tf;
  std::vector<float> texels;
  texels.reserve(TransferFunction::kEntries * 4);
  for (const auto& e : tf.table()) texels.insert(texels.end(), {e.x, e.y, e.z, e.w});
  transfer_.uploadFloat(texels, 4);
}

Status RayCaster::resize(int width, int height) {
  if (width == width_ && height == height_) return Ok{};
  entry_ = gl::Texture::create2D(gl::Format::RGBA32F, width, height);
  exit_ = gl::Texture::create2D(gl::Format::RGBA32F, width, height);
  depth_ = gl::Texture::create2D(gl::Format::Depth32F, width, height);
  color_ = gl::Texture::create2D(gl::Format::RGBA16F, width, height);
  stats_ = gl::Texture::create2D(gl::Format::RGBA32F, width, height);
  for (gl::Texture* t : {&entry_, &exit_, &depth_, &color_, &stats_})
    t->setFilter(gl::Filter::Nearest, gl::Filter::Nearest);
  entryFb_ = gl::Framebuffer::create();
  entryFb_.attachColor(0, entry_);
  entryFb_.attachDepth(depth_);
  exitFb_ = gl::Framebuffer::create();
  exitFb_.attachColor(0, exit_);
  exitFb_.attachDepth(depth_);
  marchFb_ = gl::Framebuffer::create();
  marchFb_.attachColor(0, color_);
  marchFb_.attachColor(1, stats_);
  for (auto* fb : {&entryFb_, &exitFb_})
    if (auto s = fb->finalize(1); !s) return makeError("entry/exit target: " + s.error().message);
  if (auto s = marchFb_.finalize(2); !s) return makeError("ray-cast target: " + s.error().message);
  width_ = width;
  height_ = height;
  return Ok{};
}

Status RayCaster::render(gl::Device& device, gl::PassTimer& timer, const geo::Camera& camera,
                         const globe::GBuffer& gbuffer, const VolumeTexture& texture,
                         const RayCastSettings& settings) {
  if (!hasPlacement_ || texture.empty()) return makeError("ray caster: no volume to draw");
  if (auto s = resize(camera.widthPx(), camera.heightPx()); !s) return s;
  const VolumePlacement& p = placement_;
  const glm::vec3 originRel(mesh_.originMeters - camera.positionMeters());
  const int indexCount = int(mesh_.indices.size());

  timer.beginPass("entry_exit");
  bounds_.use();
  bounds_.set("uOriginRel", originRel);
  bounds_.set("uViewProjection", camera.viewProjectionRelative());
  // Entries: nearest front faces (reversed-Z: greater is nearer).
  device.state().apply({gl::DepthTest::Off, true, gl::Blend::Off, gl::Cull::Off});
  entryFb_.bind(width_, height_);
  entryFb_.clearColor(0, glm::vec4(0.0f));
  entryFb_.clearDepth(0.0f);
  device.state().apply({gl::DepthTest::Greater, true, gl::Blend::Off, gl::Cull::Back});
  vao_.drawIndexed(gl::Primitive::Triangles, indexCount);
  // Exits: farthest back faces.
  device.state().apply({gl::DepthTest::Off, true, gl::Blend::Off, gl::Cull::Off});
  exitFb_.bind(width_, height_);
  exitFb_.clearColor(0, glm::vec4(0.0f));
  exitFb_.clearDepth(1.0f);
  device.state().apply({gl::DepthTest::Less, true, gl::Blend::Off, gl::Cull::Front});
  vao_.drawIndexed(gl::Primitive::Triangles, indexCount);
  timer.endPass();

  timer.beginPass("raycast");
  device.state().apply({});
  marchFb_.bind(width_, height_);
  gl::Program& r = raycast_;
  r.use();
  globe::setCameraUniforms(r, camera);
  // The local frame at the mesh origin: rows east, north, up (scene → local).
  const geo::Cartographic oc = geo::toCartographic(mesh_.originMeters, p.exaggeration);
  const geo::LocalFrame f = geo::localFrame(oc.longitudeRadians, oc.latitudeRadians);
  glm::dmat3 toLocal(1.0);
  for (int i = 0; i < 3; ++i) {
    toLocal[i][0] = f.east[i];
    toLocal[i][1] = f.north[i];
    toLocal[i][2] = f.up[i];
  }
  const double r0 = glm::length(mesh_.originMeters);
  r.set("uOriginRel", originRel);
  r.set("uToLocal", glm::mat3(toLocal));
  r.set("uOriginRadius", float(r0));
  r.set("uOriginC", float((r0 - geo::kEarthRadiusMeters) * (r0 + geo::kEarthRadiusMeters)));
  r.set("uRadius", float(geo::kEarthRadiusMeters));
  r.set("uK", float(p.exaggeration));
  r.set("uWest", float(p.extent.westRadians()));
  r.set("uWidth", float(p.extent.widthRadians()));
  r.set("uSouth", float(p.extent.southRadians()));
  r.set("uHeight", float(p.extent.heightRadians()));
  r.set("uBottom", float(p.bottomMeters));
  r.set("uTop", float(p.topMeters));
  const bool wrap = p.extent.isGlobal();
  r.set("uGlobal", wrap ? 1 : 0);
  const glm::vec3 cells(float(wrap ? p.nx : p.nx - 1), float(p.ny - 1), float(p.nz - 1));
  r.set("uCells", cells);
  glm::vec3 minCell = 1.0f / cells;
  glm::ivec3 nonUniform(0);
  for (int a = 0; a < 3; ++a) {
    if (!p.axes[a].empty()) {
      nonUniform[a] = 1;
      minCell[a] = float(p.axes[a].minCellSize());
    }
    axisLookup_[a].bind(7u + unsigned(a));
  }
  r.set("uNonUniform", nonUniform);
  r.set("uMinCell", minCell);
  r.set("uLookupSize", float(kLookupSize));
  r.set("uTexSize", glm::vec3(float(p.nx), float(p.ny), float(p.nz)));
  r.set("uBrickCount", glm::vec3(float(texture.bricks().width()), float(texture.bricks().height()),
                                 float(texture.bricks().depth())));
  r.set("uInside", cameraInside(camera, p) ? 1 : 0);
  r.set("uMethod", settings.method == Method::Paper ? 0 : 1);
  r.set("uSamples", settings.samples);
  r.set("uStepVoxels", float(settings.stepVoxels));
  r.set("uSkipping", settings.emptySpaceSkipping ? 1 : 0);
  r.set("uEarlyStop", settings.earlyTermination ? 1 : 0);
  r.set("uTfMin", float(tf_.minValue()));
  r.set("uTfMax", float(tf_.maxValue()));
  r.set("uNormalized", texture.format() == TextureFormat::R8 ? 1 : 0);
  r.set("uNormMin", float(texture.normalizedMin()));
  r.set("uNormRange", float(texture.normalizedMax() - texture.normalizedMin()));
  entry_.bind(0);
  exit_.bind(1);
  gbuffer.position().bind(2);
  texture.values().bind(3);
  texture.bricks().bind(4);
  transfer_.bind(5);
  texture.nextValues().bind(6);
  r.set("uTimeFraction", float(texture.fraction()));
  r.set("uSurfaceAlpha", float(std::clamp(settings.surfaceAlpha, 0.0, 1.0)));
  gbuffer.color().bind(10);
  device.drawFullscreenTriangle();
  timer.endPass();
  return Ok{};
}

Status RayCaster::renderCartesian(gl::Device& device, gl::PassTimer& timer,
                                  const geo::Camera& camera, const globe::GBuffer& gbuffer,
                                  const VolumeTexture& texture, const CartesianBox& box,
                                  const RayCastSettings& settings) {
  if (texture.empty()) return makeError("ray caster: no Cartesian volume to draw");
  if (auto s = resize(camera.widthPx(), camera.heightPx()); !s) return s;
  timer.beginPass("raycast");
  device.state().apply({});
  marchFb_.bind(width_, height_);
  gl::Program& r = cartesian_;
  r.use();
  globe::setCameraUniforms(r, camera);
  r.set("uBoxCornerRel", glm::vec3(box.cornerMeters - camera.positionMeters()));
  r.set("uSceneToBox", glm::mat3(glm::transpose(box.axes)));
  r.set("uBoxSize", glm::vec3(box.sizeMeters));
  r.set("uVoxel", glm::vec3(box.voxelMeters));
  r.set("uStepVoxels", float(settings.stepVoxels));
  r.set("uEarlyStop", settings.earlyTermination ? 1 : 0);
  r.set("uTfMin", float(tf_.minValue()));
  r.set("uTfMax", float(tf_.maxValue()));
  gbuffer.position().bind(2);
  texture.values().bind(3);
  transfer_.bind(5);
  device.drawFullscreenTriangle();
  timer.endPass();
  return Ok{};
}

}  // namespace atmo::volume
