// Sections' geometry (issue 20, curtains), no GL: the path read from text, its great-circle
// samples no coarser than the grid, and the curtain mesh exactly in the segments' planes.
#include <catch2/catch.hpp>
#include <cmath>
#include <glm/geometric.hpp>
#include <glm/vec2.hpp>
#include <string>

#include "atmoglobe/geo/earth.hpp"
#include "atmoglobe/volume/section.hpp"

using namespace atmo;
using volume::SectionPoint;

namespace {

volume::VolumePlacement placementOf(const geo::GeoExtent& extent, std::size_t nx, std::size_t ny) {
  volume::VolumePlacement p;
  p.extent = extent;
  p.bottomMeters = 0.0;
  p.topMeters = 20000.0;
  p.nx = nx;
  p.ny = ny;
  p.nz = 10;
  return p;
}

// Fractional grid index (lon, lat) of a point on a uniform placement.
glm::dvec2 indexOf(const volume::VolumePlacement& p, double lon, double lat) {
  const double cellsX = double(p.extent.isGlobal() ? p.nx : p.nx - 1);
  return {p.extent.longitudeOffsetRadians(lon) / p.extent.widthRadians() * cellsX,
          (lat - p.extent.southRadians()) / p.extent.heightRadians() * double(p.ny - 1)};
}

}  // namespace

TEST_CASE("a section's path is read from its LON,LAT points and bad paths are refused",
          "[volume][section]") {
  auto ok = volume::parseSectionPoints("--section", "-78,30;-74.5,32.5;-71,34");
  REQUIRE(ok.ok());
  REQUIRE(ok->size() == 3);
  CHECK(geo::degrees((*ok)[1].longitudeRadians) == Approx(-74.5).margin(1e-12));
  CHECK(geo::degrees((*ok)[2].latitudeRadians) == Approx(34.0).margin(1e-12));
  // Longitudes beyond 180 are wrapped; the text written back reads back the same points.
  auto wrapped = volume::parseSectionPoints("--section", "190,10;200,12");
  REQUIRE(wrapped.ok());
  CHECK(geo::degrees((*wrapped)[0].longitudeRadians) == Approx(-170.0).margin(1e-12));
  auto again = volume::parseSectionPoints("--section", volume::formatSectionPoints(ok.value()));
  REQUIRE(again.ok());
  for (std::size_t i = 0; i < 3; ++i) {
    CHECK((*again)[i].longitudeRadians == (*ok)[i].longitudeRadians);
    CHECK((*again)[i].latitudeRadians == (*ok)[i].latitudeRadians);
  }
  // Each bad path: a usage error naming the option and what is wrong.
  const std::pair<const char*, const char*> bad[] = {
      {"-78,30", "expected 2 to 64 points"},
      {"-78,30;", "point ''"},
      {"-78,30;abc,1", "point 'abc,1'"},
      {"-78,30;-74,91", "latitude 91"},
      {"-78,30;400,1", "longitude 400"},
      {"-78,30;-78,30", "the same place"},
      {"0,0;180,0", "antipodal"},
      {"-78,30,5;-74,31", "point '-78,30,5'"},
  };
  for (const auto& [text, expected] : bad) {
    const auto r = volume::parseSectionPoints("--section", text);
    INFO(text);
    REQUIRE_FALSE(r.ok());
    CHECK(r.error().usage);
    CHECK(r.error().message.find("--section") != std::string::npos);
    CHECK(r.error().message.find(expected) != std::string::npos);
  }
  std::string many;
  for (int i = 0; i < 65; ++i) many += (i ? ";" : "") + std::to_string(i) + ",0";
  CHECK_FALSE(volume::parseSectionPoints("--section", many).ok());
}

