#pragma once
/** @file
 * Terrain elevation on a longitude/latitude grid (etopo20 by default), read with the same CF
 * NetCDF reader as the atmospheric data. Sampled bilinearly; longitudes wrap when the grid is
 * global; missing values and points outside a regional grid read as sea level.
 */
#include <functional>
#include <string>
#include <vector>

#include "atmoglobe/core/result.hpp"

namespace atmo::globe {

/** @brief Elevation in metres above the sphere (negative below sea level). */
class Heightfield {
 public:
  /** @brief Everything at 0 m (no terrain file). */
  Heightfield() = default;
  /**
   * @brief Reads the 2D variable @p variable (the first 2D variable when empty) of a CF NetCDF
   * file. Units must be metres (or km); errors name the file and the problem.
   */
  static Result<Heightfield> load(const std::string& path, const std::string& variable = "");
  /**
   * @brief A global grid of @p nLon × @p nLat cell-centred samples of @p metres(lonRad, latRad):
   * known geometry for tests.
   */
  static Heightfield fromFunction(int nLon, int nLat,
                                  const std::function<double(double, double)>& metres);

  /** @brief Bilinear elevation at (lon, lat) in radians; any longitude. */
  double sample(double longitudeRadians, double latitudeRadians) const;
  /** @brief Grid spacing in radians (the larger of the two axes' mean steps); 0 when flat. */
  double cellRadians() const { return cell_; }
  bool empty() const { return values_.empty(); }
  const std::string& source() const { return source_; }
  double minMeters() const { return min_; }
  double maxMeters() const { return max_; }

 private:
  // Fractional index of x on an ascending axis; -1 outside (when not wrapping).
  static double locate(const std::vector<double>& axis, double x, bool wrap, bool uniform);
  void finish();

  std::string source_ = "flat";
  std::vector<double> lon_, lat_;  // radians, ascending; lon_ within [lon_[0], lon_[0] + 2π)
  std::vector<float> values_;      // lon fastest; NaN → 0 at load
  bool wraps_ = false;
  bool uniformLon_ = false, uniformLat_ = false;
  double cell_ = 0.0, min_ = 0.0, max_ = 0.0;
};

}  // namespace atmo::globe
