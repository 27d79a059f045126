// The data's own wind (engine/flow/data_wind.hpp): found by name and checked, turned from a
// Lambert grid's axes to east and north as wrf-python's uvmet turns it, the synthetic Isabel's
// streamlines circling its eye counter-clockwise, pathlines through its steps, and variables
// sampled along lines as `atmoglobe probe` samples them.
#include <catch2/catch.hpp>
#include <cmath>
#include <glm/geometric.hpp>

#include "atmoglobe/data/track.hpp"
#include "atmoglobe/flow/data_wind.hpp"
#include "atmoglobe/flow/seeds.hpp"
#include "atmoglobe/geo/earth.hpp"
#include "uvmet.hpp"

using namespace atmo;
using glm::dvec3;

namespace {

std::shared_ptr<const data::Dataset> isabel(const char* grid = "60x60x20") {
  data::OpenOptions o;
  o.syntheticGrid = data::GridSize::parse(grid).value();
  auto d = data::openDataset("synthetic:isabel", o);
  REQUIRE(d);
  return std::shared_ptr<const data::Dataset>(std::move(d.value()));
}

// The winding angle of @p line about (@p lon0, @p lat0) (radians, counter-clockwise seen from
// above positive), on the local plane of the centre.
double winding(const flow::TraceLine& line, double lon0, double lat0) {
  double total = 0.0, last = 0.0;
  for (std::size_t i = 0; i < line.points.size(); ++i) {
    const auto c = geo::toCartographic(line.points[i].positionMeters);
    const double a = std::atan2(c.latitudeRadians - lat0,
                                (c.longitudeRadians - lon0) * std::cos(lat0));
    if (i > 0) total += std::remainder(a - last, 2.0 * geo::kPi);
    last = a;
  }
  return total;
}

}  // namespace

TEST_CASE("the wind is found by name and checked", "[flow]") {
  const auto d = isabel();
  const auto w = flow::findWind(*d, "");
  REQUIRE(w);
  CHECK(w->u == "U");
  CHECK(w->v == "V");
  CHECK(w->w == "W");
  CHECK_FALSE(w->gridRelative);
  const auto two = flow::findWind(*d, "U,V");
  REQUIRE(two);
  CHECK(two->w.empty());
  const auto one = flow::findWind(*d, "U");
  REQUIRE_FALSE(one);
  CHECK(one.error().message == "--wind 'U': expected U,V or U,V,W (the variables' names)");
  const auto unknown = flow::findWind(*d, "U,NOPE");
  REQUIRE_FALSE(unknown);
  CHECK_THAT(unknown.error().message, Catch::Contains("--wind") && Catch::Contains("NOPE"));
  const auto cloud = flow::findWind(*d, "U,QCLOUD");
  REQUIRE_FALSE(cloud);
  CHECK_THAT(cloud.error().message, Catch::Contains("QCLOUD is in") && Catch::Contains("expected a wind in m s-1"));
}

TEST_CASE("a Lambert grid's wind is turned to east and north as wrf-python's uvmet turns it", "[flow]") {
  const auto d = test::lambertDataset();
  const auto w = flow::findWind(*d, "U,V");
  REQUIRE(w);
  CHECK(w->gridRelative);
  const test::Uvmet uvmet = test::uvmetOf(test::kLambertFile);
  const auto u = d->readStep("U", 0), v = d->readStep("V", 0);
  REQUIRE(u);
  REQUIRE(v);
  flow::DataWind wind(d, w.value());
  const double t = flow::timeOfStep(*d, 0.0);
  REQUIRE(wind.prepare(t, t));
  for (auto [i, j, k] : {std::array<std::size_t, 3>{2, 2, 5}, {7, 5, 12}, {4, 6, 20}}) {
    const std::size_t n = i + u->nx * (j + u->ny * k);
    const geo::Cartographic c0 = d->columnAt(i, j);
    const geo::Cartographic c{c0.longitudeRadians, c0.latitudeRadians, double((*u->heights)[n])};
    const glm::dvec2 earth = uvmet.earth(double(u->values[n]), double(v->values[n]), geo::degrees(c.longitudeRadians));
    const double ue = earth.x, vn = earth.y;
    const flow::WindSample s = wind.at(geo::toCartesian(c), t);
    REQUIRE(s.status == flow::WindSample::Status::Value);
    const geo::LocalFrame f = geo::localFrame(c.longitudeRadians, c.latitudeRadians);
    INFO("column " << i << "," << j << " level " << k);
    // At a node the trilinear value is the node's (to float rounding of the grid's
    // coordinates); 1e-3 m/s is a thousandth of these winds.
    CHECK(glm::dot(s.velocity, f.east) == Approx(ue).margin(1e-3));
    CHECK(glm::dot(s.velocity, f.north) == Approx(vn).margin(1e-3));
  }
}

