// atmoglobe view: the GLFW window with the ImGui panel. The engine never sees GLFW or ImGui: this
// file makes the context, feeds input to the camera and draws the UI over the engine's frame.
#include <GLFW/glfw3.h>
#include <backends/imgui_impl_glfw.h>
#include <backends/imgui_impl_opengl3.h>
#include <imgui.h>
#include <spdlog/spdlog.h>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <memory>
#include <string>

#include "atmoglobe/core/process_memory.hpp"
#include "atmoglobe/gl/shader.hpp"
#include "atmoglobe/io/image.hpp"
#include "atmoglobe/scene/moving.hpp"
#include "atmoglobe/scene/renderer.hpp"
#include "viewer/camera_controller.hpp"
#include "cli/report.hpp"
#include "viewer/view_command.hpp"
#include "cli/outputs.hpp"
#include "cli/stats.hpp"
#include "cli/view_state.hpp"
#include "atmoglobe/film/camera_path.hpp"
#include "viewer/session.hpp"

namespace atmo::app {

namespace {

std::string gGlfwError;

void onGlfwError(int code, const char* message) {
  gGlfwError = std::string(message) + " (GLFW error " + std::to_string(code) + ")";
}

// The window and GLFW itself, released in that order.
struct Window {
  GLFWwindow* handle = nullptr;
  Window() = default;
  Window(const Window&) = delete;
  Window& operator=(const Window&) = delete;
  ~Window() {
    if (handle != nullptr) glfwDestroyWindow(handle);
    glfwTerminate();
  }
};

// A 4.5 core window of the options' size; its context is current.
Status openWindow(const ViewOptions& options, int frames, Window& window) {
  const char* display = std::getenv("DISPLAY");
  const char* wayland = std::getenv("WAYLAND_DISPLAY");
  if ((display == nullptr || *display == '\0') && (wayland == nullptr || *wayland == '\0'))
    return makeError(
        "no display (DISPLAY and WAYLAND_DISPLAY are unset); use 'atmoglobe render --out "
        "FILE.png' to draw headless");
  glfwSetErrorCallback(onGlfwError);
  if (glfwInit() == GLFW_FALSE) return makeError("cannot open a window: " + gGlfwError);
  glfwWindowHint(GLFW_CONTEXT_VERSION_MAJOR, 4);
  glfwWindowHint(GLFW_CONTEXT_VERSION_MINOR, 5);
  glfwWindowHint(GLFW_OPENGL_PROFILE, GLFW_OPENGL_CORE_PROFILE);
  glfwWindowHint(GLFW_OPENGL_FORWARD_COMPAT, GLFW_TRUE);
  glfwWindowHint(GLFW_OPENGL_DEBUG_CONTEXT, options.glDebug ? GLFW_TRUE : GLFW_FALSE);
  window.handle =
      glfwCreateWindow(options.widthPx, options.heightPx, "atmoglobe", nullptr, nullptr);
  if (window.handle == nullptr)
    return makeError("cannot create an OpenGL 4.5 core window: " + gGlfwError);
  glfwMakeContextCurrent(window.handle);
  glfwSwapInterval(frames > 0 ? 0 : 1);
  return Ok{};
}

// Dear ImGui on the window, for the scope's lifetime.
struct ImGuiScope {
  explicit ImGuiScope(GLFWwindow* window) {
    IMGUI_CHECKVERSION();
    ImGui::CreateContext();
    ImGui::GetIO().IniFilename = nullptr;  // no imgui.ini left in the user's folder
    ImGui::StyleColorsDark();
    ImGui_ImplGlfw_InitForOpenGL(window, true);
    ImGui_ImplOpenGL3_Init("#version 450 core");
  }
  ImGuiScope(const ImGuiScope&) = delete;
  ImGuiScope& operator=(const ImGuiScope&) = delete;
  ~ImGuiScope() {
    ImGui_ImplOpenGL3_Shutdown();
    ImGui_ImplGlfw_Shutdown();
    ImGui::DestroyContext();
  }
};

// The frame loop: input to the camera, the session's time and panel, the engine's frame, the
// UI over it, and the scripted end (--frames, --screenshot).
class Viewer {
 public:
  Viewer(const ViewCommand& cmd, const ViewOptions& options, GLFWwindow* window,
         gl::Device& device, scene::Renderer& renderer)
      : cmd_(cmd), options_(options), window_(window), device_(device), renderer_(renderer),
        session_(options, cmd) {
    glfwGetFramebufferSize(window_, &fbW_, &fbH_);
    control_.home = initialLookAt(options, std::max(fbW_, 1), std::max(fbH_, 1));
    control_.lookAt = control_.home;
    frame_ = options.frame;
    if (auto s = applyVolume(options, renderer_, frame_); !s)
      spdlog::error("{}; the field is not drawn", s.error().message);
    // A texture for the first new step to be filled into, made now rather than in a frame
    // (making a full-grid RG32F one cost 0.9 s on llvmpipe in session 12, filling it 16 ms).
    renderer_.reserveVolumeSpare();
    stats_.gl = device_.info();
    camera_ = cameraAt(std::max(fbW_, 1), std::max(fbH_, 1));
    // Clicks come as events, not from polling: at a few frames per second a click's press and
    // release often fall between two frames. ImGui's handler, installed before, is chained.
    glfwSetWindowUserPointer(window_, this);
    previousMouseButton_ = glfwSetMouseButtonCallback(window_, onMouseButton);
    previousCursor_ = glfwSetCursorPosCallback(window_, onCursor);
    if (!cmd.pathFile.empty()) {
      (void)session_.path().load(cmd.pathFile);  // read once already in runView
      if (cmd.playPath) {
        session_.path().play();
        session_.keepPathLayerOff();  // flying the path, not looking at it
      }
    }
  }
  Viewer(const Viewer&) = delete;
  Viewer& operator=(const Viewer&) = delete;
  ~Viewer() {
    glfwSetMouseButtonCallback(window_, previousMouseButton_);
    glfwSetCursorPosCallback(window_, previousCursor_);
    glfwSetWindowUserPointer(window_, nullptr);
  }

