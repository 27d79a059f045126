#pragma once
/** @file
 * The commands of the command line. Each is one file in this folder (the window's is
 * viewer/view_command.hpp, registered by commands/view.cpp): a Command that registers its
 * subcommand's options into a struct it owns and runs on them, returning a Status that main
 * reports once (cli/report.hpp). To add a command, copy commands/probe.cpp (a small headless
 * one: its options struct, its add and run functions, its factory) and list the factory in
 * commands/commands.cpp.
 */
#include <CLI/CLI.hpp>
#include <functional>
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

/**
 * @brief A Command from two functions over the options struct it owns: @p add registers the
 * subcommand's options into it, @p run runs on them (with the parsed subcommand, for what was
 * given and what was not). Every command is one of these.
 */
template <typename Options>
class CommandOf final : public Command {
 public:
  using Add = CLI::App* (*)(CLI::App& app, Options& options);
  using Run = std::function<Status(Options& options, const CLI::App& parsed)>;
  CommandOf(Add adder, Run runner) : add_(adder), run_(std::move(runner)) {}
  CLI::App* add(CLI::App& app) override { return add_(app, options_); }
  Status run(const CLI::App& parsed) override { return run_(options_, parsed); }

 private:
  Add add_;
  Run run_;
  Options options_;
};

/** @brief A CommandOf<Options> whose run needs the parsed subcommand (what was given). */
template <typename Options>
std::unique_ptr<Command> commandOf(typename CommandOf<Options>::Add add,
                                   Status (*run)(Options& options, const CLI::App& parsed)) {
  return std::make_unique<CommandOf<Options>>(add, run);
}

/** @brief A CommandOf<Options> that runs on the options alone. */
template <typename Options>
std::unique_ptr<Command> commandOf(typename CommandOf<Options>::Add add,
                                   Status (*run)(const Options& options)) {
  return std::make_unique<CommandOf<Options>>(
      add, [run](Options& options, const CLI::App&) { return run(options); });
}

std::unique_ptr<Command> makeViewCommand();
std::unique_ptr<Command> makeRenderCommand();
std::unique_ptr<Command> makeInfoCommand();
std::unique_ptr<Command> makeMakeIsabelCommand();
std::unique_ptr<Command> makeMakeGlobalCommand();
std::unique_ptr<Command> makeCacheCommand();
std::unique_ptr<Command> makeBenchCommand();
std::unique_ptr<Command> makeProbeCommand();
std::unique_ptr<Command> makeSectionCommand();
std::unique_ptr<Command> makeTraceCommand();
std::unique_ptr<Command> makeRecordCommand();

/** @brief Every command, in the order --help lists them; the first (view) runs when none is named.
 */
std::vector<std::unique_ptr<Command>> makeCommands();

}  // namespace atmo::app
