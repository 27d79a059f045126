#pragma once
// Private to engine/data: the physical conventions the CF reader applies: the US standard
// atmosphere for pressure levels, column interpolation for column-dependent levels, and CF
// time units to ISO dates.
#include <optional>
#include <string>
#include <vector>

#include "atmoglobe/data/dataset.hpp"

namespace atmo::data {

/** Metres per unit of a length's (lower-case) units; 0 when they are not a length. "gpm"
 * (geopotential metres, GRIB's) counts as metres; units given empty or "1" are none. */
double lengthUnitMetres(const std::string& u);

/** What a column holds within half an end cell beyond its ends. */
enum class ColumnEnds {
  ExtendLine,  ///< the end cell's line, extended (hybrid levels)
  HoldValue    ///< the end value: nothing overshoots the inputs (WRF's humidity stays ≤ 100 %)
};
/**
 * Linear interpolation of a column given at ascending heights zFrom onto heights zTo. Outside
 * the column by up to half its end cell, @p ends decides; beyond, NaN.
 */
void interpolateColumn(const std::vector<double>& zFrom, const std::vector<double>& vFrom,
                       const std::vector<double>& zTo, std::vector<double>& out,
                       ColumnEnds ends = ColumnEnds::ExtendLine);

/** Seconds since 1970-01-01T00:00:00Z of "YYYY-MM-DD[[ T_]HH:MM[:SS]][Z]" (WRF's Times, ISO);
 * nothing when the text is not such a date. */
std::optional<double> secondsSinceEpoch(const std::string& text);

/** A time axis in seconds and a label per step. */
struct TimeAxis {
  Axis axis;
  std::vector<std::string> labels;
  bool cf = false;  ///< the units were CF's "UNIT since DATE" (labels are ISO times)
};
/**
 * CF time: "UNIT since DATE[ TIME]" (second, minute, hour, day) gives seconds and ISO labels;
 * anything else (or a date no number can hold) keeps the values, labelled with their units.
 */
TimeAxis cfTimeAxis(const std::string& name, const std::string& units,
                    const std::vector<double>& values);

}  // namespace atmo::data
