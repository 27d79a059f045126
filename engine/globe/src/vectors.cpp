#include "atmoglobe/globe/vectors.hpp"

#include <fmt/format.h>
#include <netcdf.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "atmoglobe/data/netcdf_lock.hpp"
#include "atmoglobe/geo/earth.hpp"

namespace atmo::globe {

namespace {

// One netCDF file, closed on every path out.
struct NcFile {
  int id = -1;
  ~NcFile() {
    if (id >= 0) nc_close(id);
  }
};

Result<std::vector<int>> readInts(int nc, const std::string& path, const char* name) {
  int var = -1;
  if (nc_inq_varid(nc, name, &var) != NC_NOERR)
    return makeError(fmt::format("{}: no variable '{}' (expected GSHHG's binned format)", path, name));
  int dims = 0;
  nc_inq_varndims(nc, var, &dims);
  int dim = -1;
  if (dims != 1 || nc_inq_vardimid(nc, var, &dim) != NC_NOERR)
    return makeError(fmt::format("{}: '{}' is not 1D", path, name));
  std::size_t len = 0;
  nc_inq_dimlen(nc, dim, &len);
  std::vector<int> v(len);
  if (len > 0 && nc_get_var_int(nc, var, v.data()) != NC_NOERR)
    return makeError(fmt::format("{}: reading '{}' failed", path, name));
  return v;
}

// True for a closed ring that the file's simplification squashed into a stroke (lakes and
// islets of a few points at the coarse resolutions): its area is under a tenth of a square's
// with the same perimeter. Drawn, such rings read as stray dashes.
bool collapsed(const std::vector<glm::dvec3>& ring) {
  // The files close rings to within a few of their 16-bit steps, not exactly.
  if (ring.size() < 3 || std::abs(ring.front().x - ring.back().x) > 0.02 ||
      std::abs(ring.front().y - ring.back().y) > 0.02)
    return false;
  const double c = std::cos(geo::radians(ring.front().y));
  double area = 0.0, perimeter = 0.0;
  for (std::size_t i = 1; i < ring.size(); ++i) {
    const double x0 = ring[i - 1].x * c, y0 = ring[i - 1].y, x1 = ring[i].x * c, y1 = ring[i].y;
    area += x0 * y1 - x1 * y0;
    perimeter += std::hypot(x1 - x0, y1 - y0);
  }
  return 0.5 * std::abs(area) < 0.1 * perimeter * perimeter / 16.0;
}

// Per segment: its point count, its level and (shorelines) the area of its polygon, km².
struct SegmentTable {
  std::vector<int> counts, levels;
  std::vector<double> areaKm2;
};

// Shorelines pack the point count and level into one word; borders store them apart.
Result<SegmentTable> readSegmentTable(int id, const std::string& path) {
  SegmentTable t;
  int infoVar = -1;
  if (nc_inq_varid(id, "Embedded_npts_levels_exit_entry_for_a_segment", &infoVar) != NC_NOERR) {
    auto n = readInts(id, path, "N_points_for_a_segment");
    if (!n) return n.error();
    auto l = readInts(id, path, "Hierarchial_level_of_a_segment");
    if (!l) return l.error();
    t.counts = n.value();
    t.levels = l.value();
    return t;
  }
  auto info = readInts(id, path, "Embedded_npts_levels_exit_entry_for_a_segment");
  if (!info) return info.error();
  for (int word : info.value()) {
    const unsigned u = unsigned(word);
    t.counts.push_back(int(u >> 9));
    t.levels.push_back(int((u >> 6) & 7u));
  }
  auto ids = readInts(id, path, "Id_of_GSHHS_ID");
  if (!ids) return ids.error();
  int areaVar = -1, areaDim = -1;
  std::size_t polygons = 0;
  if (nc_inq_varid(id, "The_km_squared_area_of_polygons", &areaVar) != NC_NOERR)
    return makeError(fmt::format("{}: no variable 'The_km_squared_area_of_polygons'", path));
  if (nc_inq_vardimid(id, areaVar, &areaDim) != NC_NOERR ||
      nc_inq_dimlen(id, areaDim, &polygons) != NC_NOERR)
    return makeError(fmt::format("{}: cannot read the size of the polygon areas", path));
  std::vector<double> areas(polygons);
  if (polygons > 0 && nc_get_var_double(id, areaVar, areas.data()) != NC_NOERR)
    return makeError(fmt::format("{}: reading polygon areas failed", path));
  for (int polygon : ids.value()) {
    if (polygon < 0 || std::size_t(polygon) >= polygons)
      return makeError(fmt::format("{}: segment names polygon {} of {}", path, polygon, polygons));
    t.areaKm2.push_back(std::abs(areas[std::size_t(polygon)]));
  }
  return t;
}

}  // namespace

Result<std::vector<Polyline>> readGshhg(const std::string& path, int maxLevel,
                                        double minAreaKm2) {
  const std::lock_guard lock(data::netcdfMutex());
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec))
    return makeError(fmt::format("{}: no such file", path));
  NcFile f;
  if (const int s = nc_open(path.c_str(), NC_NOWRITE, &f.id); s != NC_NOERR)
    return makeError(fmt::format("{}: cannot open as netCDF: {}", path, nc_strerror(s)));
  auto binMinutes = readInts(f.id, path, "Bin_size_in_minutes");
  auto binsX = readInts(f.id, path, "N_bins_in_360_longitude_range");
  auto firstSegment = readInts(f.id, path, "Id_of_first_segment_in_a_bin");
  auto segmentCount = readInts(f.id, path, "N_segments_in_a_bin");
  auto firstPoint = readInts(f.id, path, "Id_of_first_point_in_a_segment");
  auto dx = readInts(f.id, path, "Relative_longitude_from_SW_corner_of_bin");
  auto dy = readInts(f.id, path, "Relative_latitude_from_SW_corner_of_bin");
  for (const auto* r : {&binMinutes, &binsX, &firstSegment, &segmentCount, &firstPoint, &dx, &dy})
    if (!*r) return r->error();
  auto table = readSegmentTable(f.id, path);
  if (!table) return table.error();
  const std::vector<int>& counts = table->counts;
  const std::vector<int>& levels = table->levels;
  const std::vector<double>& segmentArea = table->areaKm2;
  const double binDeg = binMinutes.value().at(0) / 60.0;
  const int nx = binsX.value().at(0);
  if (!(binDeg > 0.0) || nx <= 0 || std::abs(binDeg * nx - 360.0) > 1e-6)
    return makeError(fmt::format("{}: bins of {} degrees × {} do not span 360 degrees", path,
                                 binDeg, nx));
  const auto& segFirst = firstSegment.value();
  const auto& segN = segmentCount.value();
  const auto& ptFirst = firstPoint.value();
  const auto& px = dx.value();
  const auto& py = dy.value();
  if (segN.size() != segFirst.size() || counts.size() != ptFirst.size() ||
      levels.size() != ptFirst.size() || px.size() != py.size())
    return makeError(fmt::format("{}: GSHHG arrays disagree in length", path));

  std::vector<Polyline> out;
  for (std::size_t b = 0; b < segFirst.size(); ++b) {
    const double lonSw = double(int(b) % nx) * binDeg;
    const double latSw = 90.0 - double(int(b) / nx + 1) * binDeg;
    for (int s = 0; s < segN[b]; ++s) {
      const std::size_t seg = std::size_t(segFirst[b] + s);
      if (seg >= ptFirst.size())
        return makeError(fmt::format("{}: segment {} of bin {} is past the segment table", path, seg, b));
      if (levels[seg] > maxLevel) continue;
      if (!segmentArea.empty() && segmentArea[seg] < minAreaKm2) continue;
      const std::size_t p0 = std::size_t(ptFirst[seg]);
      const std::size_t n = std::size_t(counts[seg]);
      if (p0 + n > px.size())
        return makeError(fmt::format("{}: segment {} runs past the point table", path, seg));
      if (n < 2) continue;
      Polyline line;
      line.level = levels[seg];
      // Offsets are unsigned 16-bit fractions of the bin, stored as signed shorts.
      const double west = lonSw >= 180.0 ? lonSw - 360.0 : lonSw;
      for (std::size_t i = 0; i < n; ++i) {
        const double lon = west + double(std::uint16_t(px[p0 + i])) * binDeg / 65535.0;
        const double lat = latSw + double(std::uint16_t(py[p0 + i])) * binDeg / 65535.0;
        line.points.push_back({lon, lat, kOnTerrain});
      }
      if (!collapsed(line.points)) out.push_back(std::move(line));
    }
  }
  return out;
}

