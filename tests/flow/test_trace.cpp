// The integrator against flows whose paths are known in closed form (engine/flow/analytic_wind.hpp):
// solid-body rotation on the sphere (circles, one about the poles' axis and one through the
// poles), a uniform updraft (straight up, ending at the top), a rotation whose speed varies in
// time (pathlines), backward integration, and every way a line ends.
#include <atomic>
#include <catch2/catch.hpp>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <glm/geometric.hpp>
#include <numbers>

#include "atmoglobe/flow/analytic_wind.hpp"
#include "atmoglobe/flow/seeds.hpp"
#include "atmoglobe/flow/trace.hpp"
#include "atmoglobe/geo/earth.hpp"

using namespace atmo;
using glm::dvec3;

namespace {

constexpr double kDay = 86400.0;

std::vector<flow::TraceLine> run(flow::WindField& field, const std::vector<dvec3>& seeds,
                                 const flow::TraceSettings& s, double start = 0.0) {
  auto lines = flow::trace(field, seeds, start, s);
  REQUIRE(lines);
  return std::move(lines.value());
}

dvec3 seedAt(double lonDeg, double latDeg, double h) {
  return geo::toCartesian(geo::Cartographic::fromDegrees(lonDeg, latDeg, h));
}

// The bound the controller keeps: each accepted step's local error is at most the tolerance,
// and the error of a stable flow (a rotation moves errors along, never grows them) is at most
// their sum.
double globalBound(const flow::TraceLine& l, const flow::TraceSettings& s) {
  return double(l.points.size() - 1) * s.toleranceMeters;
}

// A field that is @p inner's wind where z < 0 and missing where z ≥ 0 (a hole in the data).
class MissingNorth final : public flow::WindField {
 public:
  explicit MissingNorth(const flow::WindField& inner) : inner_(inner) {}
  flow::WindSample at(const dvec3& p, double t) const override {
    if (p.z >= 0.0) return {flow::WindSample::Status::Missing, {}};
    return inner_.at(p, t);
  }

 private:
  const flow::WindField& inner_;
};

// A field that ends at @p last seconds (a dataset's last step).
class Ending final : public flow::WindField {
 public:
  Ending(const flow::WindField& inner, double last) : inner_(inner), last_(last) {}
  flow::WindSample at(const dvec3& p, double t) const override { return inner_.at(p, t); }
  double lastTime() const override { return last_; }

 private:
  const flow::WindField& inner_;
  double last_;
};

}  // namespace

TEST_CASE("solid-body rotation closes its circles after one revolution", "[flow]") {
  const double omega = 2.0 * std::numbers::pi / kDay;  // one turn a day: 463 m/s at the equator
  flow::TraceSettings s;
  s.durationSeconds = kDay;
  s.maxStepSeconds = kDay;  // the tolerance alone sets the steps
  SECTION("about the poles' axis, at 30°N and 2 km up") {
    flow::SolidBodyRotation spin({0, 0, 1}, omega);
    const dvec3 p0 = seedAt(-60.0, 30.0, 2000.0);
    const auto lines = run(spin, {p0}, s);
    const flow::TraceLine& l = lines[0];
    CHECK(l.end == flow::LineEnd::Duration);
    CHECK(l.points.back().timeSeconds == Approx(kDay).margin(1e-6));
    const double closure = glm::length(l.points.back().positionMeters - p0);
    INFO("closure " << closure << " m over " << l.points.size() << " points");
    CHECK(closure <= globalBound(l, s));
    // The height stays: every point within the bound of 2 km.
    for (const auto& p : l.points)
      CHECK(std::abs(glm::length(p.positionMeters) - glm::length(p0)) <= globalBound(l, s));
    // Counter-clockwise seen from above the north pole: eastward, the longitude grows first.
    const auto c1 = geo::toCartographic(l.points[1].positionMeters);
    CHECK(c1.longitudeRadians > geo::radians(-60.0));
  }
  SECTION("about an axis in the equator's plane: circles through both poles") {
    flow::SolidBodyRotation spin({1, 0, 0}, omega);
    const dvec3 p0 = seedAt(90.0, 0.0, 5000.0);  // on the circle x = 0 through both poles
    const auto lines = run(spin, {p0}, s);
    const flow::TraceLine& l = lines[0];
    const double closure = glm::length(l.points.back().positionMeters - p0);
    INFO("closure " << closure << " m over " << l.points.size() << " points");
    CHECK(closure <= globalBound(l, s));
    // It passed over both poles: its latitudes reach ±89.9°.
    double most = -90.0, least = 90.0;
    for (const auto& p : l.points) {
      const double lat = geo::degrees(geo::toCartographic(p.positionMeters).latitudeRadians);
      most = std::max(most, lat);
      least = std::min(least, lat);
    }
    CHECK(most > 88.0);
    CHECK(least < -88.0);
    // Every point on the exact circle at its own time, within the bound.
    for (const auto& p : l.points)
      CHECK(glm::length(p.positionMeters - spin.positionAt(p0, p.timeSeconds)) <= globalBound(l, s));
  }
}

