#include "atmoglobe/volume/axis_map.hpp"

#include <algorithm>
#include <cassert>

namespace atmo::volume {

AxisMap::AxisMap(std::vector<double> positions, bool wraps)
    : positions_(std::move(positions)), wraps_(wraps) {
  assert(positions_.size() >= 2);
  if (wraps_) positions_.push_back(1.0);  // the wrap cell ends at 1 (index n ≡ 0)
  minCell_ = 1.0;
  for (std::size_t i = 1; i < positions_.size(); ++i)
    minCell_ = std::min(minCell_, positions_[i] - positions_[i - 1]);
}

double AxisMap::cells() const { return double(positions_.size() - 1); }

double AxisMap::index(double x) const {
  if (x <= positions_.front()) return 0.0;
  if (x >= positions_.back()) return cells();
  const auto it = std::upper_bound(positions_.begin(), positions_.end(), x);
  const std::size_t i = std::size_t(it - positions_.begin()) - 1;
  return double(i) + (x - positions_[i]) / (positions_[i + 1] - positions_[i]);
}

double AxisMap::cellSize(double x) const {
  const auto it = std::upper_bound(positions_.begin(), positions_.end(), x);
  std::size_t i = it == positions_.begin() ? 0 : std::size_t(it - positions_.begin()) - 1;
  i = std::min(i, positions_.size() - 2);
  return positions_[i + 1] - positions_[i];
}

}  // namespace atmo::volume
