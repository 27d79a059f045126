#pragma once
// What the viewer window holds besides the camera: the dataset and its time steps (streamed),
// the transfer function being edited, playback, and the panel that drives them.
#include <future>
#include <memory>
#include <optional>
#include <tuple>
#include <string>

#include "atmoglobe/gl/context.hpp"
#include "atmoglobe/scene/renderer.hpp"
#include "atmoglobe/volume/memory_plan.hpp"
#include "atmoglobe/volume/volume_source.hpp"
#include "viewer/camera_controller.hpp"
#include "cli/report.hpp"
#include "viewer/view_command.hpp"
#include "cli/stats.hpp"
#include <nlohmann/json.hpp>

#include "cli/options.hpp"
#include "cli/view_state.hpp"
#include "viewer/path_editor.hpp"
#include "viewer/panel/widgets.hpp"

namespace atmo::app {

/** The viewer's memory budget: --memory-budget, or volume::defaultViewerBudget(). */
std::size_t viewerBudgetBytes(const ViewCommand& command);

class ViewerSession {
 public:
  ViewerSession(const ViewOptions& options, const ViewCommand& command);
  /** Moves playback on by @p seconds (never past a step that is not ready) and hands the
   * steps to draw to the renderer. */
  void advance(double seconds, scene::Renderer& renderer, scene::FrameSettings& frame);
  /** The panel: data, transfer function, time, view, rendering, layers, stats. */
  void drawPanel(scene::Renderer& renderer, scene::FrameSettings& frame,
                 CameraController& control, const geo::Camera& camera, const gl::GlInfo& gl);
  /** Work that needs the finished frame (screenshot, samples per pixel). */
  void afterRender(scene::Renderer& renderer, const geo::Camera& camera,
                   const scene::FrameSettings& still, const scene::FrameSettings& drawn);
  /** The whole view, for a state file. */
  ViewState state(const geo::LookAt& lookAt, const scene::FrameSettings& frame) const;