TEST_CASE("classic RK4 at a fixed step converges at 4th order", "[flow]") {
  // Halving the step divides the error of a 4th-order method by 2^4 = 16; the rotation's
  // error is smooth in the step, so the ratio is within 12..20 until rounding (1e-9 of the
  // 6e6 m radius) matters, far below the errors here (metres).
  flow::SolidBodyRotation spin({0, 0, 1}, 2.0 * std::numbers::pi / kDay);
  const dvec3 p0 = seedAt(0.0, 45.0, 0.0);
  flow::TraceSettings s;
  s.durationSeconds = kDay;
  double last = 0.0;
  for (double step : {3600.0, 1800.0, 900.0}) {
    s.fixedStepSeconds = step;
    const auto lines = run(spin, {p0}, s);
    const double error = glm::length(lines[0].points.back().positionMeters - p0);
    INFO("step " << step << " s: error " << error << " m");
    CHECK(lines[0].points.size() == std::size_t(kDay / step) + 1);
    if (last > 0.0) {
      CHECK(last / error > 12.0);
      CHECK(last / error < 20.0);
    }
    last = error;
  }
}

TEST_CASE("a uniform updraft rises straight up and ends at the data's top", "[flow]") {
  flow::UniformUpdraft up(2.0, 10000.0);
  flow::TraceSettings s;
  s.durationSeconds = kDay;
  const dvec3 p0 = seedAt(-70.0, 25.0, 1000.0);
  const auto lines = run(up, {p0}, s);
  const flow::TraceLine& l = lines[0];
  CHECK(l.end == flow::LineEnd::LeftData);
  const auto last = geo::toCartographic(l.points.back().positionMeters);
  // It ends within one least step of the top (2 m/s × 0.25 s = 0.5 m), 9 km up after 4500 s.
  CHECK(last.heightMeters <= 10000.0);
  CHECK(last.heightMeters >= 10000.0 - 2.0 * s.minStepSeconds - 1e-6);
  CHECK(l.points.back().timeSeconds == Approx((last.heightMeters - 1000.0) / 2.0).margin(1e-3));
  // Straight up: the longitude and latitude stay to 1e-12 rad (rounding of 6e6 m).
  CHECK(last.longitudeRadians == Approx(geo::radians(-70.0)).margin(1e-12));
  CHECK(last.latitudeRadians == Approx(geo::radians(25.0)).margin(1e-12));
}

TEST_CASE("pathlines follow a flow that changes in time, forward and back", "[flow]") {
  // ω varies by ±50% over 6 h: the path is a circle traversed unevenly; its place at every time
  // is Rodrigues' rotation by the integral of ω.
  flow::SolidBodyRotation spin({0.3, -0.2, 1.0}, 2.0 * std::numbers::pi / kDay, 0.5, 6 * 3600.0);
  flow::TraceSettings s;
  s.durationSeconds = 12 * 3600.0;
  const std::vector<dvec3> seeds = flow::toCartesian(
      flow::seedsAlong(geo::Cartographic::fromDegrees(-80, 10, 0), geo::Cartographic::fromDegrees(-20, 60, 8000), 5));
  const auto lines = run(spin, seeds, s);
  REQUIRE(lines.size() == 5);
  for (std::size_t i = 0; i < lines.size(); ++i)
    for (const auto& p : lines[i].points)
      CHECK(glm::length(p.positionMeters - spin.positionAt(seeds[i], p.timeSeconds)) <=
            globalBound(lines[i], s));
  // Backward from where the lines ended, released at 12 h: back to the seeds.
  std::vector<dvec3> ends;
  for (const auto& l : lines) ends.push_back(l.points.back().positionMeters);
  s.backward = true;
  const auto back = run(spin, ends, s, 12 * 3600.0);
  for (std::size_t i = 0; i < back.size(); ++i) {
    CHECK(back[i].points.back().timeSeconds == Approx(-12 * 3600.0));
    CHECK(glm::length(back[i].points.back().positionMeters - seeds[i]) <=
          globalBound(lines[i], s) + globalBound(back[i], s));
  }
}

