#pragma once
// Facts about NetCDF files read independently of atmoglobe, through ncdump (netcdf-bin).
#include <catch2/catch.hpp>
#include <algorithm>
#include <cstdio>
#include <limits>
#include <regex>
#include <sstream>
#include <string>
#include <vector>

namespace atmo::test {

/** @brief Standard output of a shell command; the command must succeed. */
inline std::string shellOutput(const std::string& command) {
  std::string out;
  FILE* p = ::popen(command.c_str(), "r");
  REQUIRE(p != nullptr);
  char buffer[4096];
  std::size_t n;
  while ((n = std::fread(buffer, 1, sizeof buffer, p)) > 0) out.append(buffer, n);
  REQUIRE(::pclose(p) == 0);
  return out;
}

/**
 * @brief The first @p n values of a variable as `ncdump -v` prints them (all of them by
 * default); ncdump's fill mark `_` reads as −1e35.
 */
inline std::vector<double> ncdumpValues(const std::string& file, const std::string& var,
                                        std::size_t n = std::numeric_limits<std::size_t>::max()) {
  const std::string text = shellOutput("ncdump -v " + var + " '" + file + "'");
  const auto at = text.find("\n " + var + " =");
  REQUIRE(at != std::string::npos);
  std::istringstream in(text.substr(at + var.size() + 4));
  std::vector<double> v;
  std::string token;
  while (v.size() < n && in >> token) {
    const bool last = token.find(';') != std::string::npos;
    token.erase(std::remove_if(token.begin(), token.end(), [](char c) { return c == ',' || c == ';'; }),
                token.end());
    if (token == "_")
      v.push_back(-1e35);
    else if (!token.empty())
      v.push_back(std::stod(token));
    if (last) break;
  }
  return v;
}

/** @brief A dimension's length in `ncdump -h` output, fixed or UNLIMITED. */
inline std::size_t ncdumpDim(const std::string& header, const std::string& dim) {
  std::smatch m;
  if (std::regex_search(header, m,
                        std::regex("\\b" + dim + " = UNLIMITED ; // \\((\\d+) currently\\)")) ||
      std::regex_search(header, m, std::regex("\\b" + dim + " = (\\d+) ;")))
    return std::stoul(m[1].str());
  FAIL("ncdump shows no dimension " << dim);
  return 0;
}

}  // namespace atmo::test
