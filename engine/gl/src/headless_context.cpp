#include "atmoglobe/gl/headless_context.hpp"

#include <fmt/format.h>
#include <glad/egl.h>
#include <algorithm>
#include <cstdlib>
#include <string>
#include <vector>

namespace atmo::gl {

namespace {

struct Attempt {
  EGLDisplay display = EGL_NO_DISPLAY;
  EGLContext context = EGL_NO_CONTEXT;
};

std::string eglErrorName(EGLint e) {
  switch (e) {
    case EGL_NOT_INITIALIZED:
      return "EGL_NOT_INITIALIZED";
    case EGL_BAD_ACCESS:
      return "EGL_BAD_ACCESS";
    case EGL_BAD_ALLOC:
      return "EGL_BAD_ALLOC";
    case EGL_BAD_ATTRIBUTE:
      return "EGL_BAD_ATTRIBUTE";
    case EGL_BAD_CONFIG:
      return "EGL_BAD_CONFIG";
    case EGL_BAD_CONTEXT:
      return "EGL_BAD_CONTEXT";
    case EGL_BAD_DISPLAY:
      return "EGL_BAD_DISPLAY";
    case EGL_BAD_MATCH:
      return "EGL_BAD_MATCH";
    case EGL_BAD_PARAMETER:
      return "EGL_BAD_PARAMETER";
    default:
      return fmt::format("EGL error 0x{:04x}", e);
  }
}

// Initialises @p display and makes a 4.5 core context current on it, or says why not.
Result<Attempt> makeContext(EGLDisplay display, bool debug) {
  if (display == EGL_NO_DISPLAY) return makeError("no display");
  EGLint major = 0, minor = 0;
  if (eglInitialize(display, &major, &minor) == EGL_FALSE)
    return makeError("eglInitialize: " + eglErrorName(eglGetError()));
  // glad resolves the display's extensions only once a display is initialised.
  gladLoaderLoadEGL(display);
  if (eglBindAPI(EGL_OPENGL_API) == EGL_FALSE)
    return makeError("eglBindAPI(OpenGL): " + eglErrorName(eglGetError()));
  const EGLint configAttribs[] = {EGL_SURFACE_TYPE,
                                  EGL_PBUFFER_BIT,
                                  EGL_RENDERABLE_TYPE,
                                  EGL_OPENGL_BIT,
                                  EGL_RED_SIZE,
                                  8,
                                  EGL_GREEN_SIZE,
                                  8,
                                  EGL_BLUE_SIZE,
                                  8,
                                  EGL_NONE};
  EGLConfig config = nullptr;
  EGLint count = 0;
  if (eglChooseConfig(display, configAttribs, &config, 1, &count) == EGL_FALSE || count == 0) {
    if (GLAD_EGL_KHR_no_config_context == 0) return makeError("no OpenGL-capable EGL config");
    config = EGL_NO_CONFIG_KHR;
  }
  const EGLint contextAttribs[] = {EGL_CONTEXT_MAJOR_VERSION,
                                   4,
                                   EGL_CONTEXT_MINOR_VERSION,
                                   5,
                                   EGL_CONTEXT_OPENGL_PROFILE_MASK,
                                   EGL_CONTEXT_OPENGL_CORE_PROFILE_BIT,
                                   EGL_CONTEXT_OPENGL_DEBUG,
                                   debug ? EGL_TRUE : EGL_FALSE,
                                   EGL_NONE};
  EGLContext context = eglCreateContext(display, config, EGL_NO_CONTEXT, contextAttribs);
  if (context == EGL_NO_CONTEXT)
    return makeError("eglCreateContext(4.5 core): " + eglErrorName(eglGetError()));
  if (eglMakeCurrent(display, EGL_NO_SURFACE, EGL_NO_SURFACE, context) == EGL_FALSE) {
    const EGLint e = eglGetError();
    eglDestroyContext(display, context);
    return makeError("eglMakeCurrent(surfaceless): " + eglErrorName(e));
  }
  return Attempt{display, context};
}

}  // namespace

Result<std::unique_ptr<HeadlessContext>> HeadlessContext::create(bool debug) {
  if (gladLoaderLoadEGL(EGL_NO_DISPLAY) == 0)
    return makeError("headless OpenGL: libEGL.so.1 not found (install libegl1 and libegl-mesa0)");
  // Before a display exists glad leaves the EGL 1.5 eglGetPlatformDisplay unresolved, so the
  // EXT entry point is the one to use (docs/DEVELOPING.md, "Headless GL").
  if (eglGetPlatformDisplayEXT == nullptr)
    return makeError("headless OpenGL: EGL lacks EGL_EXT_platform_base");

  std::vector<std::string> tried;
  std::vector<std::pair<std::string, EGLDisplay>> candidates;
  if (GLAD_EGL_MESA_platform_surfaceless != 0)
    candidates.emplace_back(
        "EGL surfaceless",
        eglGetPlatformDisplayEXT(EGL_PLATFORM_SURFACELESS_MESA, EGL_DEFAULT_DISPLAY, nullptr));
  else
    tried.emplace_back("surfaceless: platform not offered");

  if (GLAD_EGL_EXT_platform_device != 0 && eglQueryDevicesEXT != nullptr) {
    EGLint n = 0;
    eglQueryDevicesEXT(0, nullptr, &n);
    std::vector<EGLDeviceEXT> devices(std::size_t(std::max(n, 0)));
    if (n > 0) eglQueryDevicesEXT(n, devices.data(), &n);
    for (EGLint i = 0; i < n; ++i)
      candidates.emplace_back(
          fmt::format("EGL device {}", i),
          eglGetPlatformDisplayEXT(EGL_PLATFORM_DEVICE_EXT, devices[std::size_t(i)], nullptr));
  } else {
    tried.emplace_back("device: platform not offered");
  }

  // $ATMOGLOBE_EGL_PLATFORM=device tries the devices first: on a GPU machine Mesa's surfaceless
  // platform may offer only its software rasteriser (scripts/gpu_bench.sh sets it).
  if (const char* prefer = std::getenv("ATMOGLOBE_EGL_PLATFORM");
      prefer != nullptr && std::string(prefer) == "device")
    std::stable_partition(candidates.begin(), candidates.end(),
                          [](const auto& c) { return c.first.rfind("EGL device", 0) == 0; });
  for (auto& [label, display] : candidates) {
    auto attempt = makeContext(display, debug);
    if (!attempt) {
      tried.push_back(label + ": " + attempt.error().message);
      continue;
    }
    std::unique_ptr<HeadlessContext> ctx(new HeadlessContext());
    ctx->display_ = attempt->display;
    ctx->context_ = attempt->context;
    auto device = Device::create(reinterpret_cast<ProcLoader>(eglGetProcAddress), label, debug);
    if (!device) {
      tried.push_back(label + ": " + device.error().message);
      continue;  // ctx's destructor releases the context
    }
    ctx->device_ = std::move(device.value());
    return ctx;
  }
  std::string why;
  for (const auto& t : tried) why += (why.empty() ? "" : "; ") + t;
  return makeError("headless OpenGL 4.5 core context unavailable (" + why + ")");
}

HeadlessContext::~HeadlessContext() {
  device_.reset();  // GL objects go while the context is still current
  if (context_ != nullptr) {
    eglMakeCurrent(display_, EGL_NO_SURFACE, EGL_NO_SURFACE, EGL_NO_CONTEXT);
    eglDestroyContext(display_, context_);
  }
  // No eglTerminate: EGL displays are per process and not reference counted, and another
  // context may share this one.
}

}  // namespace atmo::gl
