// The one parser of numbers and lists (engine/core/include/atmoglobe/core/parse.hpp): whole
// strings only, no locale, nothing non-finite; every edge (command line, state files, bench
// labels, grid sizes) reads its values through it, so a value it lets through wrongly reaches
// the engine from all of them.
#include <catch2/catch.hpp>

#include <cmath>
#include <limits>

#include "atmoglobe/core/parse.hpp"

using namespace atmo;

TEST_CASE("parseNumber takes the whole string as one finite number", "[core]") {
  CHECK(parseNumber("12") == 12.0);
  CHECK(parseNumber("-74.5") == -74.5);
  CHECK(parseNumber("1e-3") == 1e-3);
  CHECK(parseNumber("0.1") == 0.1);  // the nearest double, as from_chars rounds
  // Not the whole string, not a number, or not finite.
  for (const char* bad : {"", " ", "12abc", "1,5", "1.5 ", " 1.5", "--out", "nan", "inf", "-inf",
                          "1e999", "0x10", "+-1"})
    CHECK_FALSE(parseNumber(bad).has_value());
}

TEST_CASE("parseInteger takes whole numbers only", "[core]") {
  CHECK(parseInteger("0") == 0);
  CHECK(parseInteger("-7") == -7);
  CHECK(parseInteger("9223372036854775807") == std::numeric_limits<long long>::max());
  for (const char* bad : {"", "1.0", "1e3", "12a", "9223372036854775808", " 3"})
    CHECK_FALSE(parseInteger(bad).has_value());
}

TEST_CASE("splitList cuts at every separator and keeps empty parts", "[core]") {
  CHECK(splitList("", ',') == std::vector<std::string>{""});
  CHECK(splitList("a", ',') == std::vector<std::string>{"a"});
  CHECK(splitList("a,,b", ',') == std::vector<std::string>{"a", "", "b"});
  CHECK(splitList("a,", ',') == std::vector<std::string>{"a", ""});
  CHECK(splitList("1:2", ':') == std::vector<std::string>{"1", "2"});
}

TEST_CASE("parseNumberList wants exactly its count and names the option", "[core]") {
  auto ok = parseNumberList("--camera", "-74.5,30.5,1200", 3, "LON,LAT,RANGE_KM");
  REQUIRE(ok);
  CHECK(ok.value() == std::vector<double>{-74.5, 30.5, 1200.0});
  for (const char* bad : {"-74.5,30.5", "-74.5,30.5,1200,4", "-74.5,x,1200", "", "1,2,nan"}) {
    auto r = parseNumberList("--camera", bad, 3, "LON,LAT,RANGE_KM");
    REQUIRE_FALSE(r);
    // One line that names the option, the text given and what was expected.
    CHECK(r.error().message.find("--camera") != std::string::npos);
    CHECK(r.error().message.find("LON,LAT,RANGE_KM") != std::string::npos);
    CHECK(r.error().message.find('\n') == std::string::npos);
  }
}

TEST_CASE("Limits hold both ends and nothing past them", "[core]") {
  constexpr Limits<double> limits{0.25, 16.0};
  CHECK(limits.contains(0.25));
  CHECK(limits.contains(16.0));
  CHECK_FALSE(limits.contains(std::nextafter(0.25, 0.0)));
  CHECK_FALSE(limits.contains(std::nextafter(16.0, 20.0)));
  CHECK_FALSE(limits.contains(std::numeric_limits<double>::quiet_NaN()));
}
