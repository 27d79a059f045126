#pragma once
/** @file
 * Vector overlays without GL: polylines and points in degrees, read from GSHHG's binned netCDF
 * (coastlines, borders) or GeoJSON, or made (graticule), and tessellated into line segments
 * that follow the sphere and the terrain.
 */
#include <cmath>
#include <limits>
#include <memory>
#include <string>
#include <vector>

#include <glm/vec3.hpp>

#include "atmoglobe/core/result.hpp"
#include "atmoglobe/globe/terrain.hpp"

namespace atmo::globe {

/** @brief Altitude value meaning "on the terrain surface". */
inline constexpr double kOnTerrain = std::numeric_limits<double>::quiet_NaN();

/** @brief A line through (lon°, lat°, altitude m or kOnTerrain) points. */
struct Polyline {
  std::vector<glm::dvec3> points;
  int level = 1;     ///< GSHHG level (1 coast / national border, 2 lake / state border, …)
  std::string name;  ///< label, when the source has one
};

/** @brief A labelled point (lon°, lat°, altitude m or kOnTerrain). */
struct PointFeature {
  glm::dvec3 position;
  std::string name;
};

/** @brief What one overlay file holds. */
struct VectorData {
  std::vector<Polyline> lines;
  std::vector<PointFeature> points;
};

/**
 * @brief Reads a GSHHG binned netCDF file (binned_GSHHS_*.nc shorelines or binned_border_*.nc
 * borders, GMT's format) and returns its segments up to @p maxLevel, longitudes in −180…180.
 * Shoreline polygons (islands, lakes) smaller than @p minAreaKm2 are left out, and so are
 * rings the file's simplification squashed into strokes narrower than @p strokeMeters (the
 * resolution's tolerance: a barrier island wider than it is kept).
 */
Result<std::vector<Polyline>> readGshhg(
    const std::string& path, int maxLevel, double minAreaKm2 = 0.0,
    double strokeMeters = std::numeric_limits<double>::infinity());

/**
 * @brief A binned GSHHG file read bin by bin: its bin and segment tables once, then only the
 * points of the bins a view needs (the high and full resolutions: 11 million points in the full
 * one's 1° bins, of which a close view draws a few thousand). Reads hold data::netcdfMutex().
 */
class GshhgBins {
 public:
  /** @brief Opens @p path: segments of levels up to @p maxLevel, of polygons of at least
   * @p minAreaKm2 (shorelines). Errors name the file. */
  static Result<std::shared_ptr<const GshhgBins>> open(
      const std::string& path, int maxLevel, double minAreaKm2 = 0.0,
      double strokeMeters = std::numeric_limits<double>::infinity());
  ~GshhgBins();
  const std::string& path() const { return path_; }
  double binDegrees() const;
  /** @brief Every bin's lines (readGshhg). */
  Result<std::vector<Polyline>> all() const;
  /** @brief The lines of the bins that overlap LineCells cell @p cell (2.5°): a segment of a
   * bin the cell only touches is read whole, so that LineCells::cellOf finds each of the
   * cell's segments here. */
  Result<std::vector<Polyline>> near(int cell) const;

 private:
  GshhgBins();
  struct Tables;
  Result<std::pair<std::size_t, std::size_t>> pointRange(std::size_t bin) const;
  Status appendBin(std::size_t bin, const std::vector<int>& px, const std::vector<int>& py,
                   std::size_t offset, std::vector<Polyline>& out) const;
  std::string path_;
  int maxLevel_ = 1;
  double minAreaKm2_ = 0.0;
  double strokeMeters_ = 0.0;  // squashed rings narrower than this are dropped
  std::unique_ptr<Tables> t_;
};

/** @brief One resolution of a GSHHG layer and its simplification tolerance: its lines, or
 * (the high and full resolutions) its file, read by cell as views need it. */
struct GshhgLevel {
  double toleranceMeters = 0.0;
  std::vector<Polyline> lines;
  std::shared_ptr<const GshhgBins> bins;
};
enum class GshhgKind { Shorelines, Borders, Rivers };
/**
 * @brief The largest WDBII river class a resolution of the rivers keeps: 0 double-lined
 * rivers, 1 permanent major, 2 additional major, 3 additional, 4 minor; 5–7 intermittent
 * (major, additional, minor), 8–10 canals (major, minor, irrigation). A class is thinned by its
 * size on screen: the crude resolution (far views) keeps the great rivers, the full one all.
 */
int riverClassesAt(char resolution);
/**
 * @brief The resolutions of @p kind found in @p folder (GMT's binned_GSHHS_[clihf].nc,
 * binned_border_[clihf].nc or binned_river_[clihf].nc), finest first, each with its
 * Douglas-Peucker tolerance and without the islands and lakes too small to see where that
 * tolerance is within a pixel (and the rivers of classes smaller than riverClassesAt keeps):
 * the crude, low and intermediate read whole, the high and full (Debian's gmt-gshhg-high and
 * -full) opened to be read by cell (GshhgLevel::bins). Empty when none is installed.
 */
Result<std::vector<GshhgLevel>> readGshhgLevels(const std::string& folder, GshhgKind kind);

/**
 * @brief Reads a GeoJSON file: Point, MultiPoint, LineString, MultiLineString, Polygon and
 * MultiPolygon (rings as lines), GeometryCollection, Feature and FeatureCollection; a
 * feature's properties.name becomes its label; a third coordinate is an altitude in metres.
 */
Result<VectorData> readGeoJson(const std::string& path);

/** @brief Meridians and parallels every @p spacingDeg degrees (parallels stop short of the poles). */
std::vector<Polyline> graticuleLines(double spacingDeg);

/**
 * @brief A graticule line's label: a meridian's "30°W", "0°", "180°"; a parallel's "40°N",
 * and the equator's "EQ" (two "0°" side by side where the prime meridian crosses it read as one
 * line labelled twice).
 */
std::string graticuleLabel(int degrees, bool meridian);

/** @brief One end of a drawn segment: 16 bytes. */
struct LineVertex {
  glm::vec3 up;   ///< unit direction from the Earth's centre
  float height;   ///< metres above the sphere (drawn at R + height·k)
};

/**
 * @brief Segment pairs (GL_LINES order) for the polylines: segments are split to at most
 * @p maxStepDeg degrees so they follow the sphere and the terrain; points on the terrain take
 * its drawn elevation from @p terrain (0 m without one).
 */
std::vector<LineVertex> tessellateLines(const std::vector<Polyline>& lines,
                                        const TerrainModel* terrain, double maxStepDeg);

}  // namespace atmo::globe
