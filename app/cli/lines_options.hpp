#pragma once
// Streamlines and trajectories in a picture or the window (--streamlines, --trajectories and
// their look): parsed into the engine's flow::SceneLinesRequest, traced once the data is open,
// and drawn as a tube model beside the other models (engine/flow/tubes.hpp).
#include <CLI/CLI.hpp>
#include <optional>
#include <string>

#include "atmoglobe/core/result.hpp"
#include "atmoglobe/flow/tubes.hpp"

namespace atmo::app {

struct ViewOptions;

struct LinesOptionsText {
  std::string streamlines, trajectories;  // seed specs (cli/points.hpp, parseSeedSpec)
  std::string wind, colour;
  double hours = 6.0;
  double tubeKm = 0.0;
};

void addLinesOptions(CLI::App& command, LinesOptionsText& text);
/** The lines asked for, checked; none where neither --streamlines nor --trajectories is. */
Result<std::optional<flow::SceneLinesRequest>> parseLinesOptions(const LinesOptionsText& text);
/** The lines traced and their tubes at the last exaggeration asked for: rebuilt when k changes
 * (a slider, a path's pose), since their centres stand at R + h·k. */
class LineTubes {
 public:
  /** Fails where no line is long enough to draw. */
  static Result<std::shared_ptr<LineTubes>> make(flow::SceneLines lines, double k);
  /** The tubes at @p k. */
  const globe::PlacedModel& at(double k);
  const flow::SceneLines& lines() const { return lines_; }

 private:
  LineTubes(flow::SceneLines lines, globe::PlacedModel model, double k)
      : lines_(std::move(lines)), model_(std::move(model)), k_(k) {}
  flow::SceneLines lines_;
  globe::PlacedModel model_;
  double k_;
};

/** Traces the lines asked for through the file's wind at the picture's time into
 * options.tubes; nothing where none are asked. */
Status loadLines(ViewOptions& options);
/** @p models and, where there are lines, their tubes at @p k: what a frame draws. */
std::vector<globe::PlacedModel> withTubes(std::vector<globe::PlacedModel> models, LineTubes* tubes,
                                          double k);

}  // namespace atmo::app
