#include "atmoglobe/gl/debug.hpp"

#include <spdlog/spdlog.h>
#include <atomic>

#include "gl_internal.hpp"

namespace atmo::gl {

namespace {
std::atomic<std::uint64_t> gErrors{0};

void GLAPIENTRY onDebugMessage(GLenum source, GLenum type, GLuint id, GLenum severity,
                               GLsizei length, const GLchar* message, const void*) {
  (void)length;
  if (severity == GL_DEBUG_SEVERITY_NOTIFICATION) return;
  // Compiler diagnostics come back to the caller as a returned error with mapped file:line;
  // Mesa also sends them here, where they would be counted twice and unmapped.
  if (source == GL_DEBUG_SOURCE_SHADER_COMPILER) {
    spdlog::debug("GLSL: {}", message);
    return;
  }
  if (type == GL_DEBUG_TYPE_ERROR) {
    gErrors.fetch_add(1, std::memory_order_relaxed);
    spdlog::error("GL error {}: {}", id, message);
  } else if (severity == GL_DEBUG_SEVERITY_HIGH) {
    spdlog::warn("GL: {}", message);
  } else {
    spdlog::debug("GL: {}", message);
  }
}
}  // namespace

void installDebugOutput(bool synchronous) {
  glEnable(GL_DEBUG_OUTPUT);
  if (synchronous)
    glEnable(GL_DEBUG_OUTPUT_SYNCHRONOUS);
  else
    glDisable(GL_DEBUG_OUTPUT_SYNCHRONOUS);
  glDebugMessageCallback(onDebugMessage, nullptr);
}

std::uint64_t debugErrorCount() { return gErrors.load(std::memory_order_relaxed); }

}  // namespace atmo::gl
