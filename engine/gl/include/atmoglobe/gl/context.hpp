#pragma once
/** @file
 * The engine's view of one current GL context, whoever made it (EGL headless here, a GLFW window
 * in app/): functions loaded once, limits queried once, the state cache, renderer strings.
 */
#include <cstdint>
#include <memory>
#include <string>

#include "atmoglobe/core/result.hpp"
#include "atmoglobe/gl/objects.hpp"
#include "atmoglobe/gl/state.hpp"

namespace atmo::gl {

/** @brief Renderer identification, as GL reports it, plus the platform that made the context. */
struct GlInfo {
  std::string vendor;
  std::string renderer;
  std::string version;
  std::string glslVersion;
  std::string platform;  ///< e.g. "EGL surfaceless", "EGL device", "GLFW window"
};

/** @brief A software rasteriser (llvmpipe, softpipe, SwiftShader): its textures are CPU memory. */
bool softwareRenderer(const GlInfo& info);

/** @brief Resolves a GL function by name in the current context. */
using ProcLoader = void (*(*)(const char*))();

/** @brief Limits queried once at start-up. */
struct Limits {
  int max3DTextureSize = 0;
  int maxTextureSize = 0;
  /** @brief Free video memory at start-up where the driver tells it (NVX_gpu_memory_info,
   * ATI_meminfo), bytes; 0 where it does not (llvmpipe's textures are host memory). */
  std::uint64_t freeVideoMemoryBytes = 0;
};

/** @brief Per-context engine services. Create after making a 4.5 core context current. */
class Device {
 public:
  /**
   * @brief Loads GL 4.5 through @p loader, checks the version, queries limits and renderer
   * strings, and installs the KHR_debug callback (synchronous when @p debug).
   */
  static Result<std::unique_ptr<Device>> create(ProcLoader loader, std::string platform,
                                                bool debug);
  ~Device();
  Device(const Device&) = delete;
  Device& operator=(const Device&) = delete;

  const GlInfo& info() const { return info_; }
  const Limits& limits() const { return limits_; }
  StateCache& state() { return state_; }

  /** @brief Draws one triangle covering the viewport; the vertex shader makes its positions. */
  void drawFullscreenTriangle();
  /** @brief Waits until the GPU has finished all submitted work. */
  void finish();

 private:
  Device() = default;
  GlInfo info_;
  Limits limits_;
  StateCache state_;
  VertexArray emptyVertexArray_;
};

}  // namespace atmo::gl
