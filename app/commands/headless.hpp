#pragma once
// The headless start-up every picture-making command shares (render, record, bench): an EGL
// context, the checks that the loaded volume and a frame fit this GPU, and a renderer (to which
// render and record then hand the loaded volume and globe, applyVolume; bench its workloads').
#include <memory>
#include <optional>
#include <string>

#include "atmoglobe/gl/headless_context.hpp"
#include "atmoglobe/scene/renderer.hpp"
#include "cli/options.hpp"

namespace atmo::app {

/** @brief A headless context and its renderer. */
struct Headless {
  std::unique_ptr<gl::HeadlessContext> context;
  std::unique_ptr<scene::Renderer> renderer;

  gl::Device& device() { return context->device(); }
};

/**
 * @brief Starts a context (with @p debug output), checks that the loaded volume (if any) fits
 * its 3D texture limit and that a frame of @p widthPx × @p heightPx fits its texture size and
 * memory (a usage error naming @p sizeOption otherwise), and makes the renderer.
 */
Result<Headless> startHeadless(const ViewOptions& options, int widthPx, int heightPx,
                               const std::string& sizeOption);

/**
 * @brief --level bricks: chooses the bricks @p camera needs of the loaded step(s) at the frame's
 * exaggeration and the request's pixel error, within the pool the memory budget holds, reads
 * those not resident (a progress bar where many are) and has @p renderer draw them. What it
 * chose, one line in the log (@p say; else at debug level). At @p time (a fractional step)
 * where given, else the loaded volume's. Nothing where the volume is not drawn from bricks.
 */
Status applyPages(const ViewOptions& options, scene::Renderer& renderer, const geo::Camera& camera,
                  const scene::FrameSettings& frame, std::optional<double> time = std::nullopt,
                  bool say = true);

}  // namespace atmo::app
