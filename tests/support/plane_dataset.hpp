#pragma once
// A small dataset of an analytic field, linear in the grid's indices (value = 0.5·i − 0.25·j +
// 2·k + 3·step), on a regional or global lon/lat grid with stretched levels: what every level of
// detail keeps exactly (the tent average of a linear field is the field), so that a picture of
// any mix of levels is the file's. Optionally missing (NaN) over a box of columns below a level.
#include <cmath>
#include <cstddef>
#include <limits>
#include <numbers>
#include <optional>
#include <string>

#include "atmoglobe/data/dataset.hpp"
#include "field_dataset.hpp"

namespace atmo::test {

class PlaneDataset final : public FieldDataset {
 public:
  struct Hole {
    std::size_t x0, x1, y0, y1, belowLevel;  // columns [x0, x1] × [y0, y1], levels < belowLevel
  };
  PlaneDataset(std::size_t nx, std::size_t ny, std::size_t nz, bool global,
               std::optional<Hole> hole = std::nullopt, std::size_t steps = 1)
      : hole_(hole) {
    source_ = "plane";
    // A regional grid of 0.1° cells from 75° W, 23° N, or the whole globe.
    constexpr double kDeg = std::numbers::pi / 180.0;
    const double west = global ? 0.0 : -75.0, cell = global ? 360.0 / double(nx) : 0.1;
    for (std::size_t i = 0; i < nx; ++i) lon_.values.push_back((west + cell * double(i)) * kDeg);
    for (std::size_t j = 0; j < ny; ++j) lat_.values.push_back((23.0 + 0.1 * double(j)) * kDeg);
    for (std::size_t k = 0; k < nz; ++k) vertical_.values.push_back(200.0 * double(k * k + k));
    lon_.classify();
    lon_.wraps = global;
    lat_.classify();
    vertical_.classify();
    lon_.name = "lon";
    lat_.name = "lat";
    for (std::size_t s = 0; s < steps; ++s) {
      time_.values.push_back(3600.0 * double(s));
      timeLabels_.push_back("t" + std::to_string(s));
    }
    extent_ = global ? geo::GeoExtent::global()
                     : geo::GeoExtent::fromDegrees(west, 23.0, west + cell * double(nx - 1),
                                                   23.0 + 0.1 * double(ny - 1))
                           .value();
    variables_ = {{"v", "", "1", {"time", "z", "y", "x"}, 0.0, 1.0, "", ""}};
  }
  static double value(std::size_t i, std::size_t j, std::size_t k, std::size_t step = 0) {
    return 0.5 * double(i) - 0.25 * double(j) + 2.0 * double(k) + 3.0 * double(step);
  }

 private:
  float pointValue(std::size_t i, std::size_t j, std::size_t k, std::size_t step) const override {
    const bool missing = hole_ && i >= hole_->x0 && i <= hole_->x1 && j >= hole_->y0 &&
                         j <= hole_->y1 && k < hole_->belowLevel;
    return missing ? std::numeric_limits<float>::quiet_NaN() : float(value(i, j, k, step));
  }
  std::optional<Hole> hole_;
};

}  // namespace atmo::test