  Status run() {
    using Clock = std::chrono::steady_clock;
    const auto ms = [](Clock::time_point a, Clock::time_point b) {
      return std::chrono::duration<double, std::milli>(b - a).count();
    };
    const auto start = Clock::now();
    Status status = Ok{};
    bool idle = false;  // the last frame was shown again, not drawn
    while (glfwWindowShouldClose(window_) == GLFW_FALSE) {
      const auto begin = Clock::now();
      // Nothing to draw: sleep until an event or a 60th of a second (time may be playing, a
      // step or tile arriving), rather than spin. Scripted runs count frames: they poll.
      if (idle && cmd_.frames == 0)
        glfwWaitEventsTimeout(1.0 / 60.0);
      else
        glfwPollEvents();
      glfwGetFramebufferSize(window_, &fbW_, &fbH_);
      if (fbW_ <= 0 || fbH_ <= 0) continue;  // minimised
      ImGui_ImplOpenGL3_NewFrame();
      ImGui_ImplGlfw_NewFrame();
      ImGui::NewFrame();
      prepareFrame(double(ImGui::GetIO().DeltaTime));
      FrameStats::FrameTime timing;
      timing.prepareMs = ms(begin, Clock::now());
      const auto drawStart = Clock::now();
      if (auto s = drawFrame(timing); !s) {
        status = asFailure(s.error());
        break;
      }
      timing.drawMs = ms(drawStart, Clock::now());
      ++frameCount_;
      if (auto s = afterFirstFrames(); !s) {
        status = asFailure(s.error());
        break;
      }
      if (frameCount_ % 25 == 1)
        stats_.memory.push_back({frameCount_, std::chrono::duration<double>(Clock::now() - start).count(),
                                 session_.time(), residentBytes(), renderer_.gpuBytes(),
                                 session_.streamBytes()});
      const bool last = cmd_.frames > 0 && frameCount_ >= cmd_.frames;
      if (last && !cmd_.screenshotPath.empty() && status) status = screenshot();
      const auto swapStart = Clock::now();
      glfwSwapBuffers(window_);
      const auto end = Clock::now();
      timing.swapMs = ms(swapStart, end);
      timing.wallMs = ms(begin, end);
      // Time to the first picture, and to the first final one, from the process's start.
      if (frameCount_ == 1) stats_.firstFrameSeconds = processSeconds();
      if (stats_.firstFinalSeconds == 0.0 && timing.kind == FrameStats::FrameKind::Converged && drawn_.final)
        stats_.firstFinalSeconds = processSeconds();
      stats_.frameTimes.push_back(timing);
      idle = timing.kind == FrameStats::FrameKind::Reused;
      if (timing.kind == FrameStats::FrameKind::Moving) adaptReduction(timing.wallMs);
      if (last) break;
    }
    return finish(std::move(status), start);
  }

