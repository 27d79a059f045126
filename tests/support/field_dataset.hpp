#pragma once
// The test datasets' common part: a dataset in memory whose every point's value is a function
// of its indices and step (NaN where missing), read a slab of levels at a time as a file is.
#include <cstddef>
#include <string>

#include "atmoglobe/data/dataset.hpp"

namespace atmo::test {

class FieldDataset : public data::Dataset {
 public:
  Result<data::Field> readStep(const std::string& v, std::size_t step) const override {
    return readLevels(v, step, 0, vertical_.size());
  }
  Result<data::Field> readLevels(const std::string&, std::size_t step, std::size_t first,
                                 std::size_t count) const override {
    if (auto s = checkLevels(step, first, count); !s) return s.error();
    data::Field f{lon_.size(), lat_.size(), count, {}};
    f.values.reserve(f.nx * f.ny * count);
    for (std::size_t k = first; k < first + count; ++k)
      for (std::size_t j = 0; j < lat_.size(); ++j)
        for (std::size_t i = 0; i < lon_.size(); ++i) f.values.push_back(pointValue(i, j, k, step));
    return f;
  }

 protected:
  /** @brief The value at grid point (i, j, k) of step @p step; NaN where missing. */
  virtual float pointValue(std::size_t i, std::size_t j, std::size_t k, std::size_t step) const = 0;
};

}  // namespace atmo::test
