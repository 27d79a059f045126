#pragma once
/** @file
 * A vertical section's values as a CF NetCDF-4 file (`atmoglobe section --out FILE.nc`): the
 * samples along the path and the data's levels as the two dimensions, distance, longitude and
 * latitude per sample, the value per level and sample (NaN where missing or off the data).
 * Written atomically: a failed write leaves nothing.
 */
#include <filesystem>
#include <string>
#include <vector>

#include "atmoglobe/core/result.hpp"

namespace atmo::data {

struct SectionTable {
  std::string variable, units, longName;
  std::string source;     ///< the data it was sampled from
  std::string timeLabel;  ///< the data time, as the viewer shows it
  std::string path;       ///< the path's points, "LON,LAT;LON,LAT;..." (degrees)
  std::vector<double> distanceKm, longitudeDeg, latitudeDeg;  ///< per sample
  std::vector<double> altitudeMeters;                         ///< per level, above sea level
  std::vector<float> values;  ///< [level][sample]; NaN: missing or outside the data
};

/** @brief Writes @p table to @p file (checked: sizes agree, at least one sample and level). */
Status writeSectionNetcdf(const SectionTable& table, const std::filesystem::path& file);

}  // namespace atmo::data
