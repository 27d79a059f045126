#pragma once
/** @file
 * The data model every reader fills (no GL): axes in SI units, variables with their missing-value
 * rule, time steps read one at a time as float arrays, x (longitude) fastest, missing as NaN.
 */
#include <cstddef>
#include <limits>
#include <map>
#include <optional>
#include <memory>
#include <string>
#include <vector>

#include "atmoglobe/core/parse.hpp"
#include "atmoglobe/core/result.hpp"
#include "atmoglobe/geo/extent.hpp"
#include "atmoglobe/geo/grid_rotation.hpp"
#include "atmoglobe/geo/lattice.hpp"

namespace atmo::data {

/** @brief The one time label of a file without a time axis (its one step). */
inline constexpr const char* kNoTimeAxisLabel = "(no time axis)";

/** @brief A coordinate axis. Values in SI: radians (lon, lat), metres (vertical), seconds (time).
 */
struct Axis {
  std::string name;
  std::string units;  ///< units of `values` (SI), e.g. "rad", "m", "s"
  std::vector<double> values;
  bool uniform = true;  ///< equal spacing within 1e-6 of a step
  /** @brief The file's axis increases with index (data is always served ascending). */
  bool ascending = true;
  bool wraps = false;  ///< longitude only: the axis covers 360° and wraps around

  std::size_t size() const { return values.size(); }
  /** @brief Fills uniform/ascending from the values (monotonic values assumed). */
  void classify();
};

/** @brief How the vertical coordinate was given in the file (altitude is always what we store). */
/** TerrainFollowing: each column has its own level heights (WRF's eta levels, from geopotential). */
enum class VerticalKind { Height, Pressure, Depth, Hybrid, TerrainFollowing };
/**
 * @brief Pressure (Pa) → altitude (m) in the US standard atmosphere 1976: how pressure levels
 * become the altitudes of Dataset::vertical() (and where a slice at a pressure level lies).
 */
double pressureToAltitude(double pa);
/** @brief "height", "pressure", "depth", "hybrid" or "terrain-following". */
const char* toString(VerticalKind kind);

/** @brief A 3D (per time step) variable. */
struct Variable {
  std::string name;
  std::string longName;
  std::string units;
  std::vector<std::string> dims;  ///< slowest first, as in the file, e.g. {"time","z","y","x"}
  /** @brief Nominal value range (from the file's attributes or the generator), NaN if unknown. */
  double nominalMin = std::numeric_limits<double>::quiet_NaN();
  double nominalMax = std::numeric_limits<double>::quiet_NaN();
  /** @brief How missing values are recognised, in words (for `info` and docs). */
  std::string missingRule;
  /** @brief The CF standard_name where the file gives one (what the default colours follow). */
  std::string standardName;
};

/** @brief One step of one variable: nx·ny·nz floats, index x + nx·(y + ny·z), NaN = missing. */
struct Field {
  Field() = default;
  Field(std::size_t x, std::size_t y, std::size_t z, std::vector<float> v,
        std::shared_ptr<const std::vector<float>> h = nullptr)
      : nx(x), ny(y), nz(z), values(std::move(v)), heights(std::move(h)) {}
  std::size_t nx = 0, ny = 0, nz = 0;
  std::vector<float> values;
  /** @brief Where each column has its own levels (Dataset::columnLevels()): the height of
   * every node, metres above sea level, laid out as `values` (the step's, shared by its
   * variables; finite everywhere: a column the step has no data for stands on levels its
   * reader chose, a moving nest's on the nearest step's). Null where the levels are
   * Dataset::vertical()'s. */
  std::shared_ptr<const std::vector<float>> heights;
};

/**
 * @brief A box of a grid's columns: @p nx points from @p x0 across (modulo the axis where the
 * longitude wraps: a window may run over the seam) and @p ny rows from @p y0, every level.
 */
struct ColumnWindow {
  std::size_t x0 = 0, nx = 0, y0 = 0, ny = 0;
  std::size_t columns() const { return nx * ny; }
  bool operator==(const ColumnWindow&) const = default;
};

/** @brief Statistics of one field: min/max over valid values and the missing fraction. */
struct FieldStats {
  double min = std::numeric_limits<double>::quiet_NaN();
  double max = std::numeric_limits<double>::quiet_NaN();
  double missingFraction = 0.0;
};
FieldStats computeStats(const Field& field);

/** @brief An opened dataset. Reading a step may take time. Reads may come from two threads at
 * once (the viewer's stream and a still view's detail): NetCDF calls hold netcdfMutex(), a
 * reader's own caches their own lock. */
class Dataset {
 public:
  virtual ~Dataset() = default;

