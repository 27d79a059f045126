#include "cli/command_line.hpp"

#include <fmt/format.h>

#include <cctype>
#include <regex>

#include "atmoglobe/core/parse.hpp"
#include "atmoglobe/geo/earth.hpp"
#include "atmoglobe/volume/transfer_function.hpp"

namespace atmo::app {

std::string transferHelp(const std::string& what, const std::string& defaultWords) {
  return fmt::format("{}: a preset ({}) or FILE.json ({})", what,
                     fmt::join(volume::TransferFunction::presetNames(), ", "), defaultWords);
}

CLI::Validator exaggerationCheck() {
  return CLI::Validator(
      [](std::string& value) -> std::string {
        const auto k = parseNumber(value);
        if (k && geo::isValidExaggeration(*k)) return {};
        return fmt::format("'{}': expected a vertical exaggeration in (0, {}]", value,
                           geo::kMaxExaggeration);
      },
      fmt::format("(0, {}]", geo::kMaxExaggeration), "exaggeration");
}

void addDataOptions(CLI::App& command, DataText& text) {
  addDataArgument(command, text.data, true);
  addVariableOption(command, text.variable);
  addTimeOption(command, text.time, text.date);
  addGridOption(command, text.grid);
  addResampleOption(command, text.resample);
}

CLI::Option* addResampleOption(CLI::App& command, bool& resample) {
  return command.add_flag("--resample", resample,
                          "Resample a grid on a map projection's lattice (WRF's Lambert, polar "
                          "stereographic) onto longitude/latitude axes and terrain-following "
                          "levels onto fixed heights (default: sampled on its lattice and in "
                          "each column's own levels, as the model wrote them)");
}

CLI::Option* addDataArgument(CLI::App& command, std::string& data, bool required) {
  CLI::Option* o =
      command.add_option("DATA", data, kDataWords);
  return required ? o->required() : o;
}

CLI::Option* addVariableOption(CLI::App& command, std::string& variable) {
  return command.add_option("--var", variable, std::string("Variable (") + kDefaultVariableWords + ")");
}

CLI::Option* addTimeOption(CLI::App& command, double& time, std::string& date) {
  return command.add_option_function<std::string>(
      "--time",
      [&time, &date](const std::string& text) {
        if (const auto step = parseNumber(text)) {
          time = *step;
          date.clear();
        } else {
          date = text;
        }
      },
      kTimeWords);
}

CLI::Option* addGridOption(CLI::App& command, std::string& grid) {
  return command.add_option("--grid", grid,
                            "Grid of synthetic:isabel, NXxNYxNZ (default 500x500x100)");
}

void refuseOptionsAsValues(CLI::App& command) {
  static const CLI::Validator notAnOption(
      [](std::string& value) -> std::string {
        if (value.size() > 2 && value.starts_with("--") &&
            std::isalpha(static_cast<unsigned char>(value[2])))
          return "'" + value + "': expected a value, not an option (the value is missing)";
        return {};
      },
      "", "not an option");
  for (CLI::Option* o : command.get_options())
    if (o->get_type_size() > 0 && !o->get_positional()) o->check(notAnOption);
}

std::string parseErrorText(const CLI::ParseError& e) {
  static const std::regex convert(R"(^Could not convert: (\S+) = (.*)$)");
  std::smatch m;
  const std::string what = e.what();
  if (std::regex_match(what, m, convert))
    return fmt::format("{} '{}': expected a number{}", m[1].str(), m[2].str(),
                       m[2].str().starts_with("-") ? " (the value is missing)" : "");
  // A validator's "--camera: '--out': expected ..." as "--camera '--out': expected ...".
  static const std::regex validated(R"(^(--\S+): ('[^']*': .*)$)");
  if (std::regex_match(what, m, validated)) return m[1].str() + " " + m[2].str();
  // "--out: At Most 1 required but received 2": an option given twice.
  static const std::regex repeated(R"(^(--\S+): At Most 1 required but received (\d+).*$)");
  if (std::regex_match(what, m, repeated))
    return fmt::format("{}: given {} times; expected it once", m[1].str(), m[2].str());
  return what;
}

Result<std::pair<std::size_t, std::size_t>> parseStepSpan(const std::string& text,
                                                          std::size_t last) {
  if (text.empty()) return std::pair<std::size_t, std::size_t>{1, last};
  const auto parts = splitList(text, '-');
  std::optional<long long> a = parts.size() <= 2 ? parseInteger(parts[0]) : std::nullopt;
  std::optional<long long> b = parts.size() == 2 ? parseInteger(parts[1]) : a;
  if (!a || !b || *a < 1 || *b < *a || *b > static_cast<long long>(last))
    return makeUsageError(fmt::format("--steps '{}': expected A-B (or A) within 1-{}", text, last));
  return std::pair{std::size_t(*a), std::size_t(*b)};
}

Result<IndexRange> indexRange(const std::string& range, const std::string& shard, std::size_t total,
                              const std::string& option, const std::string& what) {
  IndexRange r{0, total};
  if (!range.empty()) {
    const auto parts = splitList(range, ':');
    std::optional<long long> a, b;
    if (parts.size() == 2) {
      a = parseInteger(parts[0]);
      b = parts[1].empty() ? std::optional<long long>(static_cast<long long>(total))
                           : parseInteger(parts[1]);
    }
    if (!a || !b || *a < 0 || *b <= *a || std::size_t(*b) > total)
      return makeUsageError(
          fmt::format("{} '{}': expected A:B with 0 <= A < B <= {} ({}; B may be empty)", option,
                      range, total, what));
    r = {std::size_t(*a), std::size_t(*b)};
  }
  if (!shard.empty()) {
    const auto parts = splitList(shard, '/');
    std::optional<long long> k, n;
    if (parts.size() == 2) k = parseInteger(parts[0]), n = parseInteger(parts[1]);
    if (!k || !n || *n < 1 || *k < 0 || *k >= *n)
      return makeUsageError(fmt::format("--shard '{}': expected K/N with 0 <= K < N", shard));
    const std::size_t count = r.end - r.first;
    const std::size_t first = r.first + count * std::size_t(*k) / std::size_t(*n);
    const std::size_t end = r.first + count * std::size_t(*k + 1) / std::size_t(*n);
    r = {first, end};
  }
  return r;
}

}  // namespace atmo::app
