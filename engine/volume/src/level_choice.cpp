#include "atmoglobe/volume/level_choice.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

#include "atmoglobe/geo/earth.hpp"

namespace atmo::volume {

LevelLimits LevelLimits::of(std::size_t budgetBytes, std::size_t bytesPerPoint,
                            std::size_t mostAxisPoints) {
  const double usable = double(budgetBytes) * (1.0 - kLevelBaseShare);
  return {std::size_t(usable / double(std::max<std::size_t>(bytesPerPoint, 1))), mostAxisPoints,
          double(budgetBytes)};
}

bool LevelLimits::fits(const data::LevelGrid& g) const {
  return g.points() <= mostPoints && g.x.points <= mostAxisPoints && g.y.points <= mostAxisPoints &&
         g.z.points <= mostAxisPoints;
}

namespace {

bool insideVolume(const glm::dvec3& p, const VolumePlacement& placement, double k) {
  const geo::Cartographic c = geo::toCartographic(p, k);
  return c.heightMeters >= placement.bottomMeters && c.heightMeters <= placement.topMeters &&
         placement.extent.contains(c.longitudeRadians, c.latitudeRadians);
}

// The ray's parameters [enter, leave] within the sphere of radius @p r, if it meets it.
std::optional<std::pair<double, double>> throughSphere(const glm::dvec3& origin,
                                                       const glm::dvec3& d, double r) {
  const double b = glm::dot(origin, d);
  const double c = glm::dot(origin, origin) - r * r;
  const double disc = b * b - c;
  if (disc < 0.0) return std::nullopt;
  const double s = std::sqrt(disc);
  return std::pair{-b - s, -b + s};
}

}  // namespace

std::optional<NearestPoint> nearestVisiblePoint(const geo::Camera& camera,
                                                const VolumePlacement& placement, double k) {
  const glm::dvec3 eye = camera.positionMeters();
  const double top = geo::kEarthRadiusMeters + placement.topMeters * k;
  const double bottom = geo::kEarthRadiusMeters + placement.bottomMeters * k;
  std::optional<NearestPoint> best;
  // A point in the volume, and a distance no more than the nearest one's on its ray.
  const auto offer = [&](const glm::dvec3& p, double d) {
    if (!best || d < best->meters)
      best = NearestPoint{d, geo::toCartographic(p, k).latitudeRadians};
  };
  // Rays through a lattice of the picture, each from where it enters the top shell.
  constexpr int kRaysX = 33, kRaysY = 19;
  constexpr double kStepRatio = 1.02;
  const double w = double(camera.widthPx()), h = double(camera.heightPx());
  for (int iy = 0; iy < kRaysY; ++iy)
    for (int ix = 0; ix < kRaysX; ++ix) {
      const glm::dvec3 d =
          camera.rayDirection(w * double(ix) / (kRaysX - 1), h * double(iy) / (kRaysY - 1));
      const auto shell = throughSphere(eye, d, top);
      if (!shell || shell->second <= 0.0) continue;
      // The ray ends where it meets the bottom shell (the volume lies above it).
      double end = shell->second;
      if (const auto ground = throughSphere(eye, d, bottom); ground && ground->first > 0.0)
        end = std::min(end, ground->first);
      double t = std::max(shell->first, std::max(camera.nearMeters(), 1.0));
      for (; t <= end; t = std::max(t * kStepRatio, t + 1.0)) {
        const glm::dvec3 p = eye + d * t;
        if (insideVolume(p, placement, k)) {
          // The volume begins somewhere after the last step outside it.
          offer(p, std::max(t / kStepRatio, shell->first));
          break;
        }
      }
      // Where the ray's last step passes the end, its end itself.
      if (t > end && end > 0.0 && insideVolume(eye + d * end, placement, k))
        offer(eye + d * end, end / kStepRatio);
    }
  // The extent's points (a volume smaller than the rays' spacing), where they are in view and
  // not behind the Earth (the sphere below the volume's bottom, less a margin for the chord).
  const double earth = geo::kEarthRadiusMeters + std::min(placement.bottomMeters, 0.0) * k - 100.0;
  const auto hidden = [&](const glm::dvec3& p) {
    const glm::dvec3 d = glm::normalize(p - eye);
    const auto hit = throughSphere(eye, d, earth);
    return hit && hit->first > 0.0 && hit->first < glm::length(p - eye);
  };
  constexpr int kLattice = 17;
  const geo::GeoExtent& e = placement.extent;
  for (const double height : {placement.bottomMeters, placement.topMeters})
    for (int j = 0; j < kLattice; ++j)
      for (int i = 0; i < kLattice; ++i) {
        const double lon = e.westRadians() + e.widthRadians() * double(i) / (kLattice - 1);
        const double lat = e.southRadians() + e.heightRadians() * double(j) / (kLattice - 1);
        const glm::dvec3 p = geo::toCartesian({lon, lat, height}, k);
        const glm::dvec3 px = camera.projectToPixel(p);
        if (px.z > 0.0 && px.x >= 0.0 && px.x <= w && px.y >= 0.0 && px.y <= h && !hidden(p))
          offer(p, glm::length(p - eye));
      }
  // The camera inside the volume: it is the nearest point.
  if (insideVolume(eye, placement, k))
    best = NearestPoint{0.0, geo::toCartographic(eye, k).latitudeRadians};
  return best;
}

double voxelPixels(const data::LevelGrid& g, const VolumePlacement& placement,
                   const geo::Camera& camera, double k, const NearestPoint& at) {
  const auto cells = [](const data::LevelAxis& a) {
    return double(std::max<std::size_t>(a.wraps ? a.points : a.points - 1, 1));
  };
  // The mean cell of each axis (a non-uniform axis' cells are near it: Gaussian latitudes,
  // stretched levels within a few times), east at the point's latitude.
  const double r = geo::kEarthRadiusMeters;
  const double east =
      r * std::cos(at.latitudeRadians) * placement.extent.widthRadians() / cells(g.x);
  const double north = r * placement.extent.heightRadians() / cells(g.y);
  const double up = (placement.topMeters - placement.bottomMeters) * k / cells(g.z);
  const double size = std::max({east, north, up});
  const double pixelRadians = 2.0 * std::tan(0.5 * camera.verticalFovRadians()) / camera.heightPx();
  return size / (std::max(at.meters, 1e-3) * pixelRadians);
}

Result<LevelChoice> chooseLevel(const data::Dataset& fine, const LevelLimits& limits,
                                const std::optional<ViewNeed>& view) {
  const int coarsest = data::coarsestLevel(fine);
  LevelChoice c;
  c.finestFitting = -1;
  for (int level = 0; level <= coarsest; ++level)
    if (limits.fits(data::LevelGrid::of(fine, level))) {
      c.finestFitting = level;
      break;
    }
  if (c.finestFitting < 0) {
    const data::LevelGrid g = data::LevelGrid::of(fine, coarsest);
    return makeError(fmt::format(
        "{}: even its coarsest level ({}, {}x{}x{} points) needs more than the memory budget "
        "of {:.2f} GB allows ({} points a step, {} per axis); expected a larger "
        "--memory-budget",
        fine.source(), coarsest, g.x.points, g.y.points, g.z.points, limits.budgetBytes / 1e9,
        limits.mostPoints, limits.mostAxisPoints));
  }
  c.level = c.finestFitting;
  // A grid whose file level fits whole is drawn as it is: one set of bricks at level 0, the
  // picture it always was; the view is not even looked at (the view coarsens only what could
  // not be drawn whole).
  if (view && c.finestFitting > 0) {
    const auto near = nearestVisiblePoint(view->camera, view->placement, view->exaggeration);
    if (!near) {
      c.wanted = coarsest;  // nothing of it is in view
    } else {
      c.nearestMeters = near->meters;
      c.wanted = 0;
      // The coarsest level whose voxel is still within the error (each level coarser grows it).
      for (int level = 1; level <= coarsest; ++level) {
        const double px = voxelPixels(data::LevelGrid::of(fine, level), view->placement,
                                      view->camera, view->exaggeration, *near);
        if (px > view->pixelError) break;
        c.wanted = level;
      }
    }
    c.level = std::max(c.level, c.wanted);
    if (near)
      c.voxelPixels = voxelPixels(data::LevelGrid::of(fine, c.level), view->placement, view->camera,
                                  view->exaggeration, *near);
  }
  c.grid = data::LevelGrid::of(fine, c.level);
  return c;
}

std::string LevelChoice::describe(const data::Dataset& fine) const {
  const std::string drawn = fmt::format("{}x{}x{}", grid.x.points, grid.y.points, grid.z.points);
  const std::string file = fmt::format("{}x{}x{}", fine.longitude().size(), fine.latitude().size(),
                                       fine.vertical().size());
  if (level == 0)
    return fmt::format("{}: drawn at level 0, the file's {} points", fine.source(), file);
  const std::string why =
      level == finestFitting && (wanted < 0 || wanted < level)
          ? "the finest whole level within the memory budget and texture limit"
          : fmt::format("the coarsest whose voxels are within the pixel error at {:.0f} m",
                        nearestMeters);
  return fmt::format("{}: drawn at level {} ({} points of the file's {}): {}{}", fine.source(),
                     level, drawn, file, why,
                     voxelPixels > 0.0
                         ? fmt::format("; its voxels are {:.2f} px where nearest", voxelPixels)
                         : std::string());
}

Result<LevelledDataset> datasetAtLevel(std::shared_ptr<const data::Dataset> fine,
                                       const LevelLimits& limits,
                                       const std::optional<ViewNeed>& view,
                                       std::optional<int> forced) {
  LevelChoice choice;
  if (forced) {
    choice.level = choice.finestFitting = *forced;
    choice.grid = data::LevelGrid::of(*fine, *forced);
  } else {
    auto chosen = chooseLevel(*fine, limits, view);
    if (!chosen) return chosen.error();
    choice = std::move(chosen.value());
  }
  auto levelled = data::levelDataset(std::move(fine), choice.level);
  if (!levelled) return levelled.error();
  return LevelledDataset{std::move(levelled.value()), std::move(choice)};
}

}  // namespace atmo::volume
