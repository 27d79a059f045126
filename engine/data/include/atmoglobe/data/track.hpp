#pragma once
/** @file
 * The storm track: per time step, where the near-surface pressure is lowest.
 */
#include <string>
#include <vector>

#include "atmoglobe/core/result.hpp"
#include "atmoglobe/data/dataset.hpp"

namespace atmo::data {

/** @brief The storm centre at one step. */
struct TrackPoint {
  std::size_t step = 0;
  double longitudeDeg = 0.0, latitudeDeg = 0.0;
  double value = 0.0;  ///< the pressure there, in the variable's units
  std::string label;   ///< the step's time label
};

struct StormTrack {
  std::string variable;  ///< the pressure variable used
  std::vector<TrackPoint> points;
};

/** @brief Pressure variables tried, in order, when none is named. */
inline const std::vector<std::string> kTrackPressureNames = {"P", "PSFC", "ps", "slp", "msl",
                                                               "psl", "pres"};

/**
 * @brief For each step, the column whose lowest valid value among the lowest @p levels levels
 * is smallest (the storm's centre of low pressure). Errors when the
 * dataset has none of the pressure variables (or not @p variable, when named).
 */
Result<StormTrack> computeTrack(const Dataset& dataset, const std::string& variable = "",
                                std::size_t levels = 3);

}  // namespace atmo::data
