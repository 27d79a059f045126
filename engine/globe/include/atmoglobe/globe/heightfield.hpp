#pragma once
/** @file
 * Terrain elevation on a longitude/latitude grid (etopo20 by default), read with the same CF
 * NetCDF reader as the atmospheric data. Sampled bilinearly; longitudes wrap when the grid is
 * global; missing values and points outside a regional grid read as sea level.
 */
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "atmoglobe/core/result.hpp"
#include "atmoglobe/io/raster.hpp"

namespace atmo::globe {

/** @brief The range of heights on Earth, metres (the Challenger Deep, Everest), with a margin:
 * a DEM's value outside it is a fill value, read as missing. */
inline constexpr float kLowestMeters = -11500.0f;
inline constexpr float kHighestMeters = 9000.0f;

/** @brief Samples of a DEM held in memory (16 MB as float): the copy that the error pyramid
 * and far views use; tiles finer than it read the DEM again (Heightfield::detail). */
inline constexpr std::size_t kDemSamplesInMemory = std::size_t(2048) * 2048;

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
   * @brief Band 1 of a georeferenced DEM (io::Raster: GeoTIFF, COG, a VRT of SRTM tiles; in
   * metres) over what it covers, at its own resolution or, where that passes @p maxSamples, the
   * finest that fits (GDAL averages from the overview nearest). Outside the DEM, and where it has
   * no data (voids, the sea of a land-only DEM), heights come from @p outside (etopo20, say);
   * the DEM ends half a pixel beyond its edge pixels' centres, where its georeferencing says.
   */
  static Result<Heightfield> fromRaster(std::shared_ptr<const io::Raster> raster,
                                        Heightfield outside,
                                        std::size_t maxSamples = kDemSamplesInMemory);
  /**
   * @brief Heights for one terrain tile finer than the copy in memory: the DEM read again over
   * the box (radians) at @p spacingRadians (or its own pixels, if coarser), through the
   * overview nearest. Null where this field is no DEM, its copy is already that fine, or the
   * box misses it. Sample it with sampleCovered and this field where that gives NaN.
   */
  std::shared_ptr<const Heightfield> detail(double west, double south, double east, double north,
                                            double spacingRadians) const;
  /** @brief The own bilinear value where this grid covers the point; NaN elsewhere (a DEM's
   * outside, its voids). Without a DEM, sample(). */
  double sampleCovered(double longitudeRadians, double latitudeRadians) const;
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
  /** @brief Samples across and up (the DEM's as read). */
  std::size_t columns() const { return lon_.size(); }
  std::size_t rows() const { return lat_.size(); }
  const std::string& source() const { return source_; }
  double minMeters() const { return min_; }
  double maxMeters() const { return max_; }

 private:
  // Fractional index of x on an ascending axis; -1 outside (when not wrapping).
  static double locate(const std::vector<double>& axis, double x, bool wrap, bool uniform);
  void finish();
  // A DEM's own bilinear value, NaN outside it or where its valid nodes weigh under one half.
  double sampleOwn(double lon, double lat) const;
  // A regional grid of the DEM's band 1 over box at w × h cell-centred samples (fill values
  // missing); the error names the file.
  static Result<Heightfield> readDem(const io::Raster& raster, const io::LonLatBox& box, int w,
                                     int h);

  std::string source_ = "flat";
  std::vector<double> lon_, lat_;  // radians, ascending; lon_ within [lon_[0], lon_[0] + 2π)
  std::vector<float> values_;      // lon fastest; NaN → 0 at load
  bool wraps_ = false;
  // A DEM over another heightfield (fromRaster): values_ may be NaN.
  std::shared_ptr<const Heightfield> outside_;
  std::shared_ptr<const io::Raster> raster_;  // the DEM, read again for detail
  bool uniformLon_ = false, uniformLat_ = false;
  double cell_ = 0.0, min_ = 0.0, max_ = 0.0;
};

}  // namespace atmo::globe
