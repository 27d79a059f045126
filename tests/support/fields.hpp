#pragma once
// Field comparison shared by the data tests: equal sizes, NaN exactly where the other has NaN,
// every other value bit-for-bit equal.
#include <catch2/catch.hpp>
#include <cmath>

#include "atmoglobe/data/dataset.hpp"

namespace atmo::test {

inline void requireSameField(const data::Field& a, const data::Field& b) {
  REQUIRE(a.values.size() == b.values.size());
  for (std::size_t i = 0; i < a.values.size(); ++i) {
    if (std::isnan(a.values[i]))
      REQUIRE(std::isnan(b.values[i]));
    else
      REQUIRE(a.values[i] == b.values[i]);
  }
}

}  // namespace atmo::test
