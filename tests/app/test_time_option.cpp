// --time as a date of the data's time axis (data/time_axis.hpp): the step it names, blended
// between two steps, and the errors that say why not.
#include <catch2/catch.hpp>

#include <nlohmann/json.hpp>
#include <string>

#include "cli.hpp"

using atmo::test::run;
using atmo::test::Run;

namespace {

// The Lambert WRF file: four steps three hours apart, 2005-09-21T00:00:00Z .. T09:00:00Z.
const std::string kLambert = std::string(ATMO_SOURCE_DIR) + "/tests/data/wrf/lambert_d01_cropped.nc";

// probe's JSON at one point for --time @p time.
Run probeAt(const std::string& time) {
  return run("probe '" + kLambert + "' --var tk --at 87,30,8000 --json --log-level warn --time " + time);
}

}  // namespace

TEST_CASE("the time given as a date of the data's time axis (--time)", "[cli][time]") {
  // A step's own time is that step; half way between two is half a step (blended).
  for (const auto& [date, step] : {std::pair{"2005-09-21T06:00:00Z", 2.0}, std::pair{"2005-09-21T04:30", 1.5},
                                   std::pair{"2005-09-21", 0.0}, std::pair{"2005-09-21T09:00", 3.0}}) {
    const Run r = probeAt(date);
    INFO(date << ": " << r.err);
    REQUIRE(r.code == 0);
    const auto j = nlohmann::json::parse(r.out);
    CHECK(j.at("time").get<double>() == Approx(step).margin(1e-9));
  }
  // The same value as the step given as a number.
  const auto byDate = nlohmann::json::parse(probeAt("2005-09-21T03:00Z").out);
  const auto byStep = nlohmann::json::parse(probeAt("1").out);
  CHECK(byDate.at("points").at(0).at("value") == byStep.at("points").at(0).at("value"));
}

TEST_CASE("time dates that are not on the axis are refused, saying why (--time)", "[cli][time][errors]") {
  struct Case {
    std::string args, expected;
  };
  const Case cases[] = {
      // Outside the axis: its first and last named.
      {"probe '" + kLambert + "' --at 87,30,8000 --time 2005-09-22T00:00",
       "--time 2005-09-22T00:00: outside"},
      // Not a date at all.
      {"probe '" + kLambert + "' --at 87,30,8000 --time noon", "--time noon: expected a step index >= 0 or a date"},
      // The synthetic storm's steps are hours, not dates.
      {"render --grid 24x24x8 --out never.png --time 2005-09-18", "steps are not dated"},
  };
  for (const Case& c : cases) {
    const Run r = run(c.args + " --log-level error");  // (the Lambert file warns of its resampling)
    INFO(c.args << "\n" << r.err);
    CHECK(r.code == 2);
    CHECK(r.err.find(c.expected) != std::string::npos);
    CHECK(atmo::test::lineCount(r.err) == 1);
  }
}
