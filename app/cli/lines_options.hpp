#pragma once
// The wind in a picture or the window: streamlines and trajectories (--streamlines,
// --trajectories and their look), parsed into the engine's flow::SceneLinesRequest, traced once
// the data is open and drawn as a tube model beside the other models (engine/flow/tubes.hpp);
// and barbs or arrows on a level (--barbs), placed for each view (engine/flow/barbs.hpp) and
// drawn as an overlay.
#include <CLI/CLI.hpp>
#include <optional>
#include <string>

#include "atmoglobe/core/result.hpp"
#include "atmoglobe/flow/barbs.hpp"
#include "atmoglobe/flow/tubes.hpp"
#include "atmoglobe/scene/renderer.hpp"

namespace atmo::app {

struct ViewOptions;

struct LinesOptionsText {
  std::string streamlines, trajectories;  // seed specs (cli/points.hpp, parseSeedSpec)
  std::string wind, colour;
  double hours = 6.0;
  double tubeKm = 0.0;
  std::string barbs;  // the level: metres above sea level, "ground" or "NNNhPa"; empty: none
  std::string barbStyle = "barbs";
  double barbSpacing = 40.0;
};

/** The barbs asked for: the level's text is resolved once the data is open. */
struct BarbsRequest {
  std::string level;
  flow::GlyphLayout layout;
  std::string wind;
};

void addLinesOptions(CLI::App& command, LinesOptionsText& text);
/** The lines asked for, checked; none where neither --streamlines nor --trajectories is. */
Result<std::optional<flow::SceneLinesRequest>> parseLinesOptions(const LinesOptionsText& text);
/** The barbs asked for, checked; none without --barbs. */
Result<std::optional<BarbsRequest>> parseBarbsOptions(const LinesOptionsText& text);

/** The data's wind on a level, as each view's glyphs: the wind prepared at the data time last
 * asked (a new time reads its steps). */
class WindGlyphs {
 public:
  /** Resolves the level on @p dataset (a height, "ground": its lowest level, "NNNhPa": that
   * pressure's height in the standard atmosphere) and finds the wind; errors name --barbs or
   * --wind. @p extent: where the data lies (geographic). */
  static Result<std::shared_ptr<WindGlyphs>> make(std::shared_ptr<const data::Dataset> dataset,
                                                  const BarbsRequest& request, const geo::GeoExtent& extent);
  /** The glyphs @p camera at @p k sees at the data's (fractional) @p step. */
  Result<flow::ViewGlyphs> at(const geo::Camera& camera, double k, double step);
  const flow::GlyphLayout& layout() const { return layout_; }

 private:
  WindGlyphs(std::shared_ptr<const data::Dataset> d, flow::WindVariables w, flow::GlyphLayout l,
             geo::GeoExtent e)
      : dataset_(std::move(d)), wind_(dataset_, std::move(w)), layout_(l), extent_(e) {}
  std::shared_ptr<const data::Dataset> dataset_;
  flow::DataWind wind_;
  flow::GlyphLayout layout_;
  geo::GeoExtent extent_;
  double prepared_ = -1.0;
};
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
/** Opens options.barbs' glyphs into options.glyphs; nothing where none are asked. */
Status loadBarbs(ViewOptions& options);
/** The glyphs of @p camera at @p k and @p step put in @p renderer's wind overlay (nothing where
 * @p glyphs is null); errors are a step that cannot be read. */
Status applyGlyphs(WindGlyphs* glyphs, scene::Renderer& renderer, const geo::Camera& camera,
                   double k, double step);
/** @p models and, where there are lines, their tubes at @p k: what a frame draws. */
std::vector<globe::PlacedModel> withTubes(std::vector<globe::PlacedModel> models, LineTubes* tubes,
                                          double k);

}  // namespace atmo::app
