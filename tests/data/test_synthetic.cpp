#include <catch2/catch.hpp>
#include <algorithm>
#include <cmath>
#include <cstring>

#include "atmoglobe/data/dataset.hpp"
#include "atmoglobe/data/global.hpp"
#include "atmoglobe/data/isabel.hpp"
#include "atmoglobe/data/track.hpp"
#include "fields.hpp"

using namespace atmo;
using namespace atmo::data;

namespace {
std::unique_ptr<Dataset> small() { return isabel::openSynthetic(GridSize{100, 100, 40}); }

// Surface (lowest level) pressure minimum: the storm's centre.
std::pair<double, double> surfaceCentre(const Dataset& d, std::size_t step) {
  const Field f = d.readStep("P", step).value();
  double best = 1e30;
  std::pair<double, double> at{0, 0};
  for (std::size_t j = 0; j < f.ny; ++j)
    for (std::size_t i = 0; i < f.nx; ++i) {
      const float v = f.values[i + f.nx * j];
      if (!std::isnan(v) && double(v) < best) {
        best = double(v);
        at = {geo::degrees(d.longitude().values[i]), geo::degrees(d.latitude().values[j])};
      }
    }
  return at;
}
}  // namespace

TEST_CASE("synthetic Isabel has Isabel's grid, variables and time axis", "[data][synthetic]") {
  const auto d = isabel::openSynthetic(GridSize{});
  REQUIRE(d->longitude().size() == 500);
  REQUIRE(d->latitude().size() == 500);
  REQUIRE(d->vertical().size() == 100);
  REQUIRE(d->time().size() == 48);
  REQUIRE(d->vertical().values.front() == Approx(35.0));
  REQUIRE(d->vertical().values[1] - d->vertical().values[0] == Approx(200.0));
  REQUIRE(d->vertical().values.back() == Approx(19835.0));
  REQUIRE(geo::degrees(d->extent().westRadians()) == Approx(-83.0));
  REQUIRE(geo::degrees(d->extent().northRadians()) == Approx(41.7));
  for (const char* name :
       {"QCLOUD", "QRAIN", "QVAPOR", "PRECIP", "TC", "P", "U", "V", "W", "SPEED"})
    REQUIRE(d->variable(name).ok());
  auto bad = d->variable("QFOG");
  REQUIRE_FALSE(bad.ok());
  REQUIRE(bad.error().message.find("QCLOUD") != std::string::npos);  // lists the valid names
}

TEST_CASE("every variable stays inside Isabel's published range", "[data][synthetic]") {
  const auto d = small();
  for (const auto& v : d->variables()) {
    for (std::size_t step : {std::size_t(0), std::size_t(23), std::size_t(47)}) {
      const FieldStats s = computeStats(d->readStep(v.name, step).value());
      INFO(v.name << " step " << step << ": " << s.min << " .. " << s.max);
      // The generator is built to these ranges; float rounding is the only slack (1e-6 relative).
      REQUIRE(s.min >= v.nominalMin - 1e-6 * std::abs(v.nominalMin) - 1e-12);
      REQUIRE(s.max <= v.nominalMax + 1e-6 * std::abs(v.nominalMax) + 1e-12);
      // ...and, while the storm is mature (not yet weakened inland), uses a good part of it: a
      // nearly constant field would show nothing.
      if (step < 36) REQUIRE(s.max - s.min > 0.3 * (v.nominalMax - v.nominalMin));
    }
  }
}

TEST_CASE("generation is deterministic", "[data][synthetic]") {
  const auto a = small(), b = small();
  test::requireSameField(a->readStep("QCLOUD", 11).value(), b->readStep("QCLOUD", 11).value());
}

TEST_CASE("below the terrain is missing, over the sea is not", "[data][synthetic]") {
  const auto d = small();
  const Field f = d->readStep("TC", 0).value();
  auto at = [&](double lonDeg, double latDeg, std::size_t k) {
    const auto i = std::size_t(std::lround((lonDeg + 83.0) / 21.0 * 99.0));
    const auto j = std::size_t(std::lround((latDeg - 23.7) / 18.0 * 99.0));
    return f.values[i + f.nx * (j + f.ny * k)];
  };
  REQUIRE(std::isnan(at(-80.5, 37.5, 0)));         // Blue Ridge, Virginia, lowest level
  REQUIRE_FALSE(std::isnan(at(-80.5, 37.5, 39)));  // same column near the top
  REQUIRE_FALSE(std::isnan(at(-65.0, 30.0, 0)));   // open Atlantic
  const FieldStats s = computeStats(f);
  REQUIRE(s.missingFraction > 0.0);
  REQUIRE(s.missingFraction < 0.05);
}

