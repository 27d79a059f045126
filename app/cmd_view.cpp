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
#include <string>

#include "atmoglobe/gl/shader.hpp"
#include "atmoglobe/io/image.hpp"
#include "atmoglobe/scene/renderer.hpp"
#include "commands.hpp"
#include "stats.hpp"
#include "view_state.hpp"
#include "viewer_session.hpp"

namespace atmo::app {

namespace {

std::string gGlfwError;

void onGlfwError(int code, const char* message) {
  gGlfwError = std::string(message) + " (GLFW error " + std::to_string(code) + ")";
}

// Orbit camera driven by mouse and keys: left drag pans the target, right drag turns heading and
// pitch, the wheel zooms (toward the target for now).
struct OrbitController {
  geo::LookAt home;
  geo::LookAt lookAt;
  bool dragging[2] = {false, false};
  double lastX = 0.0, lastY = 0.0;

  void pan(double dxPx, double dyPx, int heightPx) {
    const double metresPerPx =
        lookAt.rangeMeters * 2.0 * std::tan(0.5 * geo::radians(kFovYDegrees)) / heightPx;
    const double h = lookAt.headingRadians;
    // Screen right and up as east/north components on the ground.
    const double east = -dxPx * std::cos(h) + dyPx * std::sin(h);
    const double north = dxPx * std::sin(h) + dyPx * std::cos(h);
    const double cosLat = std::max(std::cos(lookAt.latitudeRadians), 1e-3);
    lookAt.longitudeRadians = geo::wrapLongitude(
        lookAt.longitudeRadians + east * metresPerPx / (geo::kEarthRadiusMeters * cosLat));
    lookAt.latitudeRadians =
        std::clamp(lookAt.latitudeRadians + north * metresPerPx / geo::kEarthRadiusMeters,
                   geo::radians(-89.9), geo::radians(89.9));
  }
  void turn(double dxPx, double dyPx) {
    lookAt.headingRadians = geo::wrapLongitude(lookAt.headingRadians + dxPx * 0.005);
    lookAt.pitchRadians = std::clamp(lookAt.pitchRadians - dyPx * 0.005, -0.5 * geo::kPi, 0.0);
  }
  void zoom(double steps) {
    lookAt.rangeMeters =
        std::clamp(lookAt.rangeMeters * std::pow(0.85, steps), 10.0, geo::kMaxRangeMeters);
  }
};

}  // namespace

int runView(const ViewCommand& cmd) {
  auto options = validate(cmd.view);
  if (!options) {
    printError("view", options.error().message);
    return kExitUsage;
  }
  if (!cmd.screenshotPath.empty()) {
    if (auto s = checkOutputPath("--screenshot", cmd.screenshotPath); !s) {
      printError("view", s.error().message);
      return kExitUsage;
    }
  }
  if (auto s = openData(cmd.view, *options); !s) {
    printError("view", s.error().message);
    return kExitFailure;
  }
  const char* display = std::getenv("DISPLAY");
  const char* wayland = std::getenv("WAYLAND_DISPLAY");
  if ((display == nullptr || *display == '\0') && (wayland == nullptr || *wayland == '\0')) {
    printError("view",
               "no display (DISPLAY and WAYLAND_DISPLAY are unset); use 'atmoglobe "
               "render --out FILE.png' to draw headless");
    return kExitFailure;
  }

  glfwSetErrorCallback(onGlfwError);
  if (glfwInit() == GLFW_FALSE) {
    printError("view", "cannot open a window: " + gGlfwError);
    return kExitFailure;
  }
  glfwWindowHint(GLFW_CONTEXT_VERSION_MAJOR, 4);
  glfwWindowHint(GLFW_CONTEXT_VERSION_MINOR, 5);
  glfwWindowHint(GLFW_OPENGL_PROFILE, GLFW_OPENGL_CORE_PROFILE);
  glfwWindowHint(GLFW_OPENGL_FORWARD_COMPAT, GLFW_TRUE);
  glfwWindowHint(GLFW_OPENGL_DEBUG_CONTEXT, options->glDebug ? GLFW_TRUE : GLFW_FALSE);
  GLFWwindow* window =
      glfwCreateWindow(options->widthPx, options->heightPx, "atmoglobe", nullptr, nullptr);
  if (window == nullptr) {
    printError("view", "cannot create an OpenGL 4.5 core window: " + gGlfwError);
    glfwTerminate();
    return kExitFailure;
  }
  glfwMakeContextCurrent(window);
  glfwSwapInterval(cmd.frames > 0 ? 0 : 1);

  int exitCode = kExitOk;
  {
    auto device = gl::Device::create(reinterpret_cast<gl::ProcLoader>(glfwGetProcAddress),
                                     "GLFW window", options->glDebug);
    if (!device) {
      printError("view", device.error().message);
      glfwDestroyWindow(window);
      glfwTerminate();
      return kExitFailure;
    }
    auto renderer =
        scene::Renderer::create(**device, gl::ShaderLibrary(gl::ShaderLibrary::defaultRoot()));
    if (!renderer) {
      printError("view", renderer.error().message);
      device.value().reset();
      glfwDestroyWindow(window);
      glfwTerminate();
      return kExitFailure;
    }

    IMGUI_CHECKVERSION();
    ImGui::CreateContext();
    ImGui::GetIO().IniFilename = nullptr;  // no imgui.ini left in the user's folder
    ImGui::StyleColorsDark();
    ImGui_ImplGlfw_InitForOpenGL(window, true);
    ImGui_ImplOpenGL3_Init("#version 450 core");

    int fbW = 0, fbH = 0;
    glfwGetFramebufferSize(window, &fbW, &fbH);
    OrbitController orbit;
    orbit.home = initialLookAt(*options, std::max(fbW, 1), std::max(fbH, 1));
    orbit.lookAt = orbit.home;
    scene::FrameSettings frame = options->frame;
    applyVolume(*options, *renderer.value(), frame);
    ViewerSession session(*options, cmd);

    FrameStats stats;
    stats.gl = (*device)->info();
    int frameCount = 0;
    bool resetWasDown = false, frameWasDown = false;
    const auto start = std::chrono::steady_clock::now();
    while (glfwWindowShouldClose(window) == GLFW_FALSE) {
      glfwPollEvents();
      glfwGetFramebufferSize(window, &fbW, &fbH);
      if (fbW <= 0 || fbH <= 0) continue;  // minimised

      ImGui_ImplOpenGL3_NewFrame();
      ImGui_ImplGlfw_NewFrame();
      ImGui::NewFrame();
      const ImGuiIO& io = ImGui::GetIO();

      // Input ImGui wants never moves the camera.
      double mx = 0.0, my = 0.0;
      glfwGetCursorPos(window, &mx, &my);
      if (!io.WantCaptureMouse) {
        for (int b = 0; b < 2; ++b) {
          const bool down = glfwGetMouseButton(window, b) == GLFW_PRESS;
          if (down && orbit.dragging[b]) {
            if (b == 0)
              orbit.pan(mx - orbit.lastX, my - orbit.lastY, fbH);
            else
              orbit.turn(mx - orbit.lastX, my - orbit.lastY);
          }
          orbit.dragging[b] = down;
        }
        if (io.MouseWheel != 0.0f) orbit.zoom(double(io.MouseWheel));
      } else {
        orbit.dragging[0] = orbit.dragging[1] = false;
      }
      orbit.lastX = mx;
      orbit.lastY = my;
      // ImGui 1.86 has no named keys; GLFW's key state is the source.
      const auto key = [window](int k) { return glfwGetKey(window, k) == GLFW_PRESS; };
      const bool resetDown = key(GLFW_KEY_R), frameDown = key(GLFW_KEY_F);
      if (!io.WantCaptureKeyboard) {
        const double step = 8.0;
        if (key(GLFW_KEY_LEFT)) orbit.pan(step, 0.0, fbH);
        if (key(GLFW_KEY_RIGHT)) orbit.pan(-step, 0.0, fbH);
        if (key(GLFW_KEY_UP)) orbit.pan(0.0, step, fbH);
        if (key(GLFW_KEY_DOWN)) orbit.pan(0.0, -step, fbH);
        if (key(GLFW_KEY_EQUAL) || key(GLFW_KEY_KP_ADD)) orbit.zoom(0.1);
        if (key(GLFW_KEY_MINUS) || key(GLFW_KEY_KP_SUBTRACT)) orbit.zoom(-0.1);
        if (resetDown && !resetWasDown) orbit.lookAt = orbit.home;
        if (frameDown && !frameWasDown)
          orbit.lookAt = geo::frameExtent(frame.placement.extent, geo::radians(kFovYDegrees),
                                          double(fbW) / double(fbH), 0.6);
        if (key(GLFW_KEY_SPACE) && !session.spaceWasDown) session.playing = !session.playing;
      }
      session.spaceWasDown = key(GLFW_KEY_SPACE);
      resetWasDown = resetDown;
      frameWasDown = frameDown;

      // Never below the terrain: the range grows until the camera clears the drawn surface.
      geo::Camera camera = geo::Camera::fromLookAt(orbit.lookAt, fbW, fbH,
                                                   geo::radians(kFovYDegrees), frame.exaggeration);
      if (options->globe.terrain && frame.layers.has(scene::Layer::Terrain)) {
        for (int i = 0; i < 60; ++i) {
          const geo::Cartographic c = geo::toCartographic(camera.positionMeters());
          const double ground =
              options->globe.terrain->elevation(c.longitudeRadians, c.latitudeRadians) *
                  frame.exaggeration + 20.0;
          if (c.heightMeters > ground) break;
          orbit.lookAt.rangeMeters *= 1.05;
          camera = geo::Camera::fromLookAt(orbit.lookAt, fbW, fbH, geo::radians(kFovYDegrees),
                                           frame.exaggeration);
        }
      }

      session.advance(double(io.DeltaTime), *renderer.value(), frame);
      session.drawPanel(*renderer.value(), frame, orbit.lookAt, orbit.home, camera, stats.gl);

      // The window never waits for tiles (ancestors stand in), except for a scripted
      // screenshot, which must show the finished picture.
      frame.waitForTiles = cmd.frames > 0 && frameCount + 1 >= cmd.frames;
      ImGui::Render();
      if (auto s = renderer.value()->render(camera, frame); !s) {
        printError("view", s.error().message);
        exitCode = kExitFailure;
        break;
      }
      session.afterRender(*renderer.value());
      renderer.value()->presentToDefault();
      gl::bindDefaultFramebuffer(fbW, fbH);
      ImGui_ImplOpenGL3_RenderDrawData(ImGui::GetDrawData());
      (*device)->state().invalidate();  // ImGui's backend changed GL state behind the cache

      ++frameCount;
      const bool last = cmd.frames > 0 && frameCount >= cmd.frames;
      if (last && !cmd.screenshotPath.empty()) {
        const io::Image shot = gl::readDefaultFramebuffer(fbW, fbH);
        if (auto s = io::writePng(cmd.screenshotPath, shot); !s) {
          printError("view", s.error().message);
          exitCode = kExitFailure;
        } else {
          std::printf("%s\n", cmd.screenshotPath.c_str());
        }
      }
      glfwSwapBuffers(window);
      if (last) break;
    }
    if (exitCode == kExitOk && !cmd.saveStatePath.empty()) {
      if (auto s = saveState(cmd.saveStatePath, session.state(orbit.lookAt, frame)); !s) {
        printError("view", s.error().message);
        exitCode = kExitFailure;
      }
    }
    stats.widthPx = fbW;
    stats.heightPx = fbH;
    stats.frames = frameCount;
    stats.passes = renderer.value()->passTimes(true);
    stats.totalMs =
        std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start)
            .count() /
        std::max(frameCount, 1);
    if (exitCode == kExitOk && !options->statsPath.empty()) {
      if (auto s = writeStats(options->statsPath, stats); !s) {
        printError("view", s.error().message);
        exitCode = kExitFailure;
      }
    }

    ImGui_ImplOpenGL3_Shutdown();
    ImGui_ImplGlfw_Shutdown();
    ImGui::DestroyContext();
    renderer.value().reset();
    device.value().reset();
  }
  glfwDestroyWindow(window);
  glfwTerminate();
  return exitCode;
}

}  // namespace atmo::app
