#pragma once
/** @file
 * Pass 1's vector overlays: anti-aliased screen-space lines drawn on the terrain (or at their
 * altitude) into the G-buffer, so the volume covers them in proportion to its opacity and
 * stops at them where they stand in front of it.
 */
#include "atmoglobe/core/result.hpp"
#include "atmoglobe/geo/camera.hpp"
#include "atmoglobe/gl/context.hpp"
#include "atmoglobe/gl/objects.hpp"
#include "atmoglobe/gl/shader.hpp"
#include "atmoglobe/globe/vectors.hpp"

namespace atmo::globe {

/** @brief Segments on the GPU. */
class LineSet {
 public:
  static LineSet build(const std::vector<LineVertex>& segments);
  bool empty() const { return count_ == 0; }
  int vertexCount() const { return count_; }

 private:
  friend class LinePass;
  gl::Buffer vertices_;
  gl::VertexArray vao_;
  int count_ = 0;
};

/** @brief How one set of lines looks. */
struct LineStyle {
  glm::vec3 colorLinear{1.0f};
  float widthPx = 1.5f;
  float opacity = 1.0f;
};

class LinePass {
 public:
  static Result<LinePass> create(const gl::ShaderLibrary& shaders);
  /**
   * @brief Draws into the bound G-buffer, depth-tested against what is there. @p biasPx is how
   * far (in pixels' worth of distance) lines are pulled towards the camera so coarse terrain
   * tiles do not swallow them; use the terrain's screen-space error plus a margin.
   */
  void draw(gl::Device& device, const geo::Camera& camera, const LineSet& lines,
            double exaggeration, const LineStyle& style, double biasPx);

 private:
  gl::Program program_;
};

}  // namespace atmo::globe