TEST_CASE("the storm moves north-north-west to landfall in North Carolina", "[data][synthetic]") {
  const auto d = isabel::openSynthetic(GridSize{200, 200, 10});
  const auto start = surfaceCentre(*d, 0);
  const auto landfall = surfaceCentre(*d, 35);  // hour 36
  const auto end = surfaceCentre(*d, 47);
  // Grid spacing is ~0.1°; the centre found on it is within a cell of the analytic track.
  REQUIRE(landfall.first == Approx(-76.4).margin(0.3));
  REQUIRE(landfall.second == Approx(34.9).margin(0.3));
  const double dLon = (landfall.first - start.first) * std::cos(geo::radians(31.0));
  const double dLat = landfall.second - start.second;
  const double bearing = geo::degrees(std::atan2(dLon, dLat));  // from north, clockwise
  REQUIRE(bearing < -15.0);                                     // west of north...
  REQUIRE(bearing > -45.0);  // ...but more north than north-west: NNW
  REQUIRE(end.second > landfall.second);
  // Weakening inland: the surface wind maximum drops after landfall.
  const double vLandfall = computeStats(d->readStep("SPEED", 35).value()).max;
  const double vEnd = computeStats(d->readStep("SPEED", 47).value()).max;
  REQUIRE(vEnd < 0.8 * vLandfall);
}

TEST_CASE("anatomy: calm eye, eyewall updrafts, warm core aloft", "[data][synthetic]") {
  const auto d = isabel::openSynthetic(GridSize{200, 200, 40});
  const auto centre = surfaceCentre(*d, 23);
  const auto index = [&](double lonDeg, double latDeg) {
    const auto i = std::size_t(std::lround((lonDeg + 83.0) / 21.0 * 199.0));
    const auto j = std::size_t(std::lround((latDeg - 23.7) / 18.0 * 199.0));
    return i + 200 * j;
  };
  const Field speed = d->readStep("SPEED", 23).value();
  const Field w = d->readStep("W", 23).value();
  const Field tc = d->readStep("TC", 23).value();
  const std::size_t eye = index(centre.first, centre.second);
  // 48 km east of the centre is on the surface radius of maximum wind (48 km at hour 24).
  const double kmPerLonDeg = 111.2 * std::cos(geo::radians(centre.second));
  const std::size_t wall = index(centre.first + 48.0 / kmPerLonDeg, centre.second);
  REQUIRE(speed.values[eye] < 0.3f * speed.values[wall]);
  // The strongest updraft at ~7.5 km sits in the eyewall ring (which slopes outward to ~62 km
  // there), at least 5 m/s; the eye column sinks.
  const std::size_t mid = 200 * 200 * 15;
  float wMax = -1e30f;
  double wMaxKm = 0.0;
  for (std::size_t j = 0; j < 200; ++j)
    for (std::size_t i = 0; i < 200; ++i) {
      const float v = w.values[mid + i + 200 * j];
      if (!std::isnan(v) && v > wMax) {
        wMax = v;
        const double lon = -83.0 + 21.0 * double(i) / 199.0, lat = 23.7 + 18.0 * double(j) / 199.0;
        wMaxKm = std::hypot((lon - centre.first) * kmPerLonDeg, (lat - centre.second) * 111.2);
      }
    }
  REQUIRE(wMax > 5.0f);
  REQUIRE(wMaxKm > 40.0);
  REQUIRE(wMaxKm < 90.0);
  REQUIRE(w.values[mid + eye] < 0.0f);
  const std::size_t upper = 200 * 200 * 20;  // ~10 km
  const std::size_t far = index(-64.0, 26.0);
  REQUIRE(tc.values[upper + eye] > tc.values[upper + far] + 5.0f);
}

