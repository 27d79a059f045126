// View state files as `render --state FILE` reads them, on arbitrary bytes: the file parsed
// (app/cli/view_state.cpp), its values put into the render command's options where the command
// line gave none, and those options validated (app/cli/options.cpp). Each input ends in options or
// one error; an exception escaping, a crash or a sanitizer report is a failure. Nothing is
// opened or drawn (the data and GL come after validation).
#include <CLI/CLI.hpp>
#include <cstdint>
#include <string>

#include "fuzz_support.hpp"
include "cli/options.hpp"
include "cli/view_state.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const auto file = atmo::fuzz::scratch("state.json");
  atmo::fuzz::write(file, data, size);
  auto state = atmo::app::loadState(file.string());
  if (!state) return 0;
  CLI::App command;
  atmo::app::ViewOptionsText text;
  atmo::app::addViewOptions(command, text, "64x36");
  command.parse("--state " + file.string(), false);
  atmo::app::applyState(state.value(), command, text);
  (void)atmo::app::validate(text);
  return 0;
}
