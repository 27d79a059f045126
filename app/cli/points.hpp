#pragma once
// Points given on the command line as "LON,LAT,ALT_M" (degrees, degrees, metres above sea
// level): probe's --at and --points, trace's seeds.
#include <array>
#include <string>
#include <vector>

#include "atmoglobe/core/result.hpp"
#include "atmoglobe/geo/earth.hpp"

namespace atmo::app {

struct GeoPoint {
  double lonDeg = 0.0, latDeg = 0.0, altMeters = 0.0;
};

/** One "LON,LAT,ALT_M", checked (longitude within ±geo::kMaxTurnDegrees, latitude −90..90);
 * the usage error names @p where and the text. */
Result<GeoPoint> parseGeoPoint(const std::string& where, const std::string& text);
/** "LON,LAT,ALT_M;LON,LAT,ALT_M;..." (one at least); errors name @p where and the point. */
Result<std::vector<GeoPoint>> parseGeoPoints(const std::string& where, const std::string& text);

/** "NXxNYxNZ" seeds over a box, each 1..1000 and kMaxSeeds in all; errors name @p where. */
Result<std::array<std::size_t, 3>> parseSeedGrid(const std::string& where, const std::string& text);
/** The most seeds one trace or picture starts lines from. */
inline constexpr std::size_t kMaxSeeds = 100000;
/**
 * Seeds as one option's text: "LON,LAT,ALT_M;..." (points), "line:A;B:N" (N points along the
 * great circle from A to B) or "box:A;B:NXxNYxNZ" (a grid over the box between corners A and
 * B), each point LON,LAT,ALT_M. Errors name @p where and what was expected.
 */
Result<std::vector<geo::Cartographic>> parseSeedSpec(const std::string& where, const std::string& text);

}  // namespace atmo::app
