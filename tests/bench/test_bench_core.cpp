// The benchmark's GL-free half: the label codec (one place parses and prints every
// configuration) and the report's medians and Pareto front.
#include <catch2/catch.hpp>

#include "atmoglobe/bench/configuration.hpp"
#include "atmoglobe/bench/report.hpp"

using namespace atmo;
using bench::Configuration;

TEST_CASE("every label reads back as the configuration it was written from", "[bench][label]") {
  std::vector<std::string> labels = bench::protocolLabels(false);
  for (const char* extra : {"adaptive/0.5/whole-mesh", "adaptive/0.5/no-early-stop",
                            "adaptive/1/r8/no-skip/no-preint/half", "cartesian/0.5", "paper/1",
                            "paper/4096", "adaptive/0.01", "adaptive/8"})
    labels.push_back(extra);
  for (const std::string& label : labels) {
    INFO(label);
    auto c = bench::parseConfiguration(label);
    REQUIRE(c.ok());
    CHECK(c->label() == label);
    CHECK(bench::parseConfiguration(c->label()).value() == c.value());
  }
  // The method column and the march settings follow from the same fields.
  const Configuration noSkip = bench::parseConfiguration("adaptive/0.5/no-skip/half").value();
  CHECK(noSkip.methodColumn() == "adaptive-noskip-half");
  CHECK_FALSE(noSkip.rayCast().emptySpaceSkipping);
  const Configuration paper = bench::parseConfiguration("paper/128").value();
  CHECK(paper.methodColumn() == "paper");
  CHECK(paper.rayCast().samples == 128);
  CHECK_FALSE(paper.rayCast().earlyTermination);  // the paper's march never stops early
}

TEST_CASE("bad labels name the label and what was expected", "[bench][label]") {
  for (const char* bad : {"adaptive/0", "adaptive/9", "paper/12.5", "paper/0", "paper/1e12",
                          "sideways/2", "adaptive/1/r12", "adaptive/1/whole", "cartesian/32",
                          "paper", "adaptive/x", "paper/128/no-skip"}) {
    INFO(bad);
    auto c = bench::parseConfiguration(bad);
    REQUIRE_FALSE(c.ok());
    CHECK(c.error().message.find(std::string("'") + bad + "'") != std::string::npos);
  }
}

TEST_CASE("medians per configuration and the Pareto front of time and error", "[bench][report]") {
  bench::Results r;
  r.exaggerations = {1.0};
  r.distancesKm = {1000.0, 2000.0, 3000.0};
  // fast: 1, 2, 3 ms at RMSE 0.3; accurate: 5, 6, 7 ms at RMSE 0.1; dominated: slower than
  // fast and worse than accurate.
  const std::pair<const char*, std::array<double, 2>> runs[] = {
      {"adaptive/1", {1.0, 0.3}}, {"adaptive/0.25", {5.0, 0.1}}, {"paper/64", {6.0, 0.4}}};
  for (const auto& [label, base] : runs)
    for (int i = 0; i < 3; ++i) {
      bench::Measurement m;
      m.config = bench::parseConfiguration(label).value();
      m.distanceKm = r.distancesKm[std::size_t(i)];
      m.msMedian = base[0] + i;
      m.error.rmse = base[1];
      r.rows.push_back(m);
    }
  const auto s = bench::summarize(r);
  REQUIRE(s.size() == 3);
  CHECK(s[0].label == "adaptive/1");
  CHECK(s[0].ms == 2.0);  // median of 1, 2, 3
  CHECK(s[0].onFront);
  CHECK(s[1].onFront);
  CHECK_FALSE(s[2].onFront);
  // The front file holds only the front, by time.
  CHECK(bench::paretoCsv(s, true) ==
        "configuration,gpu_ms_median,rmse_median,on_front\nadaptive/1,2,0.3,1\n"
        "adaptive/0.25,6,0.1,1\n");
}