 private:
  geo::Camera cameraAt(int width, int height) const {
    return geo::Camera::fromLookAt(control_.lookAt, width, height, geo::radians(kFovYDegrees),
                                   frame_.exaggeration);
  }

  // Input ImGui wants never moves the camera. ImGui 1.86 has no named keys; GLFW's key state is
  // the source.
  void handleInput(double dt) {
    const ImGuiIO& io = ImGui::GetIO();
    double mx = 0.0, my = 0.0;
    glfwGetCursorPos(window_, &mx, &my);
    // A click (pressed and released within a few pixels) picks a section's point when the
    // panel's Section asks for them; a drag still pans.
    int winW = 0, winH = 0;  // window pixels; the camera's are the framebuffer's
    glfwGetWindowSize(window_, &winW, &winH);
    for (const auto& [cx, cy] : clicks_)
      if (!io.WantCaptureMouse && session_.picking())
        session_.pick(camera_, cx * fbW_ / std::max(winW, 1), cy * fbH_ / std::max(winH, 1));
    clicks_.clear();
    if (!io.WantCaptureMouse)
      control_.mouse(glfwGetMouseButton(window_, GLFW_MOUSE_BUTTON_LEFT) == GLFW_PRESS,
                     glfwGetMouseButton(window_, GLFW_MOUSE_BUTTON_RIGHT) == GLFW_PRESS, mx, my,
                     double(io.MouseWheel), camera_);
    else
      control_.releaseMouse();
    control_.coast(dt, fbH_);
    const auto key = [this](int k) { return glfwGetKey(window_, k) == GLFW_PRESS; };
    const bool resetDown = key(GLFW_KEY_R), frameDown = key(GLFW_KEY_F), flyDown = key(GLFW_KEY_G),
               panelDown = key(GLFW_KEY_H);
    if (!io.WantCaptureKeyboard) {
      control_.keys(key(GLFW_KEY_UP) || key(GLFW_KEY_W), key(GLFW_KEY_DOWN) || key(GLFW_KEY_S),
                    key(GLFW_KEY_LEFT) || key(GLFW_KEY_A), key(GLFW_KEY_RIGHT) || key(GLFW_KEY_D),
                    key(GLFW_KEY_E), key(GLFW_KEY_Q), key(GLFW_KEY_EQUAL) || key(GLFW_KEY_KP_ADD),
                    key(GLFW_KEY_MINUS) || key(GLFW_KEY_KP_SUBTRACT), dt, camera_,
                    frame_.exaggeration);
      if (resetDown && !resetWasDown_) {
        control_.fly = false;
        control_.lookAt = control_.home;
      }
      if (frameDown && !frameWasDown_) {
        control_.fly = false;
        control_.lookAt = session_.framing(volume::geographicExtent(frame_.placement), fbW_, fbH_);
      }
      if (panelDown && !panelWasDown_) session_.togglePanel();
      if (flyDown && !flyWasDown_) control_.setFly(!control_.fly, camera_, frame_.exaggeration);
      if (key(GLFW_KEY_SPACE) && !session_.spaceWasDown) session_.playing = !session_.playing;
    }
    session_.spaceWasDown = key(GLFW_KEY_SPACE);
    resetWasDown_ = resetDown;
    frameWasDown_ = frameDown;
    panelWasDown_ = panelDown;
    flyWasDown_ = flyDown;
  }

  // Before the engine draws: input, a playing path (it drives the camera, the data time and
  // k), playback, the still view's detail (a scripted screenshot waits for it), the panel.
  void prepareFrame(double seconds) {
    handleInput(std::clamp(seconds, 1e-4, 0.25));
    pathMoving_ = false;
    if (auto pose = session_.path().pose(seconds, cmd_.frames > 0, session_.time(),
                                         frame_.exaggeration)) {
      frame_.exaggeration = pose->exaggeration;
      session_.setTime(pose->dataTime);
      camera_ = pose->camera(std::max(fbW_, 1), std::max(fbH_, 1));
      session_.placeTrackedModels(renderer_);
      pathMoving_ = true;
    } else {
      keepAboveTerrain();
    }
    session_.advance(seconds, renderer_, frame_);
    session_.updateGlyphs(camera_, renderer_, frame_.exaggeration);
    if (session_.paged())
      session_.updatePages(camera_, renderer_, frame_,
                           !control_.moving() && !pathMoving_ && !session_.playing,
                           cmd_.frames > 0 && frameCount_ + 1 >= cmd_.frames);
    else
      session_.refine(camera_, renderer_, frame_,
                      !control_.moving() && !pathMoving_ && !session_.playing,
                      cmd_.frames > 0 && frameCount_ + 1 >= cmd_.frames);
    session_.drawPanel(renderer_, frame_, control_, camera_, stats_.gl);
  }

