// Vector overlays without GL: GSHHG decoding checked against places on the map, GeoJSON (every
// geometry type, every bad input), the graticule, tessellation, label placement, the track.
#include <catch2/catch.hpp>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <set>

#include "atmoglobe/data/isabel.hpp"
#include "atmoglobe/data/track.hpp"
#include "atmoglobe/geo/earth.hpp"
#include "atmoglobe/globe/labels.hpp"
#include "atmoglobe/globe/vectors.hpp"

using namespace atmo;

namespace {

// Distance in degrees (lon scaled by cos lat) from a place to the nearest point of any line.
double nearest(const std::vector<globe::Polyline>& lines, double lon, double lat) {
  double best = 1e9;
  for (const auto& l : lines)
    for (const auto& p : l.points)
      best = std::min(best, std::hypot((p.x - lon) * std::cos(geo::radians(lat)), p.y - lat));
  return best;
}

std::filesystem::path writeTemp(const std::string& name, const std::string& text) {
  const auto path = std::filesystem::temp_directory_path() / ("atmoglobe_test_" + name);
  std::ofstream(path) << text;
  return path;
}

}  // namespace

TEST_CASE("GSHHG shorelines decode onto the places they outline", "[globe][vectors]") {
  auto coast = globe::readGshhg("/usr/share/gmt-gshhg/binned_GSHHS_l.nc", 2);
  REQUIRE(coast.ok());
  std::size_t points = 0;
  for (const auto& l : coast.value()) {
    points += l.points.size();
    for (const auto& p : l.points) {
      REQUIRE(p.x >= -180.0);
      REQUIRE(p.x <= 180.0);
      REQUIRE(std::abs(p.y) <= 90.0);
    }
  }
  CHECK(points > 50000);
  // Coastal points, known to a few km; the low resolution's tolerance is 5 km (0.05°).
  CHECK(nearest(coast.value(), -75.53, 35.25) < 0.1);  // Cape Hatteras
  CHECK(nearest(coast.value(), 151.21, -33.86) < 0.1);  // Sydney harbour
  CHECK(nearest(coast.value(), -5.61, 36.01) < 0.1);   // Tarifa, Gibraltar strait
  // And far from any coast, nothing.
  CHECK(nearest(coast.value(), -30.0, 0.0) > 3.0);     // mid-Atlantic
  // Levels: lakes (2) are there at level 2 and gone at level 1.
  auto shoresOnly = globe::readGshhg("/usr/share/gmt-gshhg/binned_GSHHS_l.nc", 1);
  REQUIRE(shoresOnly.ok());
  CHECK(nearest(coast.value(), -87.0, 44.0) < 0.5);        // Lake Michigan's shore
  CHECK(nearest(shoresOnly.value(), -87.0, 44.0) > 3.0);
  CHECK(nearest(shoresOnly.value(), -100.0, 40.0) > 3.0);  // Kansas: no sea shore near
  // An area floor drops small islands.
  auto big = globe::readGshhg("/usr/share/gmt-gshhg/binned_GSHHS_l.nc", 2, 1.0e5);
  REQUIRE(big.ok());
  CHECK(big->size() < coast->size());
}

TEST_CASE("GSHHG borders decode, and bad files are one-line errors", "[globe][vectors]") {
  auto borders = globe::readGshhg("/usr/share/gmt-gshhg/binned_border_l.nc", 1);
  REQUIRE(borders.ok());
  CHECK(nearest(borders.value(), -100.0, 49.0) < 0.05);  // the 49th parallel, US–Canada
  CHECK(nearest(borders.value(), -100.0, 45.0) > 2.0);
  auto missing = globe::readGshhg("/nonexistent/binned_GSHHS_l.nc", 1);
  REQUIRE_FALSE(missing.ok());
  CHECK(missing.error().message.find("/nonexistent/binned_GSHHS_l.nc") != std::string::npos);
  // A netCDF file of another kind names what it lacks.
  auto wrong = globe::readGshhg("/usr/share/ferret-vis/data/etopo20.cdf", 1);
  REQUIRE_FALSE(wrong.ok());
  CHECK(wrong.error().message.find("GSHHG") != std::string::npos);
  const auto text = writeTemp("not_netcdf.nc", "plain text");
  CHECK_FALSE(globe::readGshhg(text.string(), 1).ok());
}

