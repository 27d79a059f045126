#include "atmoglobe/io/raster.hpp"

#include <cpl_conv.h>
#include <cpl_error.h>
#include <fmt/format.h>
#include <gdal.h>
#include <gdalwarper.h>
#include <ogr_srs_api.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>

namespace atmo::io {

namespace {

void registerGdal() {
  static std::once_flag once;
  std::call_once(once, [] {
    GDALAllRegister();
    // Decoded blocks kept for reuse: 256 MB unless the user's GDAL_CACHEMAX says otherwise
    // (GDAL's own default is 5 % of the machine's memory).
    if (CPLGetConfigOption("GDAL_CACHEMAX", nullptr) == nullptr) GDALSetCacheMax64(256ll << 20);
    // Errors come back through CPLGetLastErrorMsg into this module's messages, not stderr.
    CPLSetErrorHandler(CPLQuietErrorHandler);
  });
}

std::string lastGdalError() {
  std::string m = CPLGetLastErrorMsg();
  return m.empty() ? "GDAL gave no reason" : m;
}

struct Srs {
  OGRSpatialReferenceH h = OSRNewSpatialReference(nullptr);
  ~Srs() { OSRDestroySpatialReference(h); }
};

// The warped VRT's options: every data band, an alpha band the warper fills with coverage, the
// source's own alpha band and nodata values honoured.
GDALWarpOptions* warpOptions(GDALDatasetH src, int dataBands, int sourceAlpha, bool paletted) {
  GDALWarpOptions* wo = GDALCreateWarpOptions();
  wo->nBandCount = dataBands;
  wo->panSrcBands = static_cast<int*>(CPLMalloc(sizeof(int) * std::size_t(dataBands)));
  wo->panDstBands = static_cast<int*>(CPLMalloc(sizeof(int) * std::size_t(dataBands)));
  bool anyNoData = false;
  std::vector<double> noData(std::size_t(dataBands), 0.0);
  for (int b = 0; b < dataBands; ++b) {
    wo->panSrcBands[b] = wo->panDstBands[b] = b + 1;
    int has = 0;
    const double v = GDALGetRasterNoDataValue(GDALGetRasterBand(src, b + 1), &has);
    if (has) {
      anyNoData = true;
      noData[std::size_t(b)] = v;
    }
  }
  if (anyNoData) {
    wo->padfSrcNoDataReal = static_cast<double*>(CPLMalloc(sizeof(double) * std::size_t(dataBands)));
    std::copy(noData.begin(), noData.end(), wo->padfSrcNoDataReal);
  }
  wo->nSrcAlphaBand = sourceAlpha;
  wo->nDstAlphaBand = dataBands + 1;
  wo->eResampleAlg = paletted ? GRA_NearestNeighbour : GRA_Bilinear;
  return wo;
}

}  // namespace

struct Raster::Window {
  int x0, y0, x1, y1;              // output pixels [x0, x1) × [y0, y1)
  double xOff, yOff, xSize, ySize; // the source window they cover, pixels
};

Raster::~Raster() {
  if (dataset_ != nullptr && dataset_ != source_) GDALClose(dataset_);
  if (source_ != nullptr) GDALClose(source_);
  if (file_ != nullptr) GDALClose(file_);
}

Result<std::shared_ptr<Raster>> Raster::open(const std::filesystem::path& path) {
  return openWith(path, false);
}

Result<std::shared_ptr<Raster>> Raster::openEquirectangular(const std::filesystem::path& path) {
  return openWith(path, true);
}

Result<std::shared_ptr<Raster>> Raster::openWith(const std::filesystem::path& path,
                                                 bool equirectangular) {
  registerGdal();
  const std::string p = path.string();
  std::error_code ec;
  if (!std::filesystem::exists(path, ec)) return makeError(fmt::format("{}: no such file", p));
  std::shared_ptr<Raster> r(new Raster());
  r->path_ = path;
  CPLErrorReset();
  r->source_ = GDALOpenEx(p.c_str(), GDAL_OF_RASTER | GDAL_OF_READONLY, nullptr, nullptr, nullptr);
  if (r->source_ == nullptr)
    return makeError(fmt::format("{}: not a raster GDAL can read ({})", p, lastGdalError()));
  r->driver_ = GDALGetDriverShortName(GDALGetDatasetDriver(r->source_));
  if (GDALGetRasterCount(r->source_) < 1) return makeError(fmt::format("{}: holds no raster band", p));
  if (equirectangular) {
    // A VRT over the file, saying where it lies: the whole globe, north row first.
    r->file_ = r->source_;
    r->source_ = GDALCreateCopy(GDALGetDriverByName("VRT"), "", r->file_, FALSE, nullptr, nullptr,
                                nullptr);
    if (r->source_ == nullptr)
      return makeError(fmt::format("{}: cannot read it through GDAL ({})", p, lastGdalError()));
    const int w = GDALGetRasterXSize(r->source_), h = GDALGetRasterYSize(r->source_);
    double gt[6] = {-180.0, 360.0 / w, 0.0, 90.0, 0.0, -180.0 / h};
    Srs wgs84;
    OSRImportFromEPSG(wgs84.h, 4326);
    OSRSetAxisMappingStrategy(wgs84.h, OAMS_TRADITIONAL_GIS_ORDER);
    GDALSetGeoTransform(r->source_, gt);
    GDALSetSpatialRef(r->source_, wgs84.h);
  }
  if (auto s = r->georeference(); !s) return s.error();
  return r;
}

// The longitude/latitude grid of source_: itself, or a warped VRT of it.
Status Raster::georeference() {
  const std::string p = path_.string();
  GDALDatasetH src = source_;
  const int n = GDALGetRasterCount(src);
  OGRSpatialReferenceH srs = GDALGetSpatialRef(src);
  double gt[6];
  if (srs == nullptr || GDALGetGeoTransform(src, gt) != CE_None)
    return makeError(fmt::format(
        "{}: not georeferenced (no coordinate system or geotransform); expected a GeoTIFF or "
        "another raster that says where it lies",
        p));
  crsName_ = OSRGetName(srs) != nullptr ? OSRGetName(srs) : "unnamed";
  const int sourceAlpha =
      GDALGetRasterColorInterpretation(GDALGetRasterBand(src, n)) == GCI_AlphaBand && n > 1 ? n : 0;
  bands_ = sourceAlpha != 0 ? n - 1 : n;

  Srs wgs84;
  OSRImportFromEPSG(wgs84.h, 4326);
  OSRSetAxisMappingStrategy(wgs84.h, OAMS_TRADITIONAL_GIS_ORDER);
  const bool lonLat = OSRIsGeographic(srs) && OSRIsSameGeogCS(srs, wgs84.h) && gt[2] == 0.0 &&
                      gt[4] == 0.0 && gt[1] > 0.0 && gt[5] < 0.0;
  if (lonLat) {
    dataset_ = src;
  } else {
    char* wkt = nullptr;
    OSRExportToWkt(wgs84.h, &wkt);
    const bool paletted = GDALGetRasterColorTable(GDALGetRasterBand(src, 1)) != nullptr;
    GDALWarpOptions* wo = warpOptions(src, bands_, sourceAlpha, paletted);
    CPLErrorReset();
    dataset_ = GDALAutoCreateWarpedVRTEx(src, nullptr, wkt, wo->eResampleAlg, 0.125, wo, nullptr);
    GDALDestroyWarpOptions(wo);
    CPLFree(wkt);
    if (dataset_ == nullptr)
      return makeError(fmt::format("{}: cannot reproject '{}' to longitude/latitude ({})", p,
                                   crsName_, lastGdalError()));
    reprojected_ = true;
    GDALGetGeoTransform(dataset_, gt);
  }
  std::copy(gt, gt + 6, transform_);
  width_ = GDALGetRasterXSize(dataset_);
  height_ = GDALGetRasterYSize(dataset_);
  bounds_ = {gt[0], gt[3] + gt[5] * height_, gt[0] + gt[1] * width_, gt[3]};
  const LonLatBox& b = bounds_;
  if (!(b.west < b.east && b.south < b.north && b.south >= -90.01 && b.north <= 90.01 &&
        b.east - b.west <= 360.01))
    return makeError(fmt::format("{}: covers longitude {}..{}, latitude {}..{}; expected a box on "
                                 "the globe (latitude within -90..90)",
                                 p, b.west, b.east, b.south, b.north));
  byteData_ = true;
  for (int i = 1; i <= bands_; ++i)
    byteData_ = byteData_ && GDALGetRasterDataType(GDALGetRasterBand(src, i)) == GDT_Byte;
  GDALColorTableH table = GDALGetRasterColorTable(GDALGetRasterBand(src, 1));
  if (bands_ == 1 && table != nullptr) {
    paletted_ = true;
    for (int i = 0; i < 256; ++i) {
      GDALColorEntry e{0, 0, 0, 0};
      if (i < GDALGetColorEntryCount(table)) GDALGetColorEntryAsRGB(table, i, &e);
      for (short c : {e.c1, e.c2, e.c3, e.c4}) palette_.push_back(std::uint8_t(c));
    }
  }
  return Ok{};
}

// The output pixels whose cells lie inside the raster, with the source window under them, for
// the raster and its copies a turn east and west (a 0..360 raster read over -180..180).
std::vector<Raster::Window> Raster::windows(const LonLatBox& box, int w, int h) const {
  std::vector<Window> out;
  const double dLon = (box.east - box.west) / w, dLat = (box.north - box.south) / h;
  const double eps = 1e-9;
  const int y0 = std::max(0, int(std::ceil((box.north - bounds_.north) / dLat - eps)));
  const int y1 = std::min(h, int(std::floor((box.north - bounds_.south) / dLat + eps)));
  if (y0 >= y1) return out;
  for (double shift : {-360.0, 0.0, 360.0}) {
    const double west = bounds_.west + shift, east = bounds_.east + shift;
    const int x0 = std::max(0, int(std::ceil((west - box.west) / dLon - eps)));
    const int x1 = std::min(w, int(std::floor((east - box.west) / dLon + eps)));
    if (x0 >= x1) continue;
    Window win{x0, y0, x1, y1, 0, 0, 0, 0};
    win.xOff = std::clamp((box.west + x0 * dLon - west) / transform_[1], 0.0, double(width_));
    win.yOff = std::clamp((bounds_.north - (box.north - y0 * dLat)) / -transform_[5], 0.0,
                          double(height_));
    win.xSize = std::min((x1 - x0) * dLon / transform_[1], double(width_) - win.xOff);
    win.ySize = std::min((y1 - y0) * dLat / -transform_[5], double(height_) - win.yOff);
    if (win.xSize > 0.0 && win.ySize > 0.0) out.push_back(win);
  }
  return out;
}

// One band (or, with mask, its mask) over a window into out (rows w wide), as Float32 or Byte.
Status Raster::readBand(int band, bool mask, const Window& win, int w, std::uint8_t* out,
                        bool asFloat) const {
  GDALRasterBandH b = GDALGetRasterBand(dataset_, band);
  const int bw = win.x1 - win.x0, bh = win.y1 - win.y0;
  if (mask) {
    // Every pixel valid: GDAL's all-valid mask has no overviews, and averaging it would read
    // the full resolution (233 M pixels of a 21600 × 10800 image for a 2048 × 1024 copy).
    if (GDALGetMaskFlags(b) == GMF_ALL_VALID) {
      for (int y = win.y0; y < win.y1; ++y)
        std::fill_n(out + std::size_t(y) * std::size_t(w) + std::size_t(win.x0), bw, std::uint8_t(255));
      return Ok{};
    }
    b = GDALGetMaskBand(b);
  }
  // A window within a millionth of a pixel of whole pixels is whole: GDAL then copies (or
  // averages) exact pixels instead of resampling a grid shifted by rounding.
  Window snapped = win;
  for (double* v : {&snapped.xOff, &snapped.yOff, &snapped.xSize, &snapped.ySize})
    if (std::abs(*v - std::round(*v)) < 1e-6) *v = std::round(*v);
  GDALRasterIOExtraArg arg;
  INIT_RASTERIO_EXTRA_ARG(arg);
  const bool minify = snapped.xSize > bw || snapped.ySize > bh;
  // Palette indices are not numbers: the nearest pixel's, never an average.
  arg.eResampleAlg = paletted_ && !mask ? GRIORA_NearestNeighbour
                     : minify           ? GRIORA_Average
                                        : GRIORA_Bilinear;
  // A fractional window only where it is one: GDAL's overview choice for a whole-pixel window
  // is the one to trust.
  const auto whole = [](double v) { return v == std::round(v); };
  arg.bFloatingPointWindowValidity = whole(snapped.xOff) && whole(snapped.yOff) &&
                                             whole(snapped.xSize) && whole(snapped.ySize)
                                         ? FALSE
                                         : TRUE;
  arg.dfXOff = snapped.xOff;
  arg.dfYOff = snapped.yOff;
  arg.dfXSize = snapped.xSize;
  arg.dfYSize = snapped.ySize;
  const int nx = int(std::floor(snapped.xOff)), ny = int(std::floor(snapped.yOff));
  const int nw =
      std::min(width_ - nx, std::max(1, int(std::ceil(snapped.xOff + snapped.xSize)) - nx));
  const int nh =
      std::min(height_ - ny, std::max(1, int(std::ceil(snapped.yOff + snapped.ySize)) - ny));
  const GSpacing pixel = asFloat ? 4 : (mask ? 1 : 4);  // bytes go into RGBA rows
  const GSpacing line = GSpacing(w) * (asFloat ? 4 : (mask ? 1 : 4));
  std::uint8_t* first = out + (std::size_t(win.y0) * std::size_t(line)) +
                        std::size_t(win.x0) * std::size_t(pixel);
  CPLErrorReset();
  if (GDALRasterIOEx(b, GF_Read, nx, ny, nw, nh, first, bw, bh, asFloat ? GDT_Float32 : GDT_Byte,
                     pixel, line, &arg) != CE_None)
    return makeError(fmt::format("{}: reading band {} failed ({})", path_.string(), band,
                                 lastGdalError()));
  return Ok{};
}

Result<std::vector<float>> Raster::readValues(int band, const LonLatBox& box, int w, int h) const {
  const float nan = std::numeric_limits<float>::quiet_NaN();
  std::vector<float> values(std::size_t(w) * std::size_t(h), nan);
  if (band < 1 || band > bands_)
    return makeError(fmt::format("{}: no band {}; it has {}", path_.string(), band, bands_));
  std::vector<std::uint8_t> mask(values.size(), 0);
  std::lock_guard lock(mutex_);
  std::vector<float> read(values.size(), nan);
  for (const Window& win : windows(box, w, h)) {
    if (auto s = readBand(band, false, win, w, reinterpret_cast<std::uint8_t*>(read.data()), true);
        !s)
      return s.error();
    if (auto s = readBand(band, true, win, w, mask.data(), false); !s) return s.error();
  }
  for (std::size_t i = 0; i < values.size(); ++i)
    if (mask[i] >= 128) values[i] = read[i];
  return values;
}

Result<Image> Raster::readRgba(const LonLatBox& box, int w, int h) const {
  if (!byteData_)
    return makeError(fmt::format("{}: imagery must be 8-bit (grey, paletted, RGB or RGBA); this "
                                 "raster's bands are not (elevations go to --terrain)",
                                 path_.string()));
  Image image(w, h);
  std::vector<std::uint8_t> mask(std::size_t(w) * std::size_t(h), 0);
  std::lock_guard lock(mutex_);
  const int colourBands = std::min(bands_, 3);
  for (const Window& win : windows(box, w, h)) {
    for (int c = 0; c < colourBands; ++c)
      if (auto s = readBand(c + 1, false, win, w, image.rgba.data() + c, false); !s)
        return s.error();
    if (auto s = readBand(1, true, win, w, mask.data(), false); !s) return s.error();
  }
  for (std::size_t i = 0; i < mask.size(); ++i) {
    std::uint8_t* px = &image.rgba[4 * i];
    if (paletted_) {
      const std::uint8_t* e = &palette_[4u * px[0]];
      std::memcpy(px, e, 3);
    } else if (colourBands == 1) {
      px[1] = px[2] = px[0];
    }
    px[3] = mask[i];
  }
  return image;
}

}  // namespace atmo::io
