// atmoglobe view (the default command): the window's options, registered here; the window
// itself is viewer/.
#include "cli/command_line.hpp"
#include "cli/view_state.hpp"
#include "commands/commands.hpp"
#include "viewer/view_command.hpp"

#include "atmoglobe/volume/memory_plan.hpp"

namespace atmo::app {

namespace {

class View final : public Command {
 public:
  CLI::App* add(CLI::App& app) override {
    CLI::App* viewCmd = app.add_subcommand("view", "Open the interactive viewer window (default)");
    viewCmd->fallthrough();  // --log-level may follow the subcommand
    addViewOptions(*viewCmd, cmd_.view, "1280x720");
    auto* framesOpt =
        viewCmd->add_option("--frames", cmd_.frames, "Render this many frames, then exit")
            ->check(within(kViewFramesLimits));
    viewCmd
        ->add_option("--screenshot", cmd_.screenshotPath,
                     "After the last frame, save the window (with its panel) as this PNG")
        ->needs(framesOpt);
    viewCmd->add_flag("--play", cmd_.play, "Start playing the time steps");
    viewCmd->add_option("--play-speed", cmd_.playSpeed, "Playback speed, steps per second (as the panel's Speed)")
        ->check(within(kPlaySpeedLimits));
    viewCmd
        ->add_option("--memory-budget", cmd_.memoryBudgetGb,
                     "Memory the viewer may use, GB, for the whole process (default 1.5, or a "
                     "quarter of this machine's memory if less): steps are read ahead within it")
        ->check(within(volume::kMemoryBudgetGbLimits));
    viewCmd->add_option("--path", cmd_.pathFile,
                        "A camera path file to load into the panel's Path section (docs/RECORDING.md)");
    viewCmd->add_flag("--play-path", cmd_.playPath,
                      "Play the --path from its start (with --frames: one film frame per window "
                      "frame, as record draws them)");
    viewCmd->add_option("--save-state", cmd_.saveStatePath,
                        "When the window closes, save the view state (camera, time, transfer "
                        "function, ...) to this JSON file for view/render --state");

    return viewCmd;
  }
  Status run(const CLI::App& parsed) override {
    if (auto s = applyStateFile(parsed, cmd_.view); !s) return s;
    return runView(cmd_);
  }

 private:
  ViewCommand cmd_;
};

}  // namespace

std::unique_ptr<Command> makeViewCommand() { return std::make_unique<View>(); }

}  // namespace atmo::app
