#include "commands/headless.hpp"

#include <fmt/format.h>

#include <algorithm>

#include <spdlog/spdlog.h>

#include <cmath>

#include "atmoglobe/gl/shader.hpp"
#include "atmoglobe/volume/brick_pool.hpp"
#include "cli/report.hpp"
#include "commands/progress.hpp"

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

Status applyPages(const ViewOptions& o, scene::Renderer& renderer, const geo::Camera& camera,
                  const scene::FrameSettings& frame, std::optional<double> time, bool say) {
  if (!o.bricks || !o.loaded) return Ok{};
  const volume::BrickSource& source = *o.bricks;
  const volume::PageLayout& layout = source.layout();
  const volume::LoadedVolume& v = *o.loaded;
  // The step(s) drawn: the next one too where the time falls between two.
  const volume::ShownSteps shown = volume::ShownSteps::at(time.value_or(v.time), o.dataset->time().size());
  const std::size_t steps = shown.count();
  const std::size_t most = volume::BrickPool::slotsOfBudget(layout, v.format, o.levelBudgetBytes);
  const volume::ViewNeed need{camera, frame.placement, frame.exaggeration, o.volume.pixelError, true};
  auto choice = volume::choosePages(layout, source.fine(), need, most / steps);
  if (!choice) return choice.error();
  // A picture's pool holds what it needs: the budget's where the detail may want more than the
  // pixel rule chose (a pool grown would hold its old and new textures at once).
  auto pool = renderer.brickPool(
      layout, v.format, o.volume.refineByDetail ? most : std::min(most, choice->bricks.size() * steps));
  if (!pool) return pool.error();
  pool.value()->beginFrame();
  std::function<void(std::size_t, std::size_t)> progress;
  if (say && choice->bricks.size() * steps >= 256) progress = progressBar("render", 10, "tenths of its bricks", "read");
  auto loaded = volume::loadRefined(*pool.value(), source, std::move(choice.value()), shown, need,
                                    o.volume.refineByDetail ? &v.transfer : nullptr,
                                    frame.rayCast.iso, most / steps, progress);
  if (!loaded) return loaded.error();
  choice = loaded->choice;
  renderer.showPages(*choice, shown);
  int finest = layout.coarsest();
  for (std::uint8_t l : choice->levelOf) finest = std::min(finest, int(l));
  spdlog::log(say ? spdlog::level::info : spdlog::level::debug,
              "bricks: {} of {} cells a side at levels {} .. {}, {} read ({:.0f} MB of pool); "
               "screen-space error {:.2g} px{}{}",
               choice->bricks.size() * steps, volume::kPageCells, finest, layout.coarsest(),
               loaded->read, double(pool.value()->bytes()) / 1e6, choice->pixelError,
               loaded->refined || loaded->heldBack
                   ? fmt::format("; {} of the file's bricks' columns finer where the transfer "
                                 "function shows detail{}",
                                 loaded->refined,
                                 loaded->heldBack ? fmt::format(" ({} more wanted, past the budget)", loaded->heldBack)
                                                  : std::string())
                   : std::string(),
               choice->pixelError > o.volume.pixelError
                   ? fmt::format(" (raised from {:.2g}: {} bricks wanted, the budget holds {})",
                                 o.volume.pixelError, choice->bricksWanted * steps, most)
                   : std::string());
  return Ok{};
}

}  // namespace atmo::app