  /** @brief What was opened, e.g. a path or "synthetic:isabel". */
  const std::string& source() const { return source_; }
  const Axis& longitude() const { return lon_; }
  const Axis& latitude() const { return lat_; }
  /** @brief Altitude of each level in metres (negative below sea level: depths); where each
   * column has its own levels (columnLevels()), each level's mean height over the columns
   * of step 0, for labels only: the samplers take a point's level from its column. */
  const Axis& vertical() const { return vertical_; }
  /** @brief Each column has its own levels, sampled where the model put them (WRF's
   * terrain-following levels, kept unless `--resample`): every step's Field::heights gives
   * them, and a point's fractional level is found in its column, linear in height between
   * levels; below a column's first level and above its last there is no data. */
  bool columnLevels() const { return columnLevels_; }
  /** @brief The lowest and highest height any level of any step reaches (metres): the
   * vertical axis' ends, or for column levels (columnLevels()) step 0's lowest first level
   * and highest last level, widened by kColumnLevelMargin of the span for the other steps. */
  std::pair<double, double> levelBounds() const;
  /** @brief Column levels' bounds are widened by this share of their span, for the steps
   * after 0 (WRF: the top is a pressure, whose height moves by tens of metres an hour; the
   * lowest level stands on the fixed ground). A later step beyond it is refused, named. */
  static constexpr double kColumnLevelMargin = 0.02;
  VerticalKind verticalKind() const { return verticalKind_; }
  /** @brief Time of each step in seconds since timeOrigin, and a label per step. */
  const Axis& time() const { return time_; }
  const std::vector<std::string>& timeLabels() const { return timeLabels_; }
  /** @brief The extent of the grid's own longitude and latitude: geographic, or about the
   * grid's rotated pole where gridRotation() is not the identity. */
  const geo::GeoExtent& extent() const { return extent_; }
  /** @brief Earth-centred axes → the axes longitude() and latitude() are counted in: the
   * identity, or a rotated pole's turn (CF rotated_latitude_longitude; geo/grid_rotation.hpp).
   * The grid is served in its own coordinates, never resampled onto geographic ones. */
  const geo::GridRotation& gridRotation() const { return gridRotation_; }
  /** @brief Where the columns lie on a cone's plane (geo/lattice.hpp: WRF's Lambert and polar
   * stereographic grids, kept as the model wrote them): longitude() and latitude() are then
   * the lattice's x and y, metres on the plane, and extent() the geographic box of its
   * outline. Empty for a lon/lat grid (plain or rotated). */
  std::optional<geo::Lattice> lattice() const;
  /** @brief The geographic longitude and latitude of column (@p i, @p j) (height 0): through
   * the lattice's projection, or the axes' values turned by gridRotation(). */
  geo::Cartographic columnAt(std::size_t i, std::size_t j) const;
  const std::vector<Variable>& variables() const { return variables_; }

  /** @brief Assumptions made while opening (one line each), for the user to see. */
  const std::vector<std::string>& warnings() const { return warnings_; }

  /** @brief The error of serving the file's grid on these axes: column-dependent levels
   * (hybrid, geopotential, terrain-following) on one vertical axis, or a projected grid on
   * longitude/latitude axes. Measured as a round trip on the file's own nodes. */
  struct Resampling {
    std::string method;    ///< what was done, one line
    std::string variable;  ///< the variable the error was measured on (step 0)
    double rms = 0.0, max = 0.0;  ///< in the variable's units
    double range = 0.0;           ///< the variable's value range, for scale
  };
  using VerticalResampling = Resampling;
  /** @brief Set when the vertical axis was resampled or averaged at load. */
  const std::optional<Resampling>& verticalResampling() const { return resampling_; }
  /** @brief Set when a projected grid (Lambert, polar stereographic) was resampled onto the
   * longitude/latitude axes. */
  const std::optional<Resampling>& horizontalResampling() const { return horizontal_; }