TEST_CASE("GSHHG rivers: the Mississippi where it runs, classes thinned by resolution", "[globe][vectors]") {
  auto levels = globe::readGshhgLevels("/usr/share/gmt-gshhg", globe::GshhgKind::Rivers);
  REQUIRE(levels.ok());
  REQUIRE(levels->size() == 5);  // full, high, intermediate, low, crude: finest first
  for (std::size_t i = 1; i < levels->size(); ++i)
    CHECK((*levels)[i].toleranceMeters > (*levels)[i - 1].toleranceMeters);
  // The crude resolution (far views) keeps only the great rivers: classes 0 and 1.
  const auto& crude = levels->back().lines;
  REQUIRE_FALSE(crude.empty());
  int highest = 0;
  for (const auto& l : crude) highest = std::max(highest, l.level);
  CHECK(highest == globe::riverClassesAt('c'));
  // The Mississippi at Vicksburg (32.35°N 90.88°W) is a permanent major river, in the crude set.
  CHECK(nearest(crude, -90.88, 32.35) < 0.15);
  // Each coarser resolution keeps fewer classes than the finer one.
  const std::string order = "clihf";
  for (std::size_t i = 1; i < order.size(); ++i)
    CHECK(globe::riverClassesAt(order[i - 1]) < globe::riverClassesAt(order[i]));
  // The full resolution is read by cell and holds the canals too (class 8 and above) around
  // the Mississippi's delta (the 2.5° cell of 90..87.5°W, 27.5..30°N, as LineCells counts).
  const auto& full = levels->front();
  REQUIRE(full.bins);
  const int delta = int(std::floor((-90.0 + 180.0) / 2.5)) + 144 * int(std::floor((29.0 + 90.0) / 2.5));
  auto nearDelta = full.bins->near(delta);
  REQUIRE(nearDelta.ok());
  int deltaHighest = 0;
  for (const auto& l : nearDelta.value()) deltaHighest = std::max(deltaHighest, l.level);
  CHECK(deltaHighest > globe::riverClassesAt('h'));
}