TEST_CASE("grid sizes parse and reject nonsense", "[data][grid]") {
  REQUIRE(GridSize::parse("64x32x10").ok());
  REQUIRE(GridSize::parse("64x32x10")->ny == 32);
  for (const char* bad : {"", "64x32", "64x32x1", "0x10x10", "64x32x10x", "axbxc", "99999x2x2"})
    REQUIRE_FALSE(GridSize::parse(bad).ok());
}

namespace {

// The mean |difference| between x-neighbours relative to the larger of the two, where that is
// above 5 % of the field's maximum: how much the field changes from one cell to the next
// inside the clouds (1 at an edge from cloud to clear air within a cell).
double cellToCell(const Field& f) {
  double top = 0.0;
  for (float v : f.values)
    if (std::isfinite(v)) top = std::max(top, double(v));
  double sum = 0.0;
  std::size_t n = 0;
  for (std::size_t k = 0; k < f.nz; ++k)
    for (std::size_t j = 0; j < f.ny; ++j)
      for (std::size_t i = 0; i + 1 < f.nx; ++i) {
        const double a = f.values[i + f.nx * (j + f.ny * k)],
                     b = f.values[i + 1 + f.nx * (j + f.ny * k)];
        if (!std::isfinite(a) || !std::isfinite(b) || std::max(a, b) < 0.05 * top) continue;
        sum += std::abs(a - b) / std::max(a, b);
        ++n;
      }
  return n ? sum / double(n) : 0.0;
}

}  // namespace

TEST_CASE("synthetic:isabel:detail adds grid-scale structure, seeded and within range",
          "[data][synthetic]") {
  const GridSize grid{400, 400, 12};
  const auto plain = openDataset("synthetic:isabel", {grid}).value();
  const auto detail = openDataset("synthetic:isabel:detail", {grid}).value();
  const auto again = openDataset("synthetic:isabel:detail=1", {grid}).value();
  const auto other = openDataset("synthetic:isabel:detail=7", {grid}).value();
  CHECK(detail->source() == "synthetic:isabel:detail=1");
  const Field p = plain->readStep("QCLOUD", 24).value();
  const Field d = detail->readStep("QCLOUD", 24).value();
  // Deterministic: the same seed gives the same bytes; another seed another field.
  const auto same = [](const Field& a, const Field& b) {
    return a.values.size() == b.values.size() &&
           std::memcmp(a.values.data(), b.values.data(), a.values.size() * sizeof(float)) == 0;
  };
  CHECK(same(d, again->readStep("QCLOUD", 24).value()));
  CHECK_FALSE(same(d, other->readStep("QCLOUD", 24).value()));
  // Inside the clouds the detailed field changes several times more from cell to cell: edges
  // a cell or two wide, where the analytic storm is smooth at the grid scale (5 km cells
  // here). Measured 0.066 plain and 0.19 detailed on this grid; 2× leaves room for other seeds.
  const double smooth = cellToCell(p), rough = cellToCell(d);
  INFO("plain " << smooth << ", detail " << rough);
  CHECK(rough > 2.0 * smooth);
  // The storm is still there: the detail thins the clouds, it does not replace them.
  double sumPlain = 0.0, sumDetail = 0.0;
  for (std::size_t n = 0; n < p.values.size(); ++n)
    if (std::isfinite(p.values[n])) {
      sumPlain += double(p.values[n]);
      sumDetail += double(d.values[n]);
    }
  CHECK(sumDetail > 0.4 * sumPlain);
  CHECK(sumDetail < 1.2 * sumPlain);
  // Every variable stays within the range the dataset declares; terrain stays missing.
  for (const char* name : {"QCLOUD", "PRECIP", "W"}) {
    const Field f = detail->readStep(name, 24).value();
    const Field g = plain->readStep(name, 24).value();
    const auto info = detail->variable(name).value();
    for (std::size_t n = 0; n < f.values.size(); ++n) {
      REQUIRE(std::isnan(f.values[n]) == std::isnan(g.values[n]));
      if (std::isfinite(f.values[n])) {
        REQUIRE(f.values[n] >= float(info->nominalMin) - 1e-6f);
        REQUIRE(f.values[n] <= float(info->nominalMax) + 1e-6f);
      }
    }
  }
  // Levels read on their own equal the whole step's.
  const Field levels = detail->readLevels("W", 24, 5, 3).value();
  const Field whole = detail->readStep("W", 24).value();
  const std::size_t plane = whole.nx * whole.ny;
  REQUIRE(levels.values.size() == 3 * plane);
  CHECK(std::memcmp(levels.values.data(), whole.values.data() + 5 * plane,
                    levels.values.size() * sizeof(float)) == 0);
}

