// Wind barbs and arrows (engine/flow/barbs.hpp): the count of pennants, barbs and half barbs by
// speed, the staff pointing where the wind comes from with the feathers on the hemisphere's side,
// on a Lambert WRF grid too (its grid-relative wind turned as wrf-python's uvmet turns it), and
// a view's glyphs spaced on screen and kept where they are as the camera moves.
#include <catch2/catch.hpp>
#include <cmath>
#include <glm/geometric.hpp>
#include <set>

#include "atmoglobe/flow/barbs.hpp"
#include "atmoglobe/flow/data_wind.hpp"
#include "uvmet.hpp"

using namespace atmo;
using glm::dvec2;

TEST_CASE("a barb's pennants, barbs and half barbs by speed, rounded to 5 kt", "[flow][barbs]") {
  using S = flow::BarbShape;
  const std::pair<double, S> cases[] = {
      {0.0, {0, 0, 0, true}},  {2.4, {0, 0, 0, true}}, {2.6, {0, 0, 1, false}},
      {7.4, {0, 0, 1, false}}, {7.6, {0, 1, 0, false}}, {47.0, {0, 4, 1, false}},
      {48.0, {1, 0, 0, false}}, {65.0, {1, 1, 1, false}}, {103.0, {2, 0, 1, false}},
      {146.0, {2, 4, 1, false}}};
  for (const auto& [knots, shape] : cases) {
    INFO(knots << " kt");
    CHECK(flow::barbShape(knots) == shape);
  }
}

TEST_CASE("a barb's staff points into the wind, its feathers on the hemisphere's side", "[flow][barbs]") {
  const double kt = flow::kMetresPerSecondPerKnot;
  SECTION("65 kt from the west, north of the equator") {
    const auto s = flow::barbStrokes(65.0 * kt, 0.0, 1000.0, false);
    REQUIRE(s.size() == 4);  // staff, pennant, barb, half barb
    CHECK(s[0].front() == dvec2(0.0));
    CHECK(s[0].back().x == Approx(-1000.0));  // west: where it comes from
    CHECK(s[0].back().y == Approx(0.0).margin(1e-9));
    CHECK(s[1].size() == 4);  // the pennant, closed
    CHECK(s[1].front() == s[1].back());
    for (std::size_t i = 1; i < 4; ++i) CHECK(s[i][1].y > 0.0);  // to the staff's right: north
    // The half barb is half a barb.
    CHECK(glm::length(s[3][1] - s[3][0]) == Approx(0.5 * glm::length(s[2][1] - s[2][0])));
  }
  SECTION("the same south of the equator: the feathers to the south") {
    const auto s = flow::barbStrokes(65.0 * kt, 0.0, 1000.0, true);
    for (std::size_t i = 1; i < 4; ++i) CHECK(s[i][1].y < 0.0);
  }
  SECTION("20 kt from the north: the staff north, two barbs to the east") {
    const auto s = flow::barbStrokes(0.0, -20.0 * kt, 1000.0, false);
    REQUIRE(s.size() == 3);
    CHECK(s[0].back().y == Approx(1000.0));
    CHECK(s[1][1].x > 0.0);
    CHECK(s[2][1].x > 0.0);
  }
  SECTION("calm: a circle") {
    const auto s = flow::barbStrokes(0.5, 0.5, 1000.0, false);
    REQUIRE(s.size() == 1);
    CHECK(glm::length(s[0][3]) == Approx(200.0));
  }
  SECTION("an arrow points downwind, as long as its speed") {
    const auto a = flow::arrowStrokes(3.0, 4.0, 100.0);
    REQUIRE(a.size() == 2);
    CHECK(a[0].back().x == Approx(300.0));
    CHECK(a[0].back().y == Approx(400.0));
  }
}

