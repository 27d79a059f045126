#include "cli/points.hpp"

#include <fmt/format.h>

#include <cmath>

#include "atmoglobe/core/parse.hpp"
#include "atmoglobe/flow/seeds.hpp"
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

Result<std::array<std::size_t, 3>> parseSeedGrid(const std::string& where, const std::string& text) {
  const auto parts = splitList(text, 'x');
  std::array<std::size_t, 3> n{};
  bool ok = parts.size() == 3;
  for (std::size_t i = 0; ok && i < 3; ++i) {
    const auto v = parseInteger(parts[i]);
    ok = v && *v >= 1 && *v <= 1000;
    if (ok) n[i] = std::size_t(*v);
  }
  if (!ok || n[0] * n[1] * n[2] > kMaxSeeds)
    return makeUsageError(fmt::format("{} '{}': expected NXxNYxNZ, each 1..1000, {} seeds at most",
                                      where, text, kMaxSeeds));
  return n;
}

namespace {

geo::Cartographic cartographicOf(const GeoPoint& p) {
  return geo::Cartographic::fromDegrees(p.lonDeg, p.latDeg, p.altMeters);
}

// "A;B" of a line or a box: two points.
Result<std::pair<geo::Cartographic, geo::Cartographic>> twoPoints(const std::string& where,
                                                                   const std::string& text) {
  auto p = parseGeoPoints(where, text);
  if (!p) return p.error();
  if (p->size() != 2)
    return makeUsageError(fmt::format("{} '{}': expected two points, LON,LAT,ALT_M;LON,LAT,ALT_M", where, text));
  return std::pair{cartographicOf((*p)[0]), cartographicOf((*p)[1])};
}

}  // namespace

Result<std::vector<geo::Cartographic>> parseSeedSpec(const std::string& where, const std::string& text) {
  const bool line = text.rfind("line:", 0) == 0, box = text.rfind("box:", 0) == 0;
  if (!line && !box) {
    auto p = parseGeoPoints(where, text);
    if (!p) return p.error();
    std::vector<geo::Cartographic> out;
    for (const GeoPoint& g : p.value()) out.push_back(cartographicOf(g));
    if (out.size() > kMaxSeeds)
      return makeUsageError(fmt::format("{}: {} seeds, expected {} at most", where, out.size(), kMaxSeeds));
    return out;
  }
  const std::string rest = text.substr(line ? 5 : 4);
  const auto colon = rest.rfind(':');
  if (colon == std::string::npos)
    return makeUsageError(fmt::format("{} '{}': expected {}", where, text,
                                      line ? "line:LON,LAT,ALT_M;LON,LAT,ALT_M:N" : "box:LON,LAT,ALT_M;LON,LAT,ALT_M:NXxNYxNZ"));
  auto ends = twoPoints(where, rest.substr(0, colon));
  if (!ends) return ends.error();
  const std::string count = rest.substr(colon + 1);
  if (line) {
    const auto n = parseInteger(count);
    if (!n || *n < 1 || std::size_t(*n) > kMaxSeeds)
      return makeUsageError(fmt::format("{} '{}': expected a count of 1..{} after the last ':'", where, text, kMaxSeeds));
    return flow::seedsAlong(ends->first, ends->second, std::size_t(*n));
  }
  auto n = parseSeedGrid(where, count);
  if (!n) return n.error();
  return flow::seedsInBox(ends->first, ends->second, (*n)[0], (*n)[1], (*n)[2]);
}

}  // namespace atmo::app
