#pragma once
// Points given on the command line as "LON,LAT,ALT_M" (degrees, degrees, metres above sea
// level): probe's --at and --points, trace's seeds.
#include <string>
#include <vector>

#include "atmoglobe/core/result.hpp"

namespace atmo::app {

struct GeoPoint {
  double lonDeg = 0.0, latDeg = 0.0, altMeters = 0.0;
};

/** One "LON,LAT,ALT_M", checked (longitude within ±geo::kMaxTurnDegrees, latitude −90..90);
 * the usage error names @p where and the text. */
Result<GeoPoint> parseGeoPoint(const std::string& where, const std::string& text);
/** "LON,LAT,ALT_M;LON,LAT,ALT_M;..." (one at least); errors name @p where and the point. */
Result<std::vector<GeoPoint>> parseGeoPoints(const std::string& where, const std::string& text);

}  // namespace atmo::app
