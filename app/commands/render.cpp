// atmoglobe render: one frame headless (EGL, or the CPU reference) to a PNG.
#include <spdlog/spdlog.h>
#include <chrono>
#include <cstdio>

#include "atmoglobe/io/image.hpp"
#include "atmoglobe/reference/reference_renderer.hpp"
#include "atmoglobe/scene/renderer.hpp"
#include "cli/command_line.hpp"
#include "cli/options.hpp"
#include "cli/report.hpp"
#include "cli/view_state.hpp"
#include "commands/commands.hpp"
#include "commands/headless.hpp"
#include "commands/legend.hpp"
#include "cli/outputs.hpp"
#include "cli/stats.hpp"

namespace atmo::app {

namespace {

struct RenderCommand {
  ViewOptionsText view;
  std::string outPath;
  std::string renderer = "gpu";
  std::string comparePath;
  double referenceStep = 0.125;
  LegendOptions legend;
};

using Clock = std::chrono::steady_clock;
double msSince(Clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
}

// The comparison scene as the CPU reference draws it (precondition: a volume is loaded).
reference::ReferenceScene referenceScene(const ViewOptions& o) {
  reference::ReferenceScene scene = reference::sceneOf(*o.loaded, &o.loaded->transfer);
  scene.sphereLinear =
      glm::dvec3(scene::kComparisonSphereLinear[0], scene::kComparisonSphereLinear[1],
                 scene::kComparisonSphereLinear[2]);
  scene.models = withTubes(o.globe.models, o.tubes.get(), o.frame.exaggeration);
  scene.globeOpacity = o.frame.globeOpacity;
  return scene;
}

// The picture from the CPU reference (comparison scene only).
Result<io::Image> renderReference(const ViewOptions& o, const geo::Camera& camera, double step) {
  if (o.bricks)
    return makeUsageError("--renderer reference draws the file's own grid: use --level 0 (or "
                          "auto), not bricks");
  if (!o.frame.comparisonScene() || !o.loaded)
    return makeUsageError(
        "--renderer reference draws the comparison scene only: use --layers volume");
  reference::ReferenceOptions options;
  options.stepVoxels = step;
  return reference::render(camera, referenceScene(o), o.frame.exaggeration, options);
}

// The picture from the GPU, headless; its GL strings, pass times and samples go into @p stats.
// With @p withoutVolume, also the same frame without the volume layer (what --compare's
// covered pixels are measured against outside the comparison scene).
Result<io::Image> renderGpu(const ViewOptions& o, const geo::Camera& camera, FrameStats& stats,
                            std::optional<io::Image>* withoutVolume) {
  auto headless = startHeadless(o, o.widthPx, o.heightPx, "--size");
  if (!headless) return headless.error();
  gl::Device& device = headless->device();
  scene::Renderer& renderer = *headless->renderer;
  scene::FrameSettings frame = o.frame;
  if (auto s = applyVolume(o, renderer, frame); !s) return s.error();
  if (auto s = applyPages(o, renderer, camera, frame); !s) return s.error();
  if (auto s = applyGlyphs(o.glyphs.get(), renderer, camera, frame.exaggeration,
                           o.loaded ? o.loaded->time : o.volume.time);
      !s)
    return s.error();
  const auto start = Clock::now();
  if (auto s = renderer.render(camera, frame); !s) return s.error();
  io::Image image = renderer.readOutput();
  stats.totalMs = msSince(start);
  stats.gl = device.info();
  stats.passes = renderer.passTimes(true);
  const scene::VolumeSampleStats samples = renderer.volumeSampleStats();
  stats.coveredPixels = samples.coveredPixels;
  stats.samplesPerPixel = samples.meanSamples;
  if (withoutVolume) {
    frame.layers.set(scene::Layer::Volume, false);
    if (auto s = renderer.render(camera, frame); !s) return s.error();
    *withoutVolume = renderer.readOutput();
  }
  return image;
}

// What --compare measures its covered pixels against: the view without the volume (the CPU
// reference's background in the comparison scene, the GPU's frame without the volume layer
// elsewhere); none when no volume is drawn.
std::optional<io::Image> backgroundFor(const ViewOptions& o, const geo::Camera& camera,
                                       std::optional<io::Image> gpuWithoutVolume) {
  if (!o.loaded || !o.frame.layers.has(scene::Layer::Volume)) return std::nullopt;
  if (o.frame.comparisonScene()) return reference::renderBackground(camera, referenceScene(o));
  return gpuWithoutVolume;
}

// Writes the picture, then the comparison and the stats when asked for.
Status finish(const RenderCommand& cmd, const ViewOptions& o, const io::Image& image,
              const std::optional<io::Image>& compareTo,
              const std::optional<io::Image>& background, FrameStats& stats) {
  if (o.loaded) {
    stats.volume = true;
    stats.variable = o.loaded->variable;
    stats.timeLabel = o.loaded->timeLabel;
    stats.format = volume::toString(o.loaded->format);
    stats.quantizationError = o.loaded->quantizationError;
    stats.method = volume::toString(o.loaded->rayCast.method);
    stats.level = o.level;
  }
  // Everything that can fail before anything is written: a failed command leaves no file.
  if (compareTo) {
    auto error = reference::compare(image, *compareTo, background ? &*background : nullptr);
    if (!error) return makeError("--compare " + cmd.comparePath + ": " + error.error().message);
    stats.comparison = error.value();
  }
  WrittenFiles written;
  if (auto s = io::writePng(cmd.outPath, image); !s) return asFailure(s.error());
  written.add(cmd.outPath);
  if (!o.statsPath.empty()) {
    if (auto s = writeStats(o.statsPath, stats); !s) {
      written.remove();
      return asFailure(s.error());
    }
  }
  std::printf("%s\n", cmd.outPath.c_str());
  if (stats.comparison) {
    const reference::ImageError& e = *stats.comparison;
    std::printf("rmse %.4f max %.0f psnr %.2f dB (8-bit units, against %s)\n", e.rmse,
                e.maxError, e.psnr, cmd.comparePath.c_str());
    if (e.enoughCoverage())
      std::printf("over the %zu pixels the volume covers (%.1f %%): rmse %.4f p99 %.0f max %.0f\n",
                  e.coveredPixels, 100.0 * e.coveredFraction, e.rmseCovered, e.p99Covered,
                  e.maxCovered);
    else if (e.coverageMeasured)
      std::printf("the volume covers %zu pixels, fewer than %zu: no covered errors\n",
                  e.coveredPixels, reference::kMinCoveredPixels);
  }
  return Ok{};
}

Status runRender(const RenderCommand& cmd) {
  auto options = validate(cmd.view);
  if (!options) return asUsage(options.error());
  if (cmd.renderer != "gpu" && cmd.renderer != "reference") {
    return makeUsageError("--renderer '" + cmd.renderer + "': expected gpu or reference");
  }
  if (cmd.outPath.empty()) return makeUsageError("--out '': expected a file name ending in .png");
  std::vector<std::string> inputs = inputFiles(cmd.view);
  inputs.push_back(cmd.comparePath);
  if (auto s = checkOutputs({{"--out", cmd.outPath, ".png"}, {"--stats", options->statsPath, ".json"}},
                            inputs);
      !s) {
    return asUsage(s.error());
  }
  std::optional<io::Image> compareTo;
  if (!cmd.comparePath.empty()) {
    auto ref = io::readImage(cmd.comparePath);
    if (!ref) return makeError("--compare " + ref.error().message);
    compareTo = std::move(ref.value());
  }
  if (auto s = openData(cmd.view.globe, *options); !s) return s.error();
  const geo::Camera camera = makeCamera(*options, options->widthPx, options->heightPx);

  FrameStats stats;
  stats.widthPx = options->widthPx;
  stats.heightPx = options->heightPx;
  io::Image image;
  std::optional<io::Image> gpuWithoutVolume;
  if (cmd.renderer == "reference") {
    const auto start = Clock::now();
    auto picture = renderReference(*options, camera, cmd.referenceStep);
    if (!picture) return picture.error();
    image = std::move(picture.value());
    stats.totalMs = msSince(start);
    stats.gl.renderer = "CPU reference (double precision)";
    stats.gl.platform = "CPU";
  } else {
    const bool needsWithoutVolume = compareTo && !options->frame.comparisonScene() &&
                                    options->frame.layers.has(scene::Layer::Volume);
    auto picture =
        renderGpu(*options, camera, stats, needsWithoutVolume ? &gpuWithoutVolume : nullptr);
    if (!picture) return picture.error();
    image = std::move(picture.value());
  }
  // The legend on the picture and on the view without the volume alike, so that --compare's
  // covered pixels are the volume's, not the legend's.
  if (auto legend = legendFor(*options, cmd.legend, options->volume.time)) {
    if (cmd.legend.scaleBar) legend->metersPerPixel = scaleFor(camera);
    auto painter = LegendPainter::create();
    if (!painter) return painter.error();
    painter->draw(image, *legend);
    if (gpuWithoutVolume) painter->draw(*gpuWithoutVolume, *legend);
  }
  const std::optional<io::Image> background =
      compareTo ? backgroundFor(*options, camera, std::move(gpuWithoutVolume)) : std::nullopt;
  return finish(cmd, *options, image, compareTo, background, stats);
}

CLI::App* addRender(CLI::App& app, RenderCommand& cmd) {
  CLI::App* renderCmd = app.add_subcommand("render", "Draw one picture headless (EGL) to a PNG");
  addViewOptions(*renderCmd, cmd.view, "1280x720");
  renderCmd->add_option("--out", cmd.outPath, "Output PNG file")->required();
  renderCmd
      ->add_option("--renderer", cmd.renderer,
                   "gpu, or reference (CPU double precision, comparison scene only)")
      ->capture_default_str();
  renderCmd
      ->add_option("--reference-step", cmd.referenceStep,
                   "Step of the reference renderer in voxels (1/64 .. 1/8)")
      ->check(within(reference::kStepVoxelLimits))
      ->capture_default_str();
  addLegendOptions(*renderCmd, cmd.legend);
  renderCmd->add_option("--compare", cmd.comparePath,
                        "Report RMSE, max error and PSNR (8-bit units) against this PNG");

  return renderCmd;
}

// A --state file fills the options not given on the command line, then render.
Status runRenderParsed(RenderCommand& cmd, const CLI::App& parsed) {
  if (auto s = applyStateFile(parsed, cmd.view); !s) return s;
  return runRender(cmd);
}

}  // namespace

std::unique_ptr<Command> makeRenderCommand() {
  return commandOf<RenderCommand>(addRender, runRenderParsed);
}

}  // namespace atmo::app