  bool playing = false;
  bool spaceWasDown = false;
  /** Folds the panel away, or opens it again (the H key). */
  void togglePanel() { foldPanel_ = !panelFolded_; }
  /** @p extent framed as the initial view frames it (kInitialFill), in the columns of the
   * @p width × @p height framebuffer the panel leaves free as the last frame drew it: right of
   * the panel (and a 2 % margin), or the whole width while it is folded. */
  geo::LookAt framing(const geo::GeoExtent& extent, int width, int height) const;
  /** Playback so far, for --stats. */
  FrameStats::Playback playbackStats() const;
  /** The panel's Path section: keys, playback, files. */
  PathEditor& path() { return pathEditor_; }
  /** While the path drives the camera: the Models section's models and the path's tracked
   * ones where their tracks put them at the film's time (docs/RECORDING.md). */
  void placeTrackedModels(scene::Renderer& renderer);
  /** The streamlines' or trajectories' tubes rebuilt where k changed (their centres stand at
   * R + h·k): the renderer's models with the new tubes in place of the old. */
  void refreshTubes(scene::Renderer& renderer, double exaggeration);
  /** The wind's barbs placed again where the camera, k or the data time changed (--barbs). */
  void updateGlyphs(const geo::Camera& camera, scene::Renderer& renderer, double exaggeration);
  /** The path layer is not turned on by itself (a path flown with --play-path). */
  void keepPathLayerOff() { pathLayerTurnedOn_ = true; }
  /** The data time shown (0-based fractional step), and setting it (a path drives it). */
  double time() const { return time_; }
  void setTime(double t) { time_ = t; }
  /** Whether clicks on the globe pick a section's points (the panel's Section). */
  bool picking() const { return sectionEditor_.picking || placingModel_ >= 0; }
  /** A click at window pixel (@p x, @p y): the ground point under it (where the ray meets the
   * sphere; a click on the sky picks nothing) is where the model the Models section is placing
   * goes, or else the section's next point. */
  void pick(const geo::Camera& camera, double x, double y);
  /** While the camera moves or time plays, frames at moving quality (scene/moving.hpp). */
  bool fastWhileMoving = true;
  /**
   * @brief Shares the memory budget out for the step shown (volume::planMemory), the base
   * measured from the process's resident memory now, and gives the stream its budget and
   * read-ahead. @p texturesInCpuMemory: a software GL. Fails where the budget cannot hold the
   * pair of steps a blend shows; the stream then reads only what is shown.
   */
  Status planMemory(const scene::Renderer& renderer, bool texturesInCpuMemory,
                    std::size_t freeGpuBytes);
  /** @brief The plan in force (none before the first step, or where it failed). */
  const std::optional<volume::MemoryPlan>& memoryPlan() const { return plan_; }
  /** The level of detail the data is drawn at (volume/level_choice.hpp), once a volume is. */
  const std::optional<volume::LevelChoice>& level() const { return level_; }
  /** @brief Bytes of prepared steps the stream holds now. */
  std::size_t streamBytes() const { return stream_ ? stream_->stats().bytes : 0; }
  /**
   * @brief The detail of a still view (docs/RENDERING.md, "The viewer's detail"): where the
   * data is drawn at a level, a view that holds still (@p still) is drawn from the finer level
   * its camera wants over the part in view, read on a worker while the level shown stays; any
   * move, time or variable change goes back to the level at once. @p wait: wait for a detail
   * on its way (a scripted screenshot).
   */
  void refine(const geo::Camera& camera, scene::Renderer& renderer, scene::FrameSettings& frame,
              bool still, bool wait);
  /** @brief --level bricks: the volume is drawn from the renderer's brick pool. */
  bool paged() const { return bricks_ != nullptr; }
  /**
   * @brief --level bricks, each frame: the bricks @p camera needs at the time shown
   * (volume::choosePages, chosen again when the camera, time or k changed), the coarsest level
   * of the steps shown read at once (so no frame is empty), the rest asked of the worker and
   * put in the pool a few a frame as they arrive; the pages shown follow. While some are
   * missing the renderer says its frame is not final. @p still (the view holds still, nothing
   * plays): refined where the resident bricks show the transfer function's detail
   * (volume::refinePages), the finer bricks asked for as the rest. @p wait: every brick read
   * now, refined until nothing changes (a scripted screenshot).
   */
  void updatePages(const geo::Camera& camera, scene::Renderer& renderer,
                   scene::FrameSettings& frame, bool still, bool wait);
  /** @brief updatePages' refinement by detail of the pages shown (volume::refinePages), a level
   * at a time while the resident bricks say so; @p wait: the bricks it wants read now, until
   * nothing changes. Sets @p changed where the pages changed, @p refining where bricks it
   * wants are still to come; false where a read failed (said in the message). */
  bool refineShownPages(const geo::Camera& camera, scene::Renderer& renderer,
                        const scene::FrameSettings& frame, volume::BrickPool& p,
                        const volume::ShownSteps& shown, std::size_t slots, bool wait,
                        bool& changed, bool& refining);
  /** @brief The most bricks updatePages() puts into the pool a frame (~16 ms of uploads of
   * Isabel-sized bricks on llvmpipe, not timed on its own). */
  static constexpr std::size_t kBricksPerFrame = 32;
  /** @brief The detail shown, if one is. */
  const std::optional<volume::LevelChoice>& detailShown() const { return detailChoice_; }
  /** @brief The share of the budget a detail may take at most; it is read only where the
   * process's resident memory and the detail stay within the budget. */
  static constexpr double kDetailShare = 0.15;