TEST_CASE("GSHHG's high and full resolutions read by cell: the bins near a cell, as a whole "
          "read has them",
          "[globe][vectors]") {
  const std::string high = "/usr/share/gmt-gshhg/binned_GSHHS_h.nc";
  const std::string full = "/usr/share/gmt-gshhg/binned_GSHHS_f.nc";
  REQUIRE(std::filesystem::is_regular_file(full));  // scripts/deps.sh: gmt-gshhg-high, -full
  // Cape Hatteras' cell (2.5°: 77.5..75°W, 35..37.5°N): the full resolution's Outer Banks pass
  // the lighthouse, which stands about 0.8 km from the sea since its move in 1999 (measured:
  // 0.65 km to the nearest point); before the width rule below, the island (a thin ring, 1 to
  // 2 km wide) was dropped as a squashed stroke and the nearest line was 2.8 km away.
  const int hatteras = (int(std::floor((-75.53 + 180.0) / 2.5))) + 144 * int(std::floor((35.25 + 90.0) / 2.5));
  auto bins = globe::GshhgBins::open(full, 2, 0.0, 50.0);  // as readGshhgLevels opens it
  REQUIRE(bins.ok());
  CHECK(bins.value()->binDegrees() == Approx(1.0));
  auto near = bins.value()->near(hatteras);
  REQUIRE(near.ok());
  std::size_t points = 0;
  for (const auto& l : near.value()) points += l.points.size();
  CHECK(points > 5000);
  CHECK(nearest(near.value(), -75.529, 35.251) < 0.01);  // 0.01°: 1.1 km
  // Every line of the high resolution with a point in a cell comes from that cell's read
  // (same first point, same length): the bins' numbering is the whole read's. Cells around
  // the antimeridian (Fiji), the Greenwich meridian and the far south test its edges.
  auto highBins = globe::GshhgBins::open(high, 2, 1.0, 200.0);
  REQUIRE(highBins.ok());
  auto whole = highBins.value()->all();
  REQUIRE(whole.ok());
  for (auto [lon, lat] : {std::pair{-75.5, 35.3}, {179.0, -17.0}, {-179.0, -17.0}, {0.5, 51.0},
                          {-64.0, -65.0}}) {
    const int cell = int(std::floor((lon + 180.0) / 2.5)) + 144 * int(std::floor((lat + 90.0) / 2.5));
    const double west = std::floor((lon + 180.0) / 2.5) * 2.5 - 180.0, south = std::floor((lat + 90.0) / 2.5) * 2.5 - 90.0;
    auto read = highBins.value()->near(cell);
    REQUIRE(read.ok());
    std::set<std::pair<std::pair<double, double>, std::size_t>> got;
    for (const auto& l : read.value()) got.insert({{l.points[0].x, l.points[0].y}, l.points.size()});
    std::size_t inCell = 0, missing = 0;
    for (const auto& l : whole.value()) {
      bool inside = false;
      // (Strictly inside: a line of the bin beside the cell may end on their common edge.)
      for (const auto& p : l.points)
        inside = inside || (p.x > west + 1e-4 && p.x < west + 2.5 - 1e-4 && p.y > south + 1e-4 &&
                            p.y < south + 2.5 - 1e-4);
      if (!inside) continue;
      ++inCell;
      missing += got.count({{l.points[0].x, l.points[0].y}, l.points.size()}) ? 0 : 1;
    }
    INFO("cell at " << lon << ", " << lat << ": " << inCell << " lines");
    CHECK(inCell > 0);
    CHECK(missing == 0);
  }
  // Bad files: one line naming them.
  auto absent = globe::GshhgBins::open("/nonexistent/binned_GSHHS_f.nc", 2);
  REQUIRE_FALSE(absent.ok());
  CHECK(absent.error().message.find("/nonexistent/binned_GSHHS_f.nc: no such file") != std::string::npos);
  auto wrong = globe::GshhgBins::open("/usr/share/ferret-vis/data/etopo20.cdf", 2);
  REQUIRE_FALSE(wrong.ok());
  CHECK(wrong.error().message.find("GSHHG") != std::string::npos);
}

TEST_CASE("GeoJSON: every geometry type, names and altitudes", "[globe][vectors]") {
  const auto path = writeTemp("all.geojson", R"({"type": "FeatureCollection", "features": [
    {"type": "Feature", "properties": {"name": "A"}, "geometry": {"type": "Point", "coordinates": [-75, 35]}},
    {"type": "Feature", "properties": {}, "geometry": {"type": "MultiPoint", "coordinates": [[1, 2], [3, 4, 500]]}},
    {"type": "Feature", "properties": {"name": "L"}, "geometry": {"type": "LineString", "coordinates": [[0, 0], [1, 1]]}},
    {"type": "Feature", "geometry": {"type": "MultiLineString", "coordinates": [[[0, 0], [1, 0]], [[0, 1], [1, 1]]]}},
    {"type": "Feature", "geometry": {"type": "Polygon", "coordinates": [[[0, 0], [1, 0], [1, 1], [0, 0]]]}},
    {"type": "Feature", "geometry": {"type": "MultiPolygon", "coordinates": [[[[5, 5], [6, 5], [6, 6], [5, 5]]], [[[7, 7], [8, 7], [8, 8], [7, 7]]]]}},
    {"type": "Feature", "geometry": {"type": "GeometryCollection", "geometries": [{"type": "Point", "coordinates": [9, 9]}]}},
    {"type": "Feature", "geometry": null}
  ]})");
  auto d = globe::readGeoJson(path.string());
  REQUIRE(d.ok());
  CHECK(d->points.size() == 4);
  CHECK(d->lines.size() == 1 + 2 + 1 + 2);
  CHECK(d->points[0].name == "A");
  CHECK(std::isnan(d->points[0].position.z));  // on the terrain
  CHECK(d->points[2].position.z == 500.0);
  CHECK(d->lines[0].name == "L");
  // A bare geometry is a valid document too.
  const auto bare = writeTemp("bare.geojson", R"({"type": "LineString", "coordinates": [[0, 0], [2, 2]]})");
  REQUIRE(globe::readGeoJson(bare.string()).ok());
}

