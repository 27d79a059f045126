#include "cli/options.hpp"

#include <spdlog/spdlog.h>

#include "atmoglobe/core/parse.hpp"
#include "atmoglobe/data/dataset.hpp"
#include "atmoglobe/data/step_cache.hpp"
#include "atmoglobe/geo/earth.hpp"
#include "atmoglobe/volume/brick_pool.hpp"
#include "atmoglobe/volume/polar_caps.hpp"
#include "cli/command_line.hpp"

#include <fmt/format.h>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <limits>
#include <vector>

namespace atmo::app {

void addViewOptions(CLI::App& c, ViewOptionsText& t, const std::string& defaultSize) {
  t.size = defaultSize;
  t.layers = scene::Layers::defaults().toString();
  c.add_option("DATA", t.data,
               std::string(kDataWords) + " (default synthetic:isabel); the camera frames it");
  c.add_option("--size", t.size, "Image size in pixels, WxH")->capture_default_str();
  c.add_option("--camera", t.camera,
               "LON,LAT,RANGE_KM[,HEADING_DEG,PITCH_DEG]: look at that ground point from that "
               "range (heading 0 = north up, pitch -90 = straight down); default frames the data");
  c.add_option("--vscale", t.exaggeration, "Vertical exaggeration k (0 < k <= 1000)")
      ->capture_default_str();
  c.add_option("--layers", t.layers,
               fmt::format("Comma-separated layers: {}", fmt::join(scene::Layers::names(), ",")))
      ->capture_default_str();
  c.add_option("--stats", t.statsPath,
               "Write GL renderer strings, size and GPU ms per pass to this JSON file");
  c.add_option("--state", t.statePath,
               "View state JSON (saved by the viewer): dataset, variable, time, camera, "
               "exaggeration, layers, transfer function, quality; options given here win");
  c.add_flag("--gl-debug", t.glDebug, "Synchronous OpenGL debug output");
  addVolumeOptions(c, t.volume);
  addGlobeOptions(c, t.globe);
  addLinesOptions(c, t.lines);
}

Result<std::pair<int, int>> parseImageSize(const std::string& text) {
  const auto parts = splitList(text, 'x');
  std::optional<long long> w, h;
  if (parts.size() == 2) w = parseInteger(parts[0]), h = parseInteger(parts[1]);
  if (!w || !h || !kImageSideLimits.contains(*w) || !kImageSideLimits.contains(*h))
    return makeUsageError(
        fmt::format("--size '{}': expected WxH with whole numbers of pixels from {} to {}", text,
                    kImageSideLimits.min, kImageSideLimits.max));
  return std::pair<int, int>{int(*w), int(*h)};
}

namespace {

Status parseSize(const std::string& text, ViewOptions& o) {
  auto size = parseImageSize(text);
  if (!size) return size.error();
  std::tie(o.widthPx, o.heightPx) = size.value();
  return Ok{};
}

Result<geo::LookAt> parseCamera(const std::string& text) {
  const auto parts = splitList(text, ',');
  std::vector<double> v;
  for (const auto& p : parts) {
    const auto n = parseNumber(p);
    if (!n) break;
    v.push_back(*n);
  }
  if ((parts.size() != 3 && parts.size() != 5) || v.size() != parts.size())
    return makeError(fmt::format(
        "--camera '{}': expected LON,LAT,RANGE_KM[,HEADING_DEG,PITCH_DEG] as numbers", text));
  auto lookAt = v.size() == 5 ? geo::LookAt::fromDegrees(v[0], v[1], v[2], v[3], v[4])
                              : geo::LookAt::fromDegrees(v[0], v[1], v[2]);
  if (!lookAt) return makeError(fmt::format("--camera '{}': {}", text, lookAt.error().message));
  return lookAt.value();
}

// Every value of @p t checked and typed; errors name the option.
Result<ViewOptions> validateText(const ViewOptionsText& t) {
  ViewOptions o;
  if (!t.data.empty()) o.dataSpec = t.data;
  if (auto s = parseSize(t.size, o); !s) return s.error();
  if (!t.camera.empty()) {
    auto lookAt = parseCamera(t.camera);
    if (!lookAt) return lookAt.error();
    o.lookAt = lookAt.value();
  }
  if (!geo::isValidExaggeration(t.exaggeration))
    return makeError(fmt::format("--vscale {}: expected a number in (0, {}]", t.exaggeration,
                                 geo::kMaxExaggeration));
  o.frame.exaggeration = t.exaggeration;
  auto layers = scene::Layers::parse(t.layers);
  if (!layers) return layers.error();
  o.frame.layers = layers.value();
  // The track is drawn by default where the data has a storm; asked for (--layers, a state's
  // layers), its absence is a warning.
  o.trackAsked = o.frame.layers.has(scene::Layer::Track) &&
                 t.layers != scene::Layers::defaults().toString();
  o.statsPath = t.statsPath;  // checked with the command's other outputs (app/cli/outputs.hpp)
  o.glDebug = t.glDebug;
  auto volume = parseVolumeOptions(t.volume);
  if (!volume) return volume.error();
  o.volume = std::move(volume.value());
  auto open = parseOpenOptions(t.volume.grid, t.volume.resample);
  if (!open) return open.error();
  o.open = open.value();
  if (auto s = validateGlobeOptions(t.globe, o.frame); !s) return s.error();
  auto lines = parseLinesOptions(t.lines);
  if (!lines) return lines.error();
  o.lines = std::move(lines.value());
  auto barbs = parseBarbsOptions(t.lines);
  if (!barbs) return barbs.error();
  o.barbs = std::move(barbs.value());
  return o;
}

}  // namespace

Result<ViewOptions> validate(const ViewOptionsText& t) {
  auto o = validateText(t);
  if (o) return o;
  // A value the state file gave is wrong in the file, not on the command line.
  Error e = o.error();
  for (const std::string& option : t.fromState)
    if (e.message.rfind(option + " ", 0) == 0 || e.message.rfind(option + ":", 0) == 0) {
      e.message =
          fmt::format("--state {}: its value for {} is wrong: {}", t.statePath, option, e.message);
      return e;
    }
  return e;
}

geo::LookAt initialLookAt(const ViewOptions& o, int widthPx, int heightPx) {
  if (o.lookAt) return *o.lookAt;
  // The data fills 60% of the view: close enough to read the storm, with the coast and the
  // land around it in view.
  return geo::frameExtent(o.dataExtent, geo::radians(kFovYDegrees),
                          double(widthPx) / double(heightPx), kInitialFill);
}

geo::Camera makeCamera(const ViewOptions& o, int widthPx, int heightPx) {
  return geo::Camera::fromLookAt(initialLookAt(o, widthPx, heightPx), widthPx, heightPx,
                                 geo::radians(kFovYDegrees), o.frame.exaggeration);
}

std::vector<std::string> inputFiles(const ViewOptionsText& t) {
  std::vector<std::string> files;
  if (!t.data.empty() && t.data.rfind("synthetic:", 0) != 0) files.push_back(t.data);
  files.push_back(t.statePath);
  if (isTransferFile(t.volume.transfer)) files.push_back(t.volume.transfer);
  if (isTransferFile(t.volume.sliceTf)) files.push_back(t.volume.sliceTf);
  if (isTransferFile(t.volume.sectionTf)) files.push_back(t.volume.sectionTf);
  if (isTransferFile(t.volume.fieldTf)) files.push_back(t.volume.fieldTf);
  files.push_back(t.globe.overlay);
  if (t.globe.terrain != "etopo20" && t.globe.terrain != "etopo5" && t.globe.terrain != "none")
    files.push_back(t.globe.terrain);
  if (t.globe.imagery != "default" && t.globe.imagery != "none") files.push_back(t.globe.imagery);
  for (const std::string& m : t.globe.models)
    if (auto parsed = globe::parseModelOption(m)) files.push_back(parsed->first);
  return files;
}

std::size_t textureLimitFor(std::size_t glLimit) {
  std::size_t most = glLimit;
  if (const char* lower = std::getenv("ATMOGLOBE_MAX_3D_TEXTURE_SIZE"))
    if (const auto n = parseInteger(lower); n && *n > 0 && std::size_t(*n) < most)
      most = std::size_t(*n);
  return most;
}

volume::LevelLimits levelLimits(std::size_t budgetBytes, std::size_t bytesPerPoint) {
  return volume::LevelLimits::of(budgetBytes, bytesPerPoint, textureLimitFor());
}

namespace {

// The file's dataset at the level its volume is drawn at: the finest whole level within the
// command's memory and every GL's texture limit and, for a picture, no finer than its view
// needs; or the level asked for. Refused, before anything is read, where even the coarsest
// level does not fit.
Status chooseVolumeLevel(ViewOptions& o) {
  if (auto v = o.dataset->variable(o.volume.variable); !v)
    return makeUsageError("--var: " + v.error().message);
  std::vector<volume::ViewNeed> needs;
  if (o.levelByView) {  // (a --level asked for is drawn over the part in view too)
    const volume::VolumePlacement fine =
        volume::placementFor(*o.dataset, o.volume.extent,
                             o.volume.closePoles ? volume::polarCapsFor(*o.dataset, o.volume.extent)
                                                 : volume::PolarCaps{});
    o.dataExtent = volume::geographicExtent(fine);  // what the default camera frames
    const bool window = !o.volume.extent.has_value();
    if (o.levelViews.empty())
      needs.push_back({makeCamera(o, o.widthPx, o.heightPx), fine, o.frame.exaggeration,
                       o.volume.pixelError, window});
    for (const auto& [camera, k] : o.levelViews)
      needs.push_back({camera, fine, k, o.volume.pixelError, window});
  }
  auto levelled = volume::datasetAtLevel(
      o.dataset, levelLimits(o.levelBudgetBytes, o.levelBytesPerPoint), needs, o.volume.level);
  if (!levelled) return levelled.error();
  if (levelled->choice.level > 0 || levelled->choice.window)
    spdlog::info("{}", levelled->choice.describe(*o.dataset));
  o.dataset = std::move(levelled->dataset);
  o.wholeLevel = std::move(levelled->whole);
  o.level = std::move(levelled->choice);
  return Ok{};
}

}  // namespace

namespace {

// A file of 2D fields only (data::openDataOrFields): no volume or track, the field drawn
// (--var names it where --field does not). A slice or section asked for is an error.
Status useFieldsOnly(ViewOptions& o, const std::string& volumeError) {
  if (o.volume.slice || o.volume.section)
    return makeUsageError(fmt::format("{} holds 2D fields only; --slice and --section expected "
                                      "a 3D variable ({})",
                                      o.dataSpec, volumeError));
  spdlog::info("no volume ({}); its 2D fields are drawn over the ground", volumeError);
  o.fieldsOnly = true;
  o.frame.layers.set(scene::Layer::Volume, false);
  o.frame.layers.set(scene::Layer::Track, false);
  if (!o.volume.field) o.volume.field = volume::FieldRequest{};
  if (o.volume.field->variable.empty()) o.volume.field->variable = o.volume.variable;
  return Ok{};
}

// The 2D field asked for (--field, or a file of 2D fields only) at the volume's time.
Status loadFieldOf(ViewOptions& o) {
  if (!o.volume.field) return Ok{};
  std::shared_ptr<const data::Dataset> surface = o.fieldsOnly ? o.file : nullptr;
  if (!surface) {
    auto opened = data::openSurfaceNetcdf(o.dataSpec);
    if (!opened) return makeUsageError("--field: " + opened.error().message);
    for (const auto& w : opened.value()->warnings()) spdlog::warn("{}", w);
    surface = std::move(opened.value());
  }
  auto field = volume::loadField(std::move(surface), *o.volume.field, o.volume.time);
  if (!field) return field.error();
  o.field = std::move(field.value());
  return Ok{};
}

}  // namespace

Status openDataOnce(ViewOptions& options) {
  if (options.dataset) return Ok{};
  auto opened = data::openDataOrFields(options.dataSpec, options.open);
  if (!opened) return opened.error();
  if (opened->fieldsOnly)
    if (auto s = useFieldsOnly(options, opened->volumeError); !s) return s;
  for (const auto& w : opened->dataset->warnings()) spdlog::warn("{}", w);
  options.dataset = std::shared_ptr<const data::Dataset>(std::move(opened->dataset));
  options.file = options.dataset;
  options.dataExtent =
      geo::geographicBounds(options.dataset->extent(), options.dataset->gridRotation());
  if (!options.fieldsOnly)
    resolveVariable(options.volume, *options.dataset);  // none asked for: the data's
  return resolveTime(options.volume, *options.dataset);
}

namespace {

// --level bricks: the file's bricks (volume::BrickSource), its levels built into the level cache
// for the steps drawn (one pass over the file; kept), and a level of at most kDefaultsBytes a
// step loaded for the transfer function's defaults and a slice's or section's values, placed as
// the file is.
constexpr std::size_t kDefaultsBytes = std::size_t(64) << 20;

Status openBricked(ViewOptions& o) {
  if (o.volume.format == volume::TextureFormat::R8)
    return makeUsageError("--level bricks: --format r8 is not paged (it is normalised over a "
                          "whole step); expected r16f or r32f");
  if (auto v = o.dataset->variable(o.volume.variable); !v)
    return makeUsageError("--var: " + v.error().message);
  auto source = volume::BrickSource::open(o.dataset, o.volume.variable);
  if (!source) return source.error();
  const volume::PageLayout& layout = source.value()->layout();
  // Refused before anything is read or built where the budget cannot hold the coarsest level.
  const std::size_t slots =
      volume::BrickPool::slotsOfBudget(layout, o.volume.format, o.levelBudgetBytes);
  if (const std::size_t least = volume::coarsestPages(layout).bricks.size(); least > slots)
    return makeError(fmt::format(
        "{}: even its coarsest level needs {} brick(s) of {:.3g} MB, more than the {} that {} "
        "holds",
        o.dataset->source(), least, double(layout.brickTexels() * sizeof(float)) / 1e6, slots,
        data::StepCacheBase::describeBudget()));
  // The transfer function's defaults (its range: percentiles of the values) from the finest
  // level within kDefaultsBytes a step: the coarsest level's averages are narrower than the
  // file's, and a range from them drew a 2000x2000 storm far too opaque (covered RMSE 43.7
  // against the file's reference, 10.4 for the level drawn whole).
  int defaultsLevel = layout.coarsest();
  for (int l = 0; l <= layout.coarsest(); ++l)
    if (layout.levels()[std::size_t(l)].grid.points() * sizeof(float) <= kDefaultsBytes) {
      defaultsLevel = l;
      break;
    }
  auto coarsest = data::levelDataset(o.dataset, defaultsLevel);
  if (!coarsest) return coarsest.error();
  const std::filesystem::path cache = data::levelCacheFolder();
  const std::size_t first = std::size_t(std::max(0.0, std::floor(o.volume.time)));
  for (std::size_t step = first; step <= std::min(first + 1, o.dataset->time().size() - 1); ++step)
    if (!cache.empty() && layout.coarsest() > 0)
      if (auto built = data::buildLevelCache(*o.dataset, o.volume.variable, step, 1, cache); !built)
        spdlog::info("level cache: {}; the levels are built from the file as bricks ask",
                     built.error().message);
  volume::VolumeRequest request = o.volume;
  request.closePoles = false;  // the pages sample the file's own rows
  // (No steps read ahead: the pages are what is drawn.)
  auto loaded = volume::loadVolume(coarsest.value(), request, volume::kNoReadAhead);
  if (!loaded) return loaded.error();
  loaded->placement = volume::placementFor(*o.dataset, o.volume.extent, {});
  o.dataExtent = volume::geographicExtent(loaded->placement);
  o.wholeLevel = coarsest.value();
  o.bricks = std::move(source.value());
  o.loaded = std::move(loaded.value());
  spdlog::info("{}: drawn from bricks of {}x{} cells, levels 0 .. {}", o.dataset->source(),
               volume::kPageCells, volume::kPageCells, layout.coarsest());
  return Ok{};
}

}  // namespace

Status openVolumeData(ViewOptions& options) {
  if (auto s = openDataOnce(options); !s) return s;
  if (options.volume.bricks &&
      (options.frame.layers.has(scene::Layer::Volume) || options.volume.slice ||
       options.volume.section)) {
    if (auto s = openBricked(options); !s) return s;
  } else if (options.frame.layers.has(scene::Layer::Volume) || options.volume.slice ||
      options.volume.section) {
    if (auto s = chooseVolumeLevel(options); !s) return s;
    auto loaded = volume::loadVolume(options.dataset, options.volume, options.stream);
    if (!loaded) return loaded.error();
    // (Of the whole grid, where only the part in view is drawn: the camera frames the data.)
    if (!options.level || !options.level->window)
      options.dataExtent = volume::geographicExtent(loaded->placement);
    options.loaded = std::move(loaded.value());
  }
  if (auto s = loadFieldOf(options); !s) return s;
  if (options.frame.layers.has(scene::Layer::Track)) {
    auto track = data::computeTrack(options.wholeLevel ? *options.wholeLevel : *options.dataset);
    if (track)
      options.track = std::move(track.value());
    else if (options.trackAsked)
      spdlog::warn("track: {}; no track drawn", track.error().message);
    else
      spdlog::info("no storm track: {}", track.error().message);
  }
  if (auto s = loadLines(options); !s) return s;
  return loadBarbs(options);
}

Status openData(const GlobeOptionsText& globeText, ViewOptions& options) {
  if (auto s = openVolumeData(options); !s) return s;
  auto globe = loadGlobe(globeText, options.frame.layers);
  if (!globe) return globe.error();
  options.globe = std::move(globe.value());
  return Ok{};
}

Status checkVolumeFits(const ViewOptions& o, const gl::Limits& limits) {
  // (Bricks are a pool's slots, within every GL's limit whatever the grid.)
  if (!o.loaded || o.bricks || limits.max3DTextureSize <= 0) return Ok{};
  const auto& p = o.loaded->placement;
  // (A lower limit from the environment, for tests on any GL: tests/bad_inputs.)
  const std::size_t most = textureLimitFor(std::size_t(limits.max3DTextureSize));
  if (p.nx <= most && p.ny <= most && p.nz <= most) return Ok{};
  const bool synthetic = o.dataSpec.rfind("synthetic:", 0) == 0;
  const std::string message = fmt::format(
      "{}: the grid {}x{}x{} exceeds this GPU's 3D texture limit of {} points per axis; "
      "expected {}",
      synthetic ? "--grid" : o.dataSpec, p.nx, p.ny, p.nz, most,
      synthetic ? "a grid within it" : "a file whose grid is within it (a subset, e.g. by ncks)");
  return synthetic ? Status(makeUsageError(message)) : Status(makeError(message));
}

Status checkFrameFits(int width, int height, const gl::Limits& limits, const std::string& option) {
  const double pixels = double(width) * double(height), gb = 1.0e9;
  const double gpu = pixels * double(scene::kFrameGpuBytesPerPixel);
  const double host = gpu + pixels * double(scene::kFrameHostBytesPerPixel);
  const std::string size = fmt::format("{} {}x{}", option, width, height);
  if (limits.freeVideoMemoryBytes > 0 && gpu > double(limits.freeVideoMemoryBytes))
    return makeUsageError(fmt::format(
        "{}: the frame's buffers need {:.2f} GB of video memory, this GPU has {:.2f} GB free; "
        "expected a smaller picture",
        size, gpu / gb, double(limits.freeVideoMemoryBytes) / gb));
  // Without a GPU of its own (llvmpipe) the buffers are host memory too.
  if (host > double(data::StepCacheBase::defaultBudget()))
    return makeUsageError(fmt::format(
        "{}: the frame needs {:.2f} GB of buffers, more than {}; expected a smaller picture", size,
        host / gb, data::StepCacheBase::describeBudget()));
  return Ok{};
}

Status applyField(const volume::LoadedField& field, scene::Renderer& renderer,
                  scene::FrameSettings& frame) {
  if (auto s = renderer.setField(field.grid, field.step, field.next); !s) return s;
  renderer.setFieldColours(field.transfer);
  frame.field = globe::FieldStyle{field.opacity, field.blend};
  return Ok{};
}

Status applyVolume(const ViewOptions& options, scene::Renderer& renderer,
                   scene::FrameSettings& frame) {
  applyGlobe(options.globe, renderer);
  if (options.tubes) renderer.setModels(withTubes(options.globe.models, options.tubes.get(), frame.exaggeration));
  if (options.track) {
    globe::Polyline line;
    for (const auto& p : options.track->points)
      line.points.push_back({p.longitudeDeg, p.latitudeDeg, globe::kOnTerrain});
    renderer.setOverlay(scene::Overlay::Track, {{0.0, {line}}});
    // A dot every step, the time label every 6.
    std::vector<scene::OverlayMark> marks;
    for (const auto& p : options.track->points)
      marks.push_back({p.longitudeDeg, p.latitudeDeg, globe::kOnTerrain,
                       p.step % 6 == 0 ? p.label : std::string(), true, 1});
    renderer.setMarks(scene::Overlay::Track, std::move(marks));
  }
  if (options.loaded) {
    const volume::LoadedVolume& v = *options.loaded;
    // (Bricks are drawn from the pool: applyPages, app/commands/headless.hpp.)
    if (!options.bricks) renderer.setVolume(v.steps, v.format, v.placement.wraps());
    renderer.setTransferFunction(v.transfer);
    frame.placement = v.placement;
    frame.rayCast = v.rayCast;
    frame.slice = v.slice;
    frame.section = v.section;
  }
  return options.field ? applyField(*options.field, renderer, frame) : Status(Ok{});
}

}  // namespace atmo::app
