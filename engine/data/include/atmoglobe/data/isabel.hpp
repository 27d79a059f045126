#pragma once
#include <cstdint>
#include <optional>
/** @file
 * Hurricane Isabel (IEEE Visualization 2004 contest), as docs/DATA.md describes it: the grid, the
 * variables and their ranges, the raw brick format, and the built-in synthetic storm on that grid.
 */
#include <filesystem>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "atmoglobe/data/dataset.hpp"

namespace atmo::data::isabel {

/** @brief Grid of the real data: 500×500×100, 83°W→62°W, 23.7°N→41.7°N, 0.035→19.835 km. */
inline constexpr double kWestDeg = -83.0, kEastDeg = -62.0, kSouthDeg = 23.7, kNorthDeg = 41.7;
inline constexpr double kBottomMeters = 35.0, kTopMeters = 19835.0;
inline constexpr std::size_t kSteps = 48;
/** @brief The value Isabel stores in below-ground voxels. */
inline constexpr float kBelowGround = 1.0e35f;

/** @brief One Isabel variable with its units and value range (docs/DATA.md). */
struct VariableInfo {
  const char* name;
  const char* longName;
  const char* units;
  double min, max;
};
/** @brief The variables the synthetic storm generates (Isabel's 13 plus wind speed). */
const std::vector<VariableInfo>& variables();

/** @brief Axes of the Isabel grid resampled to @p grid (same extent and altitude range). */
void fillAxes(const GridSize& grid, Axis& lon, Axis& lat, Axis& vertical);

/** @brief The seed `synthetic:isabel:detail` uses when none is given. */
inline constexpr std::uint32_t kDefaultDetailSeed = 1;

/**
 * @brief The built-in synthetic hurricane: deterministic, analytic, 48 hourly steps on the Isabel
 * grid (or a smaller copy), generated on demand. With @p detailSeed, grid-scale structure is
 * added (docs/DATA.md): hydrometeors broken into cells with edges a cell or two wide by a
 * seeded noise field with a k^−5/3 spectrum, and narrow updraft cores in W. Its source is then
 * "synthetic:isabel:detail=SEED".
 */
std::unique_ptr<Dataset> openSynthetic(const GridSize& grid,
                                       std::optional<std::uint32_t> detailSeed = std::nullopt);

/** @brief Opens a folder of `VARfNN.bin` / `VARfNN.bin.gz` files (any subset). */
Result<std::unique_ptr<Dataset>> openRawFolder(const std::filesystem::path& folder);

/** @brief Progress callback: done and total units of work. */
using Progress = std::function<void(std::size_t done, std::size_t total)>;

/**
 * @brief Writes steps [firstStep, lastStep] (0-based) of @p variables of @p dataset as Isabel raw
 * bricks `VARfNN.bin` (NN = step + 1): big-endian float32, x fastest, NaN written as 1.0e35.
 * A grid other than 500×500×100 also gets `isabel-grid.txt` ("NX NY NZ") so the reader knows it.
 * Each file is written atomically.
 */
Status writeRaw(const Dataset& dataset, const std::filesystem::path& folder,
                const std::vector<std::string>& variables, std::size_t firstStep,
                std::size_t lastStep, const Progress& progress = {});

/** @brief How writeNetcdf lays a dataset out: its title, time units and chunks. */
struct NetcdfLayout {
  std::string title = "atmoglobe synthetic hurricane on the Hurricane Isabel grid";
  /** @brief CF units of the time axis; the dataset's times (s) are written in its hours. */
  std::string timeUnits = "hours since 2003-09-17 00:00:00";
  /** @brief A chunk's levels, rows and columns (0: the whole axis). Steps are written a chunk's
   * levels at a time, so a step larger than memory is never held whole; 256 × 256 columns a
   * chunk, so that the part of a large grid a view needs (Dataset::readWindow) decompresses
   * little more than itself. */
  std::size_t chunkLevels = 10, chunkRows = 256, chunkColumns = 256;
};

/**
 * @brief Writes steps [firstStep, lastStep] of @p variables as one CF NetCDF-4 file (deflated,
 * float, _FillValue 1.0e35 for missing, time in the layout's hours), atomically. Progress
 * counts slabs of the layout's chunk levels.
 */
Status writeNetcdf(const Dataset& dataset, const std::filesystem::path& file,
                   const std::vector<std::string>& variables, std::size_t firstStep,
                   std::size_t lastStep, const Progress& progress = {},
                   const NetcdfLayout& layout = {});

}  // namespace atmo::data::isabel
