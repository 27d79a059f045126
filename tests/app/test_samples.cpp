// docs/DATA.md's table of Debian's sample files, run as the table has it: each file opens (and
// `info` gives the grid the table names) or is refused with the reason the table gives, in one
// line, exit 1. The table is the documentation, so the two cannot drift; scripts/sample_table.sh
// makes its rows anew after a reader changes.
#include <catch2/catch.hpp>

#include <filesystem>
#include <fstream>
#include <regex>
#include <string>
#include <vector>

#include "cli.hpp"

using atmo::test::run;
using atmo::test::Run;

namespace {

struct Row {
  std::string file, outcome, detail;
};

// The rows between the table's markers in docs/DATA.md.
std::vector<Row> sampleTable() {
  std::ifstream in(std::string(ATMO_SOURCE_DIR) + "/docs/DATA.md");
  std::vector<Row> rows;
  bool inside = false;
  static const std::regex row(R"(^\| `([^`]+)` \| (opens|refused) \| (.*) \|$)");
  for (std::string line; std::getline(in, line);) {
    if (line.find("<!-- samples:begin -->") != std::string::npos) inside = true;
    if (line.find("<!-- samples:end -->") != std::string::npos) inside = false;
    std::smatch m;
    if (inside && std::regex_match(line, m, row)) rows.push_back({m[1], m[2], m[3]});
  }
  return rows;
}

}  // namespace

TEST_CASE("Debian's sample files: each opens or is refused as docs/DATA.md's table says",
          "[cli][data][samples]") {
  const std::vector<Row> rows = sampleTable();
  // The ncarg cdf and nug samples and ferret's datasets: over a hundred files.
  REQUIRE(rows.size() >= 100);
  for (const Row& r : rows) {
    INFO(r.file);
    REQUIRE(std::filesystem::is_regular_file(r.file));  // scripts/deps.sh installs them
    const Run info = run("info '" + r.file + "' --log-level error");
    if (r.outcome == "opens") {
      CHECK(info.code == 0);
      CHECK(info.out.find(r.detail) != std::string::npos);
    } else {
      CHECK(info.code == 1);
      CHECK(atmo::test::lineCount(info.err) == 1);
      CHECK(info.err.find(r.file + ": " + r.detail) != std::string::npos);
    }
  }
}