  /** @brief How a model grid on a map projection was placed (WRF's, and CF's on a plane or
   * about a rotated pole), for `info`. */
  struct MapGrid {
    std::string projection;  ///< e.g. "Mercator (MAP_PROJ 3): true latitude 0°, ..."
    double dxMeters = 0.0, dyMeters = 0.0;
    std::size_t nx = 0, ny = 0;  ///< mass points of the file's grid (one step)
    /** @brief Worst distance between a node placed by the projection and the file's 2D
     * coordinates there (coordinates), over every step: metres and grid cells. */
    double worstMeters = 0.0, worstCells = 0.0;
    /** @brief The file's 2D coordinates the nodes were checked against ("XLAT/XLONG", or a CF
     * file's "'lat'/'lon'"); checked false where the file has none (nothing to check). */
    std::string coordinates = "XLAT/XLONG";
    bool checked = true;
    /** @brief Distinct placements over the steps (> 1: a moving nest). */
    std::size_t placements = 1;
    /** @brief True when the grid is served as it is (a lattice of the axes, no resampling). */
    bool exact = true;
  };
  const std::optional<MapGrid>& mapGrid() const { return mapGrid_; }

  /**
   * @brief The ground's height above sea level under each column of the grid (nx·ny, x
   * fastest), metres, where the data says where its ground is (the synthetic Isabel's
   * terrain); empty otherwise. Slices above ground stand on it.
   */
  const std::vector<float>& groundHeight() const { return groundMeters_; }
  /** @brief Where groundHeight() came from, for messages ("the synthetic terrain"). */
  const std::string& groundSource() const { return groundSource_; }

  /** @brief The variable of that name; the error lists the valid names. */
  Result<const Variable*> variable(const std::string& name) const;
  /** @brief Reads step @p step of @p variable; missing values are NaN. */
  virtual Result<Field> readStep(const std::string& variable, std::size_t step) const = 0;
  /**
   * @brief Levels @p first … @p first + @p count − 1 of one step (nz = count). Readers that can
   * read less than a whole step do; the default reads the step and slices it.
   */
  virtual Result<Field> readLevels(const std::string& variable, std::size_t step,
                                   std::size_t first, std::size_t count) const;
  /**
   * @brief The columns @p window of levels @p first … @p first + @p count − 1 of one step
   * (nx, ny the window's). Readers that can read a part of a level do (a NetCDF hyperslab, the
   * level cache's rows); the default reads a slab of levels at a time and keeps the window, so
   * its memory is the window and one slab, never the step.
   */
  virtual Result<Field> readWindow(const std::string& variable, std::size_t step,
                                   const ColumnWindow& window, std::size_t first,
                                   std::size_t count) const;
  /**
   * @brief The levels one chunk of @p variable's file holds, from level 0 (a netCDF-4 file's
   * chunking); 0 where it has none. A compressed chunk read in parts is decompressed once for
   * each part, so slabs of levels read a whole number of chunks (levelSlab()).
   */
  virtual std::size_t levelsPerChunk(const std::string& variable) const {
    (void)variable;
    return 0;
  }
  /** @brief The levels a slab read of @p variable holds: about @p bytes of one step's levels
   * (one level at least), a whole number of its chunks where the file has them and a chunk's
   * levels are within 1 GiB, the step's levels at most. */
  std::size_t levelSlab(const std::string& variable, std::size_t bytes = std::size_t(64) << 20) const;

