#pragma once
// Options every picture-making command shares (render, view, later record and bench), parsed by
// CLI11 as strings and validated here so each bad value gets one line naming the option.
#include <CLI/CLI.hpp>
#include <memory>
#include <optional>
#include <string>

#include "atmoglobe/core/parse.hpp"
#include "atmoglobe/core/result.hpp"
#include "atmoglobe/gl/context.hpp"
#include "atmoglobe/data/track.hpp"
#include "atmoglobe/geo/camera.hpp"
#include "atmoglobe/geo/extent.hpp"
#include "atmoglobe/scene/layers.hpp"
#include "atmoglobe/scene/renderer.hpp"
#include "atmoglobe/volume/field_source.hpp"
#include "atmoglobe/volume/bricks.hpp"
#include "atmoglobe/volume/level_choice.hpp"
#include "atmoglobe/volume/memory_plan.hpp"
#include "cli/globe_options.hpp"
#include "cli/lines_options.hpp"
#include "cli/volume_options.hpp"

namespace atmo::app {

/** Raw option text, as typed. */
struct ViewOptionsText {
  std::string data;
  std::string size;
  std::string camera;
  double exaggeration = 1.0;  // --vscale
  std::string layers;
  std::string statsPath;
  std::string statePath;
  bool glDebug = false;
  VolumeOptionsText volume;
  GlobeOptionsText globe;
  LinesOptionsText lines;
  /** The options whose values came from --state (applyState), e.g. "--method": an error in
   * one of them is the state file's, and says so. */
  std::vector<std::string> fromState;
};

/** Validated options: every value typed and checked. */
struct ViewOptions {
  /** DATA as given (synthetic:isabel when none). */
  std::string dataSpec = "synthetic:isabel";
  /** How DATA opens (the synthetic grid). */
  data::OpenOptions open;
  /** The volume to draw, when the volume layer is on. */
  volume::VolumeRequest volume;
  /** How its steps stream: only those drawn, unless a command (the viewer) reads ahead. */
  data::StepCacheBase::Options stream = volume::kNoReadAhead;
  int widthPx = 0;
  int heightPx = 0;
  std::optional<geo::LookAt> lookAt;  // empty: frame the data
  scene::FrameSettings frame;
  std::string statsPath;
  bool glDebug = false;
  /** Extent of the opened dataset: what the default camera frames. */
  geo::GeoExtent dataExtent = geo::GeoExtent::global();
  /** The step to draw (and the stream it came from), when the volume layer is on. */
  std::optional<volume::LoadedVolume> loaded;
  /** Terrain and imagery, when those layers are on. */
  LoadedGlobe globe;
  /** The opened dataset at the level its volume is drawn at (the viewer keeps reading steps
   * from it), through the part in view where a picture draws only that; the file's own grid at
   * level 0. */
  std::shared_ptr<const data::Dataset> dataset;
  /** That level's whole grid (what spans the data: the storm's track). */
  std::shared_ptr<const data::Dataset> wholeLevel;
  /** The dataset as opened, the file's own grid (the viewer's detail is chosen from it). */
  std::shared_ptr<const data::Dataset> file;
  /** How the volume's level is chosen (volume/level_choice.hpp): the memory a whole level may
   * take in this command, and whether a picture's view coarsens it. */
  std::size_t levelBudgetBytes = volume::defaultViewerBudget();
  std::size_t levelBytesPerPoint = volume::kPictureBytesPerPoint;
  bool levelByView = true;
  /** The views the level is chosen for, each camera with its exaggeration (a path's frames);
   * empty: the one camera of the options. */
  std::vector<std::pair<geo::Camera, double>> levelViews;
  /** The level chosen, when a volume is loaded. */
  std::optional<volume::LevelChoice> level;
  /** --layers named the track (not only the default layers): its absence is a warning. */
  bool trackAsked = false;
  /** The storm track, when that layer is on and the data has a storm (data/track.hpp). */
  std::optional<data::StormTrack> track;
  /** DATA holds 2D fields only (no 3D variable): `dataset` is its 2D fields, no volume is
   * drawn, the field is. */
  bool fieldsOnly = false;
  /** The 2D field drawn over the ground (--field, or a file of 2D fields only). */
  std::optional<volume::LoadedField> field;
  /** --level bricks: where the volume's bricks are read from (volume/bricks.hpp); `loaded`
   * then holds the steps of the finest level within 64 MB a step (for the transfer function's
   * defaults, a slice's and a section's values) and the file's placement, which the pages are
   * sampled in. */
  std::shared_ptr<volume::BrickSource> bricks;
  /** Streamlines or trajectories asked for (--streamlines, --trajectories), and once traced
   * (loadLines) the lines and their tubes (drawn after globe.models: withTubes). */
  std::optional<flow::SceneLinesRequest> lines;
  std::shared_ptr<LineTubes> tubes;
  /** Barbs asked for (--barbs), and once the data is open their glyphs (placed each view). */
  std::optional<BarbsRequest> barbs;
  std::shared_ptr<WindGlyphs> glyphs;
};

/** Registers the shared options on a subcommand; @p defaultSize is "WxH". */
void addViewOptions(CLI::App& command, ViewOptionsText& text, const std::string& defaultSize);
/** The most points per axis a volume's texture is given before the GL is asked: every GL's
 * (volume::kPortableTextureSize), or less where $ATMOGLOBE_MAX_3D_TEXTURE_SIZE says (tests
 * exercise the limit on any GL). */
std::size_t textureLimitFor(std::size_t glLimit = volume::kPortableTextureSize);
/** What a whole level of detail may be in a command (volume/level_choice.hpp): its share of
 * @p budgetBytes at @p bytesPerPoint, within textureLimitFor(). */
volume::LevelLimits levelLimits(std::size_t budgetBytes, std::size_t bytesPerPoint);
/** Validates; errors name the option and what was expected. */
Result<ViewOptions> validate(const ViewOptionsText& text);
/** The look-at to start from: the given one, or one that frames the data. */
geo::LookAt initialLookAt(const ViewOptions& options, int widthPx, int heightPx);
/** The camera of initialLookAt on a viewport. */
geo::Camera makeCamera(const ViewOptions& options, int widthPx, int heightPx);
/** The files the options read (DATA, --state, --tf, --overlay, --terrain, --imagery): what no
 * output may overwrite. */
std::vector<std::string> inputFiles(const ViewOptionsText& text);
/**
 * Opens DATA, records the extent the camera frames and, when the volume layer is on, reads and
 * prepares the step to draw; loads the globe's files (@p globe: their option text).
 */
Status openData(const GlobeOptionsText& globe, ViewOptions& options);
/** Opens DATA into @p options (dataset, file, the extent the camera frames; warnings logged),
 * unless it is open already, and resolves the variable and a --time date on it. */
Status openDataOnce(ViewOptions& options);
/** openData without the globe's files (a command that loaded them already). */
Status openVolumeData(ViewOptions& options);
/** Whether the loaded volume (if any) fits the GL's 3D texture limit, checked before anything
 * is uploaded: a larger grid is one line naming it and the limit (exit 2 for --grid, 1 for a
 * file). */
Status checkVolumeFits(const ViewOptions& options, const gl::Limits& limits);
/**
 * A frame of @p width × @p height pixels checked before anything is allocated: its targets
 * (scene::kFrameGpuBytesPerPixel) against the free video memory where the driver reports it,
 * and with the picture read back (kFrameHostBytesPerPixel) against this machine's memory
 * budget (a quarter of its memory, data::StepCacheBase::defaultBudget); a usage error naming
 * @p option otherwise, with what it needs and what there is.
 */
Status checkFrameFits(int width, int height, const gl::Limits& limits, const std::string& option);
/** Hands the loaded volume and field (if any) and globe files to the renderer; fills the
 * frame's settings. An error where the GL refuses the field's grid. */
Status applyVolume(const ViewOptions& options, scene::Renderer& renderer,
                   scene::FrameSettings& frame);
/** Hands @p field's steps and colours to the renderer and sets the frame's field style. */
Status applyField(const volume::LoadedField& field, scene::Renderer& renderer,
                  scene::FrameSettings& frame);

/** Pixels a side of a picture or window may have. */
inline constexpr Limits<long long> kImageSideLimits{1, 16384};
/** "WxH" within kImageSideLimits (a usage error naming --size otherwise). */
Result<std::pair<int, int>> parseImageSize(const std::string& text);
/** Vertical field of view of every camera the app makes. */
inline constexpr double kFovYDegrees = 45.0;
/** The share of the view the data fills when the camera frames it (close enough to read the
 * storm, with the coast and the land around it in view). */
inline constexpr double kInitialFill = 0.6;

}  // namespace atmo::app
