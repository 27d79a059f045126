#include "atmoglobe/core/parse.hpp"

#include <fmt/format.h>

#include <charconv>
#include <cmath>

namespace atmo {

std::optional<double> parseNumber(std::string_view text) {
  double v = 0.0;
  const char* end = text.data() + text.size();
  auto [ptr, ec] = std::from_chars(text.data(), end, v);
  if (text.empty() || ec != std::errc() || ptr != end || !std::isfinite(v)) return std::nullopt;
  return v;
}

std::optional<long long> parseInteger(std::string_view text) {
  long long v = 0;
  const char* end = text.data() + text.size();
  auto [ptr, ec] = std::from_chars(text.data(), end, v);
  if (text.empty() || ec != std::errc() || ptr != end) return std::nullopt;
  return v;
}

std::vector<std::string> splitList(std::string_view text, char separator) {
  std::vector<std::string> parts;
  std::size_t start = 0;
  while (true) {
    const std::size_t at = text.find(separator, start);
    parts.emplace_back(text.substr(start, at == std::string_view::npos ? text.npos : at - start));
    if (at == std::string_view::npos) break;
    start = at + 1;
  }
  return parts;
}

Result<std::vector<double>> parseNumberList(std::string_view option, std::string_view text,
                                            std::size_t count, std::string_view expected) {
  const auto bad = [&] { return makeError(fmt::format("{} '{}': expected {}", option, text, expected)); };
  const std::vector<std::string> parts = splitList(text, ',');
  if (parts.size() != count) return bad();
  std::vector<double> values;
  for (const std::string& part : parts) {
    const auto v = parseNumber(part);
    if (!v) return bad();
    values.push_back(*v);
  }
  return values;
}

}  // namespace atmo
