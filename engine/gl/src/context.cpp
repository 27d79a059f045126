#include "atmoglobe/gl/context.hpp"

#include <fmt/format.h>
#include <spdlog/spdlog.h>

#include "atmoglobe/core/shader_interface.hpp"
#include "atmoglobe/gl/debug.hpp"
#include "gl_internal.hpp"

namespace atmo::gl {

namespace {
std::string glString(GLenum name) {
  const auto* s = reinterpret_cast<const char*>(glGetString(name));
  return s != nullptr ? std::string(s) : std::string("?");
}

bool hasExtension(const char* name) {
  GLint n = 0;
  glGetIntegerv(GL_NUM_EXTENSIONS, &n);
  for (GLint i = 0; i < n; ++i) {
    const auto* e = reinterpret_cast<const char*>(glGetStringi(GL_EXTENSIONS, GLuint(i)));
    if (e != nullptr && std::string(e) == name) return true;
  }
  return false;
}

// Free video memory where the driver reports it (both extensions count in KiB), else 0.
std::uint64_t freeVideoMemory() {
  constexpr GLenum kNvxCurrentAvailable = 0x9049;  // GPU_MEMORY_INFO_CURRENT_AVAILABLE_VIDMEM_NVX
  constexpr GLenum kAtiTextureFree = 0x87FC;       // TEXTURE_FREE_MEMORY_ATI
  GLint kib[4] = {0, 0, 0, 0};
  if (hasExtension("GL_NVX_gpu_memory_info"))
    glGetIntegerv(kNvxCurrentAvailable, kib);
  else if (hasExtension("GL_ATI_meminfo"))
    glGetIntegerv(kAtiTextureFree, kib);
  (void)glGetError();  // a driver that names the extension but refuses the query: unknown
  return kib[0] > 0 ? std::uint64_t(kib[0]) * 1024u : 0u;
}
}  // namespace

bool softwareRenderer(const GlInfo& info) {
  for (const char* name : {"llvmpipe", "softpipe", "SwiftShader", "swrast"})
    if (info.renderer.find(name) != std::string::npos) return true;
  return false;
}

Result<std::unique_ptr<Device>> Device::create(ProcLoader loader, std::string platform,
                                               bool debug) {
  const int version = gladLoadGL(reinterpret_cast<GLADloadfunc>(loader));
  if (version == 0) return makeError(platform + ": could not load OpenGL functions");
  const int major = GLAD_VERSION_MAJOR(version), minor = GLAD_VERSION_MINOR(version);
  if (major * 10 + minor < 45)
    return makeError(
        fmt::format("{}: OpenGL {}.{} context, expected 4.5 core", platform, major, minor));
  std::unique_ptr<Device> d(new Device());
  d->info_ = {glString(GL_VENDOR), glString(GL_RENDERER), glString(GL_VERSION),
              glString(GL_SHADING_LANGUAGE_VERSION), std::move(platform)};
  glGetIntegerv(GL_MAX_3D_TEXTURE_SIZE, &d->limits_.max3DTextureSize);
  glGetIntegerv(GL_MAX_TEXTURE_SIZE, &d->limits_.maxTextureSize);
  GLint units = 0;
  glGetIntegerv(GL_MAX_TEXTURE_IMAGE_UNITS, &units);
  if (units < ATMO_TEXTURE_UNITS)
    return makeError(fmt::format("{}: {} texture units per fragment shader, expected at least {}",
                                 d->info_.platform, units, ATMO_TEXTURE_UNITS));
  d->limits_.freeVideoMemoryBytes = freeVideoMemory();
  installDebugOutput(debug);
  d->state_.initialize();
  d->emptyVertexArray_ = VertexArray::create();
  spdlog::info("OpenGL: {} | {} | {} ({})", d->info_.vendor, d->info_.renderer, d->info_.version,
               d->info_.platform);
  return d;
}

Device::~Device() = default;

void Device::drawFullscreenTriangle() { emptyVertexArray_.draw(Primitive::Triangles, 0, 3); }

void Device::finish() { glFinish(); }

}  // namespace atmo::gl
