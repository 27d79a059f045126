#pragma once
/** @file
 * Vector overlay segments grouped by where they lie, so a frame draws only what its camera can
 * see and takes each part of a line from the resolution that part needs ("model only what a
 * scene needs"). CPU only; globe::LineSet (line_pass.hpp) puts a grouped set on the GPU.
 */
#include <utility>
#include <vector>

#include <glm/vec3.hpp>

#include "atmoglobe/globe/culling.hpp"
#include "atmoglobe/globe/vectors.hpp"

namespace atmo::globe {

/**
 * @brief Segments grouped by the kCellDegrees lon/lat cell their middle lies in, each group
 * with the cap of directions and the heights its segments span.
 */
class LineCells {
 public:
  /** @brief The cells' size: 2.5° (about 280 km) culls a continent's coastline away from a
   * regional view; the world's 10 368 cells (a few thousand hold lines) cost well under a
   * millisecond to test. */
  static constexpr double kCellDegrees = 2.5;
  static constexpr int kCellsAcross = 144, kCellsUp = 72;
  struct Cell {
    int index = 0;
    int first = 0, count = 0;  ///< vertices of the reordered segments
    glm::dvec3 direction{0.0};
    double angularRadius = 0.0;
    double minHeight = 0.0, maxHeight = 0.0;  ///< metres above the sphere, before k
  };
  /** @brief Groups @p segments (GL_LINES pairs), reordering them cell by cell (each cell's
   * segments keep their order). */
  static LineCells group(std::vector<LineVertex>& segments);
  /** @brief The cell a segment belongs to: the one its middle lies in. */
  static int cellOf(const glm::vec3& a, const glm::vec3& b);
  const std::vector<Cell>& cells() const { return cells_; }
  /** @brief The highest vertex, metres above the sphere (0 when none is higher). */
  double maxHeightMeters() const { return maxHeight_; }
  /** @brief Whether @p culler keeps cell @p c at exaggeration k (conservative). */
  static bool visible(const Cell& c, const ViewCuller& culler, double k);
  /**
   * @brief The vertex ranges (first, count) of the cells @p keep accepts (by cell index) and
   * @p culler keeps at exaggeration k, neighbours merged into one range.
   */
  template <class Keep>
  std::vector<std::pair<int, int>> visibleRanges(const ViewCuller& culler, double k,
                                                 Keep&& keep) const {
    std::vector<std::pair<int, int>> ranges;
    for (const Cell& c : cells_) {
      if (!keep(c.index) || !visible(c, culler, k)) continue;
      if (!ranges.empty() && ranges.back().first + ranges.back().second == c.first)
        ranges.back().second += c.count;
      else
        ranges.emplace_back(c.first, c.count);
    }
    return ranges;
  }

 private:
  std::vector<Cell> cells_;  // by index
  double maxHeight_ = 0.0;
};

/** @brief The screen error a line's resolution may have where it is drawn. */
inline constexpr double kLineErrorPx = 1.0;

/**
 * @brief Which of an overlay's resolutions (tolerances in metres, finest first) draws cell
 * @p cell for a camera at @p cameraMeters with @p pixelsPerRadian: the coarsest whose tolerance,
 * seen from the cell's nearest point, is at most kLineErrorPx (the finest when none is). The
 * choice depends on the cell alone, so every cell is drawn from exactly one resolution.
 */
std::size_t lineLevelOf(const std::vector<double>& tolerances, int cell,
                        const glm::dvec3& cameraMeters, double pixelsPerRadian);

}  // namespace atmo::globe
