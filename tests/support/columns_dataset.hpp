#pragma once
// The column-level test datasets' common part (tests/support/ridge_dataset.hpp,
// global_columns.hpp): every column's node heights from its ground and a level function, kept
// beside the values and served with them (data::Field::heights), a slab of levels at a time.
#include <algorithm>
#include <cstddef>
#include <memory>
#include <string>
#include <vector>

#include "field_dataset.hpp"

namespace atmo::test {

class ColumnsDataset : public FieldDataset {
 public:
  // Levels first … first + count − 1 (readStep's too), each node's height beside its value
  // where the levels are the columns' own.
  Result<data::Field> readLevels(const std::string& v, std::size_t step, std::size_t first,
                                 std::size_t count) const override {
    auto f = FieldDataset::readLevels(v, step, first, count);
    if (!f || !columnLevels_) return f;
    const std::size_t plane = f->nx * f->ny;
    f->heights = first == 0 && count * plane == heights_->size()
                     ? heights_
                     : std::make_shared<const std::vector<float>>(
                           heights_->begin() + std::ptrdiff_t(first * plane),
                           heights_->begin() + std::ptrdiff_t((first + count) * plane));
    return f;
  }

 protected:
  // The levels' mean height over the columns, the lowest bottom and the highest top.
  struct ColumnSpan {
    std::vector<double> mean;
    double lowest = 1e30, highest = -1e30;
  };
  // Fills heights_ and groundMeters_ for nx × ny columns of nz levels: ground(i, j) and
  // level(g, k), the height of level k over ground g, in metres.
  template <class Ground, class Level>
  ColumnSpan buildColumns(std::size_t nx, std::size_t ny, std::size_t nz, Ground ground, Level level) {
    const std::size_t plane = nx * ny;
    heights_ = std::make_shared<std::vector<float>>(plane * nz);
    ColumnSpan span;
    span.mean.assign(nz, 0.0);
    for (std::size_t j = 0; j < ny; ++j)
      for (std::size_t i = 0; i < nx; ++i) {
        const double g = ground(i, j);
        groundMeters_.push_back(float(g));
        for (std::size_t k = 0; k < nz; ++k) {
          const double z = level(g, k);
          (*heights_)[i + nx * j + plane * k] = float(z);
          span.mean[k] += z / double(plane);
          if (k == 0) span.lowest = std::min(span.lowest, z);
          if (k + 1 == nz) span.highest = std::max(span.highest, z);
        }
      }
    return span;
  }

  std::shared_ptr<std::vector<float>> heights_;
};

}  // namespace atmo::test
