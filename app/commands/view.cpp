// atmoglobe view (the default command): the window's options, registered here; the window
// itself is viewer/.
#include "cli/command_line.hpp"
#include "cli/view_state.hpp"
#include "commands/commands.hpp"
#include "viewer/view_command.hpp"

#include "atmoglobe/volume/memory_plan.hpp"

namespace atmo::app {

namespace {

CLI::App* addView(CLI::App& app, ViewCommand& cmd) {
  CLI::App* viewCmd = app.add_subcommand("view", "Open the interactive viewer window (default)");
  addViewOptions(*viewCmd, cmd.view, "1280x720");
  auto* framesOpt =
      viewCmd->add_option("--frames", cmd.frames, "Render this many frames, then exit")
          ->check(within(kViewFramesLimits));
  viewCmd
      ->add_option("--screenshot", cmd.screenshotPath,
                   "After the last frame, save the window (with its panel) as this PNG")
      ->needs(framesOpt);
  viewCmd->add_flag("--play", cmd.play, "Start playing the time steps");
  viewCmd
      ->add_option("--play-speed", cmd.playSpeed,
                   "Playback speed, steps per second (as the panel's Speed)")
      ->check(within(kPlaySpeedLimits));
  viewCmd
      ->add_option("--memory-budget", cmd.memoryBudgetGb,
                   "Memory the viewer may use, GB, for the whole process (default 1.5, or a "
                   "quarter of this machine's memory if less): steps are read ahead within it")
      ->check(within(volume::kMemoryBudgetGbLimits));
  viewCmd->add_option(
      "--path", cmd.pathFile,
      "A camera path file to load into the panel's Path section (docs/RECORDING.md)");
  viewCmd->add_flag("--play-path", cmd.playPath,
                    "Play the --path from its start (with --frames: one film frame per window "
                    "frame, as record draws them)");
  viewCmd->add_option("--save-state", cmd.saveStatePath,
                      "When the window closes, save the view state (camera, time, transfer "
                      "function, ...) to this JSON file for view/render --state");

  return viewCmd;
}

// A --state file fills the options not given on the command line, then the window.
Status runViewParsed(ViewCommand& cmd, const CLI::App& parsed) {
  if (auto s = applyStateFile(parsed, cmd.view); !s) return s;
  return runView(cmd);
}

}  // namespace

std::unique_ptr<Command> makeViewCommand() {
  return commandOf<ViewCommand>(addView, runViewParsed);
}

}  // namespace atmo::app