  // What the first frames drawn tell: the panel's width (an auto-sized window settles over its
  // first frames), so the data is framed in the part of the window it leaves and R comes back
  // there; and, after the first, what a frame needs, so the memory budget is shared out.
  Status afterFirstFrames() {
    if (frameCount_ <= kPanelSettleFrames && !options_.lookAt &&
        control_.lookAt == control_.home && !control_.moving()) {
      control_.home = session_.framing(options_.dataExtent, fbW_, fbH_);
      control_.lookAt = control_.home;
    }
    if (frameCount_ != 1) return Ok{};
    return session_.planMemory(renderer_, gl::softwareRenderer(device_.info()),
                               device_.limits().freeVideoMemoryBytes);
  }

  // Never below the terrain: the range (orbit) or the eye (fly) rises until it clears the
  // drawn surface.
  void keepAboveTerrain() {
    camera_ = cameraAt(fbW_, fbH_);
    const bool drawn = frame_.layers.has(scene::Layer::Terrain);
    const globe::TerrainModel* terrain = drawn ? options_.globe.terrain.get() : nullptr;
    const double k = frame_.exaggeration;
    for (int i = 0; i < 60; ++i) {
      const geo::Cartographic c = geo::toCartographic(camera_.positionMeters());
      const double ground = globe::lowestEyeHeight(terrain, c.longitudeRadians, c.latitudeRadians, k);
      if (c.heightMeters > ground) break;
      if (control_.fly)
        control_.lookAt.targetHeightMeters += (ground - c.heightMeters + 1.0) / k;
      else
        control_.lookAt.rangeMeters *= 1.05;
      camera_ = cameraAt(fbW_, fbH_);
    }
  }

  // The engine's frame into the window, the panel over it. While the camera moves (or a path
  // or the data time plays) the frame is drawn at moving quality (scene/moving.hpp): the volume
  // at reduced resolution against the full-resolution globe. When everything has held still
  // for kSettleSeconds the converged frame follows, once; after it, until something changes,
  // the last frame is shown again without drawing it (the panel is still drawn each frame).
  Status drawFrame(FrameStats::FrameTime& timing) {
    using Clock = std::chrono::steady_clock;
    const bool scriptedLast = cmd_.frames > 0 && frameCount_ + 1 >= cmd_.frames;
    // The window never waits for tiles (ancestors stand in), except for a scripted
    // screenshot, which must show the finished picture.
    frame_.waitForTiles = scriptedLast;
    ImGui::Render();
    const auto now = Clock::now();
    const bool changed = !drawn_.valid || !(camera_ == drawn_.camera) || !(frame_ == drawn_.frame) ||
                         renderer_.generation() != drawn_.generation;
    // A change made in the panel (a transfer function point dragged, k, a layer) is answered
    // at once at moving quality too, and refined when it settles.
    const bool moving = control_.moving() || pathMoving_ || session_.playing ||
                        (changed && drawn_.valid);
    if (moving) lastMotion_ = now;
    const bool settling = std::chrono::duration<double>(now - lastMotion_).count() < kSettleSeconds;
    // Not final (tiles still building, segments still integrating): drawn again, fast, until
    // it is; then the converged frame.
    const bool fast = session_.fastWhileMoving && !scriptedLast &&
                      (moving || settling || (drawn_.valid && !drawn_.final));
    control_.endFrame();
    const bool redraw = changed || !drawn_.final || (drawn_.fast && !fast) || scriptedLast;
    if (redraw) {
      const scene::FrameSettings drawnFrame =
          fast ? scene::whileMoving(frame_, {movingReduction_}) : frame_;
      if (auto s = renderer_.render(camera_, drawnFrame); !s) return s;
      drawn_ = {true, camera_, frame_, drawnFrame, renderer_.generation(), fast,
                renderer_.lastFrameFinal()};
      timing.kind = fast ? FrameStats::FrameKind::Moving : FrameStats::FrameKind::Converged;
      timing.passes = renderer_.passTimes(false);
      timing.reduction = fast ? movingReduction_ : 1;
    } else {
      timing.kind = FrameStats::FrameKind::Reused;
    }
    session_.afterRender(renderer_, camera_, frame_, drawn_.rendered);
    renderer_.presentToDefault(fbW_, fbH_);
    gl::bindDefaultFramebuffer(fbW_, fbH_);
    ImGui_ImplOpenGL3_RenderDrawData(ImGui::GetDrawData());
    device_.state().invalidate();  // ImGui's backend changed GL state behind the cache
    return Ok{};
  }

