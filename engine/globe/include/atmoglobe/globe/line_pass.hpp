#pragma once
/** @file
 * Pass 1's vector overlays: anti-aliased screen-space lines drawn on the terrain (or at their
 * altitude) into the G-buffer, so the volume covers them in proportion to its opacity and
 * stops at them where they stand in front of it.
 */
#include "atmoglobe/core/result.hpp"
#include "atmoglobe/frame/camera_block.hpp"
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
  /** @brief The highest vertex, metres above the sphere (0 when empty). */
  double maxHeightMeters() const { return maxHeight_; }

 private:
  friend class LinePass;
  gl::Buffer vertices_;
  gl::VertexArray vao_;
  int count_ = 0;
  double maxHeight_ = 0.0;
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
  void draw(gl::Device& device, const frame::CameraBlock& cameraBlock, const LineSet& lines,
            double exaggeration, const LineStyle& style, double biasPx);
  /** @brief How far a line's quad reaches from its centre line, pixels: half its width and
   * the anti-aliasing fringe (overlay_lines.geom). */
  static double reachPx(const LineStyle& style) { return 0.5 * double(style.widthPx) + 1.0; }

 private:
  gl::Program program_;
};

}  // namespace atmo::globe
