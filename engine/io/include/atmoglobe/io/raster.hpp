#pragma once
/** @file
 * Georeferenced rasters through GDAL: GeoTIFF, Cloud-Optimized GeoTIFF, VRT mosaics of tile sets
 * (gdalbuildvrt), JPEG 2000 … in any coordinate system GDAL knows. A raster that is not on a
 * north-up longitude/latitude grid is read through a warped VRT to EPSG:4326 (bilinear, within
 * 0.125 pixel of the exact transform), so every reader here works in degrees. Reads are windows
 * of longitude/latitude at a chosen size: GDAL picks the overview nearest that size (a COG's
 * internal overviews, or a .ovr file), so a far view reads a few kilobytes of a 21600 × 10800
 * image, not the whole. Thread-safe: reads are serialised on the one GDAL handle.
 */
#include <filesystem>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include "atmoglobe/core/result.hpp"
#include "atmoglobe/io/image.hpp"

namespace atmo::io {

/** @brief A longitude/latitude box in degrees; west < east (east may pass 180), south < north. */
struct LonLatBox {
  double west = -180.0, south = -90.0, east = 180.0, north = 90.0;
  bool operator==(const LonLatBox&) const = default;
};

class Raster {
 public:
  /**
   * @brief Opens @p path read-only. Errors (one line, naming the file): not a raster GDAL reads,
   * no coordinate system or geotransform, a coordinate system that cannot be transformed to
   * longitude/latitude.
   */
  static Result<std::shared_ptr<Raster>> open(const std::filesystem::path& path);
  /**
   * @brief A picture with no georeferencing (a JPEG or PNG too large for one texture, as NASA's
   * 21600 × 10800 Blue Marble) read as equirectangular: −180…180, north row first. GDAL decodes
   * such files row by row and keeps the rows in its block cache (GDAL_CACHEMAX), so the first
   * read pays for the decode; a Cloud-Optimized GeoTIFF of it reads only what a view needs.
   */
  static Result<std::shared_ptr<Raster>> openEquirectangular(const std::filesystem::path& path);
  ~Raster();
  Raster(const Raster&) = delete;
  Raster& operator=(const Raster&) = delete;

  const std::filesystem::path& path() const { return path_; }
  /** @brief What the grid covers (pixel edges), degrees, after any warp. */
  const LonLatBox& bounds() const { return bounds_; }
  /** @brief Pixels of the longitude/latitude grid read (the warped grid's where reprojected). */
  int width() const { return width_; }
  int height() const { return height_; }
  /** @brief Pixel size, degrees of longitude and latitude. */
  double pixelLon() const { return (bounds_.east - bounds_.west) / width_; }
  double pixelLat() const { return (bounds_.north - bounds_.south) / height_; }
  /** @brief Bands of data (an alpha band not counted). */
  int bands() const { return bands_; }
  /** @brief Every data band is 8-bit (what imagery must be). */
  bool byteData() const { return byteData_; }
  /** @brief True when read through a warp to longitude/latitude. */
  bool reprojected() const { return reprojected_; }
  /** @brief The file's own coordinate system, by name ("WGS 84", "WGS 84 / UTM zone 18N"). */
  const std::string& crsName() const { return crsName_; }
  /** @brief The file's GDAL driver ("GTiff", "VRT" …). */
  const std::string& driver() const { return driver_; }

  /**
   * @brief Band @p band (1-based) over @p box as @p w × @p h cell-centred samples, north row
   * first, each GDAL's average of the source pixels under the sample's cell when minifying,
   * bilinear when magnifying. NaN where the raster has no data: outside it, its nodata value,
   * its mask or alpha below one half.
   */
  Result<std::vector<float>> readValues(int band, const LonLatBox& box, int w, int h) const;
  /**
   * @brief The raster as colour over @p box (8-bit data only): 1 band grey or paletted, 3 RGB,
   * 4 RGBA; alpha 0 where the raster has no data, its mask's coverage along its edges.
   */
  Result<Image> readRgba(const LonLatBox& box, int w, int h) const;

 private:
  Raster() = default;
  static Result<std::shared_ptr<Raster>> openWith(const std::filesystem::path& path,
                                                  bool equirectangular);
  Status georeference();
  struct Window;
  std::vector<Window> windows(const LonLatBox& box, int w, int h) const;
  Status readBand(int band, bool mask, const Window& win, int w, std::uint8_t* out,
                  bool asFloat) const;

  std::filesystem::path path_;
  void* file_ = nullptr;    // GDALDatasetH of the file, when source_ is a VRT over it
  void* source_ = nullptr;  // GDALDatasetH of the file (or a VRT giving it georeferencing)
  void* dataset_ = nullptr; // GDALDatasetH read (the warped VRT, or the source itself)
  LonLatBox bounds_;
  double transform_[6] = {};
  int width_ = 0, height_ = 0, bands_ = 0;
  bool byteData_ = false, reprojected_ = false, paletted_ = false;
  std::vector<std::uint8_t> palette_;  // RGBA per index when paletted
  std::string crsName_, driver_;
  mutable std::mutex mutex_;
};

}  // namespace atmo::io
