#include "atmoglobe/globe/vectors.hpp"

#include <fmt/format.h>
#include <netcdf.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "atmoglobe/data/netcdf_lock.hpp"
#include "atmoglobe/geo/earth.hpp"
#include "atmoglobe/globe/line_cells.hpp"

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
// with the same perimeter, and its mean width (2·area / perimeter) under @p widthMeters, the
// resolution's tolerance. Drawn, such rings read as stray dashes; a barrier island (Hatteras,
// 1 km wide) is as thin, but real where the resolution is finer than its width.
bool collapsed(const std::vector<glm::dvec3>& ring, double widthMeters) {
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
  constexpr double kMetresPerDegree = geo::kEarthRadiusMeters * geo::kPi / 180.0;
  const double width = perimeter > 0.0 ? std::abs(area) / perimeter * kMetresPerDegree : 0.0;
  return 0.5 * std::abs(area) < 0.1 * perimeter * perimeter / 16.0 && width < widthMeters;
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

struct GshhgBins::Tables {
  NcFile file;
  int pxVar = -1, pyVar = -1;
  double binDeg = 0.0;
  int nx = 0;
  std::vector<int> segFirst, segN, ptFirst;
  SegmentTable segments;
};

GshhgBins::GshhgBins() = default;
GshhgBins::~GshhgBins() = default;

Result<std::shared_ptr<const GshhgBins>> GshhgBins::open(const std::string& path, int maxLevel,
                                                         double minAreaKm2, double strokeMeters) {
  const std::lock_guard lock(data::netcdfMutex());
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec))
    return makeError(fmt::format("{}: no such file", path));
  auto bins = std::shared_ptr<GshhgBins>(new GshhgBins());
  bins->path_ = path;
  bins->maxLevel_ = maxLevel;
  bins->minAreaKm2_ = minAreaKm2;
  bins->strokeMeters_ = strokeMeters;
  bins->t_ = std::make_unique<Tables>();
  Tables& t = *bins->t_;
  if (const int s = nc_open(path.c_str(), NC_NOWRITE, &t.file.id); s != NC_NOERR)
    return makeError(fmt::format("{}: cannot open as netCDF: {}", path, nc_strerror(s)));
  auto binMinutes = readInts(t.file.id, path, "Bin_size_in_minutes");
  auto binsX = readInts(t.file.id, path, "N_bins_in_360_longitude_range");
  auto firstSegment = readInts(t.file.id, path, "Id_of_first_segment_in_a_bin");
  auto segmentCount = readInts(t.file.id, path, "N_segments_in_a_bin");
  auto firstPoint = readInts(t.file.id, path, "Id_of_first_point_in_a_segment");
  for (const auto* r : {&binMinutes, &binsX, &firstSegment, &segmentCount, &firstPoint})
    if (!*r) return r->error();
  for (auto [name, var] : {std::pair{"Relative_longitude_from_SW_corner_of_bin", &t.pxVar},
                           std::pair{"Relative_latitude_from_SW_corner_of_bin", &t.pyVar}})
    if (nc_inq_varid(t.file.id, name, var) != NC_NOERR)
      return makeError(fmt::format("{}: no variable '{}' (expected GSHHG's binned format)", path, name));
  auto table = readSegmentTable(t.file.id, path);
  if (!table) return table.error();
  t.segments = std::move(table.value());
  t.binDeg = binMinutes.value().at(0) / 60.0;
  t.nx = binsX.value().at(0);
  if (!(t.binDeg > 0.0) || t.nx <= 0 || std::abs(t.binDeg * t.nx - 360.0) > 1e-6)
    return makeError(fmt::format("{}: bins of {} degrees × {} do not span 360 degrees", path,
                                 t.binDeg, t.nx));
  t.segFirst = std::move(firstSegment.value());
  t.segN = std::move(segmentCount.value());
  t.ptFirst = std::move(firstPoint.value());
  if (t.segN.size() != t.segFirst.size() || t.segments.counts.size() != t.ptFirst.size() ||
      t.segments.levels.size() != t.ptFirst.size())
    return makeError(fmt::format("{}: GSHHG arrays disagree in length", path));
  return std::shared_ptr<const GshhgBins>(std::move(bins));
}