Result<std::vector<GshhgLevel>> readGshhgLevels(const std::string& folder, GshhgKind kind) {
  // GSHHG's crude, low and intermediate resolutions with their Douglas-Peucker tolerances
  // (25, 5 and 1 km); the renderer takes each part of a view from the coarsest one within a
  // pixel there (globe::LineLevels). Islands and lakes smaller than a few pixels where a
  // resolution serves are clutter: 5 km at a pixel puts a 1 500 km² lake at ~8 px.
  struct Resolution {
    char letter;
    double toleranceMeters;
    double minAreaKm2;
  };
  const Resolution resolutions[] = {{'c', 25e3, 5000.0}, {'l', 5e3, 1500.0}, {'i', 1e3, 30.0}};
  const bool shorelines = kind == GshhgKind::Shorelines;
  const char* prefix = shorelines ? "binned_GSHHS_" : "binned_border_";
  const int maxLevel = shorelines ? 2 : 1;  // land and lakes; national borders
  std::vector<GshhgLevel> out;
  for (const Resolution& r : resolutions) {
    const std::string path = fmt::format("{}/{}{}.nc", folder, prefix, r.letter);
    std::error_code ec;
    if (!std::filesystem::is_regular_file(path, ec)) continue;
    auto lines = readGshhg(path, maxLevel, r.minAreaKm2);
    if (!lines) return lines.error();
    out.push_back({r.toleranceMeters, std::move(lines.value())});
  }
  std::reverse(out.begin(), out.end());  // finest first
  return out;
}

