#pragma once
// Terrain-following levels over a 3 km ridge, in memory: a lon/lat grid at 45° N whose columns
// each have their own levels (data::Dataset::columnLevels()), as WRF's do, and a fog layer
// 150 m above the ground, the case resampling onto fixed heights draws as steps. With
// `fixedHeights` the same field is served as the WRF reader's --resample serves its columns
// (engine/data/src/wrf_reader.cpp): interpolated in each column onto fixed heights a quarter
// of the mean layer apart, the end values held beyond the columns.
#include <algorithm>
#include <cmath>
#include <cstddef>
#include <memory>
#include <string>
#include <vector>

#include "atmoglobe/geo/earth.hpp"
#include "columns_dataset.hpp"

namespace atmo::test {

class RidgeColumns final : public ColumnsDataset {
 public:
  static constexpr double kRidgeMeters = 3000.0, kLayerMeters = 150.0, kTopMeters = 12000.0;
  static constexpr std::size_t kNx = 97, kNy = 25, kNz = 30;

  explicit RidgeColumns(bool fixedHeights = false) {
    source_ = fixedHeights ? "ridge (fixed heights)" : "ridge (terrain-following)";
    // 2° × 0.6° about (10° E, 45° N): ~1.7 km cells across the ridge, which runs north-south.
    for (std::size_t i = 0; i < kNx; ++i)
      lon_.values.push_back(geo::radians(9.0 + 2.0 * double(i) / double(kNx - 1)));
    for (std::size_t j = 0; j < kNy; ++j)
      lat_.values.push_back(geo::radians(44.7 + 0.6 * double(j) / double(kNy - 1)));
    lon_.classify();
    lat_.classify();
    lon_.name = "lon";
    lat_.name = "lat";
    lon_.units = lat_.units = "rad";
    time_.values = {0.0};
    timeLabels_ = {"t0"};
    extent_ = geo::GeoExtent::fromDegrees(9.0, 44.7, 11.0, 45.3).value();
    variables_ = {{"fog", "fog layer", "1", {"time", "z", "y", "x"}, 0.0, 1.0, "", ""}};
    verticalKind_ = data::VerticalKind::TerrainFollowing;
    const auto [mean, lowest, highest] = buildColumns(kNx, kNy, kNz, ground, levelHeight);
    groundSource_ = "the ridge";
    if (fixedHeights) {
      const double step = (highest - lowest) / double(4 * (kNz - 1));
      for (double z = lowest; z < highest + 0.5 * step; z += step) vertical_.values.push_back(z);
      vertical_.values.back() = highest;
    } else {
      vertical_.values = mean;
      columnLevels_ = true;
      columnBottom_ = lowest;
      columnTop_ = highest;
    }
    vertical_.name = "level";
    vertical_.units = "m";
    vertical_.classify();
  }

  // The ground: a ridge along the meridian of 10° E, 3 km high, ~20 km wide at half height.
  static double ground(std::size_t i, std::size_t) {
    const double x = (double(i) / double(kNx - 1) - 0.5) * 2.0;  // degrees from 10° E
    return kRidgeMeters * std::exp(-std::pow(x / 0.15, 2.0));
  }
  // Level k's height over ground g: the first 20 m up, layers thickening upward (WRF's η).
  static double levelHeight(double g, std::size_t k) {
    const double eta = std::pow(double(k) / double(kNz - 1), 1.6);
    return g + 20.0 + (kTopMeters - g - 20.0) * eta;
  }
  // The fog: 1 at 150 m above the ground, falling off within ~60 m, a little thinner over the
  // ridge's top.
  static double fog(double aboveGround) {
    return std::exp(-std::pow((aboveGround - kLayerMeters) / 60.0, 2.0));
  }

 private:
  float pointValue(std::size_t i, std::size_t j, std::size_t k, std::size_t) const override {
    const double g = ground(i, j);
    if (columnLevels_) return float(fog(levelHeight(g, k) - g));
    // As --resample: linear in height between the column's levels, its end values held.
    const double z = vertical_.values[k];
    double below = levelHeight(g, 0), value = fog(below - g);
    for (std::size_t l = 1; l < kNz && z > below; ++l) {
      const double above = levelHeight(g, l);
      const double a = fog(below - g), b = fog(above - g);
      value = z >= above ? b : a + (b - a) * (z - below) / (above - below);
      below = above;
    }
    return float(value);
  }

};

}  // namespace atmo::test
