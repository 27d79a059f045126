#pragma once
/** @file
 * Parsing of typed values from text, for every edge that reads them (command line, state files,
 * benchmark labels, grid sizes): one number parser, one list splitter, one way to report a bad
 * value. Whole strings only: "12abc" and "" are not numbers, and neither is a non-finite value.
 */
#include <cstddef>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "atmoglobe/core/result.hpp"

namespace atmo {

/** @brief A finite number spelling the whole of @p text (std::from_chars, no locale). */
std::optional<double> parseNumber(std::string_view text);
/** @brief A whole number spelling the whole of @p text. */
std::optional<long long> parseInteger(std::string_view text);
/** @brief @p text cut at every @p separator ("" gives one empty part). */
std::vector<std::string> splitList(std::string_view text, char separator);

/**
 * @brief Exactly @p count comma-separated numbers; otherwise "OPTION 'TEXT': expected EXPECTED".
 * @p option names the option or key, @p expected says what a good value looks like.
 */
Result<std::vector<double>> parseNumberList(std::string_view option, std::string_view text,
                                            std::size_t count, std::string_view expected);

/** @brief An inclusive range of allowed values, defined once per setting and shown in errors. */
template <typename T>
struct Limits {
  T min, max;
  bool contains(T v) const { return v >= min && v <= max; }
};

}  // namespace atmo
