#pragma once
/** @file
 * The commands of the command line. Each is one file in this folder (the window's is
 * viewer/view_command.hpp, registered by commands/view.cpp): a Command that registers its
 * subcommand's options into a struct it owns and runs on them, returning a Status that main
 * reports once (cli/report.hpp). To add a command, copy commands/probe.cpp (a small headless
 * one) and list its factory in commands/commands.cpp.
 */
#include <CLI/CLI.hpp>
#include <memory>
#include <vector>

#include "atmoglobe/core/result.hpp"

namespace atmo::app {

/** @brief A subcommand: its options, and what it does with them. */
class Command {
 public:
  virtual ~Command() = default;
  /** @brief Registers the subcommand and its options on @p app; returns the subcommand. */
  virtual CLI::App* add(CLI::App& app) = 0;
  /** @brief Runs the command; @p parsed is the subcommand add() returned, parsed. */
  virtual Status run(const CLI::App& parsed) = 0;
};

std::unique_ptr<Command> makeViewCommand();
std::unique_ptr<Command> makeRenderCommand();
std::unique_ptr<Command> makeInfoCommand();
std::unique_ptr<Command> makeMakeIsabelCommand();
std::unique_ptr<Command> makeBenchCommand();
std::unique_ptr<Command> makeProbeCommand();
std::unique_ptr<Command> makeSectionCommand();
std::unique_ptr<Command> makeRecordCommand();

/** @brief Every command, in the order --help lists them; the first (view) runs when none is named. */
std::vector<std::unique_ptr<Command>> makeCommands();

}  // namespace atmo::app
