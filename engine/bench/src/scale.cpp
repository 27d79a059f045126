#include "atmoglobe/bench/scale.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <functional>
#include <cmath>
#include <memory>
#include <optional>

#include "atmoglobe/core/large_buffer.hpp"
#include "atmoglobe/core/process_memory.hpp"
#include "atmoglobe/geo/earth.hpp"
#include "atmoglobe/reference/compare.hpp"
#include "atmoglobe/reference/reference_renderer.hpp"
#include "atmoglobe/volume/brick_pool.hpp"
#include "atmoglobe/volume/bricks.hpp"
#include "atmoglobe/volume/level_choice.hpp"
#include "atmoglobe/volume/polar_caps.hpp"
#include "atmoglobe/volume/volume_source.hpp"
#include "measuring.hpp"

namespace atmo::bench {

namespace {

const char* const kViewNames[] = {"far", "middle", "near"};

std::string viewName(std::size_t i, double km) {
  return fmt::format("{} {:.0f} km", i < 3 ? kViewNames[i] : "view", km);
}

// A grid of the suite opened, with what every row of it shares.
struct Grid {
  std::string spec, variable;  // --var, or the data's default
  std::shared_ptr<const data::Dataset> fine;
  volume::VolumePlacement placement;  // the file's whole grid
  volume::TransferFunction transfer;  // over the whole grid's range, for every row
  geo::Cartographic centre;           // where its transfer function shows the most
};

// The columns' centre of what @p tf shows in @p v (a level of @p level's grid): the mean of
// their positions weighted by the opacity each column adds up (a circular mean in longitude),
// so that the views look at the storm and not at the clear air beside it; the extent's centre
// where nothing shows.
geo::Cartographic shownCentre(const data::Dataset& level, const volume::PreparedVolume& v,
                              const volume::TransferFunction& tf) {
  const auto& table = tf.table();
  const double lo = tf.minValue(), span = std::max(tf.maxValue() - lo, 1e-300);
  const double last = double(table.size() - 1);
  double east = 0.0, north = 0.0, lat = 0.0, total = 0.0;
  // (A global grid closed to its poles has a row added at each, volume/polar_caps.hpp: the
  // level's rows are those after the south one.)
  const volume::PolarCaps caps = volume::polarCapsFor(level);
  const std::size_t south = caps.south ? 1 : 0, rows = level.latitude().size();
  const bool onLattice = level.lattice().has_value();
  for (std::size_t j = south; j < std::min(v.ny(), rows + south); ++j)
    for (std::size_t i = 0; i < v.nx(); ++i) {
      double w = 0.0;
      for (std::size_t k = 0; k < v.nz(); ++k) {
        const float x = v.values()[i + v.nx() * (j + v.ny() * k)];
        if (v.validityAt(i, j, k) < 0.5f || !(x == x)) continue;
        const double at = std::clamp((double(x) - lo) / span, 0.0, 1.0) * last;
        w += double(table[std::size_t(at + 0.5)].w);
      }
      // (A lattice's columns through its projection: geographic, as its turn is the identity.)
      const geo::Cartographic c =
          onLattice ? level.columnAt(i, j - south)
                    : geo::Cartographic{level.longitude().values[i],
                                        level.latitude().values[j - south], 0.0};
      const double lon = c.longitudeRadians, phi = c.latitudeRadians;
      east += w * std::cos(lon);
      north += w * std::sin(lon);
      lat += w * phi;
      total += w;
    }
  // (In the grid's own longitude and latitude: geographic where it is about a rotated pole.)
  const geo::GridRotation& turn = level.gridRotation();
  if (!(total > 0.0))
    return turn.earthOf(geo::Cartographic{level.extent().centerLongitudeRadians(),
                                          level.extent().centerLatitudeRadians(), 0.0});
  return turn.earthOf(geo::Cartographic{std::atan2(north, east), lat / total, 0.0});
}

volume::VolumeRequest requestOf(const ScaleRequest& r, const Grid& g) {
  volume::VolumeRequest v;
  v.variable = g.variable;
  v.time = r.time;
  v.transfer = r.transfer;
  return v;
}

// The budget of the level the transfer function's range is taken from: the whole grid at the
// finest level within it (a 3600x1800x60 grid's level 3), whose averages keep the field's range
// within a few per cent where the coarsest level's would flatten its peaks.
constexpr std::size_t kTransferBudgetBytes = std::size_t(256) << 20;

// DATA opened; its transfer function from the whole grid at a level within
// kTransferBudgetBytes, so that each row and its reference draw one function whatever level
// they are at.
Result<Grid> openGrid(const std::string& spec, const ScaleRequest& r) {
  auto dataset = data::openDataset(spec, r.open);
  if (!dataset) return dataset.error();
  Grid g;
  g.spec = spec;
  g.fine = std::shared_ptr<const data::Dataset>(std::move(dataset.value()));
  g.variable = r.variable.empty() ? data::defaultVariable(*g.fine) : r.variable;
  if (auto v = g.fine->variable(g.variable); !v) return makeUsageError("--var: " + v.error().message);
  g.placement = volume::placementFor(*g.fine, std::nullopt, volume::polarCapsFor(*g.fine, std::nullopt));
  auto whole = volume::datasetAtLevel(
      g.fine, volume::LevelLimits::of(kTransferBudgetBytes, volume::kPictureBytesPerPoint,
                                       r.limits.mostAxisPoints));
  if (!whole) return whole.error();
  auto loaded = volume::loadVolume(whole->dataset, requestOf(r, g));
  if (!loaded) return loaded.error();
  g.transfer = loaded->transfer;
  g.centre = shownCentre(*whole->dataset, *loaded->steps.current, g.transfer);
  return g;
}

// The grid drawn for @p views at @p pixelError (as render chooses), or at the file's own
// points over the part in view (@p forced 0: the reference).
Result<std::pair<volume::LoadedVolume, volume::LevelChoice>> loadFor(
    const Grid& g, const ScaleRequest& r, const geo::Camera& camera, double pixelError,
    std::optional<int> forced) {
  const volume::ViewNeed need{camera, g.placement, r.exaggeration, pixelError, true};
  auto levelled = volume::datasetAtLevel(
      g.fine, r.limits, {need}, forced);
  if (!levelled) return levelled.error();
  auto loaded = volume::loadVolume(levelled->dataset, requestOf(r, g));
  if (!loaded) return loaded.error();
  return std::pair{std::move(loaded.value()), levelled->choice};
}

// The camera of the pixel-filtered comparison: @p s times the size, the same frustum.
geo::Camera supersampled(const geo::Camera& camera, int s) {
  return camera.resized(camera.widthPx() * s, camera.heightPx() * s);
}

// The reference of one view: the file's own points over the part in view, and the same
// drawn at the supersampled size and averaged down (empty without supersampling).
struct ViewReference {
  io::Image picture, background, filtered;
  std::size_t points = 0;
};

Result<ViewReference> referenceOf(const Grid& g, const ScaleRequest& r, const geo::Camera& camera) {
  auto full = loadFor(g, r, camera, volume::kDefaultPixelError, 0);
  if (!full) return full.error();
  const volume::LoadedVolume& v = full->first;
  const reference::ReferenceScene scene =
      comparisonScene(v, g.transfer, volume::TextureFormat::R32F);
  ViewReference ref;
  ref.picture = reference::render(camera, scene, r.exaggeration, {});
  ref.background = reference::renderBackground(camera, scene);
  if (r.supersample > 1)
    ref.filtered = io::downsample(
        reference::render(supersampled(camera, r.supersample), scene, r.exaggeration, {}),
        r.supersample);
  ref.points = v.placement.nx * v.placement.ny * v.placement.nz;
  return ref;  // (its step's buffer is let go by the caller: the rows' memory is their own)
}

using Clock = std::chrono::steady_clock;

// A row's measurements once its picture is set up in @p renderer to be drawn with @p frame:
// the first picture (timed from @p start, reading from @p readBefore), then its frames, its
// error against @p ref and the process's memory.
Status measureFrames(scene::Renderer& renderer, const ScaleRequest& r, const geo::Camera& camera,
                     const scene::FrameSettings& frame, const ViewReference& ref,
                     Clock::time_point start, std::uint64_t readBefore, ScaleRow& row) {
  if (auto s = renderer.render(camera, frame); !s) return s;
  (void)renderer.passTimes(true);  // the first picture is on the screen
  row.secondsToPicture = std::chrono::duration<double>(Clock::now() - start).count();
  row.bytesRead = data::bytesRead() - readBefore;
  auto times = timeFrames(renderer, camera, frame, r.frames);
  if (!times) return times.error();
  row.gpuMs = times->gpuMedian;
  row.frameMs = times->wallMedian;
  auto error = reference::compare(renderer.readOutput(), ref.picture, &ref.background);
  if (!error) return error.error();
  row.error = error.value();
  if (r.supersample > 1) {
    if (auto s = renderer.render(supersampled(camera, r.supersample), frame); !s) return s;
    auto filtered = reference::compare(io::downsample(renderer.readOutput(), r.supersample),
                                       ref.filtered, &ref.background);
    if (!filtered) return filtered.error();
    row.filteredError = filtered.value();
  }
  row.residentBytes = residentBytes();
  row.peakResidentBytes = peakResidentBytes();
  return Ok{};
}

// One row: the picture asked for and drawn (timed from the ask), then its frames.
Result<ScaleRow> measureRow(scene::Renderer& renderer, const Grid& g, const ScaleRequest& r,
                            const geo::Camera& camera, double pixelError,
                            const ViewReference& ref) {
  ScaleRow row;
  const std::uint64_t readBefore = data::bytesRead();
  const auto start = Clock::now();
  auto drawn = loadFor(g, r, camera, pixelError, std::nullopt);
  if (!drawn) return drawn.error();
  const volume::LoadedVolume& v = drawn->first;
  renderer.setVolume(v.steps, volume::TextureFormat::R32F, v.placement.wraps());
  // (The default ray cast, as render draws it.)
  const scene::FrameSettings frame =
      volumeFrame(v.placement, r.exaggeration, volume::RayCastSettings{});
  if (auto s = measureFrames(renderer, r, camera, frame, ref, start, readBefore, row); !s)
    return s.error();
  const volume::LevelChoice& choice = drawn->second;
  row.level = choice.level;
  row.window = choice.window.has_value();
  row.drawnNx = v.placement.nx;
  row.drawnNy = v.placement.ny;
  row.drawnNz = v.placement.nz;
  return row;
}

// The same drawn from bricks (render --level bricks): a pool of its own, within the budget of
// r.limits, filled with what the view needs at @p pixelError, refined where the transfer
// function shows detail ("bricks") or by the pixel rule alone ("bricks-pixels").
Result<ScaleRow> measureBricksRow(scene::Renderer& renderer, const Grid& g, const ScaleRequest& r,
                                  const geo::Camera& camera, double pixelError,
                                  const ViewReference& ref, bool byDetail) {
  ScaleRow row;
  row.drawing = byDetail ? "bricks" : "bricks-pixels";
  const std::uint64_t readBefore = data::bytesRead();
  const auto start = Clock::now();
  auto source = volume::BrickSource::open(g.fine, g.variable);
  if (!source) return source.error();
  const volume::PageLayout& layout = source.value()->layout();
  const volume::VolumePlacement placement = volume::placementFor(*g.fine, std::nullopt, {});
  const std::size_t most = volume::BrickPool::slotsOfBudget(layout, volume::TextureFormat::R32F,
                                                            std::size_t(r.limits.budgetBytes));
  const volume::ViewNeed need{camera, placement, r.exaggeration, pixelError, true};
  auto choice = volume::choosePages(layout, *g.fine, need, most);
  if (!choice) return choice.error();
  renderer.dropPages(true);  // a row's pool starts empty
  auto pool = renderer.brickPool(layout, volume::TextureFormat::R32F,
                                 byDetail ? most : std::min(most, choice->bricks.size()));
  if (!pool) return pool.error();
  pool.value()->beginFrame();
  const volume::ShownSteps shown = volume::ShownSteps::at(std::floor(r.time), g.fine->time().size());
  auto loaded = volume::loadRefined(*pool.value(), *source.value(), std::move(choice.value()), shown,
                                    need, byDetail ? &g.transfer : nullptr, {}, most);
  if (!loaded) return loaded.error();
  renderer.showPages(loaded->choice, shown.step);
  choice = loaded->choice;
  const scene::FrameSettings frame = volumeFrame(placement, r.exaggeration, volume::RayCastSettings{});
  if (auto s = measureFrames(renderer, r, camera, frame, ref, start, readBefore, row); !s)
    return s.error();
  renderer.dropPages(true);
  row.level = layout.coarsest();
  for (std::uint8_t l : choice->levelOf) row.level = std::min(row.level, int(l));
  row.bricks = choice->bricks.size();
  row.bricksPixelError = choice->pixelError;
  row.drawnNx = placement.nx;
  row.drawnNy = placement.ny;
  row.drawnNz = placement.nz;
  return row;
}

}  // namespace

std::vector<geo::LookAt> scaleViews(const geo::Cartographic& target, const std::vector<double>& km) {
  std::vector<geo::LookAt> views;
  for (double d : km) {
    geo::LookAt look;
    look.longitudeRadians = target.longitudeRadians;
    look.latitudeRadians = target.latitudeRadians;
    look.rangeMeters = d * 1000.0;
    look.headingRadians = geo::radians(20.0);
    look.pitchRadians = geo::radians(-60.0);
    views.push_back(look);
  }
  return views;
}

Result<std::vector<ScaleRow>> runScale(scene::Renderer& renderer, const ScaleRequest& request,
                                       const ScaleProgress& progress) {
  if (request.data.empty())
    return makeUsageError("--suite scale: expected grids to draw (--scale-data FILE,...)");
  // (Far to near, whatever order --distances gave: the views are named so.)
  ScaleRequest r = request;
  std::sort(r.distancesKm.begin(), r.distancesKm.end(), std::greater<>());
  std::vector<ScaleRow> rows;
  const std::size_t total =
      r.data.size() * r.distancesKm.size() * r.pixelErrors.size() * r.drawings.size();
  std::optional<geo::Cartographic> target;
  for (const std::string& spec : r.data) {
    auto grid = openGrid(spec, r);
    if (!grid) return grid.error();
    if (!target) target = grid->centre;
    const auto looks = scaleViews(*target, r.distancesKm);
    renderer.setTransferFunction(grid->transfer);
    for (std::size_t i = 0; i < looks.size(); ++i) {
      const geo::Camera camera = geo::Camera::fromLookAt(looks[i], r.widthPx, r.heightPx,
                                                         r.verticalFovRadians, r.exaggeration);
      auto ref = referenceOf(*grid, r, camera);
      if (!ref) return ref.error();
      dropRecycledFloats();  // the reference's step, kept for a read of its size
      for (double e : r.pixelErrors)
        for (const std::string& drawing : r.drawings) {
        auto row = drawing.starts_with("bricks")
                       ? measureBricksRow(renderer, *grid, r, camera, e, ref.value(), drawing == "bricks")
                                       : measureRow(renderer, *grid, r, camera, e, ref.value());
        if (!row) return row.error();
        row->data = spec;
        row->nx = grid->placement.nx;
        row->ny = grid->placement.ny;
        row->nz = grid->placement.nz;
        row->view = viewName(i, r.distancesKm[i]);
        row->distanceKm = r.distancesKm[i];
        row->pixelError = e;
        row->exaggeration = r.exaggeration;
        row->referencePoints = ref->points;
        rows.push_back(std::move(row.value()));
        if (progress) progress(rows.size(), total, rows.back());
      }
    }
  }
  return rows;
}

std::string scaleCsv(const std::vector<ScaleRow>& rows) {
  std::string out =
      "data,nx,ny,nz,view,distance_km,pixel_error,k,level,window,drawn_nx,drawn_ny,drawn_nz,"
      "drawn_points,bytes_read,seconds_to_picture,gpu_ms,frame_ms,resident_bytes,"
      "peak_resident_bytes,reference_points,covered_pixels,rmse_covered,p99_covered,"
      "max_covered,rmse,filtered_rmse_covered,filtered_p99_covered,filtered_max_covered,"
      "drawing,bricks,bricks_pixel_error\n";
  for (const ScaleRow& w : rows)
    out += fmt::format(
        "{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{:.3f},{:.2f},{:.2f},{},{},{},{},{:.4f},{:.1f},"
        "{:.1f},{:.4f},{:.4f},{:.1f},{:.1f},{},{},{:.3g}\n",
        w.data, w.nx, w.ny, w.nz, w.view, w.distanceKm, w.pixelError, w.exaggeration, w.level,
        w.window ? 1 : 0, w.drawnNx, w.drawnNy, w.drawnNz, w.drawnNx * w.drawnNy * w.drawnNz,
        w.bytesRead, w.secondsToPicture, w.gpuMs, w.frameMs, w.residentBytes,
        w.peakResidentBytes, w.referencePoints, w.error.coveredPixels, w.error.rmseCovered,
        w.error.p99Covered, w.error.maxCovered, w.error.rmse, w.filteredError.rmseCovered,
        w.filteredError.p99Covered, w.filteredError.maxCovered, w.drawing, w.bricks,
        w.bricksPixelError);
  return out;
}

namespace {

// The target on the far view: the largest grid's frame within 1.5× the smallest's, at
// 1 px (or the first error asked where 1 px was not).
std::string farViewLine(const std::vector<ScaleRow>& rows, const std::string& drawing) {
  if (rows.empty()) return {};
  const double e = std::any_of(rows.begin(), rows.end(),
                               [](const ScaleRow& w) { return w.pixelError == 1.0; })
                       ? 1.0
                       : rows.front().pixelError;
  const ScaleRow *smallest = nullptr, *largest = nullptr;
  const auto columns = [](const ScaleRow& w) { return w.nx * w.ny; };
  for (const ScaleRow& w : rows) {
    if (w.pixelError != e || w.view.rfind(kViewNames[0], 0) != 0 || w.drawing != drawing) continue;
    if (!smallest || columns(w) < columns(*smallest)) smallest = &w;
    if (!largest || columns(w) > columns(*largest)) largest = &w;
  }
  if (!smallest || !largest || smallest == largest) return {};
  return fmt::format(
      "Far view at {} px, {}: the {}x{} grid's frame takes {:.1f} ms, {:.2f}x the {}x{} grid's "
      "{:.1f} ms (target: at most 1.5x); first picture {:.2f} s against {:.2f} s.\n\n",
      e, drawing, largest->nx, largest->ny, largest->frameMs, largest->frameMs / smallest->frameMs,
      smallest->nx, smallest->ny, smallest->frameMs, largest->secondsToPicture,
      smallest->secondsToPicture);
}

}  // namespace

std::string scaleMarkdown(const std::vector<ScaleRow>& rows, const std::string& renderer) {
  std::string out = fmt::format(
      "# bench --suite scale\n\nRenderer: {}. Every row is the picture `render` draws for the "
      "view at that screen-space error (the level and the part in view chosen by "
      "volume/level_choice.hpp), timed from the ask; its error is against the CPU reference of "
      "the file's own points over the same view (8-bit units, over the pixels the data "
      "covers).\n\n",
      renderer);
  for (const char* drawing : {"levels", "bricks-pixels", "bricks"}) out += farViewLine(rows, drawing);
  // The worst at 1 px, one ray a pixel and pixel-filtered.
  const auto worst = [&](bool filtered, const std::string& drawing) {
    double rmse = -1.0, p99 = 0.0;
    for (const ScaleRow& w : rows) {
      const reference::ImageError& e = filtered ? w.filteredError : w.error;
      if (w.pixelError != 1.0 || !e.enoughCoverage() || w.drawing != drawing) continue;
      rmse = std::max(rmse, e.rmseCovered);
      p99 = std::max(p99, e.p99Covered);
    }
    return std::pair{rmse, p99};
  };
  for (const char* drawing : {"levels", "bricks-pixels", "bricks"})
    for (const bool filtered : {false, true})
      if (const auto [rmse, p99] = worst(filtered, drawing); rmse >= 0.0)
        out += fmt::format(
            "At 1 px, {}, {}, the worst covered RMSE is {:.2f} and the worst p99 {:.0f} "
            "(targets: at most 0.5 and 8).\n\n",
            drawing, filtered ? "both pictures pixel-filtered" : "one ray a pixel", rmse, p99);
  out +=
      "| grid | view | px | drawing | level | drawn | window | read MB | first picture s | frame ms "
      "| GPU ms | resident MB | covered RMSE | p99 | max | filtered RMSE | p99 |\n"
      "| --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- "
      "| --- | --- |\n";
  for (const ScaleRow& w : rows)
    out += fmt::format(
        "| {}x{}x{} | {} | {} | {} | {} | {} | {} | {:.1f} | {:.2f} | {:.1f} | {:.1f} | {:.0f} | "
        "{} | {} | {} | {} | {} |\n",
        w.nx, w.ny, w.nz, w.view, w.pixelError,
        w.drawing.starts_with("bricks") && w.bricksPixelError > w.pixelError
            ? fmt::format("{} (at {:.2g} px)", w.drawing, w.bricksPixelError)
            : w.drawing,
        w.drawing.starts_with("bricks") ? fmt::format("{} ..", w.level) : fmt::format("{}", w.level),
        w.drawing.starts_with("bricks") ? fmt::format("{} bricks", w.bricks)
                              : fmt::format("{}x{}x{}", w.drawnNx, w.drawnNy, w.drawnNz),
        w.window ? "yes" : "no", double(w.bytesRead) / 1e6, w.secondsToPicture, w.frameMs,
        w.gpuMs, double(w.residentBytes) / 1e6,
        w.error.enoughCoverage() ? fmt::format("{:.2f}", w.error.rmseCovered) : "-",
        w.error.enoughCoverage() ? fmt::format("{:.0f}", w.error.p99Covered) : "-",
        w.error.enoughCoverage() ? fmt::format("{:.0f}", w.error.maxCovered) : "-",
        w.filteredError.enoughCoverage() ? fmt::format("{:.2f}", w.filteredError.rmseCovered) : "-",
        w.filteredError.enoughCoverage() ? fmt::format("{:.0f}", w.filteredError.p99Covered) : "-");
  return out;
}

}  // namespace atmo::bench