TEST_CASE("GeoJSON: bad inputs are one line naming the file", "[globe][vectors]") {
  const std::pair<const char*, const char*> bad[] = {
      {"truncated", R"({"type": "FeatureCollection", "features": [)"},
      {"no_type", R"({"features": []})"},
      {"unknown_type", R"({"type": "Circle", "coordinates": [0, 0]})"},
      {"bad_position", R"({"type": "Point", "coordinates": ["a", 0]})"},
      {"lat_out_of_range", R"({"type": "Point", "coordinates": [0, 95]})"},
      {"empty", R"({"type": "FeatureCollection", "features": []})"},
      {"no_geometry", R"({"type": "Feature", "properties": {}})"},
  };
  for (const auto& [name, text] : bad) {
    const auto path = writeTemp(std::string(name) + ".geojson", text);
    auto r = globe::readGeoJson(path.string());
    INFO(name);
    REQUIRE_FALSE(r.ok());
    CHECK(r.error().message.find(path.string()) != std::string::npos);
    CHECK(r.error().message.find('\n') == std::string::npos);
  }
  CHECK_FALSE(globe::readGeoJson("/nonexistent/x.geojson").ok());
}

TEST_CASE("tessellation follows the sphere and takes the short way round", "[globe][vectors]") {
  globe::Polyline across;
  across.points = {{179.0, 10.0, 0.0}, {-179.0, 10.0, 0.0}};  // 2° across the antimeridian
  const auto v = globe::tessellateLines({across}, nullptr, 0.5);
  REQUIRE(v.size() == 2 * 4);  // four 0.5° steps, not 716
  for (const auto& p : v) REQUIRE(std::abs(glm::length(glm::dvec3(p.up)) - 1.0) < 1e-6);
  const auto grid = globe::graticuleLines(10.0);
  CHECK(grid.size() == 36 + 17);
}

TEST_CASE("graticule labels: one 0°, the prime meridian's, and the equator is EQ", "[globe][labels]") {
  CHECK(globe::graticuleLabel(0, true) == "0°");
  CHECK(globe::graticuleLabel(0, false) == "EQ");
  CHECK(globe::graticuleLabel(180, true) == "180°");
  CHECK(globe::graticuleLabel(-30, true) == "30°W");
  CHECK(globe::graticuleLabel(120, true) == "120°E");
  CHECK(globe::graticuleLabel(-40, false) == "40°S");
  CHECK(globe::graticuleLabel(60, false) == "60°N");
  // Every label of a 10° graticule names one line only.
  std::set<std::string> seen;
  for (int lon = -170; lon <= 180; lon += 10) CHECK(seen.insert(globe::graticuleLabel(lon, true)).second);
  for (int lat = -80; lat <= 80; lat += 10) CHECK(seen.insert(globe::graticuleLabel(lat, false)).second);
}

