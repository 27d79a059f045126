#pragma once
/** @file
 * Streamlines and trajectories as files others read (`atmoglobe trace --out`): a CSV table, one
 * row a point (`line,t_s,lon,lat,alt_m`, the variables sampled, and `end`, why the line stopped,
 * on each line's last row), and a CF discrete sampling geometry NetCDF-4 file (featureType
 * trajectory, contiguous ragged array: `rowSize` points per line). Both written atomically: a
 * failed write leaves nothing.
 */
#include <filesystem>
#include <string>
#include <vector>

#include "atmoglobe/core/result.hpp"

namespace atmo::data {

struct TrajectoryTable {
  std::string source;       ///< the data the wind came from
  std::string releaseTime;  ///< the data time the seeds were released at, as the viewer shows it
  std::string kind;         ///< "streamlines" or "pathlines"
  std::string method;       ///< the integrator, one line (for the file's history)
  std::vector<std::size_t> rowSize;  ///< points per line
  std::vector<std::string> ends;     ///< per line: why it stopped (flow::describe)
  /** @brief Per point, the lines' points one after another. */
  std::vector<double> timeSeconds, longitudeDeg, latitudeDeg, altitudeMeters;
  struct Column {
    std::string name, units;
    std::vector<double> values;  ///< per point; NaN: missing or outside the data
  };
  std::vector<Column> columns;  ///< the wind and the variables sampled
};

/** @brief Checks that @p table's sizes agree (a programmer's or a caller's mistake named). */
Status checkTable(const TrajectoryTable& table);
/** @brief The table as CSV (checked first). */
Status writeTrajectoryCsv(const TrajectoryTable& table, const std::filesystem::path& file);
/** @brief The table as CF trajectory NetCDF-4 (checked first). */
Status writeTrajectoryNetcdf(const TrajectoryTable& table, const std::filesystem::path& file);

}  // namespace atmo::data
