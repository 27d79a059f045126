#pragma once
/** @file
 * Non-uniform axes (Gaussian latitudes, pressure-derived altitudes): the map from a normalised
 * physical coordinate (0 at the extent's first edge, 1 at its last) to a fractional grid index,
 * and the local cell size. Uniform axes need none of this; the GPU samples the map from a 1D
 * lookup texture, the CPU reference evaluates it exactly.
 */
#include <cstddef>
#include <vector>

namespace atmo::volume {

class AxisMap {
 public:
  AxisMap() = default;
  /**
   * @brief From the normalised position of each grid index, strictly increasing. A wrapping
   * (global longitude) axis has positions in [0, 1) and a cell from the last index back to 1.
   */
  AxisMap(std::vector<double> positions, bool wraps);

  bool empty() const { return positions_.empty(); }
  /** @brief The normalised position of each grid index (a wrapping axis ends with 1). */
  const std::vector<double>& positions() const { return positions_; }
  /** @brief Fractional index of a normalised coordinate (clamped to the axis' ends). */
  double index(double x) const;
  /** @brief Size of the cell holding x, in normalised units. */
  double cellSize(double x) const;
  /** @brief The smallest cell anywhere on the axis. */
  double minCellSize() const { return minCell_; }
  /** @brief Cells along the axis (n − 1, or n when wrapping). */
  double cells() const;
  bool operator==(const AxisMap&) const = default;

 private:
  std::vector<double> positions_;
  bool wraps_ = false;
  double minCell_ = 1.0;
};

}  // namespace atmo::volume
