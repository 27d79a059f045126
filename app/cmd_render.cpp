// atmoglobe render: one frame headless (EGL) to a PNG.
#include <spdlog/spdlog.h>
#include <chrono>
#include <cstdio>

#include "atmoglobe/gl/headless_context.hpp"
#include "atmoglobe/gl/shader.hpp"
#include "atmoglobe/io/image.hpp"
#include "atmoglobe/scene/renderer.hpp"
#include "commands.hpp"
#include "stats.hpp"

namespace atmo::app {

int runRender(const RenderCommand& cmd) {
  auto options = validate(cmd.view);
  if (!options) {
    printError("render", options.error().message);
    return kExitUsage;
  }
  if (auto s = checkOutputPath("--out", cmd.outPath); !s) {
    printError("render", s.error().message);
    return kExitUsage;
  }
  if (auto s = openData(cmd.view.data, *options); !s) {
    printError("render", s.error().message);
    return kExitFailure;
  }
  auto context = gl::HeadlessContext::create(options->glDebug);
  if (!context) {
    printError("render", context.error().message);
    return kExitFailure;
  }
  gl::Device& device = context.value()->device();
  if (options->widthPx > device.limits().maxTextureSize ||
      options->heightPx > device.limits().maxTextureSize) {
    printError("render", "--size: larger than this GPU's maximum texture size " +
                             std::to_string(device.limits().maxTextureSize));
    return kExitUsage;
  }
  auto renderer =
      scene::Renderer::create(device, gl::ShaderLibrary(gl::ShaderLibrary::defaultRoot()));
  if (!renderer) {
    printError("render", renderer.error().message);
    return kExitFailure;
  }
  const geo::Camera camera = makeCamera(*options, options->widthPx, options->heightPx);

  const auto start = std::chrono::steady_clock::now();
  if (auto s = renderer.value()->render(camera, options->frame); !s) {
    printError("render", s.error().message);
    return kExitFailure;
  }
  const io::Image image = renderer.value()->readOutput();
  const double totalMs =
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();

  if (auto s = io::writePng(cmd.outPath, image); !s) {
    printError("render", s.error().message);
    return kExitFailure;
  }
  if (!options->statsPath.empty()) {
    FrameStats stats{device.info(),     options->widthPx,
                     options->heightPx, renderer.value()->passTimes(true),
                     totalMs,           1};
    if (auto s = writeStats(options->statsPath, stats); !s) {
      printError("render", s.error().message);
      return kExitFailure;
    }
  }
  std::printf("%s\n", cmd.outPath.c_str());
  return kExitOk;
}

}  // namespace atmo::app