TEST_CASE("labels never overlap, and priority decides who stays", "[globe][labels]") {
  std::vector<globe::LabelCandidate> c;
  // Twenty labels on one spot: at most four fit around it (one per side).
  for (std::size_t i = 0; i < 20; ++i) c.push_back({{200.0, 200.0}, {60.0, 15.0}, 0, i});
  c.push_back({{200.0, 200.0}, {60.0, 15.0}, 5, 99});
  const auto placed = globe::placeLabels(c, 2.0, 640, 480);
  REQUIRE(placed.size() == 4);
  CHECK(placed.front().id == 99);
  for (std::size_t a = 0; a < placed.size(); ++a)
    for (std::size_t b = a + 1; b < placed.size(); ++b) {
      const auto& p = placed[a].cornerPx;
      const auto& q = placed[b].cornerPx;
      const bool apart = p.x + 60.0 + 2.0 <= q.x || q.x + 60.0 + 2.0 <= p.x ||
                         p.y + 15.0 + 2.0 <= q.y || q.y + 15.0 + 2.0 <= p.y;
      REQUIRE(apart);
    }
  // Off-screen boxes are not placed.
  CHECK(globe::placeLabels({{{-100.0, -100.0}, {60.0, 15.0}, 0, 0}}, 2.0, 640, 480).empty());
}

TEST_CASE("background labels thin out along converging lines and keep to one side",
          "[globe][labels]") {
  // Parallels' labels near the limb: anchors 12 px apart down a line, boxes 15 px high. Plain
  // labels hop round their anchors and fill the gaps; sparse ones stay right-above theirs and
  // keep half a height (7.5 px) clear: boxes 22.5 px apart at least, so every other anchor
  // (24 px apart) keeps its label, 5 of the 10.
  std::vector<globe::LabelCandidate> plain, sparse;
  for (std::size_t i = 0; i < 10; ++i) {
    plain.push_back({{300.0, 100.0 + 12.0 * double(i)}, {40.0, 15.0}, -1, i, false});
    sparse.push_back({{300.0, 100.0 + 12.0 * double(i)}, {40.0, 15.0}, -1, i, true});
  }
  const auto p = globe::placeLabels(plain, 3.0, 640, 480);
  const auto s = globe::placeLabels(sparse, 3.0, 640, 480);
  CHECK(p.size() > s.size());
  CHECK(s.size() == 5);
  for (const auto& l : s) {
    const auto& anchor = sparse[l.id].anchorPx;
    CHECK(l.cornerPx.x > anchor.x);  // right of its anchor
    CHECK(l.cornerPx.y < anchor.y);  // above it
  }
  for (std::size_t a = 0; a < s.size(); ++a)
    for (std::size_t b = a + 1; b < s.size(); ++b)
      CHECK(std::abs(s[a].cornerPx.y - s[b].cornerPx.y) >= 15.0 + 7.5);
  // A track label (sparse off, higher priority) still takes its place first.
  sparse.push_back({{300.0, 130.0}, {40.0, 15.0}, 5, 99, false});
  CHECK(globe::placeLabels(sparse, 3.0, 640, 480).front().id == 99);
}

TEST_CASE("the synthetic storm's track runs north-north-west to the Carolina coast",
          "[globe][track]") {
  const auto d = data::isabel::openSynthetic({100, 100, 20});
  auto track = data::computeTrack(*d);
  REQUIRE(track.ok());
  CHECK(track->variable == "P");
  REQUIRE(track->points.size() == 48);
  const auto& first = track->points.front();
  const auto& last = track->points.back();
  CHECK(last.latitudeDeg > first.latitudeDeg + 5.0);
  CHECK(last.longitudeDeg < first.longitudeDeg);
  // Landfall at Drum Inlet, NC (34.9°N, 76.4°W) at hour 36 by the synthetic storm's design;
  // found within 1° on this 0.2° grid (the pressure minimum is the vortex centre, displaced a
  // little by the steering flow).
  const auto& landfall = track->points[35];
  CHECK(std::abs(landfall.latitudeDeg - 34.9) < 1.0);
  CHECK(std::abs(landfall.longitudeDeg + 76.4) < 1.0);
  for (const auto& p : track->points) CHECK(p.value < 0.0);  // P is a perturbation: low inside
  auto bad = data::computeTrack(*d, "NOPE");
  REQUIRE_FALSE(bad.ok());
  CHECK(bad.error().message.find("NOPE") != std::string::npos);
}
