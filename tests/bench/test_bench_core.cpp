// The benchmark's GL-free half: the label codec (one place parses and prints every
// configuration) and the report's medians and Pareto front.
#include <catch2/catch.hpp>

#include "atmoglobe/bench/configuration.hpp"
#include "atmoglobe/bench/report.hpp"

#include <array>
#include <sstream>

using namespace atmo;
using bench::Configuration;

TEST_CASE("every label reads back as the configuration it was written from", "[bench][label]") {
  std::vector<std::string> labels = bench::protocolLabels(false);
  for (const char* extra : {"adaptive/0.5/whole-mesh", "adaptive/0.5/no-early-stop",
                            "adaptive/1/r8/no-skip/no-preint/half", "adaptive/2/no-faces", "cartesian/0.5", "paper/1",
                            "paper/4096", "adaptive/0.01", "adaptive/8", "moving", "adaptive/1/no-faces/r3",
                            "adaptive/0.5/r2"})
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
  const Configuration noFaces = bench::parseConfiguration("adaptive/1/no-faces").value();
  CHECK(noFaces.methodColumn() == "adaptive-nofaces");
  CHECK_FALSE(noFaces.rayCast().faceStops);
  CHECK(bench::parseConfiguration("adaptive/1").value().rayCast().faceStops);
  // /rN: the volume at reduced resolution; `moving`: the viewer's moving frame, the default
  // adaptive/0.5 through scene::whileMoving at MovingQuality's reduction.
  const Configuration reduced = bench::parseConfiguration("adaptive/1/no-faces/r3").value();
  CHECK(reduced.reduction == 3);
  CHECK(reduced.methodColumn() == "adaptive-nofaces-reduced");
  const Configuration moving = bench::parseConfiguration("moving").value();
  CHECK(moving.moving);
  CHECK(moving.reduction == volume::MovingQuality{}.reduction);
  CHECK(moving.methodColumn() == "moving");
  CHECK(moving.rayCast().stepVoxels == 0.5);  // whileMoving changes it, at draw time
  for (const char* bad : {"adaptive/1/r1", "adaptive/1/r9", "adaptive/1/r2.5"}) {
    INFO(bad);
    CHECK_FALSE(bench::parseConfiguration(bad).ok());
  }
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

namespace {

// A run of one workload: each label at three views with its time and covered error.
bench::Results runOf(const std::vector<std::pair<const char*, std::array<double, 2>>>& runs,
                     const char* workload = "w") {
  bench::Results r;
  r.workloads.push_back({workload, "explore", "field", "sharp", 3, 8, 8, 8});
  for (const auto& [label, base] : runs)
    for (int i = 0; i < 3; ++i) {
      bench::Measurement m;
      m.config = bench::parseConfiguration(label).value();
      m.workload = workload;
      m.viewIndex = std::size_t(i);
      m.msMedian = base[0] + i;
      m.error.rmse = base[1] / 10.0;
      m.error.coverageMeasured = true;
      m.error.coveredPixels = reference::kMinCoveredPixels;
      m.error.rmseCovered = base[1];
      r.rows.push_back(m);
    }
  return r;
}

}  // namespace

TEST_CASE("medians per configuration and the Pareto front of time and error", "[bench][report]") {
  // fast: 1, 2, 3 ms at 0.3; accurate: 5, 6, 7 ms at 0.1; dominated: slower than fast and
  // worse than accurate.
  const bench::Results r =
      runOf({{"adaptive/1", {1.0, 0.3}}, {"adaptive/0.25", {5.0, 0.1}}, {"paper/64", {6.0, 0.4}}});
  const auto s = bench::summarize(r);
  REQUIRE(s.size() == 3);
  CHECK(s[0].label == "adaptive/1");
  CHECK(s[0].ms == 2.0);     // median of 1, 2, 3
  CHECK(s[0].msWorst == 3.0);
  CHECK(s[0].errorName() == std::string("rmse_covered"));
  CHECK(s[0].onFront);
  CHECK(s[1].onFront);
  CHECK_FALSE(s[2].onFront);
  // The front file holds only the front, by time.
  CHECK(bench::paretoCsv(s, true) ==
        "configuration,gpu_ms_median,rmse_median,on_front,workload,rmse_covered_median,"
        "p99_err_median,error\nadaptive/1,2,0.03,1,w,0.3,0,0.3\n"
        "adaptive/0.25,6,0.01,1,w,0.1,0,0.1\n");
}

TEST_CASE("a view with too few covered pixels leaves the covered error out", "[bench][report]") {
  bench::Results r = runOf({{"adaptive/0.5", {1.0, 0.2}}, {"paper/128", {3.0, 0.5}}});
  // The first view of each covers 99 pixels: its covered errors are left out of the medians,
  // and the front falls back to the whole-picture RMSE, which every view has.
  for (bench::Measurement& m : r.rows)
    if (m.viewIndex == 0) m.error.coveredPixels = reference::kMinCoveredPixels - 1;
  const auto s = bench::summarize(r);
  REQUIRE(s.size() == 2);
  CHECK(s[0].views == 3);
  CHECK(s[0].coveredViews == 2);
  CHECK(s[0].errorName() == std::string("rmse"));
  CHECK(s[0].error() == Approx(0.02));
  const std::string md = bench::summaryMarkdown(r, s);
  CHECK(md.find("too few (99 px)") != std::string::npos);
}

TEST_CASE("the default's place on paper's curve, interpolated in log-log", "[bench][report]") {
  // Paper: 64 samples at 4 ms and error 0.4, 256 at 16 ms and 0.1: along the curve, error
  // falls as 1/time. The configuration: 2 ms at error 0.2.
  const bench::Results r = runOf({{"paper/64", {3.0, 0.4}},
                                  {"paper/256", {15.0, 0.1}},
                                  {"adaptive/0.5", {1.0, 0.2}}});
  const auto s = bench::summarize(r);
  REQUIRE(s.size() == 3);
  // Paper reaches 0.2 at 8 ms: 4× the configuration's 2 ms. At 2 ms paper is off its curve's
  // fast end (4 ms), so its error there is at least that end's, 0.4: 2× the configuration's.
  const bench::Standing st = bench::standingOnPaperCurve(s, s[2]);
  CHECK(st.timeRatio == Approx(4.0).epsilon(1e-9));
  CHECK(st.timeNote.empty());
  CHECK(st.errorRatio == Approx(2.0).epsilon(1e-9));
  CHECK(st.errorNote == "at least ");
  // A configuration as fast as paper/256's half-way time gets an interpolated error ratio:
  // at 8 ms paper has 0.2.
  bench::ConfigurationSummary mid = s[2];
  mid.ms = 8.0;
  mid.rmseCovered = 0.1;
  const bench::Standing m = bench::standingOnPaperCurve(s, mid);
  CHECK(m.errorRatio == Approx(2.0).epsilon(1e-9));
  CHECK(m.errorNote.empty());
  CHECK(m.timeRatio == Approx(2.0).epsilon(1e-9));  // paper needs 16 ms for 0.1
}

TEST_CASE("the curves file keeps each curve's rows together, by setting", "[bench][report]") {
  const bench::Results r = runOf({{"paper/256", {15.0, 0.1}},
                                  {"adaptive/1", {1.0, 0.3}},
                                  {"adaptive/0.5/r8", {1.0, 0.3}},
                                  {"paper/64", {3.0, 0.4}},
                                  {"adaptive/0.25", {2.0, 0.1}}});
  const std::string csv = bench::curvesCsv(bench::summarize(r));
  std::vector<std::string> order;
  std::istringstream in(csv);
  std::string line;
  std::getline(in, line);  // header
  while (std::getline(in, line)) order.push_back(line.substr(0, line.find(',', line.find(',') + 1)));
  CHECK(order == std::vector<std::string>{"w,paper", "w,paper", "w,adaptive", "w,adaptive",
                                          "w,other"});
  CHECK(csv.find("w,paper,paper/64,") < csv.find("w,paper,paper/256,"));
  CHECK(csv.find("w,adaptive,adaptive/0.25,") < csv.find("w,adaptive,adaptive/1,"));
}
