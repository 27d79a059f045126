#include "viewer/session.hpp"

#include <fmt/format.h>
#include <imgui.h>

#include <algorithm>
#include <limits>
#include <chrono>
#include <cmath>
#include <filesystem>

#include "atmoglobe/data/levels.hpp"
#include "atmoglobe/data/window.hpp"
#include "atmoglobe/geo/earth.hpp"
#include "atmoglobe/io/image.hpp"
#include "atmoglobe/volume/brick_pool.hpp"
#include "atmoglobe/volume/step_delivery.hpp"
#include "viewer/ui_map.hpp"

namespace atmo::app {

std::size_t viewerBudgetBytes(const ViewCommand& cmd) {
  return cmd.memoryBudgetGb > 0.0 ? std::size_t(cmd.memoryBudgetGb * 1e9)
                                  : volume::defaultViewerBudget();
}

ViewerSession::ViewerSession(const ViewOptions& o, const ViewCommand& cmd)
    : dataSpec_(o.dataSpec),
      grid_(cmd.view.volume.grid),
      open_(o.open),
      dataset_(o.dataset),
      level_(o.level),
      variable_(o.volume.variable),
      time_(o.volume.time) {
  file_ = o.file ? o.file : o.dataset;
  closePoles_ = !cmd.view.volume.polarGap;
  budgetBytes_ = viewerBudgetBytes(cmd);
  playing = cmd.play;
  speed_ = float(cmd.playSpeed);
  firstTime_ = time_;
  openPath_ = dataSpec_;
  models_ = o.globe.models;
  tubes_ = o.tubes;
  glyphs_ = o.glyphs;
  dataExtent_ = o.dataExtent;
  if (o.barbs) {
    wind_.barbs = true;
    wind_.barbSpacing = float(o.barbs->layout.spacingPx);
    wind_.barbStyle = o.barbs->layout.style == flow::GlyphStyle::Arrows ? 1 : 0;
  }
  if (o.glyphs) wind_.barbLevelM = float(o.glyphs->layout().heightMeters);
  if (o.tubes) {
    wind_.seedsText = o.lines->pathlines ? cmd.view.lines.trajectories : cmd.view.lines.streamlines;
    wind_.drawnPathlines = o.lines->pathlines;
    wind_.drawnHours = cmd.view.lines.hours;
  }
  tubesK_ = o.frame.exaggeration;
  modelMinPixels_ = cmd.view.globe.modelMinPixels;
  recent_.push_back(dataSpec_);
  field_ = o.field;
  if (field_) fieldOpacity_ = float(field_->opacity);
  openFields(o.field ? o.field->dataset : nullptr);
  if (o.loaded) {
    tf_ = o.loaded->transfer;
    hasTf_ = true;
    units_ = o.loaded->units;
    format_ = o.loaded->format;
  }
  if (o.bricks) {
    bricks_ = o.bricks;
    brickLoader_ = std::make_unique<volume::BrickLoader>(bricks_);
    pixelError_ = o.volume.pixelError;
    refineByDetail_ = o.volume.refineByDetail;
  }
  if (dataset_ && o.frame.layers.has(scene::Layer::Volume)) {
    // The stream the first step came from keeps streaming: its steps are already held.
    stream_ = o.loaded ? o.loaded->stream : newStream();
    setGround(o.loaded && o.loaded->slice && o.loaded->slice->groundMeters
                  ? o.loaded->slice->groundMeters
                  : volume::groundFor(stream_->dataset(), stream_->caps()));
    if (o.loaded) {
      recordShown(o.loaded->steps);
    }
  }
}

void ViewerSession::openFields(std::shared_ptr<const data::Dataset> opened) {
  surface_ = std::move(opened);
  std::error_code ec;
  if (!surface_ && std::filesystem::is_regular_file(dataSpec_, ec))
    if (auto fields = data::openSurfaceNetcdf(dataSpec_))  // the file's 2D fields, if any
      surface_ = std::move(fields.value());
  fieldNames_.clear();
  if (surface_)
    for (const auto& v : surface_->variables()) fieldNames_.push_back(v.name);
}

std::shared_ptr<volume::StepStream> ViewerSession::newStream() const {
  return std::make_shared<volume::StepStream>(
      // Until the plan for its first step (planMemory): what is shown, and the next step.
      dataset_, variable_, volume::StepStream::Options{.budgetBytes = budgetBytes_, .prefetch = 1},
      closePoles_ ? volume::polarCapsFor(*dataset_) : volume::PolarCaps{});
}

void ViewerSession::applyTransfer(scene::Renderer& renderer) {
  // An edit in the panel does not wait for the pre-integrated segments: while an opacity point
  // is dragged the frame would stall ~75 ms each time.
  renderer.setTransferFunction(tf_, !tfEdited_);
  if (shown_.current) histogram_ = histogramOf(*shown_.current, tf_.minValue(), tf_.maxValue());
  tfDirty_ = false;
  tfEdited_ = false;
}

void ViewerSession::advance(double seconds, scene::Renderer& renderer, scene::FrameSettings& frame) {
  if (bricks_ && stream_) {  // the pages follow the time (updatePages): playback never waits
    const std::size_t steps = std::max<std::size_t>(stream_->stepCount(), 1);
    const double before = time_;
    const bool wasPlaying = playing;
    time_ = playedTo(seconds, steps);
    if (wasPlaying) {
      // Never held: on by the speed (whole loops of a long frame too), or to the end.
      playSeconds_ += seconds;
      stepsPlayed_ += playing ? seconds * double(speed_) : std::max(time_ - before, 0.0);
    }
    if (tfDirty_) applyTransfer(renderer);
  } else if (stream_) {
    advanceVolume(seconds, renderer, frame);
  } else if (field_) {  // a file of 2D fields only: its steps are read at once
    time_ = playedTo(seconds, field_->dataset->time().size());
  }
  updateField(renderer, frame);
  refreshTubes(renderer, frame.exaggeration);
}

void ViewerSession::advanceVolume(double seconds, scene::Renderer& renderer,
                                  scene::FrameSettings& frame) {
  const std::size_t steps = std::max<std::size_t>(stream_->stepCount(), 1);
  // Playback's account for --stats, whichever way this returns: seconds playing, steps moved on.
  struct Account {
    ViewerSession& session;
    double before, seconds;
    std::size_t steps;
    bool playing;
    ~Account() {
      if (playing) session.accountPlayback(before, seconds, steps);
    }
  } account{*this, time_, seconds, steps, playing};
  // Reading ahead yields the cores to the frames while nothing plays (a still view converges
  // sooner); playing, it must keep up.
  stream_->setBackground(!playing);
  const double next = playedTo(seconds, steps);
  // A still view's detail stays while nothing it was read for changes (refine); else the level
  // comes back before the new steps are looked at.
  if (detail_) {
    if (next == detail_->time && detailCurrent(*detail_) && !playing) {
      renderer.pumpVolume();
      if (tfDirty_) applyTransfer(renderer);
      return;
    }
    dropDetail(renderer, frame);
  }
  // The steps the new time needs; without interpolation, whole steps only.
  const std::optional<volume::VolumeSteps> ready =
      volume::tryStepsAt(*stream_, interpolate_ ? next : std::floor(next), +1);
  // A step read and prepared may still be on its way to the GPU (stageVolume): a frame shows
  // what it showed until it is there.
  renderer.pumpVolume();
  waiting_ = false;
  if (!ready) return wait(next);
  const volume::StepDelivery delivery =
      volume::deliveryOf(shown_, frame.placement, *ready, resetTfOnNext_, formatDirty_);
  if (delivery == volume::StepDelivery::Stage) {
    // The same grid: staged, so a new step never stalls the frame.
    if (!showStaged(*ready, next, renderer, frame, steps)) return wait(next);
    return;
  }
  time_ = next;
  if (delivery == volume::StepDelivery::Upload) showUploaded(*ready, renderer, frame);
  if (tfDirty_) applyTransfer(renderer);
}

// --stats' playback: @p seconds more of it, from @p before to the time now.
void ViewerSession::accountPlayback(double before, double seconds, std::size_t steps) {
  playSeconds_ += seconds;
  double moved = time_ - before;
  if (moved < -1e-9) moved += double(steps);  // looped round
  stepsPlayed_ += std::max(moved, 0.0);
}

// The data time after @p seconds: on by the speed while playing, looped or stopped at the end.
double ViewerSession::playedTo(double seconds, std::size_t steps) {
  const double last = double(steps - 1);
  double next = time_;
  if (playing) {
    next += seconds * double(speed_);
    if (next > last + (loop_ ? 1.0 : 0.0) - 1e-9) {
      if (loop_) {
        next = std::fmod(next, double(steps));
      } else {
        next = last;
        playing = false;
      }
    }
  }
  return next;
}

// Playback holds still rather than skipping a step it has not got (read, or uploaded); a
// slider move shows the step once it arrives.
void ViewerSession::wait(double next) {
  waiting_ = true;
  if (playing) {
    ++waits_;
    if (playSeconds_ > 1.0) ++waitsLate_;
  }
  if (!playing) time_ = next;
}

// A new pair on the grid shown, staged (Renderer::stageVolume); false while it is on its way.
bool ViewerSession::showStaged(const volume::VolumeSteps& ready, double next,
                               scene::Renderer& renderer, const scene::FrameSettings& frame,
                               std::size_t steps) {
  if (!renderer.stageVolume(ready, format_, frame.placement.wraps())) return false;
  time_ = next;
  recordShown(ready);
  if (tfDirty_) applyTransfer(renderer);
  // Playing: the step after the pair shown goes to the GPU ahead, so the next pair is shown
  // without a frame's wait.
  if (playing && interpolate_)
    renderer.prefetchVolume(stream_->peek(volume::stepAfterPair(time_, steps)), format_,
                            frame.placement.wraps());
  return true;
}

// A pair uploaded whole: a new variable, grid or format (its transfer function reset to the
// variable's default where the variable is new, the placement and memory plan made anew).
void ViewerSession::showUploaded(const volume::VolumeSteps& ready, scene::Renderer& renderer,
                                 scene::FrameSettings& frame) {
  const auto& p0 = ready.current;
  const bool firstOfVariable = resetTfOnNext_;
  if (resetTfOnNext_) {
    // A new variable: its default preset over the default range of the step shown.
    auto variable = stream_->dataset().variable(variable_);
    auto tf = variable ? volume::makeTransfer({}, *variable.value(), volume::defaultRange(*p0))
                       : Result<volume::TransferFunction>(variable.error());
    if (tf) {
      tf_ = std::move(tf.value());
      hasTf_ = true;
    } else {
      message_ = tf.error().message;
    }
    resetTfOnNext_ = false;
  }
  if (frame.placement.nx != p0->nx() || frame.placement.ny != p0->ny() ||
      frame.placement.nz != p0->nz())
    frame.placement = volume::placementFor(stream_->dataset(), std::nullopt, stream_->caps());
  renderer.setVolume(ready, format_, frame.placement.wraps());
  renderer.reserveVolumeSpare();  // playback's next step is filled into it
  formatDirty_ = false;
  if (firstOfVariable || !hasTf_) tfDirty_ = true;
  recordShown(ready);
  if (replan_ && plan_) {
    // Another file, variable or format: its steps and textures are other sizes.
    if (auto s = planMemory(renderer, texturesInCpu_, freeGpuBytes_); !s) message_ = s.error().message;
  }
}

// The pair now on screen; the histogram follows its current step (a new blend fraction shows
// the same one).
void ViewerSession::recordShown(const volume::VolumeSteps& shown) {
  const bool newStep = shown.current != shown_.current;
  shown_ = shown;
  if (newStep) histogram_ = histogramOf(*shown_.current, tf_.minValue(), tf_.maxValue());
}

Status ViewerSession::planMemory(const scene::Renderer& renderer, bool texturesInCpuMemory,
                                 std::size_t freeGpuBytes) {
  texturesInCpu_ = texturesInCpuMemory;
  freeGpuBytes_ = freeGpuBytes;
  replan_ = false;
  plan_.reset();
  // Drawn from bricks, no step is uploaded or read ahead: the pool holds what is drawn, within
  // its share of the budget (volume::kPoolShare), and the stream only the defaults' level.
  if (bricks_) return Ok{};
  if (!stream_ || !shown_.current) return Ok{};
  volume::MemoryNeeds n;
  n.budgetBytes = budgetBytes_;
  // The base: what the process holds now but the steps and, with a software GL, the textures
  // (a step on its way in is counted in it: the plan errs on the safe side).
  const std::size_t resident = residentBytes();
  const std::size_t volume = stream_->stats().bytes + (texturesInCpuMemory ? renderer.volumeTextureBytes() : 0);
  n.baseBytes = resident > volume ? resident - volume : 0;
  n.stepBytes = shown_.current->bytes();
  n.textureBytes = volume::VolumeTexture::stepBytes(*shown_.current, format_);
  n.stagingBytes = volume::VolumeTexture::stagingBytes(*shown_.current, format_);
  n.textureCount = volume::VolumeTexture::kMostStepTextures;
  n.texturesInCpuMemory = texturesInCpuMemory;
  n.freeGpuBytes = freeGpuBytes;
  n.stepCount = stream_->stepCount();
  n.what = fmt::format("{} of {}", variable_, dataSpec_);
  auto plan = volume::planMemory(n);
  if (!plan) {
    stream_->setBudget(budgetBytes_, 1);  // what is shown and the next step only
    return plan.error();
  }
  stream_->setBudget(plan->stepsBytes, plan->readAhead);
  plan_ = plan.value();
  return Ok{};
}

void ViewerSession::startOpen(const std::string& path) {
  opening_ = std::async(std::launch::async, [path, open = open_] {
    return data::openDataOrFields(path, open);  // a file of 2D fields only opens as those
  });
  message_ = "opening " + path + " …";
}

void ViewerSession::showFieldsOnly(std::shared_ptr<const data::Dataset> fields,
                                   scene::FrameSettings& frame, geo::LookAt& lookAt,
                                   const geo::Camera& camera, scene::Renderer& renderer) {
  dataset_ = file_ = fields;
  level_.reset();
  detail_.reset();
  detailChoice_.reset();
  detailAskedFor_.reset();
  stream_.reset();
  hasTf_ = false;
  shown_ = {};
  frame.layers.set(scene::Layer::Volume, false);
  frame.layers.set(scene::Layer::Track, false);
  frame.slice.reset();
  frame.section.reset();
  dataSpec_ = openPath_;
  if (std::find(recent_.begin(), recent_.end(), openPath_) == recent_.end())
    recent_.insert(recent_.begin(), openPath_);
  openFields(fields);
  time_ = std::min(time_, double(std::max<std::size_t>(fields->time().size(), 1) - 1));
  chooseField(data::defaultVariable(*fields), renderer, frame);
  lookAt = framing(geo::geographicBounds(fields->extent(), fields->gridRotation()),
                   camera.widthPx(), camera.heightPx());
  message_ = "opened " + fields->source() + ": 2D fields only, drawn over the ground";
}

void ViewerSession::finishOpen(scene::FrameSettings& frame, geo::LookAt& lookAt,
                               const geo::Camera& camera, scene::Renderer& renderer) {
  if (!opening_.valid() || opening_.wait_for(std::chrono::seconds(0)) != std::future_status::ready)
    return;
  auto opened = opening_.get();
  if (!opened) {
    message_ = opened.error().message;
    return;
  }
  std::shared_ptr<const data::Dataset> file(std::move(opened->dataset));
  if (opened->fieldsOnly) return showFieldsOnly(std::move(file), frame, lookAt, camera, renderer);
  if (file->variables().empty()) {
    message_ = file->source() + ": no variable to draw";
    return;
  }
  // At the finest whole level the viewer's budget holds, as at start (cli/options.cpp).
  auto levelled = volume::datasetAtLevel(
      file, levelLimits(budgetBytes_, volume::kViewerBytesPerPoint));
  if (!levelled) {
    message_ = levelled.error().message;
    return;
  }
  dataset_ = std::move(levelled->dataset);
  level_ = std::move(levelled->choice);
  file_ = file;
  detail_.reset();  // (the renderer's volume is replaced with the new file's first step)
  detailChoice_.reset();
  detailAskedFor_.reset();
  dataSpec_ = openPath_;
  field_.reset();  // the new file's 2D fields are listed; none is drawn until chosen
  frame.field.reset();
  openFields(nullptr);
  if (std::find(recent_.begin(), recent_.end(), openPath_) == recent_.end())
    recent_.insert(recent_.begin(), openPath_);
  if (!dataset_->variable(variable_)) variable_ = data::defaultVariable(*dataset_);
  units_ = dataset_->variable(variable_).value()->units;
  stream_ = newStream();
  setGround(volume::groundFor(stream_->dataset(), stream_->caps()));
  // A slice above ground stands on the new data's ground, or goes with the old.
  if (frame.slice && frame.slice->groundMeters) {
    if (ground_)
      frame.slice->groundMeters = ground_;
    else
      frame.slice.reset();
  }
  shown_ = {};
  frame.placement.nx = 0;  // a new grid: placed on its first step
  time_ = std::min(time_, double(std::max<std::size_t>(dataset_->time().size(), 1) - 1));
  resetTfOnNext_ = true;
  replan_ = true;
  frame.layers.set(scene::Layer::Volume, true);
  lookAt = framing(geo::geographicBounds(dataset_->extent(), dataset_->gridRotation()),
                   camera.widthPx(), camera.heightPx());  // as at start
  message_ = level_->level > 0 ? level_->describe(*file) : "opened " + dataset_->source();
}

void ViewerSession::drawPanel(scene::Renderer& renderer, scene::FrameSettings& frame,
                              CameraController& control, const geo::Camera& camera,
                              const gl::GlInfo& gl) {
  geo::LookAt& lookAt = control.lookAt;
  finishOpen(frame, lookAt, camera, renderer);
  const ImGuiIO& io = ImGui::GetIO();
  ImGui::SetNextWindowPos(ImVec2(10, 10), ImGuiCond_FirstUseEver);
  if (foldPanel_) ImGui::SetNextWindowCollapsed(*foldPanel_, ImGuiCond_Always);
  foldPanel_.reset();
  ImGui::SetNextWindowSizeConstraints(ImVec2(300, 0), ImVec2(420, io.DisplaySize.y - 20));
  ImGui::Begin("atmoglobe", nullptr, ImGuiWindowFlags_AlwaysAutoResize);
  uimap::beginFrame();
  panelFolded_ = ImGui::IsWindowCollapsed();
  panelRight_ = ImGui::GetWindowPos().x + ImGui::GetWindowSize().x;
  ImGui::Text("%.1f FPS (%.1f ms)", double(io.Framerate), 1000.0 / double(std::max(io.Framerate, 1e-3f)));

  if (uimap::header("Data", ImGuiTreeNodeFlags_DefaultOpen)) panelData();
  if (stream_ && hasTf_ && uimap::header("Transfer function", ImGuiTreeNodeFlags_DefaultOpen)) panelTransfer();
  if (stream_ && uimap::header("Time", ImGuiTreeNodeFlags_DefaultOpen)) panelTime();
  if (!fieldNames_.empty() &&
      uimap::header("2D field", field_ ? ImGuiTreeNodeFlags_DefaultOpen : ImGuiTreeNodeFlags_None))
    panelField(renderer, frame);
  if (uimap::header("View", ImGuiTreeNodeFlags_DefaultOpen)) panelView(frame, control, camera);
  if (stream_ && hasTf_ && uimap::header("Isosurfaces")) {
    if (frame.rayCast.method != volume::Method::Adaptive)
      ImGui::TextWrapped("Isosurfaces are found by the adaptive method (Rendering).");
    else
      drawIsoEditor(frame.rayCast.iso, histogram_, tf_, isoEditor_);
  }
  if (stream_ && hasTf_ && uimap::header("Slice")) {
    const volume::PreparedVolume* step = shown_.current.get();
    const std::array<double, 2> valid =
        step ? std::array<double, 2>{step->validMin(), step->validMax() > step->validMin()
                                                           ? step->validMax()
                                                           : step->validMin() + 1.0}
             : std::array<double, 2>{tf_.minValue(), tf_.maxValue()};
    drawSliceEditor(frame.slice, frame.placement.bottomMeters, frame.placement.topMeters, valid,
                    step, ground_, groundLowest_);
  }
  if (stream_ && hasTf_ && uimap::header("Section")) {
    drawSectionEditor(frame.section, sectionEditor_,
                      {frame.slice ? frame.slice->transfer.minValue() : tf_.minValue(),
                       frame.slice ? frame.slice->transfer.maxValue() : tf_.maxValue()},
                      shown_.current.get());
  } else {
    sectionEditor_.pending.clear();  // picked while the section is folded away: nothing
  }
  if (uimap::header("Path")) {
    if (auto go = pathEditor_.draw(lookAt, time_, frame.exaggeration)) lookAt = *go;
  }
  showPath(renderer, frame);
  if (uimap::header("Rendering")) panelRendering(frame);
  if (uimap::header("Layers")) panelLayers(frame);
  if (uimap::header("Models")) panelModels(renderer, lookAt);
  if (file_ && uimap::header("Wind")) panelWind(renderer, lookAt);
  finishTracing(renderer, frame.exaggeration);
  if (uimap::header("Stats")) panelStats(renderer, gl);
  if (uimap::enabled()) mapView(frame, lookAt, camera);
  ImGui::End();
  drawColourBars(frame);
}

void ViewerSession::drawColourBars(const scene::FrameSettings& frame) const {
  const ImGuiIO& io = ImGui::GetIO();
  const bool volumeBar = hasTf_ && frame.layers.has(scene::Layer::Volume);
  if (volumeBar) drawColorBar(tf_, variable_, units_, io.DisplaySize.x, io.DisplaySize.y);
  if (frame.slice)
    drawColorBar(frame.slice->transfer,
                 frame.slice->pressureHpa
                     ? fmt::format("{} at {:g} hPa", variable_, *frame.slice->pressureHpa)
                 : frame.slice->groundMeters
                     ? fmt::format("{} {:.0f} m above ground", variable_, frame.slice->heightMeters)
                     : fmt::format("{} at {:.0f} m", variable_, frame.slice->heightMeters),
                 units_,
                 io.DisplaySize.x, io.DisplaySize.y, volumeBar ? 64.0f : 0.0f);
  const bool sectionBar = frame.section && frame.section->points.size() >= 2;
  if (sectionBar)
    drawColorBar(frame.section->transfer, fmt::format("{} on the section", variable_), units_,
                 io.DisplaySize.x, io.DisplaySize.y,
                 (volumeBar ? 64.0f : 0.0f) + (frame.slice ? 64.0f : 0.0f));
  const bool fieldBar = field_ && frame.field;
  if (fieldBar)
    drawColorBar(field_->transfer, field_->variable, field_->units, io.DisplaySize.x,
                 io.DisplaySize.y,
                 64.0f * float(int(volumeBar) + int(frame.slice.has_value()) + int(sectionBar)));
  if (tubes_) {  // the lines' colours (flow/tubes.hpp: the style's map over its range)
    const flow::SceneLines& l = tubes_->lines();
    if (auto tf = volume::TransferFunction::preset(l.style.colormap, l.style.minValue, l.style.maxValue))
      drawColorBar(tf.value(), fmt::format("lines: {}", l.colourName), l.colourUnits, io.DisplaySize.x,
                   io.DisplaySize.y,
                   64.0f * float(int(volumeBar) + int(frame.slice.has_value()) + int(sectionBar) + int(fieldBar)));
  }
}

// The view in the UI map: the camera, where the data's centre is drawn (framebuffer pixels)
// and the panel's rectangle (window pixels), the framing test's facts; then the map written.
void ViewerSession::mapView(const scene::FrameSettings& frame, const geo::LookAt& lookAt,
                            const geo::Camera& camera) const {
  uimap::state("camera", {geo::degrees(lookAt.longitudeRadians),
                          geo::degrees(lookAt.latitudeRadians), lookAt.rangeMeters});
  const geo::GeoExtent& e = frame.placement.extent;
  const glm::dvec3 c = camera.projectToPixel(
      geo::toCartesian(frame.placement.rotation.earthOf(geo::Cartographic{
                           e.centerLongitudeRadians(), e.centerLatitudeRadians(), 0.0}),
                       frame.exaggeration));
  uimap::state("data_centre_px", {c.x, c.y});
  uimap::state("data_centre", {geo::degrees(e.centerLongitudeRadians()),
                               geo::degrees(e.centerLatitudeRadians())});
  uimap::state("panel", {ImGui::GetWindowPos().x, ImGui::GetWindowPos().y, panelRight_,
                         ImGui::GetWindowPos().y + ImGui::GetWindowSize().y});
  uimap::state("panel_folded", panelFolded_);
  if (!trackState_.is_null()) uimap::state("track_models", trackState_);
  if (!trackState_.is_null()) uimap::state("film_s", filmState_);
  uimap::endFrame();
}

geo::LookAt ViewerSession::framing(const geo::GeoExtent& extent, int width, int height) const {
  const double w = std::max(width, 1);
  double x0 = 0.0;
  if (!panelFolded_ && panelRight_ > 0.0f) {
    // Window pixels to framebuffer pixels; never narrower than a third of the window.
    const double scale = w / double(std::max(ImGui::GetIO().DisplaySize.x, 1.0f));
    x0 = std::min(double(panelRight_) * scale + 0.02 * w, 2.0 * w / 3.0);
  }
  return geo::frameExtentIn(extent, geo::radians(kFovYDegrees), int(w), std::max(height, 1), x0, w,
                            kInitialFill);
}

void ViewerSession::setGround(std::shared_ptr<const std::vector<float>> ground) {
  ground_ = std::move(ground);
  groundLowest_ = ground_ ? double(*std::min_element(ground_->begin(), ground_->end())) : 0.0;
}

void ViewerSession::showPath(scene::Renderer& renderer, scene::FrameSettings& frame) {
  if (pathEditor_.revision() == pathShown_.revision && frame.exaggeration == pathShown_.k) return;
  pathShown_ = {pathEditor_.revision(), frame.exaggeration};
  // The eye's way at its true height: overlays are drawn at R + h·k, so h / k.
  const double k = frame.exaggeration;
  globe::Polyline line;
  for (const auto& p : pathEditor_.way(time_, k)) line.points.push_back({p.x, p.y, p.z / k});
  std::vector<scene::OverlayMark> marks;
  int n = 0;
  for (const auto& p : pathEditor_.keyEyes(time_, k))
    marks.push_back({p.x, p.y, p.z / k, fmt::format("K{}", ++n), true, 2});
  std::vector<scene::OverlayLevel> levels;
  if (!line.points.empty()) levels.push_back({0.0, {line}});
  renderer.setOverlay(scene::Overlay::Path, std::move(levels));
  renderer.setMarks(scene::Overlay::Path, std::move(marks));
  // Shown once a path exists (the Layers section turns it off again).
  if (!line.points.empty() && !pathLayerTurnedOn_) {
    frame.layers.set(scene::Layer::Path, true);
    pathLayerTurnedOn_ = true;
  }
}

void ViewerSession::placeTrackedModels(scene::Renderer& renderer) {
  const auto& tracked = pathEditor_.trackModels();
  if (tracked.empty()) return;
  std::vector<globe::PlacedModel> models = modelsOnFilm(
      models_, pathEditor_.path(), tracked, pathEditor_.filmSeconds(), modelMinPixels_);
  if (uimap::enabled()) {  // for the map of this frame (mapView)
    trackState_ = nlohmann::json::array();
    for (std::size_t i = models_.size(); i < models.size(); ++i) {
      const globe::ModelPlacement& p = models[i].placement;
      trackState_.push_back({p.longitudeDeg, p.latitudeDeg, p.altitudeMeters});
    }
    filmState_ = pathEditor_.filmSeconds();
  }
  showModels(renderer, std::move(models));
}

void ViewerSession::showModels(scene::Renderer& renderer, std::vector<globe::PlacedModel> models) {
  renderer.setModels(withTubes(std::move(models), tubes_.get(), tubesK_));
}

void ViewerSession::refreshTubes(scene::Renderer& renderer, double k) {
  if (!tubes_ || k == tubesK_) return;
  const globe::Model* old = tubes_->at(tubesK_).model.get();
  tubesK_ = k;
  std::vector<globe::PlacedModel> models = renderer.models();
  for (globe::PlacedModel& m : models)
    if (m.model.get() == old) m = tubes_->at(k);
  renderer.setModels(std::move(models));
}

void ViewerSession::updateGlyphs(const geo::Camera& camera, scene::Renderer& renderer, double k) {
  if (!glyphs_) return;
  const auto view = std::make_tuple(camera, k, time_);
  if (glyphsView_ == view) return;
  glyphsView_ = view;
  if (auto s = applyGlyphs(glyphs_.get(), renderer, camera, k, time_); !s) message_ = s.error().message;
}

void ViewerSession::pick(const geo::Camera& camera, double x, double y) {
  const auto ground = camera.groundAt(x, y);
  if (!ground) return;
  const geo::Cartographic c = geo::toCartographic(*ground);
  if (placingModel_ >= 0 && std::size_t(placingModel_) < models_.size()) {
    globe::ModelPlacement& p = models_[std::size_t(placingModel_)].placement;
    p.longitudeDeg = geo::degrees(c.longitudeRadians);
    p.latitudeDeg = geo::degrees(c.latitudeRadians);
    placingModel_ = -1;
    modelsMoved_ = true;
    return;
  }
  placingModel_ = -1;
  sectionEditor_.pending.push_back({c.longitudeRadians, c.latitudeRadians});
}

bool ViewerSession::detailCurrent(const Detail& d) const {
  return d.file == file_ && d.variable == variable_ && d.time == time_ && !formatDirty_ &&
         !resetTfOnNext_ && d.volume.format == format_;
}

void ViewerSession::dropDetail(scene::Renderer& renderer, scene::FrameSettings& frame) {
  if (!detail_) return;
  detail_.reset();
  detailChoice_.reset();
  detailAskedFor_.reset();  // asked again once still (at the same camera too, for a new time)
  frame.placement = basePlacement_;
  if (shown_.current) renderer.setVolume(shown_, format_, basePlacement_.wraps());
}

void ViewerSession::refine(const geo::Camera& camera, scene::Renderer& renderer,
                           scene::FrameSettings& frame, bool still, bool wait) {
  // Any move goes back to the level, resident all along.
  if (detail_ && (!still || !detailAskedFor_ || !(camera == *detailAskedFor_)))
    dropDetail(renderer, frame);
  if (!file_ || !level_ || level_->level == 0 || !stream_ || !shown_.current || !hasTf_ ||
      !frame.layers.has(scene::Layer::Volume))
    return;
  if (detailLoading_.valid()) {
    if (wait) detailLoading_.wait();
    if (detailLoading_.wait_for(std::chrono::seconds(0)) != std::future_status::ready) return;
    auto loaded = detailLoading_.get();
    if (!loaded) {
      message_ = loaded.error().message;
      return;
    }
    // None wanted (no finer level for this view), or read for another camera, time, variable
    // or file: not shown (asked again once still).
    if (!loaded->has_value()) return;
    Detail& d = **loaded;
    if (!still || playing || !detailAskedFor_ || !(camera == *detailAskedFor_) ||
        !detailCurrent(d)) {
      detailAskedFor_.reset();
      return;
    }
    basePlacement_ = frame.placement;
    renderer.setVolume(d.volume.steps, format_, d.volume.placement.wraps());
    frame.placement = d.volume.placement;
    detailChoice_ = d.choice;
    message_ = "detail: " + d.choice.describe(*file_);
    detail_ = std::move(d);
    return;
  }
  if (!still || playing || detail_ || (detailAskedFor_ && camera == *detailAskedFor_)) return;
  detailAskedFor_ = camera;
  volume::VolumeRequest r;
  r.variable = variable_;
  r.time = time_;
  r.format = format_;
  r.closePoles = closePoles_;
  r.transfer.range = volume::ValueRange{tf_.minValue(), tf_.maxValue()};
  const volume::PolarCaps caps = closePoles_ ? volume::polarCapsFor(*file_) : volume::PolarCaps{};
  const volume::ViewNeed need{camera, volume::placementFor(*file_, std::nullopt, caps),
                              frame.exaggeration, volume::kDefaultPixelError};
  // Chosen on the worker too (the nearest point's search takes ~15 ms of rays, a frame's
  // worth on this machine): what this view wants, within the detail's share of the budget, as a
  // picture chooses (cli/options.cpp), only where it is finer than the level shown and only
  // within what the budget has left (the level's steps, read ahead, stay held).
  const std::size_t bytes = std::size_t(double(budgetBytes_) * kDetailShare);
  const volume::LevelLimits limits = levelLimits(bytes, volume::kPictureBytesPerPoint);
  detailLoading_ = std::async(
      std::launch::async, [file = file_, need, limits, r, bytes, shownLevel = level_->level,
                           budget = budgetBytes_]() -> Result<std::optional<Detail>> {
        auto choice = volume::chooseLevel(*file, limits, need);
        if (!choice || choice->level >= shownLevel) return std::optional<Detail>{};
        const volume::LevelChoice& c = choice.value();
        const std::size_t points =
            c.window ? c.window->columns() * c.grid.z.points : c.grid.points();
        const std::size_t after = residentBytes() + points * volume::kPictureBytesPerPoint;
        if (after > budget)
          return makeError(fmt::format(
              "no detail: the view's {} would take the viewer to {:.2f} GB, past its memory "
              "budget of {:.2f} GB",
              c.describe(*file), double(after) / 1e9, double(budget) / 1e9));
        auto level = data::levelDataset(file, c.level);
        if (!level) return level.error();
        std::shared_ptr<const data::Dataset> drawn = level.value();
        if (c.window) {
          auto part = data::windowDataset(drawn, *c.window);
          if (!part) return part.error();
          drawn = part.value();
        }
        auto loaded = volume::loadVolume(
            drawn, r, volume::StepStream::Options{.budgetBytes = bytes, .prefetch = 0});
        if (!loaded) return loaded.error();
        return std::optional<Detail>{Detail{c, std::move(loaded.value()), file, r.variable, r.time}};
      });
}

std::vector<volume::BrickKey> ViewerSession::aheadOf(volume::BrickPool& pool,
                                                     const volume::ShownSteps& shown,
                                                     std::size_t stepCount) {
  std::size_t upcoming = std::size_t(shown.step) + shown.count();
  if (upcoming >= stepCount) {
    if (!loop_ || stepCount <= shown.count()) return {};
    upcoming %= stepCount;
  }
  const std::size_t wanted = pageChoice_.bricks.size() * shown.count();
  const std::size_t room = pool.slots() > wanted ? std::min(pool.slots() - wanted, pool.slots() / 4) : 0;
  std::vector<volume::BrickKey> keys = pageChoice_.bricks;  // coarse first, as far as there is room
  std::stable_sort(keys.begin(), keys.end(), [](const auto& a, const auto& b) { return a.level > b.level; });
  keys.resize(std::min(keys.size(), room));
  return pool.need(keys, std::uint32_t(upcoming));  // resident ones kept, the rest to read
}

bool ViewerSession::choosePagesFor(const geo::Camera& camera, const scene::FrameSettings& frame,
                                   double t, std::size_t slots, bool wait, bool& changed) {
  const PagesFor asked{camera, t, frame.exaggeration};
  const auto use = [&](Result<volume::PageChoice> choice, const PagesFor& chosenFor) {
    if (!choice) {
      message_ = choice.error().message;
      return false;
    }
    // A small move mostly wants the same bricks: the pages (and the skipping masks drawn from
    // them) are shown again only where the choice differs.
    if (choice->levelOf != pageChoice_.levelOf || choice->bricks != pageChoice_.bricks)
      changed = true;
    pageChoice_ = std::move(choice.value());
    pagesFor_ = chosenFor;
    return true;
  };
  const volume::PageLayout& layout = bricks_->layout();
  const volume::ViewNeed need{camera, frame.placement, frame.exaggeration, pixelError_, true};
  if (choosing_.valid() && (wait || choosing_.wait_for(std::chrono::seconds(0)) == std::future_status::ready)) {
    auto chosen = choosing_.get();
    if (!use(std::move(chosen), choosingFor_)) return false;
  }
  if (pagesFor_ == asked) return true;
  // The first choice, and a frame that waits, here; later ones on a worker while the frames
  // go on drawing the last (a 2000 × 2000 grid's choice is several ms of the frame's thread).
  if (!pagesFor_ || wait) return use(volume::choosePages(layout, bricks_->fine(), need, slots), asked);
  if (!choosing_.valid()) {
    choosingFor_ = asked;
    choosing_ = std::async(std::launch::async, [source = bricks_, need, slots] {
      return volume::choosePages(source->layout(), source->fine(), need, slots);
    });
  }
  return true;
}

bool ViewerSession::refineShownPages(const geo::Camera& camera, scene::Renderer& renderer,
                                     const scene::FrameSettings& frame, volume::BrickPool& p,
                                     const volume::ShownSteps& shown, std::size_t slots, bool wait,
                                     bool& changed, bool& refining) {
  const volume::PageLayout& layout = bricks_->layout();
  const volume::ViewNeed need{camera, frame.placement, frame.exaggeration, pixelError_, true};
  for (int pass = 0; pass <= volume::kMostLevelsFiner + layout.coarsest(); ++pass) {
    volume::Refinement r = volume::refinePages(
        layout, bricks_->fine(), need, pageChoice_,
        [&](const volume::BrickKey& k) { return p.detailOf({shown.step, k.level, k.bx, k.by}); },
        slots / shown.count());
    if (r.choice.levelOf == pageChoice_.levelOf) {
      detailSettled_ = true;
      return true;
    }
    pageChoice_ = std::move(r.choice);
    changed = true;
    if (!renderer.brickPoolFor(layout, format_, slots, slots)) return true;
    const std::vector<volume::BrickKey> wanted = p.need(pageChoice_, shown);
    refining = !wanted.empty();
    if (!wait) return true;  // the loader reads them; refined again as they arrive
    // A frame that waits (a scripted screenshot's) reads them now and refines on.
    if (auto s = volume::loadBricks(p, *bricks_, wanted); !s) {
      message_ = s.error().message;
      return false;
    }
    refining = false;
  }
  return true;
}

void ViewerSession::updatePages(const geo::Camera& camera, scene::Renderer& renderer,
                                scene::FrameSettings& frame, bool still, bool wait) {
  if (!bricks_ || !hasTf_ || !frame.layers.has(scene::Layer::Volume)) return;
  const volume::PageLayout& layout = bricks_->layout();
  const std::size_t stepCount = bricks_->fine().time().size();
  const double t = interpolate_ ? time_ : std::floor(time_);
  const volume::ShownSteps shown = volume::ShownSteps::at(t, stepCount);
  const std::size_t slots = volume::BrickPool::slotsOfBudget(layout, format_, budgetBytes_);
  bool changed = !renderer.paged() || pagesShownAt_ != t;  // (a new fraction is shown too)
  if (!choosePagesFor(camera, frame, t, slots / shown.count(), wait, changed)) return;
  // The pool: the first frame's holds the coarsest level only (a few bricks; the frame is
  // never empty), the next frames' the budget's slots, the first pool's bricks copied over (on
  // llvmpipe a texture is cleared when made: the 490 MB pool of a 2000 x 2000 storm was a
  // second before the first frame; grown once from a few bricks, the two are never both large).
  const std::size_t coarsest = volume::coarsestPages(layout).bricks.size() * shown.count();
  auto pool = renderer.brickPoolFor(layout, format_, renderer.paged() ? slots : coarsest, slots);
  if (!pool) {
    message_ = pool.error().message;
    return;
  }
  volume::BrickPool& p = *pool.value();
  p.beginFrame();
  const std::vector<volume::BrickKey> missing = p.need(pageChoice_, shown);
  // The coarsest level now (a few bricks; the frame is never empty), then coarse to fine.
  std::vector<volume::BrickKey> now, later;
  for (const volume::BrickKey& k : missing)
    (wait || k.level == layout.coarsest() ? now : later).push_back(k);
  std::stable_sort(later.begin(), later.end(), [](const auto& a, const auto& b) { return a.level > b.level; });
  if (!now.empty()) {
    if (auto s = volume::loadBricks(p, *bricks_, now); !s) {
      message_ = s.error().message;
      return;
    }
    changed = true;
  }
  // Playing: the step after those shown read ahead, coarse to fine, in the slots the view
  // leaves (so that a new step is not a frame of its coarsest level read then, nor a blur).
  const std::size_t shownLater = later.size();
  if (playing && !wait) {
    const std::vector<volume::BrickKey> ahead = aheadOf(p, shown, stepCount);
    later.insert(later.end(), ahead.begin(), ahead.end());
  }
  brickLoader_->ask(later);
  for (volume::Brick& b : brickLoader_->take(kBricksPerFrame)) {
    if (auto s = p.put(std::move(b)); !s) break;  // every slot needed: the rest next frame
    changed = true;
  }
  if (auto e = brickLoader_->takeError()) message_ = *e;
  // Finer where the resident bricks show the transfer function's detail (refinePages, their
  // detail under the function the last pages were shown with): the refined bricks are asked
  // for next frame, and refined again as they arrive.
  // Only while the view holds still: a moving frame is drawn at the march's reduced
  // resolution, where the detail would not show, and would pay for its bricks' faces.
  bool refining = false;
  if (changed) detailSettled_ = false;  // new pages or bricks: their detail not looked at yet
  if (refineByDetail_ && (still || wait) && renderer.paged() && !choosing_.valid() && !detailSettled_ &&
      !refineShownPages(camera, renderer, frame, p, shown, slots, wait, changed, refining))
    return;
  if (changed) renderer.showPages(pageChoice_, shown);
  pagesShownAt_ = t;
  // The frame is final when every brick of the steps shown is there (not those read ahead)
  // and no choice is still being made for this view.
  const auto missingNow = std::count_if(later.begin(), later.begin() + std::ptrdiff_t(shownLater),
                                        [&](const volume::BrickKey& k) { return !p.holds(k); });
  renderer.setPagesPending(std::size_t(missingNow) + (choosing_.valid() || refining ? 1 : 0));
}

void ViewerSession::afterRender(scene::Renderer& renderer, const geo::Camera& camera,
                                const scene::FrameSettings& still,
                                const scene::FrameSettings& drawn) {
  if (measureSamples_) {
    samplesPerPixel_ = renderer.volumeSampleStats().meanSamples;
    measureSamples_ = false;
  }
  if (!screenshotRequested_) return;
  screenshotRequested_ = false;
  const std::string name = uniqueFileName("atmoglobe", "png");
  // The picture without the panel, at the window's size or the one asked for (drawn again,
  // with every terrain tile, then the window's frame is drawn as it was).
  const int w = shotSize_[0] > 0 ? std::min(shotSize_[0], 16384) : camera.widthPx();
  const int h = shotSize_[1] > 0 ? std::min(shotSize_[1], 16384) : camera.heightPx();
  scene::FrameSettings full = still;  // at full quality whatever the window's frame was
  full.waitForTiles = true;
  const geo::Camera sized = camera.resized(w, h);
  const Status shot = renderer.render(sized, full);
  auto s = shot ? io::writePng(name, renderer.readOutput()) : Status(shot.error());
  message_ = s ? fmt::format("saved {} ({}x{})", name, w, h) : s.error().message;
  if (w != camera.widthPx() || h != camera.heightPx() || !(full == drawn))
    (void)renderer.render(camera, drawn);
}

FrameStats::Playback ViewerSession::playbackStats() const {
  FrameStats::Playback p;
  p.firstTime = firstTime_;
  p.lastTime = time_;
  p.waitedFrames = waits_;
  p.waitedAfterFirstSecond = waitsLate_;
  p.playingSeconds = playSeconds_;
  p.stepsPlayed = stepsPlayed_;
  if (stream_) {
    const auto stats = stream_->stats();
    p.hits = stats.hits;
    p.misses = stats.misses;
    p.reads = stats.reads;
    p.readSeconds = stats.readSeconds;
    p.readCpuSeconds = stats.readCpuSeconds;
  }
  return p;
}

ViewState ViewerSession::state(const geo::LookAt& lookAt, const scene::FrameSettings& frame) const {
  ViewState s;
  s.data = dataSpec_;
  s.grid = grid_;
  s.variable = variable_;
  s.time = interpolate_ ? time_ : std::floor(time_);
  s.camera = lookAt;
  s.exaggeration = frame.exaggeration;
  s.layers = frame.layers.toString();
  if (hasTf_) s.transferJson = tf_.toJson();
  s.method = volume::toString(frame.rayCast.method);
  s.step = frame.rayCast.stepVoxels;
  s.samples = frame.rayCast.samples;
  s.format = volume::toString(format_);
  s.polarGap = !closePoles_;
  s.iso = volume::isoListText(frame.rayCast.iso.surfaces);
  s.isoOnly = !frame.rayCast.iso.showVolume;
  if (frame.slice) {
    s.sliceHeight = frame.slice->heightMeters;
    s.slicePressure = frame.slice->pressureHpa;
    s.sliceAboveGround = frame.slice->groundMeters != nullptr;
    s.sliceTf = frame.slice->transfer.colormapName();
    s.sliceRange = fmt::format("{},{}", frame.slice->transfer.minValue(), frame.slice->transfer.maxValue());
    s.sliceOpacity = frame.slice->opacity;
  }
  if (field_ && frame.field) {
    s.field = field_->variable;
    s.fieldTf = field_->transfer.colormapName();
    s.fieldRange = fmt::format("{},{}", field_->transfer.minValue(), field_->transfer.maxValue());
    s.fieldOpacity = frame.field->opacity;
  }
  for (const globe::PlacedModel& m : models_)  // what is drawn: a hidden model is not kept
    if (m.visible && m.model) s.models.push_back(globe::formatModelOption(m.model->path, m.placement));
  if (tubes_ && !wind_.seedsText.empty()) {
    (wind_.drawnPathlines ? s.trajectories : s.streamlines) = wind_.seedsText;
    s.lineHours = wind_.drawnHours;
  }
  if (glyphs_) {
    s.barbs = fmt::format("{}", glyphs_->layout().heightMeters);
    s.barbStyle = glyphs_->layout().style == flow::GlyphStyle::Arrows ? "arrows" : "barbs";
    s.barbSpacing = glyphs_->layout().spacingPx;
  }
  if (frame.section && frame.section->points.size() >= 2) {
    s.section = volume::formatSectionPoints(frame.section->points);
    s.sectionTf = frame.section->transfer.colormapName();
    s.sectionRange = fmt::format("{},{}", frame.section->transfer.minValue(),
                                 frame.section->transfer.maxValue());
    s.sectionOpacity = frame.section->opacity;
  }
  return s;
}

}  // namespace atmo::app
