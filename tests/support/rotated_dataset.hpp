#pragma once
// A storm on a rotated-pole grid (CORDEX EUR-11's pole: grid (0, 0) at 18° E, 50.75° N), in
// memory: rlon −10..10°, rlat −8..8°, 0..15 km, three smooth cells of cloud and a shear layer
// in the grid's own coordinates, so the picture has edges, overlaps and empty space the march
// must get right wherever it crosses the grid. Optionally the same field on a geographic grid
// (no rotation) for comparisons that do not involve the turn, and the grid moved by
// @p lonOffset degrees of grid longitude (180: across the grid's own ±180°).
#include <cmath>
#include <cstddef>
#include <numbers>
#include <string>

#include "atmoglobe/data/dataset.hpp"
#include "atmoglobe/geo/grid_rotation.hpp"
#include "field_dataset.hpp"

namespace atmo::test {

class RotatedStorm final : public FieldDataset {
 public:
  RotatedStorm(std::size_t nx, std::size_t ny, std::size_t nz, bool rotated = true,
               double lonOffset = 0.0)
      : lonOffset_(lonOffset) {
    source_ = rotated ? "rotated-storm" : "plain-storm";
    constexpr double kDeg = std::numbers::pi / 180.0;
    for (std::size_t i = 0; i < nx; ++i)
      lon_.values.push_back((lonOffset - 10.0 + 20.0 * double(i) / double(nx - 1)) * kDeg);
    for (std::size_t j = 0; j < ny; ++j)
      lat_.values.push_back((-8.0 + 16.0 * double(j) / double(ny - 1)) * kDeg);
    for (std::size_t k = 0; k < nz; ++k) vertical_.values.push_back(15000.0 * double(k) / double(nz - 1));
    lon_.classify();
    lat_.classify();
    vertical_.classify();
    lon_.name = "rlon";
    lat_.name = "rlat";
    time_.values = {0.0};
    timeLabels_ = {"t0"};
    extent_ = geo::GeoExtent::fromDegrees(lonOffset - 10.0, -8.0, lonOffset + 10.0, 8.0).value();
    if (rotated) gridRotation_ = geo::GridRotation::fromCf(-162.0 * kDeg, 39.25 * kDeg).value();
    variables_ = {{"q", "cloud", "1", {"time", "z", "rlat", "rlon"}, 0.0, 1.0, "", ""}};
  }
  // The field at grid (rlon, rlat) degrees and height metres.
  static double value(double x, double y, double h) {
    const auto cell = [&](double cx, double cy, double ch, double r, double rh) {
      const double d2 = ((x - cx) * (x - cx) + (y - cy) * (y - cy)) / (r * r) +
                        (h - ch) * (h - ch) / (rh * rh);
      return std::exp(-d2);
    };
    const double shear = 0.4 * std::exp(-(h - 11000.0) * (h - 11000.0) / (1500.0 * 1500.0)) *
                         (0.5 + 0.5 * std::sin(0.6 * x + 0.3 * y));
    return cell(-4.0, 2.0, 4000.0, 2.5, 2500.0) + 0.8 * cell(3.0, -3.0, 6000.0, 3.0, 3000.0) +
           0.6 * cell(5.5, 4.0, 8000.0, 1.5, 2000.0) + shear;
  }

 private:
  float pointValue(std::size_t i, std::size_t j, std::size_t k, std::size_t) const override {
    constexpr double kDeg = std::numbers::pi / 180.0;
    return float(value(lon_.values[i] / kDeg - lonOffset_, lat_.values[j] / kDeg, vertical_.values[k]));
  }
  double lonOffset_ = 0.0;
};

}  // namespace atmo::test