 private:
  void mapView(const scene::FrameSettings& frame, const geo::LookAt& lookAt,
               const geo::Camera& camera) const;
  std::optional<bool> foldPanel_;  // asked for by togglePanel, applied in the next panel
  bool panelFolded_ = false;
  float panelRight_ = 0.0f;  // the panel's right edge, window pixels (0: not drawn yet)
  double playedTo(double seconds, std::size_t steps);
  void wait(double next);
  bool showStaged(const volume::VolumeSteps& ready, double next, scene::Renderer& renderer,
                  const scene::FrameSettings& frame, std::size_t steps);
  void showUploaded(const volume::VolumeSteps& ready, scene::Renderer& renderer,
                    scene::FrameSettings& frame);
  void recordShown(const volume::VolumeSteps& shown);
  void applyTransfer(scene::Renderer& renderer);
  void advanceVolume(double seconds, scene::Renderer& renderer, scene::FrameSettings& frame);
  // The 2D field at the time shown (its steps read where they change) and its style.
  void updateField(scene::Renderer& renderer, scene::FrameSettings& frame);
  // A 2D field chosen in the panel (empty: none), loaded at the time shown.
  void chooseField(const std::string& variable, scene::Renderer& renderer,
                   scene::FrameSettings& frame);
  void panelField(scene::Renderer& renderer, scene::FrameSettings& frame);
  // The 2D fields of DATA: @p opened, or the file's opened now (none where it has none).
  void openFields(std::shared_ptr<const data::Dataset> opened);
  // The file's 2D fields (data::openSurfaceNetcdf) and the one drawn over the ground.
  std::shared_ptr<const data::Dataset> surface_;
  std::vector<std::string> fieldNames_;
  std::optional<volume::LoadedField> field_;
  float fieldOpacity_ = 1.0f;
  // The panel's sections, one each.
  void panelData();
  void panelTransfer();
  void panelTime();
  void panelView(scene::FrameSettings& frame, CameraController& control, const geo::Camera& camera);
  void panelRendering(scene::FrameSettings& frame);
  void panelLayers(scene::FrameSettings& frame);
  void panelModels(scene::Renderer& renderer, const geo::LookAt& lookAt);
  void panelWind(scene::Renderer& renderer, const geo::LookAt& lookAt);
  // The colour bars over the picture: the volume's, the slice's, the section's, the 2D field's
  // and the lines', stacked from the bottom.
  void drawColourBars(const scene::FrameSettings& frame) const;
  void panelStats(scene::Renderer& renderer, const gl::GlInfo& gl);
  void startOpen(const std::string& path);
  void finishOpen(scene::FrameSettings& frame, geo::LookAt& lookAt, const geo::Camera& camera,
                  scene::Renderer& renderer);
  // A file of 2D fields only, opened from the panel: no volume, its first field drawn.
  void showFieldsOnly(std::shared_ptr<const data::Dataset> fields, scene::FrameSettings& frame,
                      geo::LookAt& lookAt, const geo::Camera& camera, scene::Renderer& renderer);
  // A stream of the variable, closed to the poles unless --polar-gap.
  std::shared_ptr<volume::StepStream> newStream() const;
  // The detail of a still view (refine): what was read, for which file, variable and time.
  struct Detail {
    volume::LevelChoice choice;
    volume::LoadedVolume volume;
    std::shared_ptr<const data::Dataset> file;
    std::string variable;
    double time = 0.0;
  };
  void dropDetail(scene::Renderer& renderer, scene::FrameSettings& frame);
  bool detailCurrent(const Detail& d) const;
  std::shared_ptr<const data::Dataset> file_;  // the file's own grid (level 0)
  // --level bricks (updatePages): where bricks come from, the worker reading them, what the
  // pages were chosen for and what they are.
  std::shared_ptr<volume::BrickSource> bricks_;
  std::unique_ptr<volume::BrickLoader> brickLoader_;
  struct PagesFor {
    geo::Camera camera;
    double time = 0.0, exaggeration = 1.0;
    bool operator==(const PagesFor&) const = default;
  };
  std::optional<PagesFor> pagesFor_;
  volume::PageChoice pageChoice_;
  // The next choice, made on a worker for choosingFor_ (choosePagesFor).
  std::future<Result<volume::PageChoice>> choosing_;
  PagesFor choosingFor_;
  double pagesShownAt_ = -1.0;  // the time last shown (its step and fraction)
  std::vector<volume::BrickKey> aheadOf(volume::BrickPool& pool, const volume::ShownSteps& shown,
                                        std::size_t stepCount);
  void accountPlayback(double before, double seconds, std::size_t steps);
  bool choosePagesFor(const geo::Camera& camera, const scene::FrameSettings& frame, double t,
                      std::size_t slots, bool wait, bool& changed);
  double pixelError_ = volume::kDefaultPixelError;
  bool refineByDetail_ = true;  // --brick-rule detail
  bool detailSettled_ = false;  // the pages shown are refined as far as the resident bricks say
  // The detail being chosen and read on a worker: none where the view wants no finer level.
  std::future<Result<std::optional<Detail>>> detailLoading_;
  std::optional<Detail> detail_;                    // shown
  std::optional<volume::LevelChoice> detailChoice_;  // that detail's choice
  std::optional<geo::Camera> detailAskedFor_;       // the camera the last one was chosen for
  volume::VolumePlacement basePlacement_;           // the level's, while the detail is shown

