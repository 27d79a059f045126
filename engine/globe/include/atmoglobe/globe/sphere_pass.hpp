#pragma once
/** @file
 * The plain globe: the Earth sphere ray-traced per pixel (exact silhouette at every range, the
 * same sphere the CPU reference traces), shaded with a procedural colour, written into the
 * G-buffer. The graticule is an overlay (LinePass), drawn on it like on the terrain.
 */
#include "atmoglobe/core/result.hpp"
#include "atmoglobe/frame/camera_block.hpp"
#include "atmoglobe/geo/camera.hpp"
#include "atmoglobe/gl/context.hpp"
#include "atmoglobe/gl/objects.hpp"
#include "atmoglobe/gl/shader.hpp"
#include "atmoglobe/globe/field_layer.hpp"

namespace atmo::globe {

/** @brief Settings of the plain-globe pass. */
struct SphereStyle {
  /** @brief One unlit colour (the comparison scene), instead of the shaded globe. */
  bool flat = false;
  glm::vec3 flatColorLinear{0.05f, 0.05f, 0.05f};
  /** @brief Unit direction towards the light, scene axes. */
  glm::dvec3 lightDirection{1.0, 0.0, 0.0};
  /**
   * @brief Writes the exact depth for the passes that test against it (overlays). Off when
   * nothing does: the ray caster reads the position target, and a shader-written depth costs
   * (on llvmpipe) half the pass.
   */
  bool writeDepth = true;
  /** @brief A 2D field over the sphere (null: none; never on the flat sphere). */
  const FieldLayer* field = nullptr;
  FieldStyle fieldStyle;
};

/** @brief Draws the sphere into the bound G-buffer. */
class SpherePass {
 public:
  static Result<SpherePass> create(const gl::ShaderLibrary& shaders);
  /** @brief Draws; the caller has bound and cleared the G-buffer. */
  void draw(gl::Device& device, const geo::Camera& camera, const frame::CameraBlock& cameraBlock,
            const SphereStyle& style);

 private:
  gl::Program program_;       // writes gl_FragDepth
  gl::Program programNoDepth_;
};

/**
 * @brief The pixel rectangle (GL window coordinates) the sphere of @p radiusMeters about the
 * Earth's centre can cover in @p camera's image: the exact bounds of its perspective projection
 * (tangent planes through the camera's up and right axes), one pixel wider for rounding. The
 * whole image when the camera is inside the sphere or a tangent point lies behind it.
 */
gl::Scissor sphereFootprint(const geo::Camera& camera, double radiusMeters);

}  // namespace atmo::globe