  // The frame budget while moving: the reduction rises when moving frames take longer than
  // kMovingBudgetMs and falls when they take under half of it, judged on the mean of the last
  // few moving frames so one slow frame (a step upload, a tile) does not swing it.
  void adaptReduction(double wallMs) {
    movingMs_.push_back(wallMs);
    if (movingMs_.size() < 4) return;
    double mean = 0.0;
    for (double m : movingMs_) mean += m;
    mean /= double(movingMs_.size());
    movingMs_.clear();
    if (mean > kMovingBudgetMs && movingReduction_ < scene::kMaxMovingReduction) ++movingReduction_;
    else if (mean < 0.5 * kMovingBudgetMs && movingReduction_ > scene::kMinMovingReduction) --movingReduction_;
  }

  Status screenshot() {
    const io::Image shot = gl::readDefaultFramebuffer(fbW_, fbH_);
    if (auto s = io::writePng(cmd_.screenshotPath, shot); !s) return asFailure(s.error());
    written_.add(cmd_.screenshotPath);
    std::printf("%s\n", cmd_.screenshotPath.c_str());
    return Ok{};
  }

  // The view state and the stats, when asked for and nothing failed; a failure takes back what
  // this run wrote.
  Status finish(Status status, std::chrono::steady_clock::time_point start) {
    if (status && !cmd_.saveStatePath.empty()) {
      if (auto s = saveState(cmd_.saveStatePath, session_.state(control_.lookAt, frame_)); !s) {
        status = asFailure(s.error());
      } else if (cmd_.saveStatePath != cmd_.view.statePath) {
        written_.add(cmd_.saveStatePath);  // (a state saved back over its own file is kept)
      }
    }
    stats_.widthPx = fbW_;
    stats_.heightPx = fbH_;
    stats_.frames = frameCount_;
    stats_.playback = session_.playbackStats();
    stats_.passes = renderer_.passTimes(true);
    stats_.peakResidentBytes = peakResidentBytes();
    stats_.memoryBudgetBytes = viewerBudgetBytes(cmd_);
    stats_.memoryPlan = session_.memoryPlan();
    stats_.level = session_.level();
    stats_.detail = session_.detailShown();
    stats_.totalMs =
        std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start)
            .count() /
        std::max(frameCount_, 1);
    if (status && !options_.statsPath.empty()) {
      if (auto s = writeStats(options_.statsPath, stats_); !s) status = asFailure(s.error());
    }
    if (!status) written_.remove();
    return status;
  }

  const ViewCommand& cmd_;
  const ViewOptions& options_;
  GLFWwindow* window_;
  gl::Device& device_;
  scene::Renderer& renderer_;
  CameraController control_;
  scene::FrameSettings frame_;
  ViewerSession session_;
  FrameStats stats_;
  geo::Camera camera_;
  WrittenFiles written_;
  int fbW_ = 0, fbH_ = 0, frameCount_ = 0;
  bool panelWasDown_ = false;
  // Frames over which the initial framing follows the panel's width as ImGui sizes it.
  static constexpr int kPanelSettleFrames = 3;
  bool resetWasDown_ = false, frameWasDown_ = false, flyWasDown_ = false;
  // What the frame last drawn was drawn from, and whether a later one would show more.
  struct Drawn {
    bool valid = false;
    geo::Camera camera;
    scene::FrameSettings frame;     // the settings asked for
    scene::FrameSettings rendered;  // what was drawn (at moving quality: whileMoving's)
    std::uint64_t generation = 0;
    bool fast = false;
    bool final = false;
  };
  Drawn drawn_;
  static constexpr double kSettleSeconds = 0.25;  // still this long: the converged frame
  static constexpr double kMovingBudgetMs = 1000.0 / 15.0;
  int movingReduction_ = scene::MovingQuality{}.reduction;
  std::vector<double> movingMs_;
  std::chrono::steady_clock::time_point lastMotion_{};
  bool pathMoving_ = false;
  GLFWmousebuttonfun previousMouseButton_ = nullptr;  // ImGui's
  GLFWcursorposfun previousCursor_ = nullptr;         // ImGui's
  double cursorX_ = 0.0, cursorY_ = 0.0;  // the cursor as the events had it, in order
  double pressX_ = 0.0, pressY_ = 0.0;  // where the left button went down, window pixels
  std::vector<std::pair<double, double>> clicks_;  // since the last frame, window pixels

