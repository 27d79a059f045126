#pragma once
/** @file
 * A dataset's time axis by date: ISO 8601 dates and times as seconds, and the (fractional)
 * step of a date on a dataset whose steps are labelled by dates (CF "UNIT since DATE" axes and
 * WRF's Times; the synthetic storm's "hour 01" labels are not dates).
 */
#include <optional>
#include <string>

#include "atmoglobe/core/result.hpp"
#include "atmoglobe/data/dataset.hpp"

namespace atmo::data {

/** @brief Seconds since 1970-01-01T00:00:00Z of "YYYY-MM-DD" or "YYYY-MM-DD[ T_]HH:MM[:SS][Z]"
 * (UTC); nothing when the text is not such a date. */
std::optional<double> isoSeconds(const std::string& text);

/**
 * @brief The 0-based step of @p date on @p dataset's time axis: a whole step where it is one of
 * the steps' times, a fraction between the two around it (what --time's fractions blend). The
 * error (a usage error, naming @p option) says why not: not a date, a time axis without dates,
 * or a date outside the axis (naming its first and last).
 */
Result<double> stepOfDate(const Dataset& dataset, const std::string& date,
                          const std::string& option = "--time");

}  // namespace atmo::data
