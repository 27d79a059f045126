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
#include "camera_controller.hpp"
#include "viewer_session.hpp"

namespace atmo::app {

namespace {

std::string gGlfwError;

void onGlfwError(int code, const char* message) {
  gGlfwError = std::string(message) + " (GLFW error " + std::to_string(code) + ")";
}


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
  if (auto s = openData(cmd.view.globe, *options); !s) {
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
    CameraController control;
    control.home = initialLookAt(*options, std::max(fbW, 1), std::max(fbH, 1));
    control.lookAt = control.home;
    scene::FrameSettings frame = options->frame;
    applyVolume(*options, *renderer.value(), frame);
    ViewerSession session(*options, cmd);

    FrameStats stats;
    stats.gl = (*device)->info();
    int frameCount = 0;
    bool resetWasDown = false, frameWasDown = false, flyWasDown = false;
    const auto start = std::chrono::steady_clock::now();
    geo::Camera camera = geo::Camera::fromLookAt(control.lookAt, std::max(fbW, 1),
                                                 std::max(fbH, 1), geo::radians(kFovYDegrees),
                                                 frame.exaggeration);
    while (glfwWindowShouldClose(window) == GLFW_FALSE) {
      glfwPollEvents();
      glfwGetFramebufferSize(window, &fbW, &fbH);
      if (fbW <= 0 || fbH <= 0) continue;  // minimised

      ImGui_ImplOpenGL3_NewFrame();
      ImGui_ImplGlfw_NewFrame();
      ImGui::NewFrame();
      const ImGuiIO& io = ImGui::GetIO();
      const double dt = std::clamp(double(io.DeltaTime), 1e-4, 0.25);

      // Input ImGui wants never moves the camera.
      double mx = 0.0, my = 0.0;
      glfwGetCursorPos(window, &mx, &my);
      if (!io.WantCaptureMouse)
        control.mouse(glfwGetMouseButton(window, GLFW_MOUSE_BUTTON_LEFT) == GLFW_PRESS,
                      glfwGetMouseButton(window, GLFW_MOUSE_BUTTON_RIGHT) == GLFW_PRESS, mx, my,
                      double(io.MouseWheel), camera);
      else
        control.releaseMouse();
      control.coast(dt, fbH);
      // ImGui 1.86 has no named keys; GLFW's key state is the source.
      const auto key = [window](int k) { return glfwGetKey(window, k) == GLFW_PRESS; };
      const bool resetDown = key(GLFW_KEY_R), frameDown = key(GLFW_KEY_F), flyDown = key(GLFW_KEY_G);
      if (!io.WantCaptureKeyboard) {
        control.keys(key(GLFW_KEY_UP) || key(GLFW_KEY_W), key(GLFW_KEY_DOWN) || key(GLFW_KEY_S),
                     key(GLFW_KEY_LEFT) || key(GLFW_KEY_A), key(GLFW_KEY_RIGHT) || key(GLFW_KEY_D),
                     key(GLFW_KEY_E), key(GLFW_KEY_Q),
                     key(GLFW_KEY_EQUAL) || key(GLFW_KEY_KP_ADD),
                     key(GLFW_KEY_MINUS) || key(GLFW_KEY_KP_SUBTRACT), dt, camera,
                     frame.exaggeration);
        if (resetDown && !resetWasDown) {
          control.fly = false;
          control.lookAt = control.home;
        }
        if (frameDown && !frameWasDown) {
          control.fly = false;
          control.lookAt = geo::frameExtent(frame.placement.extent, geo::radians(kFovYDegrees),
                                            double(fbW) / double(fbH), 0.6);
        }
        if (flyDown && !flyWasDown) control.setFly(!control.fly, camera, frame.exaggeration);
        if (key(GLFW_KEY_SPACE) && !session.spaceWasDown) session.playing = !session.playing;
      }
      session.spaceWasDown = key(GLFW_KEY_SPACE);
      resetWasDown = resetDown;
      frameWasDown = frameDown;
      flyWasDown = flyDown;

      // Never below the terrain: the range (orbit) or the eye (fly) rises until it clears the
      // drawn surface.
      camera = geo::Camera::fromLookAt(control.lookAt, fbW, fbH, geo::radians(kFovYDegrees),
                                       frame.exaggeration);
      const auto* terrain = options->globe.terrain.get();
      for (int i = 0; i < 60; ++i) {
        const geo::Cartographic c = geo::toCartographic(camera.positionMeters());
        const double ground =
            (terrain && frame.layers.has(scene::Layer::Terrain)
                 ? std::max(terrain->elevation(c.longitudeRadians, c.latitudeRadians), 0.0) *
                       frame.exaggeration
                 : 0.0) +
            20.0;
        if (c.heightMeters > ground) break;
        if (control.fly)
          control.lookAt.targetHeightMeters += (ground - c.heightMeters + 1.0) / frame.exaggeration;
        else
          control.lookAt.rangeMeters *= 1.05;
        camera = geo::Camera::fromLookAt(control.lookAt, fbW, fbH, geo::radians(kFovYDegrees),
                                         frame.exaggeration);
      }
      session.advance(double(io.DeltaTime), *renderer.value(), frame);
      session.drawPanel(*renderer.value(), frame, control, camera, stats.gl);

      // The window never waits for tiles (ancestors stand in), except for a scripted
      // screenshot, which must show the finished picture.
      frame.waitForTiles = cmd.frames > 0 && frameCount + 1 >= cmd.frames;
      ImGui::Render();
      // While the camera moves the frame is drawn at half size and scaled up; the full picture
      // follows as soon as it stops.
      const bool coarse = session.coarseWhileMoving && control.moving() && !frame.waitForTiles;
      const geo::Camera drawn =
          coarse ? geo::Camera::fromLookAt(control.lookAt, std::max(fbW / 2, 1),
                                           std::max(fbH / 2, 1), geo::radians(kFovYDegrees),
                                           frame.exaggeration)
                 : camera;
      control.endFrame();
      if (auto s = renderer.value()->render(drawn, frame); !s) {
        printError("view", s.error().message);
        exitCode = kExitFailure;
        break;
      }
      session.afterRender(*renderer.value(), drawn, frame);
      renderer.value()->presentToDefault(fbW, fbH);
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
      if (auto s = saveState(cmd.saveStatePath, session.state(control.lookAt, frame)); !s) {
        printError("view", s.error().message);
        exitCode = kExitFailure;
      }
    }
    stats.widthPx = fbW;
    stats.heightPx = fbH;
    stats.frames = frameCount;
    stats.playback = session.playbackStats();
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
