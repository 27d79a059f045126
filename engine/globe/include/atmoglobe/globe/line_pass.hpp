#pragma once
/** @file
 * Pass 1's vector overlays: anti-aliased screen-space lines drawn on the terrain (or at their
 * altitude) into the G-buffer, so the volume covers them in proportion to its opacity and
 * stops at them where they stand in front of it.
 */
#include <cstdint>
#include <functional>
#include <map>
#include <memory>
#include <set>
#include <utility>
#include <vector>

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

/** @brief The segments (GL_LINES pairs, as tessellateLines gives them) of one LineCells cell
 * of a streamed level: those whose middle lies in the cell. */
using CellSegments = std::function<std::vector<LineVertex>(int cell)>;

/** @brief One overlay at several resolutions, finest first, each with its tolerance (how far
 * its lines stray from the true ones); each cell is drawn from the one lineLevelOf picks. The
 * finest may be streamed: read cell by cell on a worker thread when a frame first asks for that
 * cell from it (a close view; GSHHG's read and the tessellation: 1.6 ms a cell on average, 11 ms at
 * most, over the US east coast's full resolution on this project's machine), built
 * on the GPU by the frame that finds it read, kept for the kStreamedCells cells drawn last.
 * Until then the cell is drawn from the finest built level, so a moving view never waits. */
class LineLevels {
 public:
  LineLevels();
  ~LineLevels();
  LineLevels(const LineLevels&) = delete;
  LineLevels& operator=(const LineLevels&) = delete;
  /** @brief The streamed cells kept on the GPU (a few thousand segments each at most). */
  static constexpr std::size_t kStreamedCells = 256;
  /** @brief Adds the next coarser level. */
  void add(double toleranceMeters, LineSet set);
  /** @brief Adds the next coarser level, streamed; streamed levels come before built ones. */
  void addStreamed(double toleranceMeters, CellSegments read);
  bool empty() const { return sets_.empty(); }
  std::size_t size() const { return sets_.size(); }
  bool streamed(std::size_t i) const { return bool(read_[i]); }
  const LineSet& level(std::size_t i) const { return sets_[i]; }
  /**
   * @brief Streamed level @p i's set of @p cell: built when read, null while it is being read
   * (asked for now if it was not); with @p wait, read first.
   */
  const LineSet* cell(std::size_t i, int cell, bool wait) const;
  /** @brief Forgets the reads asked for and not begun: what the view no longer wants is never
   * read (each frame asks again for the cells it draws). */
  void beginFrame() const;
  /** @brief Cells asked for and not yet built. */
  std::size_t pending() const;
  /** @brief The cells a streamed level may draw: those of the finest built level (a cell with
   * no line there, an islet far from any coast the intermediate resolution has, is not). */
  const LineSet* candidates() const;
  const std::vector<double>& tolerances() const { return tolerances_; }
  double maxHeightMeters() const;

 private:
  std::vector<double> tolerances_;
  std::vector<LineSet> sets_;  // empty for a streamed level
  std::vector<CellSegments> read_;
  struct Cached {
    LineSet set;
    std::uint64_t used = 0;
  };
  mutable std::map<std::pair<std::size_t, int>, Cached> cells_;
  mutable std::uint64_t clock_ = 0;
  struct Worker;  // the reading thread, its queue and what it has read
  std::unique_ptr<Worker> worker_;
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
           const LineStyle& style, double biasPx, std::vector<int>* perLevel = nullptr,
           bool waitForCells = true);
  /** @brief How far a line's quad reaches from its centre line, pixels: half its width and
   * the anti-aliasing fringe (overlay_lines.geom). */
  static double reachPx(const LineStyle& style) { return 0.5 * double(style.widthPx) + 1.0; }

 private:
  // A streamed level's cells that this view draws from it, each read on first use; those
  // still being read go into @p deferred (drawn from the finest built level instead).
  int drawStreamed(const LineLevels& lines, std::size_t level, const ViewCuller& culler,
                   double exaggeration, const glm::dvec3& eye, double pixelsPerRadian, bool wait,
                   std::set<int>& deferred);
  gl::Program program_;
};

}  // namespace atmo::globe