TEST_CASE("the synthetic Isabel's streamlines circle its eye counter-clockwise", "[flow]") {
  const auto d = isabel();
  const auto track = data::computeTrack(*d);
  REQUIRE(track);
  const double lon0 = geo::radians(track->points[0].longitudeDeg);
  const double lat0 = geo::radians(track->points[0].latitudeDeg);
  const auto w = flow::findWind(*d, "U,V");  // horizontal: the lines stay at 3 km
  REQUIRE(w);
  flow::DataWind wind(d, w.value());
  flow::FrozenWind frozen(wind, flow::timeOfStep(*d, 0.0));
  std::vector<geo::Cartographic> ring;
  for (int a = 0; a < 8; ++a) {
    const double th = a * geo::kPi / 4.0;
    ring.push_back({lon0 + geo::radians(1.5) * std::cos(th) / std::cos(lat0),
                    lat0 + geo::radians(1.5) * std::sin(th), 3000.0});
  }
  flow::TraceSettings s;
  s.durationSeconds = 3 * 3600.0;
  auto lines = flow::trace(frozen, flow::toCartesian(ring), 0.0, s);
  REQUIRE(lines);
  for (const auto& l : lines.value()) {
    const double turn = winding(l, lon0, lat0);
    INFO("winding " << geo::degrees(turn) << "° over " << l.points.size() << " points, end "
                    << flow::describe(l.end));
    // 1.5° (about 165 km) from the eye the synthetic storm's wind is 30–50 m/s tangential:
    // 3 h carry a line a quarter to half a turn, always counter-clockwise.
    CHECK(turn > geo::radians(45.0));
    CHECK(l.end == flow::LineEnd::Duration);
  }
}

TEST_CASE("pathlines move through the data's steps and stop at its last", "[flow]") {
  const auto d = isabel("40x40x10");
  REQUIRE(d->time().size() >= 4);
  const auto w = flow::findWind(*d, "");
  REQUIRE(w);
  flow::DataWind wind(d, w.value());
  const double start = flow::timeOfStep(*d, double(d->time().size()) - 2.5);  // 2.5 steps before the end
  flow::TraceSettings s;
  s.durationSeconds = 10 * 3600.0;
  const std::vector<dvec3> seeds =
      flow::toCartesian({geo::Cartographic::fromDegrees(-70.0, 28.0, 2000.0)});
  auto path = flow::trace(wind, seeds, start, s);
  REQUIRE(path);
  const flow::TraceLine& l = path->front();
  if (l.end == flow::LineEnd::DataTimeEnd)
    CHECK(l.points.back().timeSeconds == Approx(d->time().values.back() - start));
  else
    CHECK(l.end == flow::LineEnd::LeftData);
  CHECK(l.points.size() > 2);
  // The streamline from the same seed at the same time differs: the storm moves.
  flow::FrozenWind frozen(wind, start);
  s.durationSeconds = l.points.back().timeSeconds;
  auto stream = flow::trace(frozen, seeds, start, s);
  REQUIRE(stream);
  CHECK(glm::length(stream->front().points.back().positionMeters - l.points.back().positionMeters) > 100.0);
}

TEST_CASE("variables along a line are sampled as probe samples them", "[flow]") {
  const auto d = isabel("40x40x10");
  const auto w = flow::findWind(*d, "");
  REQUIRE(w);
  flow::DataWind wind(d, w.value());
  const double start = flow::timeOfStep(*d, 1.0);
  flow::TraceSettings s;
  s.durationSeconds = 5400.0;
  const auto seed = geo::Cartographic::fromDegrees(-72.0, 27.0, 1500.0);
  auto lines = flow::trace(wind, flow::toCartesian({seed}), start, s);
  REQUIRE(lines);
  auto sampled = flow::sampleAlong(d, lines.value(), {"U", "TC"}, start, false);
  REQUIRE(sampled);
  REQUIRE(sampled->values.size() == 2);
  // The seed's U: the step's own value there (no blend at a whole step).
  flow::StepSamples one(d, {"U"});
  REQUIRE(one.prepare(start, start));
  const auto u0 = one.at(0, seed, start);
  REQUIRE(u0.status == reference::ProbeValue::Status::Value);
  CHECK(sampled->values[0][0] == Approx(u0.value).epsilon(1e-12));
  // Every point has a temperature (the line stays in the data).
  for (double t : sampled->values[1]) CHECK(std::isfinite(t));
  const auto table = flow::tableOf(sampled.value());
  CHECK(data::checkTable(table));
  CHECK(table.rowSize.front() == lines->front().points.size());
  auto bad = flow::sampleAlong(d, lines.value(), {"NOPE"}, start, false);
  REQUIRE_FALSE(bad);
  CHECK_THAT(bad.error().message, Catch::Contains("--sample") && Catch::Contains("NOPE"));
}
