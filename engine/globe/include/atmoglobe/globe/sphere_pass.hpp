#pragma once
/** @file
 * The plain globe: the Earth sphere ray-traced per pixel (exact silhouette at every range, the
 * same sphere the CPU reference traces), shaded with a procedural colour, written into the
 * G-buffer. The graticule is an overlay (LinePass), drawn on it like on the terrain.
 */
#include "atmoglobe/core/result.hpp"
#include "atmoglobe/geo/camera.hpp"
#include "atmoglobe/gl/context.hpp"
#include "atmoglobe/gl/objects.hpp"
#include "atmoglobe/gl/shader.hpp"

namespace atmo::globe {

/** @brief Settings of the plain-globe pass. */
struct SphereStyle {
  /** @brief One unlit colour (the comparison scene), instead of the shaded globe. */
  bool flat = false;
  glm::vec3 flatColorLinear{0.05f, 0.05f, 0.05f};
  /** @brief Unit direction towards the light, scene axes. */
  glm::dvec3 lightDirection{1.0, 0.0, 0.0};
};

/** @brief Draws the sphere into the bound G-buffer. */
class SpherePass {
 public:
  static Result<SpherePass> create(const gl::ShaderLibrary& shaders);
  /** @brief Draws; the caller has bound and cleared the G-buffer. */
  void draw(gl::Device& device, const geo::Camera& camera, const SphereStyle& style);

 private:
  gl::Program program_;
};

/** @brief Camera uniforms every full-screen ray pass shares (common_camera.glsl). */
void setCameraUniforms(gl::Program& program, const geo::Camera& camera);

}  // namespace atmo::globe