TEST_CASE("barbs on a Lambert WRF grid point where wrf-python's uvmet says", "[flow][barbs]") {
  const auto d = test::lambertDataset();
  const auto w = flow::findWind(*d, "U,V");
  REQUIRE(w);
  flow::DataWind wind(d, w.value());
  const double t = flow::timeOfStep(*d, 1.0);
  REQUIRE(wind.prepare(t, t));
  const flow::GroundWind ground = flow::groundWindOf(wind, t);
  // At column (8, 6), 9 km up: the staff along −(east, north) of uvmet's turn.
  geo::Cartographic c = d->columnAt(8, 6);
  c.heightMeters = 9000.0;
  flow::StepSamples samples(d, {"U", "V"});
  REQUIRE(samples.prepare(t, t));
  const double u = samples.at(0, c, t).value, v = samples.at(1, c, t).value;
  const dvec2 earth = test::uvmetOf(test::kLambertFile).earth(u, v, geo::degrees(c.longitudeRadians));
  const auto g = ground(c);
  REQUIRE(g);
  CHECK(g->x == Approx(earth.x).margin(1e-6));
  CHECK(g->y == Approx(earth.y).margin(1e-6));
  const auto strokes = flow::barbStrokes(g->x, g->y, 1000.0, false);
  const dvec2 staff = glm::normalize(strokes[0].back());
  CHECK(glm::dot(staff, -glm::normalize(earth)) == Approx(1.0).margin(1e-9));
}

namespace {
// A uniform wind of 30 kt from the south-west over the storm's box.
std::optional<dvec2> steady(const geo::Cartographic&) {
  return dvec2(1.0, 1.0) * (30.0 * flow::kMetresPerSecondPerKnot / std::sqrt(2.0));
}
}  // namespace

TEST_CASE("a view's barbs are spaced on screen and stay where they are as the camera moves", "[flow][barbs]") {
  const auto extent = geo::GeoExtent::fromDegrees(-83, 23.7, -62, 41.7).value();
  flow::GlyphLayout layout;
  layout.heightMeters = 3000.0;
  layout.spacingPx = 40.0;
  const auto cameraAt = [](double lon) {
    return geo::Camera::fromLookAt(geo::LookAt::fromDegrees(lon, 30.0, 1500.0, 0.0, -60.0).value(),
                                   640, 360, geo::radians(45.0), 5.0);
  };
  const auto a = flow::glyphsForView(cameraAt(-72.0), 5.0, extent, layout, steady);
  const auto b = flow::glyphsForView(cameraAt(-71.9), 5.0, extent, layout, steady);
  INFO(a.glyphs << " glyphs on a lattice of " << a.latticeDegrees << "°");
  CHECK(a.glyphs > 40);
  CHECK(a.glyphs < 640 * 360 / (40 * 40) + 50);
  CHECK(a.latticeDegrees == b.latticeDegrees);
  // 30 kt: a staff and three barbs a glyph, the staff first, from the glyph's node.
  const auto nodes = [](const flow::ViewGlyphs& g) {
    REQUIRE(g.lines.size() == 4 * g.glyphs);
    std::set<std::pair<long, long>> out;
    for (std::size_t i = 0; i < g.lines.size(); i += 4)
      out.insert({std::lround(g.lines[i].points[0].x * 1e6), std::lround(g.lines[i].points[0].y * 1e6)});
    return out;
  };
  const auto na = nodes(a), nb = nodes(b);
  std::size_t shared = 0;
  for (const auto& n : na) shared += nb.count(n);
  // A pan of 0.1° (a fraction of the lattice) keeps most glyphs on the same nodes.
  CHECK(double(shared) > 0.7 * double(na.size()));
  // Every node is on the lattice: a whole number of its spacing in degrees.
  for (const auto& [lon, lat] : na) {
    CHECK(std::abs(double(lon) * 1e-6 / a.latticeDegrees - std::round(double(lon) * 1e-6 / a.latticeDegrees)) < 1e-4);
    CHECK(std::abs(double(lat) * 1e-6 / a.latticeDegrees - std::round(double(lat) * 1e-6 / a.latticeDegrees)) < 1e-4);
  }
}