double GshhgBins::binDegrees() const { return t_->binDeg; }

// The points of bin @p b's segments, [first, end) of the point arrays; an error where the
// tables point past each other.
Result<std::pair<std::size_t, std::size_t>> GshhgBins::pointRange(std::size_t b) const {
  const Tables& t = *t_;
  std::size_t first = SIZE_MAX, end = 0;
  for (int s = 0; s < t.segN[b]; ++s) {
    const std::size_t seg = std::size_t(t.segFirst[b] + s);
    if (seg >= t.ptFirst.size())
      return makeError(fmt::format("{}: segment {} of bin {} is past the segment table", path_, seg, b));
    first = std::min(first, std::size_t(t.ptFirst[seg]));
    end = std::max(end, std::size_t(t.ptFirst[seg]) + std::size_t(t.segments.counts[seg]));
  }
  return std::pair{first == SIZE_MAX ? 0 : first, end};
}

Status GshhgBins::appendBin(std::size_t b, const std::vector<int>& px, const std::vector<int>& py,
                            std::size_t offset, std::vector<Polyline>& out) const {
  const Tables& t = *t_;
  const double lonSw = double(int(b) % t.nx) * t.binDeg;
  const double latSw = 90.0 - double(int(b) / t.nx + 1) * t.binDeg;
  const double west = lonSw >= 180.0 ? lonSw - 360.0 : lonSw;
  for (int s = 0; s < t.segN[b]; ++s) {
    const std::size_t seg = std::size_t(t.segFirst[b] + s);
    if (t.segments.levels[seg] > maxLevel_) continue;
    if (!t.segments.areaKm2.empty() && t.segments.areaKm2[seg] < minAreaKm2_) continue;
    const std::size_t p0 = std::size_t(t.ptFirst[seg]);
    const std::size_t n = std::size_t(t.segments.counts[seg]);
    if (p0 < offset || p0 - offset + n > px.size() || px.size() != py.size())
      return makeError(fmt::format("{}: segment {} runs past the point table", path_, seg));
    if (n < 2) continue;
    Polyline line;
    line.level = t.segments.levels[seg];
    // Offsets are unsigned 16-bit fractions of the bin, stored as signed shorts.
    for (std::size_t i = p0 - offset; i < p0 - offset + n; ++i)
      line.points.push_back({west + double(std::uint16_t(px[i])) * t.binDeg / 65535.0,
                             latSw + double(std::uint16_t(py[i])) * t.binDeg / 65535.0, kOnTerrain});
    if (!collapsed(line.points, strokeMeters_)) out.push_back(std::move(line));
  }
  return Ok{};
}

Result<std::vector<Polyline>> GshhgBins::all() const {
  const std::lock_guard lock(data::netcdfMutex());
  auto dx = readInts(t_->file.id, path_, "Relative_longitude_from_SW_corner_of_bin");
  auto dy = readInts(t_->file.id, path_, "Relative_latitude_from_SW_corner_of_bin");
  for (const auto* r : {&dx, &dy})
    if (!*r) return r->error();
  std::vector<Polyline> out;
  for (std::size_t b = 0; b < t_->segFirst.size(); ++b)
    if (auto s = appendBin(b, dx.value(), dy.value(), 0, out); !s) return s.error();
  return out;
}