 protected:
  Dataset() : extent_(geo::GeoExtent::global()) {}
  /** @brief Step @p step and levels @p first … @p first + @p count − 1 lie within the data's
   * (a readLevels' arguments); the error names the source and the valid range. */
  Status checkLevels(std::size_t step, std::size_t first, std::size_t count) const;
  /** @brief Takes @p d's description (source, axes, times, extent, variables, warnings,
   * resampling, map grid, ground): a dataset that serves another's data in another form (a
   * level of it, a window of it) then changes what differs. */
  void describeAs(const Dataset& d);
  /** @brief And @p window lies within the grid (across the seam only where it wraps). */
  Status checkWindow(const ColumnWindow& window) const;
  /** @brief Serves the levels in their columns (columnLevels()), the bounds from step 0's
   * node @p heights (nx·ny·nz, x fastest, levels ascending) widened by kColumnLevelMargin. */
  void keepColumnLevels(const std::vector<float>& heights, std::size_t nx, std::size_t ny,
                        std::size_t nz);
  /** @brief Step @p step's node @p heights within the bounds keepColumnLevels() set; the
   * error names the first column (i, j) beyond them. */
  Status checkColumnBounds(const std::vector<float>& heights, std::size_t nx, std::size_t ny,
                           std::size_t nz, std::size_t step) const;
  std::string source_;
  Axis lon_, lat_, vertical_, time_;
  VerticalKind verticalKind_ = VerticalKind::Height;
  std::vector<std::string> timeLabels_;
  geo::GeoExtent extent_;
  geo::GridRotation gridRotation_;
  /** @brief The cone a lattice lies on (lattice()); its nodes are the axes' values. */
  std::optional<geo::MapProjection> latticeProjection_;
  std::vector<Variable> variables_;
  std::vector<std::string> warnings_;
  std::optional<Resampling> resampling_, horizontal_;
  std::optional<MapGrid> mapGrid_;
  std::vector<float> groundMeters_;
  std::string groundSource_;
  bool columnLevels_ = false;
  /** @brief Column levels' bounds (levelBounds()). */
  double columnBottom_ = 0.0, columnTop_ = 0.0;
  /** @brief Variables found but not usable, with the reason (e.g. "has 2 dimensions ..."). */
  std::map<std::string, std::string> unsupported_;
};

/** @brief Copies @p window's columns of every level of @p from (a whole grid's levels) into
 * @p to (the window's grid) from its level @p toLevel on. */
void copyWindow(const Field& from, const ColumnWindow& window, Field& to, std::size_t toLevel);

/**
 * @brief The variable drawn where none is asked for: QCLOUD where @p dataset has it (Isabel's
 * and WRF's cloud water), else its first usable (3D) variable in the file's order; empty where
 * it has none.
 */
std::string defaultVariable(const Dataset& dataset);

/**
 * @brief Bytes of values this process has read from data files and the level cache, all
 * threads, since it started (the file's own bytes per value: a packed short counts 2). What a
 * view costs in reading: the benchmark's scale suite reports it per picture.
 */
std::uint64_t bytesRead();
/** @brief Adds @p bytes to bytesRead() (each reader, after a read that succeeded). */
void countRead(std::uint64_t bytes);

/** @brief Grid dimensions, e.g. from `--grid 64x64x20`. */
struct GridSize {
  /** @brief Points per axis a synthetic grid may have. */
  static constexpr Limits<long long> kPointsPerAxis{2, 4096};
  std::size_t nx = 500, ny = 500, nz = 100;
  /** @brief Parses "NXxNYxNZ" (each within kPointsPerAxis). */
  static Result<GridSize> parse(const std::string& text);
};

/** @brief Options for openDataset. */
struct OpenOptions {
  /** @brief Grid of the synthetic dataset (ignored for files). */
  GridSize syntheticGrid;
  /** @brief Resample what is kept as the model wrote it (`--resample`): a grid on a cone's
   * lattice (WRF's Lambert, polar stereographic; Dataset::lattice()) onto longitude/latitude
   * axes, and terrain-following levels (Dataset::columnLevels()) onto fixed heights. */
  bool resample = false;
};

/**
 * @brief Opens DATA: "synthetic:isabel", a folder of Isabel raw bricks, or a CF NetCDF file.
 * Errors are one line naming the path and the problem.
 */
Result<std::unique_ptr<Dataset>> openDataset(const std::string& spec,
                                             const OpenOptions& options = {});

/**
 * @brief Opens the 2D longitude/latitude fields of a CF NetCDF file (terrain, e.g. etopo20's
 * ROSE) with the same reader and rules as openDataset: one level at 0 m, one time step.
 */
Result<std::unique_ptr<Dataset>> openSurfaceNetcdf(const std::string& path);

/** @brief What DATA opened as: a volume's dataset, or a file's 2D fields where it has no 3D
 * field (drawn over the ground). */
struct OpenedData {
  std::unique_ptr<Dataset> dataset;
  bool fieldsOnly = false;
  /** @brief Why it did not open as a volume (fieldsOnly), for the log. */
  std::string volumeError;
};
/**
 * @brief openDataset, or where a file does not open as a volume, openSurfaceNetcdf: a file of
 * 2D fields only (SST, sea ice, surface pressure) opens as those. Where neither opens, the
 * volume's error with the 2D fields' reason after it ("; as 2D fields: ...") where that
 * differs.
 */
Result<OpenedData> openDataOrFields(const std::string& spec, const OpenOptions& options = {});

}  // namespace atmo::data