TEST_CASE("a bad synthetic spec names itself and the forms", "[data][synthetic]") {
  for (const char* bad : {"synthetic:isabel:detail=x", "synthetic:isabel:detail=-1",
                          "synthetic:isabel:detail=4294967296", "synthetic:isabel:detai",
                          "synthetic:katrina"}) {
    INFO(bad);
    const auto d = openDataset(bad);
    REQUIRE_FALSE(d.ok());
    CHECK(d.error().usage);
    CHECK(d.error().message.find(std::string("'") + bad + "'") != std::string::npos);
    CHECK(d.error().message.find("synthetic:isabel:detail=SEED") != std::string::npos);
  }
}

TEST_CASE("synthetic:global: a wrapping grid of cell-centred rows, regimes where they belong, "
          "levels read alone as in the step",
          "[data][synthetic]") {
  OpenOptions open;
  open.syntheticGrid = GridSize{96, 48, 12};
  auto opened = openDataset("synthetic:global", open);
  REQUIRE(opened.ok());
  const Dataset& d = *opened.value();
  REQUIRE(d.longitude().wraps);
  REQUIRE(d.longitude().size() == 96);
  // Rows are cell centres: the first half a row (1.875°) north of the south pole.
  REQUIRE(geo::degrees(d.latitude().values.front()) == Approx(-90.0 + 1.875));
  REQUIRE(d.extent().isGlobal());
  REQUIRE(d.time().size() == global::kSteps);
  const Field q = d.readStep("QCLOUD", 2).value();
  REQUIRE(q.nz == 12);
  // Cloud where the regimes are (the ITCZ's deep layer near the equator at 5 km), clear air in
  // the dry subtropics aloft (30°S at 12 km), and never negative nor missing.
  const auto at = [&](const Field& f, double lonDeg, double latDeg, std::size_t k) {
    const auto i = std::size_t((lonDeg + 180.0) / 360.0 * 96.0);
    const auto j = std::size_t((latDeg + 90.0) / 180.0 * 48.0);
    return double(f.values[i + 96 * (j + 48 * k)]);
  };
  double tropics = 0.0;
  for (double lon = -180.0; lon < 180.0; lon += 7.5) tropics += at(q, lon, 5.0, 3);
  REQUIRE(tropics > 0.0);
  double dry = 0.0;
  for (double lon = -180.0; lon < 180.0; lon += 7.5) dry += at(q, lon, -30.0, 7);
  REQUIRE(dry == 0.0);
  for (float v : q.values) REQUIRE((std::isfinite(v) && v >= 0.0f));
  const Field t = d.readStep("T", 0).value();
  for (float v : t.values) REQUIRE((v > 150.0f && v < 320.0f));
  // Levels read alone are the step's (generated per level, whatever else is asked).
  const Field part = d.readLevels("QCLOUD", 2, 5, 3).value();
  for (std::size_t p = 0; p < part.values.size(); ++p)
    REQUIRE(part.values[p] == q.values[5 * 96 * 48 + p]);
  REQUIRE_FALSE(d.readLevels("QCLOUD", 2, 11, 2).ok());
  REQUIRE_FALSE(d.readStep("QCLOUD", global::kSteps).ok());
}

TEST_CASE("the synthetic storm's track is found at every step, deep below its surroundings",
          "[data][synthetic][track]") {
  // The eye's pressure deficit against data::kTrackMinDepthPa (5 hPa): found at every hour,
  // weakening inland (measured 6.6 hPa at hour 48, from tens of hPa over the sea) but still a
  // storm.
  const auto d = isabel::openSynthetic(GridSize{100, 100, 10});
  auto track = computeTrack(*d);
  INFO((track ? "" : track.error().message));
  REQUIRE(track.ok());
  REQUIRE(track->points.size() == 48);
  for (const auto& p : track->points) {
    INFO("hour " << p.step + 1 << ": " << p.depth << " Pa");
    CHECK(p.depth >= kTrackMinDepthPa);
  }
}
