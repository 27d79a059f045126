#include "atmoglobe/globe/model_pass.hpp"

#include "atmoglobe/core/shader_interface.hpp"

#include <algorithm>
#include <cmath>
#include <cstddef>

#include <glm/mat3x3.hpp>
#include <glm/matrix.hpp>

namespace atmo::globe {

Result<ModelPass> ModelPass::create(const gl::ShaderLibrary& shaders) {
  auto program = shaders.graphics("model.vert", "model.frag");
  if (!program) return program.error();
  auto peel = shaders.graphics("model.vert", "model.frag", {"PEEL"});
  if (!peel) return peel.error();
  ModelPass pass;
  pass.program_ = std::move(program.value());
  pass.peel_ = std::move(peel.value());
  return pass;
}

ModelPass::GpuModel& ModelPass::upload(const std::shared_ptr<const Model>& model) {
  for (auto it = gpu_.begin(); it != gpu_.end();)
    it = it->second.model.expired() ? gpu_.erase(it) : std::next(it);
  auto [it, added] = gpu_.try_emplace(model.get());
  GpuModel& g = it->second;
  if (!added && g.model.lock() == model) return g;
  g = {};
  g.model = model;
  for (const io::Image& t : model->textures) {
    const int levels = 1 + int(std::floor(std::log2(double(std::max(t.width, t.height)))));
    gl::Texture tex = gl::Texture::create2D(gl::Format::SRGB8_ALPHA8, t.width, t.height, levels);
    tex.uploadRgba8(t.rgba);
    tex.generateMipmaps();
    tex.setFilter(gl::Filter::LinearMipmapLinear, gl::Filter::Linear);
    tex.setWrap(gl::Wrap::Repeat);
    g.textures.push_back(std::move(tex));
  }
  for (const ModelPrimitive& p : model->primitives) g.primitives.push_back(uploadPrimitive(p));
  for (const ModelLevel& level : model->levels) {
    g.levels.emplace_back();
    for (const ModelPrimitive& p : level.primitives) g.levels.back().push_back(uploadPrimitive(p));
  }
  return g;
}

ModelPass::GpuPrimitive ModelPass::uploadPrimitive(const ModelPrimitive& p) {
  GpuPrimitive gp;
  gp.vertices = gl::Buffer::create(p.vertices.size() * sizeof(ModelVertex), p.vertices.data());
  gp.indices = gl::Buffer::create(std::max<std::size_t>(p.indices.size(), 1) * sizeof(std::uint32_t),
                                  p.indices.data());
  gp.vao = gl::VertexArray::create();
  gp.vao.setVertexBuffer(0, gp.vertices, sizeof(ModelVertex));
  gp.vao.setFloatAttribute(0, 0, 3, offsetof(ModelVertex, position));
  gp.vao.setFloatAttribute(1, 0, 3, offsetof(ModelVertex, normal));
  gp.vao.setFloatAttribute(2, 0, 2, offsetof(ModelVertex, uv));
  gp.vao.setIndexBuffer(gp.indices);
  gp.count = int(p.indices.size());
  return gp;
}

namespace {

// The coarsest of @p model's levels (-1: the model itself) whose cells' diagonal spans under a
// pixel at the model's nearest point, @p m placing it, seen by @p camera.
int levelFor(const Model& model, const glm::dmat4& m, const geo::Camera& camera) {
  if (model.levels.empty()) return -1;
  const glm::dvec3 centre = glm::dvec3(m * glm::dvec4(0.5 * (model.boundsMin + model.boundsMax), 1.0));
  const double scale = std::max({glm::length(glm::dvec3(m[0])), glm::length(glm::dvec3(m[1])),
                                 glm::length(glm::dvec3(m[2]))});
  const double radius = 0.5 * glm::length(model.boundsMax - model.boundsMin) * scale;
  const double nearest = glm::length(centre - camera.positionMeters()) - radius;
  if (!(nearest > 0.0)) return -1;
  const double pixelsPerMeter =
      0.5 * double(camera.heightPx()) / std::tan(0.5 * camera.verticalFovRadians()) / nearest;
  int chosen = -1;
  for (std::size_t l = 0; l < model.levels.size(); ++l)
    if (model.levels[l].cellMeters * std::sqrt(3.0) * scale * pixelsPerMeter < 1.0) chosen = int(l);
  return chosen;
}

}  // namespace

std::size_t ModelPass::draw(gl::Device& device, const geo::Camera& camera,
                            const frame::CameraBlock& cameraBlock,
                            const std::vector<PlacedModel>& models, double exaggeration,
                            const glm::dvec3& lightDirection, bool shade, int peel) {
  std::size_t triangles = 0;
  if (models.empty()) return 0;
  device.state().apply({gl::DepthTest::Greater, true, gl::Blend::Off, gl::Cull::Off});
  gl::Program& program = peel >= 0 ? peel_ : program_;
  program.use();
  cameraBlock.bind();
  program.set("uLightDir", glm::vec3(lightDirection));
  program.set("uShade", shade ? 1 : 0);
  if (peel >= 0) program.set("uPeelLayer", peel);
  for (const PlacedModel& pm : models) {
    if (!pm.visible || !pm.model) continue;
    GpuModel& g = upload(pm.model);
    const glm::dmat4 m = modelToView(pm, camera, exaggeration);
    const glm::dmat3 linear(m);
    program.set("uLinear", glm::mat3(linear));
    program.set("uNormal", glm::mat3(glm::transpose(glm::inverse(linear))));
    program.set("uOriginRel", glm::vec3(glm::dvec3(m[3]) - camera.positionMeters()));
    const int level = levelFor(*pm.model, m, camera);
    const auto& gpu = level < 0 ? g.primitives : g.levels[std::size_t(level)];
    const auto& prims = level < 0 ? pm.model->primitives : pm.model->levels[std::size_t(level)].primitives;
    for (std::size_t i = 0; i < gpu.size(); ++i) {
      const ModelPrimitive& p = prims[i];
      if ((p.alpha == AlphaMode::Blend) != (peel >= 0)) continue;  // the other pass's
      const bool textured = p.texture >= 0 && std::size_t(p.texture) < g.textures.size();
      program.set("uHasTexture", textured ? 1 : 0);
      if (textured) g.textures[std::size_t(p.texture)].bind(ATMO_MODEL_BASE_COLOR);
      program.set("uBaseFactor", p.baseColor);
      program.set("uMask", p.alpha == AlphaMode::Mask ? 1 : 0);
      program.set("uCutoff", p.alphaCutoff);
      if (gpu[i].count == 0) continue;
      device.state().apply({gl::DepthTest::Greater, true, gl::Blend::Off,
                            p.doubleSided ? gl::Cull::Off : gl::Cull::Back});
      gpu[i].vao.drawIndexed(gl::Primitive::Triangles, gpu[i].count);
      triangles += std::size_t(gpu[i].count / 3);
    }
  }
  return triangles;
}

bool ModelPass::anyTranslucent(const std::vector<PlacedModel>& models) {
  for (const PlacedModel& pm : models)
    if (pm.visible && pm.model)
      for (const ModelPrimitive& p : pm.model->primitives)
        if (p.alpha == AlphaMode::Blend) return true;
  return false;
}

}  // namespace atmo::globe
