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
#include "atmoglobe/globe/culling.hpp"
#include "atmoglobe/globe/line_cells.hpp"
#include "atmoglobe/globe/vectors.hpp"

namespace atmo::globe {

/** @brief Segments on the GPU, grouped by LineCells so a frame draws only the cells it sees. */
class LineSet {
 public:
  static LineSet build(std::vector<LineVertex> segments);
  bool empty() const { return count_ == 0; }
  int vertexCount() const { return count_; }
  const LineCells& cells() const { return cells_; }

 private:
  friend class LinePass;
  gl::Buffer vertices_;
  gl::VertexArray vao_;
  LineCells cells_;
  int count_ = 0;
};

/** @brief One overlay at several resolutions, finest first, each with its tolerance (how far
 * its lines stray from the true ones); each cell is drawn from the one lineLevelOf picks. */
class LineLevels {
 public:
  /** @brief Adds the next coarser level. */
  void add(double toleranceMeters, LineSet set);
  bool empty() const { return sets_.empty(); }
  std::size_t size() const { return sets_.size(); }
  const LineSet& level(std::size_t i) const { return sets_[i]; }
  const std::vector<double>& tolerances() const { return tolerances_; }
  double maxHeightMeters() const;

 private:
  std::vector<double> tolerances_;
  std::vector<LineSet> sets_;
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
   * @brief Draws into the bound G-buffer, depth-tested against what is there, each cell
   * @p culler keeps from the level that serves it; returns the segments drawn. @p biasPx is how far (in pixels' worth of
   * distance) lines are pulled towards the camera so coarse terrain tiles do not swallow them;
   * use the terrain's screen-space error plus a margin.
   */
  int draw(gl::Device& device, const frame::CameraBlock& cameraBlock, const geo::Camera& camera,
           const ViewCuller& culler, const LineLevels& lines, double exaggeration,
           const LineStyle& style, double biasPx);
  /** @brief How far a line's quad reaches from its centre line, pixels: half its width and
   * the anti-aliasing fringe (overlay_lines.geom). */
  static double reachPx(const LineStyle& style) { return 0.5 * double(style.widthPx) + 1.0; }

 private:
  gl::Program program_;
};

}  // namespace atmo::globe