TEST_CASE("a line ends where the wind goes missing, at the data's last time, at its point limit", "[flow]") {
  flow::SolidBodyRotation spin({1, 0, 0}, 2.0 * std::numbers::pi / kDay);
  const dvec3 p0 = seedAt(90.0, -30.0, 0.0);  // a turn about +x takes it north, over x = 0
  flow::TraceSettings s;
  s.durationSeconds = kDay;
  SECTION("missing wind north of the equator: it stops at the equator") {
    MissingNorth hole(spin);
    const auto lines = run(hole, {p0}, s);
    CHECK(lines[0].end == flow::LineEnd::MissingWind);
    const dvec3 last = lines[0].points.back().positionMeters;
    // Within one least step's travel (463 m/s × 0.25 s) of the plane z = 0.
    CHECK(last.z < 0.0);
    CHECK(last.z > -463.4 * s.minStepSeconds * 1.01 - 1.0);
  }
  SECTION("missing wind at the seed: one point") {
    MissingNorth hole(spin);
    const auto lines = run(hole, {seedAt(0, 10, 0)}, s);
    CHECK(lines[0].end == flow::LineEnd::MissingWind);
    CHECK(lines[0].points.size() == 1);
  }
  SECTION("the data's time ends at 3 h") {
    Ending short3(spin, 3 * 3600.0);
    const auto lines = run(short3, {p0}, s);
    CHECK(lines[0].end == flow::LineEnd::DataTimeEnd);
    CHECK(lines[0].points.back().timeSeconds == Approx(3 * 3600.0));
  }
  SECTION("the point limit") {
    s.maxPoints = 7;
    const auto lines = run(spin, {p0}, s);
    CHECK(lines[0].end == flow::LineEnd::PointLimit);
    CHECK(lines[0].points.size() == 7);
  }
}

TEST_CASE("seeds along a great circle and over a box", "[flow]") {
  const auto a = geo::Cartographic::fromDegrees(-80, 0, 0), b = geo::Cartographic::fromDegrees(-60, 0, 1000);
  const auto line = flow::seedsAlong(a, b, 5);
  REQUIRE(line.size() == 5);
  CHECK(geo::degrees(line[2].longitudeRadians) == Approx(-70.0));
  CHECK(line[2].heightMeters == Approx(500.0));
  CHECK(geo::degrees(line[4].longitudeRadians) == Approx(-60.0));
  CHECK(flow::seedsAlong(a, b, 1)[0].heightMeters == Approx(500.0));
  const auto box = flow::seedsInBox(a, geo::Cartographic::fromDegrees(-60, 20, 1000), 3, 2, 2);
  REQUIRE(box.size() == 12);
  CHECK(geo::degrees(box[1].longitudeRadians) == Approx(-70.0));
  CHECK(geo::degrees(box[3].latitudeRadians) == Approx(20.0));
  CHECK(box[6].heightMeters == Approx(1000.0));
}

namespace {
// @p inner, counting the samples taken (the integrator's cost).
class Counted final : public flow::WindField {
 public:
  explicit Counted(const flow::WindField& inner) : inner_(inner) {}
  flow::WindSample at(const dvec3& p, double t) const override {
    ++count;
    return inner_.at(p, t);
  }
  mutable std::atomic<std::size_t> count{0};

 private:
  const flow::WindField& inner_;
};
}  // namespace

// Not a check: the table of docs/RENDERING.md ("Streamlines and trajectories"), each method's
// error against its cost on the two analytic flows. scripts/flow_table.sh runs it.
TEST_CASE("the integrator's error against its step", "[.table]") {
  const char* out = std::getenv("ATMOGLOBE_FLOW_TABLE");
  REQUIRE(out);
  std::ofstream csv(out);
  csv << "method,setting,flow,samples,points,error_m\n";
  flow::SolidBodyRotation steady({0, 0, 1}, 2.0 * std::numbers::pi / kDay);
  flow::SolidBodyRotation varying({0.3, -0.2, 1.0}, 2.0 * std::numbers::pi / kDay, 0.5, 6 * 3600.0);
  const dvec3 p0 = seedAt(-60.0, 45.0, 2000.0);
  const auto row = [&](const char* method, double setting, flow::TraceSettings s) {
    for (auto [name, field] : {std::pair{"rotation, one turn (24 h)", &steady},
                               {"varying rotation (12 h)", &varying}}) {
      s.durationSeconds = field == &steady ? kDay : 12 * 3600.0;
      Counted counted(*field);
      const auto lines = run(counted, {p0}, s);
      const auto& l = lines[0];
      const double error = glm::length(l.points.back().positionMeters -
                                       field->positionAt(p0, l.points.back().timeSeconds));
      csv << method << "," << setting << ",\"" << name << "\"," << counted.count << ","
          << l.points.size() << "," << error << "\n";
    }
  };
  for (double step : {3600.0, 1800.0, 900.0, 450.0, 225.0, 112.5}) {
    flow::TraceSettings s;
    s.fixedStepSeconds = step;
    row("rk4 step s", step, s);
  }
  for (double tol : {100.0, 10.0, 1.0, 0.1, 0.01}) {
    flow::TraceSettings s;
    s.toleranceMeters = tol;
    s.maxStepSeconds = kDay;
    row("dopri5 tolerance m", tol, s);
  }
}
