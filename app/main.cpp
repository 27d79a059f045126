// atmoglobe: the command line's entry. It only dispatches: the commands register their options
// and run (commands/), and their one Status becomes a line and an exit code here (cli/report.hpp).
// `atmoglobe [DATA] [options]` means `atmoglobe view ...`.
#include <spdlog/sinks/stdout_color_sinks.h>
#include <spdlog/spdlog.h>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <cstdio>
#include <exception>
#include <filesystem>
#include <new>
#include <string>
#include <vector>

#include "atmoglobe/core/large_buffer.hpp"
#include "atmoglobe/data/netcdf_lock.hpp"
#include "atmoglobe/io/interrupt.hpp"
#include "cli/command_line.hpp"
#include "cli/report.hpp"
#include "commands/commands.hpp"

namespace {

using namespace atmo::app;

// "a, b or c".
std::string listed(const std::vector<std::string>& names) {
  std::string text;
  for (std::size_t i = 0; i < names.size(); ++i)
    text += (i == 0 ? "" : i + 1 == names.size() ? " or " : ", ") + names[i];
  return text;
}

// The arguments with the command named: a first word that is no command means `view` (DATA or
// an option follows), except a bare word that is no file either ("rendr"): a mistyped command,
// refused with the list.
atmo::Result<std::vector<std::string>> withCommand(std::vector<std::string> args,
                                                   const std::vector<std::string>& commands) {
  const bool topLevel =
      !args.empty() && (args[0] == "--help" || args[0] == "-h" || args[0] == "--version");
  const bool isCommand =
      !args.empty() && std::find(commands.begin(), commands.end(), args[0]) != commands.end();
  if (!topLevel && !isCommand && !args.empty() && !args[0].starts_with("-") &&
      args[0].find_first_of("/.:") == std::string::npos) {
    std::error_code ec;
    if (!std::filesystem::exists(args[0], ec))
      return atmo::makeUsageError("unknown command '" + args[0] + "' (expected " +
                                  listed(commands) +
                                  "; or DATA: a file, a folder or synthetic:isabel)");
  }
  if (!topLevel && !isCommand) args.insert(args.begin(), commands.front());
  return args;
}

}  // namespace

int main(int argc, char** argv) {
  atmo::tuneAllocatorForStreaming();  // before anything large is allocated
  // Logs go to stderr so stdout carries only results (written file paths, reports).
  spdlog::set_default_logger(spdlog::stderr_color_mt("atmoglobe"));
  spdlog::set_pattern("[%l] %v");
  atmo::data::prepareNetcdfProcess();
  // Interrupted, a command leaves no temporary file behind (atmoglobe/io/interrupt.hpp).
  atmo::io::installInterruptCleanup();

  CLI::App app{"atmoglobe: 3D atmospheric data on a virtual globe (spherical volume textures)"};
  app.set_version_flag("--version", "atmoglobe 0.1.0");
  app.require_subcommand(1);
  std::string logLevel = "info";
  app.add_option("--log-level", logLevel, "trace, debug, info, warn, error or off")
      ->check(CLI::IsMember({"trace", "debug", "info", "warn", "error", "off"}));
  const auto commands = makeCommands();
  std::vector<std::pair<CLI::App*, Command*>> registered;
  std::vector<std::string> names;
  for (const auto& command : commands) {
    CLI::App* sub = command->add(app);
    sub->fallthrough();  // --log-level may follow the subcommand
    refuseOptionsAsValues(*sub);
    registered.emplace_back(sub, command.get());
    names.push_back(sub->get_name());
  }

  auto args = withCommand(std::vector<std::string>(argv + 1, argv + argc), names);
  if (!args) {
    std::fprintf(stderr, "atmoglobe: error: %s\n", args.error().message.c_str());
    return kExitUsage;
  }
  std::vector<const char*> cargs{argv[0]};
  for (const auto& a : *args) cargs.push_back(a.c_str());
  try {
    app.parse(int(cargs.size()), cargs.data());
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForVersion& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    std::string name;
    for (const auto& [sub, command] : registered)
      if (sub->parsed()) name = sub->get_name();
    std::fprintf(stderr, "atmoglobe%s%s: error: %s (see --help)\n", name.empty() ? "" : " ",
                 name.c_str(), parseErrorText(e).c_str());
    return kExitUsage;
  }
  spdlog::set_level(spdlog::level::from_str(logLevel));

  for (const auto& [sub, command] : registered) {
    if (!sub->parsed()) continue;
    // The last line of defence: whatever a command did not foresee (memory that ran out, a
    // library's exception) ends as one line and exit 1, never as an abort.
    try {
      return report(sub->get_name(), command->run(*sub));
    } catch (const std::bad_alloc&) {
      printError(sub->get_name(),
                 "out of memory (the data, grid or picture asked for more than "
                 "this machine could allocate)");
    } catch (const std::exception& e) {
      printError(sub->get_name(), std::string("unexpected failure: ") + e.what());
    }
    return kExitFailure;
  }
  return kExitUsage;  // require_subcommand(1): not reached
}
