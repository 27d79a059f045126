#include "cf_units.hpp"

#include "atmoglobe/data/time_axis.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>
#include <regex>

#include "atmoglobe/core/parse.hpp"

namespace atmo::data {

double lengthUnitMetres(const std::string& u) {
  if (u == "m" || u == "meter" || u == "meters" || u == "metre" || u == "metres" || u == "gpm" ||
      u == "m above sea level")
    return 1.0;
  if (u == "km" || u == "kilometer" || u == "kilometers" || u == "kilometre" || u == "kilometres")
    return 1000.0;
  if (u == "dam" || u == "decameter" || u == "decameters" || u == "decametre" || u == "decametres")
    return 10.0;
  if (u == "ft" || u == "feet" || u == "foot") return 0.3048;
  if (u == "cm") return 0.01;
  return 0.0;
}

namespace {

// Days from 1970-01-01 to a proleptic Gregorian date (Howard Hinnant's algorithm).
long long daysFromCivil(long long y, unsigned m, unsigned d) {
  y -= m <= 2;
  const long long era = (y >= 0 ? y : y - 399) / 400;
  const unsigned yoe = unsigned(y - era * 400);
  const unsigned doy = (153 * (m + (m > 2 ? -3 : 9)) + 2) / 5 + d - 1;
  const unsigned doe = yoe * 365 + yoe / 4 - yoe / 100 + doy;
  return era * 146097 + static_cast<long long>(doe) - 719468;
}

std::string isoFromSeconds(double secondsSinceEpoch) {
  // A time no calendar date can name (NaN, or beyond about nine million years, where the day
  // arithmetic below would overflow) is labelled by its value.
  if (!std::isfinite(secondsSinceEpoch) || std::abs(secondsSinceEpoch) > 3.0e14)
    return fmt::format("{:g} s since 1970-01-01", secondsSinceEpoch);
  const long long total = static_cast<long long>(std::floor(secondsSinceEpoch));
  long long days = total >= 0 ? total / 86400 : -((-total + 86399) / 86400);
  long long rest = total - days * 86400;
  // civil from days
  days += 719468;
  const long long era = (days >= 0 ? days : days - 146096) / 146097;
  const unsigned doe = unsigned(days - era * 146097);
  const unsigned yoe = (doe - doe / 1460 + doe / 36524 - doe / 146096) / 365;
  long long y = static_cast<long long>(yoe) + era * 400;
  const unsigned doy = doe - (365 * yoe + yoe / 4 - yoe / 100);
  const unsigned mp = (5 * doy + 2) / 153;
  const unsigned d = doy - (153 * mp + 2) / 5 + 1;
  const unsigned m = mp < 10 ? mp + 3 : mp - 9;
  y += m <= 2;
  return fmt::format("{:04}-{:02}-{:02}T{:02}:{:02}:{:02}Z", y, m, d, rest / 3600, (rest / 60) % 60,
                     rest % 60);
}

// Seconds per CF time unit; 0 for one this reader does not know (months and years are not
// fixed lengths).
double unitSeconds(const std::string& unit) {
  return unit == "second" || unit == "sec"               ? 1.0
         : unit == "minute" || unit == "min"             ? 60.0
         : unit == "hour" || unit == "hr" || unit == "h" ? 3600.0
         : unit == "day"                                 ? 86400.0
                                                         : 0.0;
}

}  // namespace

// Standard atmosphere (US 1976) pressure → geometric-ish (geopotential) altitude, metres.
double pressureToAltitude(double pa) {
  struct Layer {
    double baseH, baseP, baseT, lapse;
  };
  static const Layer layers[] = {{0.0, 101325.0, 288.15, -0.0065},
                                 {11000.0, 22632.06, 216.65, 0.0},
                                 {20000.0, 5474.889, 216.65, 0.001},
                                 {32000.0, 868.0187, 228.65, 0.0028},
                                 {47000.0, 110.9063, 270.65, 0.0}};
  constexpr double g0 = 9.80665, R = 287.053;
  const Layer* l = &layers[0];
  for (const auto& layer : layers)
    if (pa <= layer.baseP) l = &layer;
  if (l->lapse == 0.0) return l->baseH + R * l->baseT / g0 * std::log(l->baseP / pa);
  return l->baseH + l->baseT / l->lapse * (std::pow(pa / l->baseP, -R * l->lapse / g0) - 1.0);
}

// Beyond half an end cell there is no data: below the ground or above the model top.
void interpolateColumn(const std::vector<double>& zFrom, const std::vector<double>& vFrom,
                       const std::vector<double>& zTo, std::vector<double>& out, ColumnEnds ends) {
  const std::size_t n = zFrom.size();
  const double line = ends == ColumnEnds::ExtendLine ? 1.0 : 0.0;
  out.assign(zTo.size(), std::numeric_limits<double>::quiet_NaN());
  if (n < 2 || vFrom.size() < n) return;  // no column to interpolate in: nothing (NaN)
  for (std::size_t m = 0; m < zTo.size(); ++m) {
    const double z = zTo[m];
    if (std::isnan(z)) continue;
    if (z <= zFrom[0]) {
      const double cell = zFrom[1] - zFrom[0];
      if (zFrom[0] - z <= 0.5 * cell)
        out[m] = vFrom[0] + line * (z - zFrom[0]) / cell * (vFrom[1] - vFrom[0]);
      continue;
    }
    if (z >= zFrom[n - 1]) {
      const double cell = zFrom[n - 1] - zFrom[n - 2];
      if (z - zFrom[n - 1] <= 0.5 * cell)
        out[m] = vFrom[n - 1] + line * (z - zFrom[n - 1]) / cell * (vFrom[n - 1] - vFrom[n - 2]);
      continue;
    }
    const std::size_t k =
        std::size_t(std::upper_bound(zFrom.begin(), zFrom.end(), z) - zFrom.begin());
    // Only a column that does not ascend (the callers refuse those) puts k at an end.
    if (k == 0 || k >= n) continue;
    const double t = (z - zFrom[k - 1]) / (zFrom[k] - zFrom[k - 1]);
    out[m] = vFrom[k - 1] + t * (vFrom[k] - vFrom[k - 1]);  // NaN at either end stays NaN
  }
}

std::optional<double> secondsSinceEpoch(const std::string& text) {
  static const std::regex date(
      R"(^\s*(-?\d{1,6})-(\d{1,2})-(\d{1,2})(?:[ T_](\d{1,2}):(\d{2})(?::(\d{2}))?)?Z?\s*$)");
  std::smatch m;
  if (!std::regex_match(text, m, date)) return std::nullopt;
  const auto y = parseInteger(m[1].str()), mo = parseInteger(m[2].str()), d = parseInteger(m[3].str());
  const auto h = m[4].matched ? parseInteger(m[4].str()) : std::optional<long long>(0);
  const auto mi = m[5].matched ? parseInteger(m[5].str()) : std::optional<long long>(0);
  const auto s = m[6].matched ? parseInteger(m[6].str()) : std::optional<long long>(0);
  if (!y || !mo || !d || !h || !mi || !s || *mo < 1 || *mo > 12 || *d < 1 || *d > 31 || *h > 23 ||
      *mi > 59 || *s > 60)
    return std::nullopt;
  return double(daysFromCivil(*y, unsigned(*mo), unsigned(*d))) * 86400.0 + double(*h) * 3600.0 +
         double(*mi) * 60.0 + double(*s);
}

std::optional<double> isoSeconds(const std::string& text) { return secondsSinceEpoch(text); }

Result<double> stepOfDate(const Dataset& d, const std::string& date, const std::string& option) {
  const auto when = isoSeconds(date);
  if (!when)
    return makeUsageError(fmt::format(
        "{} {}: expected a step index >= 0 or a date and time (YYYY-MM-DD[THH:MM[:SS]][Z], UTC)",
        option, date));
  const auto& labels = d.timeLabels();
  std::vector<double> seconds;
  for (const std::string& l : labels)
    if (const auto s = isoSeconds(l)) seconds.push_back(*s);
  if (labels.empty() || seconds.size() != labels.size())
    return makeUsageError(fmt::format(
        "{} {}: {}'s steps are not dated ({} .. {}); expected a step index 0..{}", option, date,
        d.source(), labels.empty() ? "" : labels.front(), labels.empty() ? "" : labels.back(),
        labels.empty() ? 0 : labels.size() - 1));
  for (std::size_t k = 0; k < seconds.size(); ++k) {
    if (*when == seconds[k]) return double(k);
    if (k + 1 < seconds.size() && *when > seconds[k] && *when < seconds[k + 1])
      return double(k) + (*when - seconds[k]) / (seconds[k + 1] - seconds[k]);
  }
  return makeUsageError(fmt::format("{} {}: outside {}'s time axis, {} .. {}", option, date,
                                    d.source(), labels.front(), labels.back()));
}
TimeAxis cfTimeAxis(const std::string& name, const std::string& units,
                    const std::vector<double>& values) {
  static const std::regex since(
      R"(^\s*(\w+?)s?\s+since\s+(-?\d+)-(\d+)-(\d+)(?:[ T](\d+):(\d+)(?::(\d+(?:\.\d*)?))?)?)");
  TimeAxis out;
  out.axis.name = name;
  out.axis.units = "s";
  std::smatch m;
  double perUnit = 0.0;
  long long originDays = 0;
  double originSeconds = 0.0;
  // A date no number can hold (a year of 20 digits) is not a CF origin: the values are
  // labelled with their units instead.
  std::optional<long long> year, month, day;
  std::optional<double> hours, minutes, seconds;
  if (std::regex_search(units, m, since)) {
    year = parseInteger(m[2].str());
    month = parseInteger(m[3].str());
    day = parseInteger(m[4].str());
    const auto clock = [&](int i) -> std::optional<double> {
      return m[i].matched ? parseNumber(m[i].str()) : 0.0;
    };
    hours = clock(5);
    minutes = clock(6);
    seconds = clock(7);
  }
  if (year && month && day && hours && minutes && seconds && std::abs(*year) < 1000000) {
    perUnit = unitSeconds(m[1].str());
    originDays = daysFromCivil(*year, unsigned(*month), unsigned(*day));
    originSeconds = *hours * 3600.0 + *minutes * 60.0 + *seconds;
  }
  out.cf = perUnit > 0.0;
  for (double t : values) {
    if (perUnit > 0.0) {
      const double s = t * perUnit;
      out.axis.values.push_back(s);
      out.labels.push_back(isoFromSeconds(double(originDays) * 86400.0 + originSeconds + s));
    } else {
      out.axis.values.push_back(t);
      out.labels.push_back(fmt::format("{} {}", t, units));
    }
  }
  out.axis.classify();
  return out;
}

}  // namespace atmo::data
