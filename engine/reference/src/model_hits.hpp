#pragma once
/** @file
 * glTF models as the CPU reference draws them (ReferenceScene::models): every triangle in scene
 * metres, in double, met by an exact two-sided ray–triangle test; coloured by its base colour
 * times its base-colour texture (bilinear on the texture's full-size image, sRGB decoded,
 * repeating), unlit, as the comparison scene draws them (scene::Renderer: models unshaded there
 * as its sphere is flat). OPAQUE and MASK (at or above its cutoff) end the ray; BLEND is a
 * translucent layer at its distance. None of the GPU's code: the placement alone is shared
 * (globe::modelToView), as the volume's is.
 */
#include <cstddef>
#include <vector>

#include <glm/vec2.hpp>
#include <glm/vec3.hpp>
#include <glm/vec4.hpp>

#include "atmoglobe/geo/camera.hpp"
#include "atmoglobe/globe/model.hpp"

namespace atmo::reference {

/** @brief What the models put on a ray: the nearest opaque hit, and the BLEND hits before it. */
struct ModelReach {
  double opaqueT = -1.0;          ///< metres along the ray; < 0: none
  glm::dvec3 opaqueColour{0.0};   ///< linear
  struct Layer {
    double t;
    glm::dvec4 colour;  ///< linear, premultiplied
  };
  std::vector<Layer> blends;  ///< nearer than opaqueT (where there is one), unsorted
};

class ModelTriangles {
 public:
  /** @brief The shown models' triangles where @p camera sees them at exaggeration @p k. */
  ModelTriangles(const std::vector<globe::PlacedModel>& models, const geo::Camera& camera, double k);
  bool empty() const { return triangles_.empty(); }
  /** @brief The models along the ray from @p origin in unit direction @p direction (scene axes). */
  ModelReach trace(const glm::dvec3& origin, const glm::dvec3& direction) const;

 private:
  struct Triangle {
    glm::dvec3 a, e1, e2;   // a corner and the edges to the other two
    glm::dvec2 uv0, uv1, uv2;
    const globe::ModelPrimitive* primitive;
    const io::Image* texture;  // null: none
  };
  struct Box {  // one model's triangles and their bounds, a ray misses most of them at once
    glm::dvec3 lo, hi;
    std::size_t first, count;
  };
  glm::dvec4 colourAt(const Triangle& tri, double u, double v) const;

  std::vector<Triangle> triangles_;
  std::vector<Box> boxes_;
};

}  // namespace atmo::reference
