#pragma once
// The viewer's command: atmoglobe view's options (registered by commands/view.cpp) and the
// window that runs on them (viewer/window.cpp).
#include <string>

#include "atmoglobe/core/result.hpp"
#include "cli/options.hpp"

namespace atmo::app {

/** @brief Window frames a scripted run (--frames) may draw. */
inline constexpr Limits<int> kViewFramesLimits{1, 1000000};
/** @brief Playback speed, steps per second (--play-speed, the panel's Speed). */
inline constexpr Limits<double> kPlaySpeedLimits{0.1, 12.0};

struct ViewCommand {
  ViewOptionsText view;
  int frames = 0;  // 0: run until the window closes
  std::string screenshotPath;
  std::string saveStatePath;  // written when the window closes
  bool play = false;          // start playing
  double playSpeed = 2.0;     // --play-speed: steps per second
  std::string pathFile;       // --path: a camera path loaded into the Path section
  bool playPath = false;      // --play-path: play it from the start
  double memoryBudgetGb = 0;  // --memory-budget; 0: volume::defaultViewerBudget()
};

/** @brief Opens the window and runs it until it closes (or --frames are drawn). */
Status runView(const ViewCommand& command);

}  // namespace atmo::app
