#include "cli/command_line.hpp"

#include <fmt/format.h>

#include <cctype>
#include <regex>

#include "atmoglobe/geo/earth.hpp"

namespace atmo::app {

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
  addTimeOption(command, text.time);
  addGridOption(command, text.grid);
}

CLI::Option* addDataArgument(CLI::App& command, std::string& data, bool required) {
  CLI::Option* o =
      command.add_option("DATA", data, "NetCDF file, folder of Isabel files, or synthetic:isabel");
  return required ? o->required() : o;
}

CLI::Option* addVariableOption(CLI::App& command, std::string& variable) {
  return command.add_option("--var", variable, "Variable")->capture_default_str();
}

CLI::Option* addTimeOption(CLI::App& command, double& time) {
  return command.add_option("--time", time, "Time step, 0-based (fractions blend two steps)")
      ->capture_default_str();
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

}  // namespace atmo::app
