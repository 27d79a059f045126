#include "commands/headless.hpp"

#include <fmt/format.h>

#include <algorithm>

#include "atmoglobe/gl/shader.hpp"
#include "cli/report.hpp"

namespace atmo::app {

Result<Headless> startHeadless(const ViewOptions& options, int widthPx, int heightPx,
                               const std::string& sizeOption) {
  auto created = gl::HeadlessContext::create(options.glDebug);
  if (!created) return asFailure(created.error());
  Headless h;
  h.context = std::move(created.value());
  const gl::Limits& limits = h.device().limits();
  if (std::max(widthPx, heightPx) > limits.maxTextureSize)
    return makeUsageError(fmt::format("{}: {}x{} is beyond this GPU's {} pixels a side", sizeOption,
                                      widthPx, heightPx, limits.maxTextureSize));
  if (auto s = checkVolumeFits(options, limits); !s) return s.error();
  if (auto s = checkFrameFits(widthPx, heightPx, limits, sizeOption); !s) return asUsage(s.error());
  auto renderer =
      scene::Renderer::create(h.device(), gl::ShaderLibrary(gl::ShaderLibrary::defaultRoot()));
  if (!renderer) return asFailure(renderer.error());
  h.renderer = std::move(renderer.value());
  return h;
}

}  // namespace atmo::app