Result<std::vector<Polyline>> GshhgBins::near(int cell) const {
  const Tables& t = *t_;
  const double d = LineCells::kCellDegrees;
  const double west = (cell % LineCells::kCellsAcross) * d - 180.0;
  const double south = (cell / LineCells::kCellsAcross) * d - 90.0;
  // Bins are numbered from the north-west, longitudes 0..360 east.
  const int ny = int(t.segFirst.size()) / t.nx;
  const int row0 = std::max(0, int(std::floor((90.0 - (south + d)) / t.binDeg)));
  const int row1 = std::min(ny - 1, int(std::ceil((90.0 - south) / t.binDeg)) - 1);
  const int col0 = int(std::floor((west + 360.0) / t.binDeg));
  const int col1 = int(std::ceil((west + d + 360.0) / t.binDeg)) - 1;
  std::vector<Polyline> out;
  const std::lock_guard lock(data::netcdfMutex());
  for (int row = row0; row <= row1; ++row)
    for (int c = col0; c <= col1; ++c) {
      const std::size_t b = std::size_t(row * t.nx + ((c % t.nx) + t.nx) % t.nx);
      if (b >= t.segFirst.size() || t.segN[b] <= 0) continue;
      auto range = pointRange(b);
      if (!range) return range.error();
      const auto [first, end] = range.value();
      if (end <= first) continue;
      std::vector<int> px(end - first), py(end - first);
      const std::size_t start[1] = {first}, count[1] = {end - first};
      if (nc_get_vara_int(t.file.id, t.pxVar, start, count, px.data()) != NC_NOERR ||
          nc_get_vara_int(t.file.id, t.pyVar, start, count, py.data()) != NC_NOERR)
        return makeError(fmt::format("{}: reading the points of bin {} failed", path_, b));
      if (auto s = appendBin(b, px, py, first, out); !s) return s.error();
    }
  return out;
}

Result<std::vector<Polyline>> readGshhg(const std::string& path, int maxLevel,
                                        double minAreaKm2, double strokeMeters) {
  auto bins = GshhgBins::open(path, maxLevel, minAreaKm2, strokeMeters);
  if (!bins) return bins.error();
  return bins.value()->all();
}

int riverClassesAt(char resolution) {
  switch (resolution) {
    case 'c': return 1;   // 25 km a pixel: the permanent major rivers
    case 'l': return 2;   // 5 km: the additional major ones
    case 'i': return 3;   // 1 km: additional rivers
    case 'h': return 5;   // 200 m: minor and major intermittent rivers
    default: return 10;   // 50 m: every river and canal
  }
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
  // The high (0.2 km) and full resolutions are read by cell: a 1 km² lake is ~5 px where the
  // high one serves; the full one keeps everything (its tolerance, 50 m, is that of its
  // sources, the World Vector Shoreline at 1:250 000).
  const Resolution resolutions[] = {{'c', 25e3, 5000.0}, {'l', 5e3, 1500.0}, {'i', 1e3, 30.0},
                                    {'h', 200.0, 1.0},   {'f', 50.0, 0.0}};
  const bool shorelines = kind == GshhgKind::Shorelines, rivers = kind == GshhgKind::Rivers;
  const char* prefix = shorelines ? "binned_GSHHS_" : rivers ? "binned_river_" : "binned_border_";
  std::vector<GshhgLevel> out;
  for (const Resolution& r : resolutions) {
    const std::string path = fmt::format("{}/{}{}.nc", folder, prefix, r.letter);
    std::error_code ec;
    if (!std::filesystem::is_regular_file(path, ec)) continue;
    // Land and lakes; national borders; the river classes this resolution's distance shows
    // (rivers are lines: no area, never a squashed ring).
    const int maxLevel = shorelines ? 2 : rivers ? riverClassesAt(r.letter) : 1;
    auto bins = rivers ? GshhgBins::open(path, maxLevel, 0.0, 0.0)
                       : GshhgBins::open(path, maxLevel, r.minAreaKm2, r.toleranceMeters);
    if (!bins) return bins.error();
    if (r.letter == 'h' || r.letter == 'f') {
      out.push_back({r.toleranceMeters, {}, std::move(bins.value())});
      continue;
    }
    auto lines = bins.value()->all();
    if (!lines) return lines.error();
    out.push_back({r.toleranceMeters, std::move(lines.value()), nullptr});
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