TEST_CASE("a path's length and points are the great circle's", "[volume][section]") {
  const double R = geo::kEarthRadiusMeters;
  // A quarter of the equator, and a meridian from pole to equator: πR/2 each (1e-9 relative:
  // double rounding only).
  const std::vector<SectionPoint> equator{{0.0, 0.0}, {geo::radians(90.0), 0.0}};
  CHECK(volume::pathLengthMeters(equator) == Approx(0.5 * geo::kPi * R).epsilon(1e-12));
  const std::vector<SectionPoint> meridian{{0.0, geo::radians(90.0)}, {0.0, 0.0}};
  CHECK(volume::pathLengthMeters(meridian) == Approx(0.5 * geo::kPi * R).epsilon(1e-12));
  // The point a third of the way along the equator is at 30° E; along two segments the
  // distance carries over the corner.
  const auto third = volume::pointAlong(equator, 0.5 * geo::kPi * R / 3.0);
  CHECK(geo::degrees(third.longitudeRadians) == Approx(30.0).margin(1e-9));
  CHECK(third.latitudeRadians == Approx(0.0).margin(1e-12));
  const std::vector<SectionPoint> corner{{0.0, 0.0}, {geo::radians(10.0), 0.0},
                                         {geo::radians(10.0), geo::radians(10.0)}};
  const auto up = volume::pointAlong(corner, geo::radians(15.0) * R);
  CHECK(geo::degrees(up.longitudeRadians) == Approx(10.0).margin(1e-9));
  CHECK(geo::degrees(up.latitudeRadians) == Approx(5.0).margin(1e-9));
  // Off either end: the end.
  CHECK(volume::pointAlong(corner, 1e9).distanceMeters == Approx(geo::radians(20.0) * R));
  // A great circle between two points at 60° N leaves the parallel towards the pole: its
  // middle at 90° apart in longitude lies at atan(tan 60° / cos 45°) = 67.79° N.
  const std::vector<SectionPoint> high{{geo::radians(-45.0), geo::radians(60.0)},
                                       {geo::radians(45.0), geo::radians(60.0)}};
  const auto middle = volume::pointAlong(high, 0.5 * volume::pathLengthMeters(high));
  CHECK(middle.longitudeRadians == Approx(0.0).margin(1e-12));
  CHECK(geo::degrees(middle.latitudeRadians) ==
        Approx(geo::degrees(std::atan(std::tan(geo::radians(60.0)) / std::cos(geo::radians(45.0)))))
            .margin(1e-9));
}

TEST_CASE("a path's samples are no farther apart than the grid's cells", "[volume][section]") {
  // The Isabel-like box at 500×500 and a global 1° grid; paths diagonal, along a parallel,
  // along a meridian, across the antimeridian, and one reaching 85° N where a cell's width is
  // a tenth of its height. Between neighbouring samples the grid index moves by at most one
  // cell in |Δi| + |Δj| (1.02: the step is taken from the cell at its start, and the cell
  // width changes across the step by cos φ's change, under 2 % here).
  struct Case {
    const char* name;
    volume::VolumePlacement placement;
    std::vector<SectionPoint> points;
  };
  const auto deg = [](double lon, double lat) {
    return SectionPoint{geo::radians(lon), geo::radians(lat)};
  };
  const geo::GeoExtent isabel = geo::GeoExtent::fromDegrees(-83.0, 23.7, -62.0, 41.7).value();
  const Case cases[] = {
      {"diagonal", placementOf(isabel, 500, 500), {deg(-80, 25), deg(-74.4, 32.3), deg(-65, 40)}},
      {"parallel", placementOf(isabel, 500, 500), {deg(-82, 30), deg(-63, 30)}},
      {"meridian", placementOf(isabel, 500, 500), {deg(-70, 24), deg(-70, 41)}},
      {"antimeridian", placementOf(geo::GeoExtent::global(), 360, 181), {deg(170, 10), deg(-170, 20)}},
      {"polar", placementOf(geo::GeoExtent::global(), 360, 181), {deg(-30, 70), deg(40, 85)}},
  };
  for (const Case& c : cases) {
    INFO(c.name);
    auto samples = volume::samplePath(c.points, c.placement);
    REQUIRE(samples.ok());
    const auto& s = samples.value();
    REQUIRE(s.size() > 10);
    // The path's points are samples, the first and last exactly.
    CHECK(s.front().distanceMeters == 0.0);
    CHECK(s.back().distanceMeters == Approx(volume::pathLengthMeters(c.points)).epsilon(1e-12));
    CHECK(s.back().longitudeRadians == Approx(c.points.back().longitudeRadians).margin(1e-12));
    double worst = 0.0;
    for (std::size_t i = 0; i + 1 < s.size(); ++i) {
      CHECK(s[i + 1].distanceMeters > s[i].distanceMeters);
      const glm::dvec2 a = indexOf(c.placement, s[i].longitudeRadians, s[i].latitudeRadians);
      const glm::dvec2 b = indexOf(c.placement, s[i + 1].longitudeRadians, s[i + 1].latitudeRadians);
      double dx = std::abs(b.x - a.x);
      if (c.placement.extent.isGlobal()) dx = std::min(dx, double(c.placement.nx) - dx);
      worst = std::max(worst, dx + std::abs(b.y - a.y));
    }
    INFO("largest step " << worst << " cells over " << s.size() << " samples");
    CHECK(worst <= 1.02);
    CHECK(worst >= 0.9);  // and not needlessly finer
    CHECK(volume::pathTouchesExtent(s, c.placement));
  }
  // A path off the data touches nothing; one that needs too many samples is refused.
  const auto away = volume::samplePath({deg(10, 10), deg(12, 11)}, placementOf(isabel, 500, 500));
  REQUIRE(away.ok());
  CHECK_FALSE(volume::pathTouchesExtent(away.value(), placementOf(isabel, 500, 500)));
  // 27 m cells (a 1° box at 4096 points) along 6 700 km: 250 000 samples.
  const auto huge = volume::samplePath(
      {deg(0, 0), deg(60, 0)},
      placementOf(geo::GeoExtent::fromDegrees(0.0, 0.0, 1.0, 1.0).value(), 4096, 4096));
  REQUIRE_FALSE(huge.ok());
  CHECK(huge.error().message.find("samples") != std::string::npos);
}

