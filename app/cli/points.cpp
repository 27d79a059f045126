#include "cli/points.hpp"

#include <fmt/format.h>

#include <cmath>

#include "atmoglobe/core/parse.hpp"
#include "atmoglobe/geo/camera.hpp"

namespace atmo::app {

Result<GeoPoint> parseGeoPoint(const std::string& where, const std::string& text) {
  auto v = parseNumberList(where, text, 3, "LON,LAT,ALT_M (degrees, degrees, metres)");
  if (!v) return makeUsageError(v.error().message);
  const GeoPoint p{(*v)[0], (*v)[1], (*v)[2]};
  if (std::abs(p.lonDeg) > geo::kMaxTurnDegrees)
    return makeUsageError(fmt::format("{} '{}': longitude {} beyond ±{}", where, text, p.lonDeg,
                                      geo::kMaxTurnDegrees));
  if (std::abs(p.latDeg) > 90.0)
    return makeUsageError(
        fmt::format("{} '{}': latitude {} outside −90..90", where, text, p.latDeg));
  return p;
}

Result<std::vector<GeoPoint>> parseGeoPoints(const std::string& where, const std::string& text) {
  std::vector<GeoPoint> out;
  for (const std::string& one : splitList(text, ';')) {
    auto p = parseGeoPoint(where, one);
    if (!p) return p.error();
    out.push_back(p.value());
  }
  if (out.empty())
    return makeUsageError(fmt::format("{} '{}': expected LON,LAT,ALT_M;... (one point at least)", where, text));
  return out;
}

}  // namespace atmo::app