namespace {

using nlohmann::json;

Status readPosition(const json& c, glm::dvec3& out, const std::string& where) {
  if (!c.is_array() || c.size() < 2 || !c[0].is_number() || !c[1].is_number())
    return makeError(where + ": a position must be [lon, lat] or [lon, lat, altitude]");
  const double lon = c[0].get<double>(), lat = c[1].get<double>();
  if (!std::isfinite(lon) || !std::isfinite(lat) || std::abs(lat) > 90.0)
    return makeError(fmt::format("{}: position [{}, {}] is not a longitude and latitude in degrees", where, lon, lat));
  out = {lon, lat, c.size() >= 3 && c[2].is_number() ? c[2].get<double>() : kOnTerrain};
  return Ok{};
}

Status readLine(const json& coords, const std::string& name, VectorData& d, const std::string& where) {
  if (!coords.is_array()) return makeError(where + ": coordinates must be an array of positions");
  Polyline line;
  line.name = name;
  for (const auto& c : coords) {
    glm::dvec3 p;
    if (auto s = readPosition(c, p, where); !s) return s;
    line.points.push_back(p);
  }
  if (line.points.size() >= 2) d.lines.push_back(std::move(line));
  return Ok{};
}

Status readGeometry(const json& g, const std::string& name, VectorData& d, const std::string& where) {
  if (g.is_null()) return Ok{};  // a feature without geometry
  if (!g.is_object() || !g.contains("type") || !g["type"].is_string())
    return makeError(where + ": a geometry needs a \"type\"");
  const std::string type = g["type"].get<std::string>();
  if (type == "GeometryCollection") {
    if (!g.contains("geometries") || !g["geometries"].is_array())
      return makeError(where + ": GeometryCollection needs \"geometries\"");
    for (const auto& child : g["geometries"])
      if (auto s = readGeometry(child, name, d, where); !s) return s;
    return Ok{};
  }
  if (!g.contains("coordinates")) return makeError(where + ": " + type + " needs \"coordinates\"");
  const json& c = g["coordinates"];
  auto each = [&](const json& list, auto&& fn) -> Status {
    if (!list.is_array()) return makeError(where + ": " + type + " coordinates must be an array");
    for (const auto& item : list)
      if (auto s = fn(item); !s) return s;
    return Ok{};
  };
  if (type == "Point") {
    glm::dvec3 p;
    if (auto s = readPosition(c, p, where); !s) return s;
    d.points.push_back({p, name});
    return Ok{};
  }
  if (type == "MultiPoint")
    return each(c, [&](const json& item) -> Status {
      glm::dvec3 p;
      if (auto s = readPosition(item, p, where); !s) return s;
      d.points.push_back({p, name});
      return Ok{};
    });
  if (type == "LineString") return readLine(c, name, d, where);
  if (type == "MultiLineString" || type == "Polygon")
    return each(c, [&](const json& ring) { return readLine(ring, name, d, where); });
  if (type == "MultiPolygon")
    return each(c, [&](const json& polygon) {
      return each(polygon, [&](const json& ring) { return readLine(ring, name, d, where); });
    });
  return makeError(where + ": unknown geometry type '" + type + "'");
}

Status readObject(const json& o, VectorData& d, const std::string& where) {
  if (!o.is_object() || !o.contains("type") || !o["type"].is_string())
    return makeError(where + ": expected a GeoJSON object with a \"type\"");
  const std::string type = o["type"].get<std::string>();
  if (type == "FeatureCollection") {
    if (!o.contains("features") || !o["features"].is_array())
      return makeError(where + ": FeatureCollection needs a \"features\" array");
    for (const auto& f : o["features"])
      if (auto s = readObject(f, d, where); !s) return s;
    return Ok{};
  }
  if (type == "Feature") {
    std::string name;
    if (o.contains("properties") && o["properties"].is_object() &&
        o["properties"].contains("name") && o["properties"]["name"].is_string())
      name = o["properties"]["name"].get<std::string>();
    if (!o.contains("geometry")) return makeError(where + ": a Feature needs \"geometry\"");
    return readGeometry(o["geometry"], name, d, where);
  }
  return readGeometry(o, "", d, where);
}

}  // namespace