TEST_CASE("the curtain mesh lies in the segments' planes and spans the data's heights",
          "[volume][section]") {
  // Every vertex within 1 m of its segment's plane through the Earth's centre (float positions
  // relative to the origin: 0.5 m at 4 000 km), bottom vertices at R + bottom·k, top edges'
  // chords at or above R + top·k at their middles, none farther than kCurtainColumnRadians.
  const geo::GeoExtent isabel = geo::GeoExtent::fromDegrees(-83.0, 23.7, -62.0, 41.7).value();
  const auto p = placementOf(isabel, 500, 500);
  const std::vector<SectionPoint> pts{{geo::radians(-80.0), geo::radians(25.0)},
                                      {geo::radians(-74.4), geo::radians(32.3)},
                                      {geo::radians(-50.0), geo::radians(40.0)}};
  const double k = 20.0, R = geo::kEarthRadiusMeters;
  const auto m = volume::buildCurtainMesh(pts, p, k);
  REQUIRE(m.positions.size() % 6 == 0);
  REQUIRE(m.positions.size() >= 6 * 40);  // 3.5° + 21° in ≤ 0.5° columns
  std::size_t segment = 0;
  double worstPlane = 0.0;
  const double rBottom = R + p.bottomMeters * k, rTop = R + p.topMeters * k;
  for (std::size_t q = 0; q < m.positions.size(); q += 6) {
    const glm::dvec3 b0 = m.originMeters + glm::dvec3(m.positions[q]);
    const glm::dvec3 t0 = m.originMeters + glm::dvec3(m.positions[q + 1]);
    const glm::dvec3 b1 = m.originMeters + glm::dvec3(m.positions[q + 2]);
    const glm::dvec3 t1 = m.originMeters + glm::dvec3(m.positions[q + 5]);
    // Which segment: the one whose plane holds the column.
    auto planeOf = [&](std::size_t s) {
      return glm::normalize(glm::cross(volume::unitVector(pts[s]), volume::unitVector(pts[s + 1])));
    };
    if (std::abs(glm::dot(planeOf(segment), b1)) > 1.0) ++segment;  // b0 may be the corner
    REQUIRE(segment < 2);
    for (const glm::dvec3& v : {b0, t0, b1, t1})
      worstPlane = std::max(worstPlane, std::abs(glm::dot(planeOf(segment), v)));
    CHECK(glm::length(b0) == Approx(rBottom).margin(1.0));
    CHECK(glm::length(0.5 * (t0 + t1)) >= rTop - 1.0);
    CHECK(std::acos(glm::dot(glm::normalize(b0), glm::normalize(b1))) <=
          volume::kCurtainColumnRadians + 1e-9);
    // Radial sides: the top vertex straight above the bottom one.
    CHECK(glm::length(glm::cross(glm::normalize(b0), glm::normalize(t0))) < 1e-6);
  }
  INFO("farthest vertex from its plane: " << worstPlane << " m");
  CHECK(worstPlane <= 1.0);
  CHECK(segment == 1);
}
