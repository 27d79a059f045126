#pragma once
// GeoTIFFs made in a test through GDAL's API, with the georeferencing the test chooses: where
// their pixels lie is then known exactly (io::Raster, ImageryTiles, Heightfield::fromRaster).
#include <catch2/catch.hpp>
#include <gdal.h>
#include <ogr_srs_api.h>

#include <array>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

namespace atmo::test {

struct GeoTiff {
  int width = 0, height = 0, bands = 1;
  GDALDataType type = GDT_Float32;
  std::array<double, 6> transform{};  // GDAL's geotransform: x0, dx, 0, y0, 0, -dy
  int epsg = 4326;
  std::vector<float> values;          // band after band, rows north first
  std::optional<double> noData;
  bool alphaLast = false;             // the last band is alpha
};

/** Writes @p t to @p path (tiled, with overviews when @p overviews). */
inline void writeGeoTiff(const std::filesystem::path& path, const GeoTiff& t, bool overviews = false) {
  GDALAllRegister();
  GDALDriverH driver = GDALGetDriverByName("GTiff");
  REQUIRE(driver != nullptr);
  char* options[] = {const_cast<char*>("TILED=YES"), nullptr};
  GDALDatasetH ds = GDALCreate(driver, path.string().c_str(), t.width, t.height, t.bands, t.type,
                               options);
  REQUIRE(ds != nullptr);
  double gt[6];
  std::copy(t.transform.begin(), t.transform.end(), gt);
  GDALSetGeoTransform(ds, gt);
  OGRSpatialReferenceH srs = OSRNewSpatialReference(nullptr);
  OSRImportFromEPSG(srs, t.epsg);
  GDALSetSpatialRef(ds, srs);
  OSRDestroySpatialReference(srs);
  const std::size_t plane = std::size_t(t.width) * std::size_t(t.height);
  REQUIRE(t.values.size() == plane * std::size_t(t.bands));
  for (int b = 0; b < t.bands; ++b) {
    GDALRasterBandH band = GDALGetRasterBand(ds, b + 1);
    if (t.noData) GDALSetRasterNoDataValue(band, *t.noData);
    if (t.alphaLast && b == t.bands - 1) GDALSetRasterColorInterpretation(band, GCI_AlphaBand);
    std::vector<float> v(t.values.begin() + std::ptrdiff_t(plane * std::size_t(b)),
                         t.values.begin() + std::ptrdiff_t(plane * std::size_t(b + 1)));
    REQUIRE(GDALRasterIO(band, GF_Write, 0, 0, t.width, t.height, v.data(), t.width, t.height,
                         GDT_Float32, 0, 0) == CE_None);
  }
  if (overviews) {
    int levels[] = {2, 4, 8};
    REQUIRE(GDALBuildOverviews(ds, "AVERAGE", 3, levels, 0, nullptr, nullptr, nullptr) == CE_None);
  }
  GDALClose(ds);
}

/** A north-up longitude/latitude transform: the box's west, north and pixel sizes. */
inline std::array<double, 6> lonLatTransform(double west, double north, double dLon, double dLat) {
  return {west, dLon, 0.0, north, 0.0, -dLat};
}

}  // namespace atmo::test