Result<VectorData> readGeoJson(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return makeError(fmt::format("{}: cannot open", path));
  json doc;
  try {
    doc = json::parse(in);
  } catch (const json::exception& e) {  // a syntax error, or a number no double holds
    return makeError(fmt::format("{}: not valid JSON: {}", path, e.what()));
  }
  VectorData d;
  if (auto s = readObject(doc, d, path); !s) return s.error();
  if (d.lines.empty() && d.points.empty())
    return makeError(fmt::format("{}: holds no points or lines", path));
  return d;
}

std::string graticuleLabel(int degrees, bool meridian) {
  const int a = std::abs(degrees);
  if (meridian)
    return a == 0 || a == 180 ? fmt::format("{}°", a) : fmt::format("{}°{}", a, degrees < 0 ? 'W' : 'E');
  return a == 0 ? std::string("EQ") : fmt::format("{}°{}", a, degrees < 0 ? 'S' : 'N');
}

std::vector<Polyline> graticuleLines(double spacingDeg) {
  std::vector<Polyline> lines;
  const int n = int(std::lround(360.0 / spacingDeg));
  for (int i = 0; i < n; ++i) {
    Polyline meridian;
    const double lon = -180.0 + i * spacingDeg;
    for (double lat = -90.0 + spacingDeg; lat <= 90.0 - spacingDeg + 1e-9; lat += 0.5)
      meridian.points.push_back({lon, lat, kOnTerrain});
    meridian.name = fmt::format("{:g}°", lon);
    lines.push_back(std::move(meridian));
  }
  for (double lat = -90.0 + spacingDeg; lat <= 90.0 - spacingDeg + 1e-9; lat += spacingDeg) {
    Polyline parallel;
    for (double lon = -180.0; lon <= 180.0 + 1e-9; lon += 0.5)
      parallel.points.push_back({lon, lat, kOnTerrain});
    parallel.name = fmt::format("{:g}°", lat);
    lines.push_back(std::move(parallel));
  }
  return lines;
}

std::vector<LineVertex> tessellateLines(const std::vector<Polyline>& lines,
                                        const TerrainModel* terrain, double maxStepDeg) {
  std::vector<LineVertex> out;
  auto vertex = [&](const glm::dvec3& p) {
    const double lon = geo::radians(p.x), lat = geo::radians(p.y);
    const double h = std::isnan(p.z) ? (terrain ? terrain->elevation(lon, lat) : 0.0) : p.z;
    return LineVertex{glm::vec3(geo::surfaceNormal(lon, lat)), float(h)};
  };
  for (const auto& line : lines) {
    for (std::size_t i = 1; i < line.points.size(); ++i) {
      glm::dvec3 a = line.points[i - 1], b = line.points[i];
      // The short way round: a step of more than 180° in longitude crosses the antimeridian.
      if (b.x - a.x > 180.0) b.x -= 360.0;
      if (a.x - b.x > 180.0) b.x += 360.0;
      const double span = std::max(std::abs(b.x - a.x), std::abs(b.y - a.y));
      const int steps = std::max(1, int(std::ceil(span / maxStepDeg)));
      LineVertex prev = vertex(a);
      for (int s = 1; s <= steps; ++s) {
        const double t = double(s) / steps;
        glm::dvec3 p = a + (b - a) * t;
        if (std::isnan(a.z) || std::isnan(b.z)) p.z = std::isnan(b.z) ? b.z : a.z;
        const LineVertex next = vertex(p);
        out.push_back(prev);
        out.push_back(next);
        prev = next;
      }
    }
  }
  return out;
}

}  // namespace atmo::globe
