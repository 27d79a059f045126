#pragma once
/** @file
 * Pass 1's glTF models (globe::Model, model.hpp): each placed model's primitives drawn into the
 * bound G-buffer like the terrain (colour and camera-relative position, depth written), so the
 * volume stops at an opaque model exactly and lines and labels are hidden behind it. Placed in
 * double precision with the eye subtracted before floats. BLEND primitives are translucent:
 * drawn not there but as peel passes of frame::TranslucentLayers, composited with the volume
 * in depth order. Far away a model is drawn from its coarsest level whose cells' diagonal
 * spans under a pixel at its nearest point (Model::levels: the surface moves less than that).
 */
#include <map>
#include <memory>
#include <vector>

#include "atmoglobe/core/result.hpp"
#include "atmoglobe/frame/camera_block.hpp"
#include "atmoglobe/geo/camera.hpp"
#include "atmoglobe/gl/context.hpp"
#include "atmoglobe/gl/objects.hpp"
#include "atmoglobe/gl/shader.hpp"
#include "atmoglobe/globe/model.hpp"

namespace atmo::globe {

class ModelPass {
 public:
  static Result<ModelPass> create(const gl::ShaderLibrary& shaders);
  /** @brief Draws @p models' OPAQUE and MASK primitives into the bound G-buffer at
   * exaggeration k (@p peel < 0), or their BLEND primitives as peel pass @p peel ≥ 0 into the
   * bound layer of frame::TranslucentLayers; returns the triangles drawn. GPU copies are made
   * on first use and kept while the model is. */
  std::size_t draw(gl::Device& device, const geo::Camera& camera,
                   const frame::CameraBlock& cameraBlock, const std::vector<PlacedModel>& models,
                   double exaggeration, const glm::dvec3& lightDirection, bool shade,
                   int peel = -1);
  /** @brief Whether any shown model has a BLEND primitive (drawn in the peel passes). */
  static bool anyTranslucent(const std::vector<PlacedModel>& models);

 private:
  struct GpuPrimitive {
    gl::Buffer vertices, indices;
    gl::VertexArray vao;
    int count = 0;
  };
  struct GpuModel {
    std::weak_ptr<const Model> model;
    std::vector<GpuPrimitive> primitives;
    std::vector<std::vector<GpuPrimitive>> levels;  // Model::levels', in order
    std::vector<gl::Texture> textures;
  };
  static GpuPrimitive uploadPrimitive(const ModelPrimitive& p);
  GpuModel& upload(const std::shared_ptr<const Model>& model);

  gl::Program program_, peel_;  // model.frag, and its PEEL variant
  std::map<const Model*, GpuModel> gpu_;
};

}  // namespace atmo::globe
