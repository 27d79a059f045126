#pragma once
// Terrain-following levels on a global grid, in memory: 5° cells round the Earth (the
// longitude wraps, the rows stop half a cell short of the poles, which the loader closes), a
// 4 km mountain on the antimeridian at 60° N and a 2.5 km plateau round the South Pole, each
// column's levels following its ground (data::Dataset::columnLevels()), and a cloud layer
// 1.5 km above the ground whose density varies with longitude: the column search must wrap its
// heights across ±180° and close them at the poles as the values are (shaders/common_volume.glsl,
// levelHeight; volume::closePoles).
#include <cmath>
#include <cstddef>
#include <memory>
#include <string>
#include <vector>

#include "atmoglobe/geo/earth.hpp"
#include "columns_dataset.hpp"

namespace atmo::test {

class GlobalColumns final : public ColumnsDataset {
 public:
  static constexpr std::size_t kNx = 72, kNy = 36, kNz = 16;
  static constexpr double kTopMeters = 20000.0, kLayerMeters = 1500.0;

  GlobalColumns() {
    source_ = "global columns";
    for (std::size_t i = 0; i < kNx; ++i)
      lon_.values.push_back(geo::radians(-180.0 + 360.0 * double(i) / double(kNx)));
    for (std::size_t j = 0; j < kNy; ++j)
      lat_.values.push_back(geo::radians(-90.0 + 180.0 * (double(j) + 0.5) / double(kNy)));
    lon_.classify();
    lat_.classify();
    lon_.wraps = true;
    lon_.name = "lon";
    lat_.name = "lat";
    lon_.units = lat_.units = "rad";
    time_.values = {0.0};
    timeLabels_ = {"t0"};
    const double half = 90.0 / double(kNy);
    extent_ = geo::GeoExtent::fromDegrees(-180.0, -90.0 + half, 180.0, 90.0 - half).value();
    variables_ = {{"cloud", "cloud layer", "1", {"time", "z", "y", "x"}, 0.0, 1.0, "", ""}};
    verticalKind_ = data::VerticalKind::TerrainFollowing;
    const auto [mean, lowest, highest] = buildColumns(
        kNx, kNy, kNz, [this](std::size_t i, std::size_t j) { return ground(i, j); }, levelHeight);
    groundSource_ = "the mountains";
    vertical_.values = mean;
    vertical_.name = "level";
    vertical_.units = "m";
    vertical_.classify();
    columnLevels_ = true;
    columnBottom_ = lowest;
    columnTop_ = highest;
  }

  double lonDeg(std::size_t i) const { return geo::degrees(lon_.values[i]); }
  double latDeg(std::size_t j) const { return geo::degrees(lat_.values[j]); }
  // The mountain on the antimeridian (its peak between the last and the first column) and the
  // southern plateau.
  double ground(std::size_t i, std::size_t j) const {
    const double dLon = std::remainder(lonDeg(i) - 180.0, 360.0), dLat = latDeg(j) - 60.0;
    const double mountain = 4000.0 * std::exp(-(dLon * dLon + dLat * dLat) / (15.0 * 15.0));
    const double plateau = latDeg(j) < -65.0 ? 2500.0 : 0.0;
    return mountain + plateau;
  }
  static double levelHeight(double g, std::size_t k) {
    const double eta = std::pow(double(k) / double(kNz - 1), 1.5);
    return g + 30.0 + (kTopMeters - g - 30.0) * eta;
  }

 private:
  float pointValue(std::size_t i, std::size_t j, std::size_t k, std::size_t) const override {
    const double g = ground(i, j), above = levelHeight(g, k) - g;
    const double layer = std::exp(-std::pow((above - kLayerMeters) / 900.0, 2.0));
    return float(layer * (0.6 + 0.4 * std::cos(3.0 * lon_.values[i])));
  }

};

}  // namespace atmo::test