  std::string dataSpec_;
  std::string grid_;          // --grid as given, for the state file
  data::OpenOptions open_;    // how a dataset opened from the panel opens (typed --grid)
  std::shared_ptr<const data::Dataset> dataset_;  // at the level drawn (level_)
  std::optional<volume::LevelChoice> level_;
  // The data's ground on the placed grid (volume::groundFor), for slices above it; null: none.
  std::shared_ptr<const std::vector<float>> ground_;
  double groundLowest_ = 0.0;  // its lowest point (the slice's height limit above it)
  void setGround(std::shared_ptr<const std::vector<float>> ground);
  std::shared_ptr<volume::StepStream> stream_;
  bool closePoles_ = true;
  std::string variable_, units_;
  volume::TransferFunction tf_;
  bool hasTf_ = false, tfDirty_ = false, resetTfOnNext_ = false;
  bool tfEdited_ = false;  // the change came from the panel's editor
  volume::TextureFormat format_ = volume::TextureFormat::R32F;
  bool formatDirty_ = false;
  TransferEditorState tfEditor_;
  IsoEditorState isoEditor_;
  SectionEditorState sectionEditor_;
  PathEditor pathEditor_;
  // The path layer's line and key marks follow the keys and k.
  void showPath(scene::Renderer& renderer, scene::FrameSettings& frame);
  struct {
    unsigned revision = ~0u;
    double k = 0.0;
  } pathShown_;
  bool pathLayerTurnedOn_ = false;
  Histogram histogram_;
  volume::VolumeSteps shown_;  // the pair on screen (current null: none yet)
  double time_ = 0.0;
  bool loop_ = true, interpolate_ = true;
  float speed_ = 2.0f;  // steps per second
  bool waiting_ = false;
  double firstTime_ = 0.0;
  std::size_t waits_ = 0;
  std::size_t waitsLate_ = 0;   // after the first second of playing
  double playSeconds_ = 0.0;    // spent playing
  double stepsPlayed_ = 0.0;    // data time moved on while playing
  bool screenshotRequested_ = false;
  int shotSize_[2] = {0, 0};  // 0: the window's size
  char bookmarkName_[64] = "view";
  float sunLonLat_[2] = {-60.0f, 20.0f};
  std::size_t budgetBytes_ = 0;
  std::optional<volume::MemoryPlan> plan_;
  bool replan_ = false;  // a new file, variable or format: planned again on its first step
  bool texturesInCpu_ = false;
  std::size_t freeGpuBytes_ = 0;
  std::string message_;
  std::string openPath_;
  std::vector<globe::PlacedModel> models_;  // the Models section's list (renderer.setModels)
  // The lines' tubes (--streamlines, --trajectories), drawn after the models at tubesK_.
  std::shared_ptr<LineTubes> tubes_;
  // The barbs (--barbs) and the view they were last placed for.
  std::shared_ptr<WindGlyphs> glyphs_;
  std::optional<std::tuple<geo::Camera, double, double>> glyphsView_;
  // The Wind section (app/viewer/panel/wind.cpp): the lines it asks for, traced on a worker,
  // and the barbs it shows.
  struct WindPanel {
    int seeds = 8;          // per side of the box around the target
    int levels = 1;         // heights from the box's bottom to its top
    float boxKm = 400.0f;   // half the box's side
    float bottomM = 2000.0f, topM = 8000.0f;
    float hours = 6.0f;
    bool pathlines = false;
    bool barbs = false;
    float barbLevelM = 1500.0f, barbSpacing = 40.0f;
    int barbStyle = 0;      // 0 barbs, 1 arrows
    std::string status;
    // The lines drawn, as a state file keeps them: their seeds' text, kind and hours.
    std::string seedsText;
    bool drawnPathlines = false;
    double drawnHours = 6.0;
  } wind_;
  std::future<Result<flow::SceneLines>> tracing_;
  void finishTracing(scene::Renderer& renderer, double exaggeration);
  void showBarbs(scene::Renderer& renderer);
  // Where the data lies (geographic): what the barbs' lattice covers.
  geo::GeoExtent dataExtent_ = geo::GeoExtent::global();
  double tubesK_ = 1.0;
  // @p models and the tubes, to the renderer.
  void showModels(scene::Renderer& renderer, std::vector<globe::PlacedModel> models);
  char modelPath_[512] = "";
  double modelMinPixels_ = 0.0;  // --model-min-px, for the models the section adds
  int placingModel_ = -1;        // the model the next click on the globe places; -1: none
  nlohmann::json trackState_;    // the UI map's: the path's tracked models' places, its film time
  double filmState_ = 0.0;
  bool modelsMoved_ = false;     // a click placed one: the section gives the list to the renderer
  std::vector<std::string> recent_;
  std::future<Result<data::OpenedData>> opening_;
  double samplesPerPixel_ = -1.0;
  bool measureSamples_ = false;
};

}  // namespace atmo::app
