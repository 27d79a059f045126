#pragma once
/** @file A windowless OpenGL 4.5 core context through EGL, for tests, render, record and bench. */
#include <memory>

#include "atmoglobe/core/result.hpp"
#include "atmoglobe/gl/context.hpp"

namespace atmo::gl {

/**
 * @brief Owns an EGL display and context, current on the creating thread.
 *
 * Tries EGL's surfaceless platform first (Mesa: llvmpipe or a GPU driver), then every device of
 * the device platform (what NVIDIA's driver offers headless). Rendering goes into framebuffer
 * objects: no EGL surface exists.
 */
class HeadlessContext {
 public:
  /** @brief Creates and makes current a 4.5 core context; the error lists what each try said. */
  static Result<std::unique_ptr<HeadlessContext>> create(bool debug = false);
  ~HeadlessContext();
  HeadlessContext(const HeadlessContext&) = delete;
  HeadlessContext& operator=(const HeadlessContext&) = delete;

  Device& device() { return *device_; }

 private:
  HeadlessContext() = default;
  void* display_ = nullptr;
  void* context_ = nullptr;
  std::unique_ptr<Device> device_;
};

}  // namespace atmo::gl