  static void onMouseButton(GLFWwindow* window, int button, int action, int mods) {
    auto* self = static_cast<Viewer*>(glfwGetWindowUserPointer(window));
    if (self == nullptr) return;
    if (self->previousMouseButton_ != nullptr) self->previousMouseButton_(window, button, action, mods);
    if (button != GLFW_MOUSE_BUTTON_LEFT) return;
    // Where the events put the cursor (glfwGetCursorPos would give where the last of this
    // frame's events left it).
    const double x = self->cursorX_, y = self->cursorY_;
    if (action == GLFW_PRESS) {
      self->pressX_ = x, self->pressY_ = y;
    } else if (action == GLFW_RELEASE && std::hypot(x - self->pressX_, y - self->pressY_) < 4.0) {
      self->clicks_.emplace_back(x, y);
    }
  }
  static void onCursor(GLFWwindow* window, double x, double y) {
    auto* self = static_cast<Viewer*>(glfwGetWindowUserPointer(window));
    if (self == nullptr) return;
    if (self->previousCursor_ != nullptr) self->previousCursor_(window, x, y);
    self->cursorX_ = x, self->cursorY_ = y;
  }
};

}  // namespace

Status runView(const ViewCommand& cmd) {
  auto options = validate(cmd.view);
  if (!options) return asUsage(options.error());
  // The view's own state file may be saved back over itself: it is read whole before the
  // window opens. Every other input is protected.
  std::vector<std::string> inputs = inputFiles(cmd.view);
  if (cmd.saveStatePath == cmd.view.statePath) std::erase(inputs, cmd.view.statePath);
  if (auto s = checkOutputs({{"--screenshot", cmd.screenshotPath, ".png"},
                             {"--save-state", cmd.saveStatePath, ".json"},
                             {"--stats", options->statsPath, ".json"}},
                            inputs);
      !s) {
    return asUsage(s.error());
  }
  if (cmd.playPath && cmd.pathFile.empty()) {
    return makeUsageError("--play-path: expected --path FILE too");
  }
  if (!cmd.pathFile.empty()) {  // and its models' files: a bad one is refused before a window opens
    auto p = film::loadCameraPath(cmd.pathFile);
    if (!p) return p.error();
    if (auto m = loadTrackModels(p.value(), cmd.pathFile); !m) return m.error();
  }
  // The viewer plays: it reads ahead of the shown step, once the first frame has measured what
  // the memory budget leaves for steps (ViewerSession::planMemory); until then, the next one.
  options->stream = {.budgetBytes = viewerBudgetBytes(cmd), .prefetch = 1};
  // A whole level the viewer's plan holds (steps ahead, four textures), whatever the camera
  // does next: the level is chosen once, at open (a still view then reads its detail:
  // ViewerSession::refine).
  options->levelBudgetBytes = viewerBudgetBytes(cmd);
  options->levelBytesPerPoint = volume::kViewerBytesPerPoint;
  options->levelByView = false;
  GlobeOptionsText globeText = cmd.view.globe;
  globeText.everyOverlay = true;  // the panel's Layers turns any of them on
  if (auto s = openData(globeText, *options); !s) return s.error();
  Window window;
  if (auto s = openWindow(*options, cmd.frames, window); !s) return asFailure(s.error());
  auto device = gl::Device::create(reinterpret_cast<gl::ProcLoader>(glfwGetProcAddress),
                                   "GLFW window", options->glDebug);
  if (!device) return asFailure(device.error());
  if (auto s = checkVolumeFits(*options, (*device)->limits()); !s) return s.error();
  if (auto s = checkFrameFits(options->widthPx, options->heightPx, (*device)->limits(), "--size");
      !s) {
    return asUsage(s.error());
  }
  auto renderer =
      scene::Renderer::create(**device, gl::ShaderLibrary(gl::ShaderLibrary::defaultRoot()));
  if (!renderer) return asFailure(renderer.error());
  const ImGuiScope imgui(window.handle);
  return Viewer(cmd, *options, window.handle, **device, *renderer.value()).run();
}

}  // namespace atmo::app
