#include "atmoglobe/volume/level_choice.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <tuple>

#include "atmoglobe/data/window.hpp"
#include "atmoglobe/geo/earth.hpp"

namespace atmo::volume {

LevelLimits LevelLimits::of(std::size_t budgetBytes, std::size_t bytesPerPoint,
                            std::size_t mostAxisPoints) {
  const double usable = double(budgetBytes) * (1.0 - kLevelBaseShare);
  return {std::size_t(usable / double(std::max<std::size_t>(bytesPerPoint, 1))), mostAxisPoints,
          double(budgetBytes)};
}

bool LevelLimits::fits(const data::LevelGrid& g) const {
  return fits(g.x.points, g.y.points, g.z.points);
}

bool LevelLimits::fits(std::size_t nx, std::size_t ny, std::size_t nz) const {
  return nx * ny * nz <= mostPoints && nx <= mostAxisPoints && ny <= mostAxisPoints &&
         nz <= mostAxisPoints;
}

namespace {

constexpr double kTwoPi = 2.0 * geo::kPi;

bool insideVolume(const glm::dvec3& p, const VolumePlacement& placement, double k) {
  const geo::Cartographic c = geo::toCartographic(p, k);
  return c.heightMeters >= placement.bottomMeters && c.heightMeters <= placement.topMeters &&
         onGrid(placement, c);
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

namespace {

// Calls @p visit(p, before) at the steps of rays through an @p nx × @p ny lattice of the picture
// that lie in the volume, each ray stepped @p stepRatio further at a time from where it enters
// the top shell to where it meets the bottom one (before: the step before's distance, the
// nearest the volume can begin there), and at the ray's end where that lies in the volume; with
// @p firstOnly, a ray's first such step only.
template <typename Visit>
void walkRays(const geo::Camera& camera, const VolumePlacement& placement, double k, int nx,
              int ny, bool firstOnly, const Visit& visit, double stepRatio = 1.02) {
  const glm::dvec3 eye = camera.positionMeters();
  const double top = geo::kEarthRadiusMeters + placement.topMeters * k;
  const double bottom = geo::kEarthRadiusMeters + placement.bottomMeters * k;
  const double w = double(camera.widthPx()), h = double(camera.heightPx());
  for (int iy = 0; iy < ny; ++iy)
    for (int ix = 0; ix < nx; ++ix) {
      const glm::dvec3 d = camera.rayDirection(w * double(ix) / (nx - 1), h * double(iy) / (ny - 1));
      const auto shell = throughSphere(eye, d, top);
      if (!shell || shell->second <= 0.0) continue;
      // The ray ends where it meets the bottom shell (the volume lies above it).
      double end = shell->second;
      if (const auto ground = throughSphere(eye, d, bottom); ground && ground->first > 0.0)
        end = std::min(end, ground->first);
      double t = std::max(shell->first, std::max(camera.nearMeters(), 1.0));
      bool found = false;
      for (; t <= end; t = std::max(t * stepRatio, t + 1.0)) {
        const glm::dvec3 p = eye + d * t;
        if (insideVolume(p, placement, k)) {
          // The volume begins somewhere after the last step outside it.
          visit(p, std::max(t / stepRatio, shell->first));
          found = true;
          if (firstOnly) break;
        }
      }
      // Where the ray's last step passes the end, its end itself.
      if ((!found || !firstOnly) && t > end && end > 0.0 &&
          insideVolume(eye + d * end, placement, k))
        visit(eye + d * end, end / stepRatio);
    }
}

// Calls @p visit(p, distance) at the points of a 17×17 lattice of the extent on both shells,
// corners included, that are in view and not behind the Earth (the sphere below the volume's
// bottom, less a margin for the chord): a volume smaller than the rays' spacing.
template <typename Visit>
void visitExtentLattice(const geo::Camera& camera, const VolumePlacement& placement, double k,
                        const Visit& visit) {
  const glm::dvec3 eye = camera.positionMeters();
  const double w = double(camera.widthPx()), h = double(camera.heightPx());
  const double earth = geo::kEarthRadiusMeters + std::min(placement.bottomMeters, 0.0) * k - 100.0;
  const auto hidden = [&](const glm::dvec3& p) {
    const glm::dvec3 d = glm::normalize(p - eye);
    const auto hit = throughSphere(eye, d, earth);
    return hit && hit->first > 0.0 && hit->first < glm::length(p - eye);
  };
  constexpr int kLattice = 17;
  for (const double height : {placement.bottomMeters, placement.topMeters})
    for (int j = 0; j < kLattice; ++j)
      for (int i = 0; i < kLattice; ++i) {
        const glm::dvec3 p = geo::toCartesian(
            gridAxesAt(placement, double(i) / (kLattice - 1), double(j) / (kLattice - 1), height), k);
        const glm::dvec3 px = camera.projectToPixel(p);
        if (px.z > 0.0 && px.x >= 0.0 && px.x <= w && px.y >= 0.0 && px.y <= h && !hidden(p))
          visit(p, glm::length(p - eye));
      }
}

// The fractional point index of @p value on an ascending axis, clamped to it; on a wrapping
// longitude, in [0, n) with the last cell running on to the first point a turn later.
double fractionalIndex(const data::Axis& a, double value) {
  const std::vector<double>& v = a.values;
  if (v.size() < 2) return 0.0;
  double x = value;
  if (a.wraps) {
    x = v.front() + std::fmod(std::fmod(value - v.front(), kTwoPi) + kTwoPi, kTwoPi);
    if (x >= v.back()) {
      const double cell = v.front() + kTwoPi - v.back();
      return double(v.size() - 1) + std::min((x - v.back()) / std::max(cell, 1e-30), 1.0);
    }
  } else if (std::abs(value - v.front()) > geo::kPi && v.back() - v.front() <= kTwoPi) {
    // A longitude a turn away from the axis' (an axis past 180°, a point given before it).
    x = v.front() + std::fmod(std::fmod(value - v.front(), kTwoPi) + kTwoPi, kTwoPi);
  }
  if (x <= v.front()) return 0.0;
  if (x >= v.back()) return double(v.size() - 1);
  const auto it = std::upper_bound(v.begin(), v.end(), x);
  const auto j = std::size_t(it - v.begin()) - 1;
  return double(j) + (x - v[j]) / (v[j + 1] - v[j]);
}

}  // namespace

std::optional<NearestPoint> nearestVisiblePoint(const geo::Camera& sceneCamera,
                                                const VolumePlacement& placement, double k) {
  // In the grid's axes, where its extent is a lon/lat box (the latitude below is the grid's,
  // the one its cells' width follows).
  const geo::Camera camera = inGridAxes(sceneCamera, placement);
  const glm::dvec3 eye = camera.positionMeters();
  std::optional<NearestPoint> best;
  // A point in the volume, and a distance no more than the nearest one's on its ray.
  const auto offer = [&](const glm::dvec3& p, double d) {
    if (!best || d < best->meters)
      best = NearestPoint{d, geo::toCartographic(p, k).latitudeRadians};
  };
  walkRays(camera, placement, k, 33, 19, true, offer);
  visitExtentLattice(camera, placement, k, offer);
  // The camera inside the volume: it is the nearest point.
  if (insideVolume(eye, placement, k))
    best = NearestPoint{0.0, geo::toCartographic(eye, k).latitudeRadians};
  return best;
}

std::optional<VisibleBox> visibleBox(const data::Dataset& fine, const geo::Camera& camera,
                                   const VolumePlacement& placement, double k) {
  return visibleBox(fine, std::vector<ViewNeed>{ViewNeed{camera, placement, k}});
}

std::optional<VisibleBox> visibleBox(const data::Dataset& fine, const std::vector<ViewNeed>& views) {
  std::vector<double> xs;
  double y0 = HUGE_VAL, y1 = -HUGE_VAL;
  for (const ViewNeed& v : views) {
    const double k = v.exaggeration;
    const auto add = [&](const glm::dvec3& p, double) {
      const geo::Cartographic c = geo::toCartographic(p, k);
      if (const auto& l = v.placement.lattice) {  // a lattice's index through its projection
        const glm::dvec2 uv = l->coordinatesOf(c.longitudeRadians, c.latitudeRadians);
        const double nx = double(fine.longitude().size() - 1), ny = double(fine.latitude().size() - 1);
        xs.push_back(std::clamp(uv.x, 0.0, 1.0) * nx);
        y0 = std::min(y0, std::clamp(uv.y, 0.0, 1.0) * ny);
        y1 = std::max(y1, std::clamp(uv.y, 0.0, 1.0) * ny);
        return;
      }
      xs.push_back(fractionalIndex(fine.longitude(), c.longitudeRadians));
      const double y = fractionalIndex(fine.latitude(), c.latitudeRadians);
      y0 = std::min(y0, y);
      y1 = std::max(y1, y);
    };
    // Steps of 5 %, not 2 %: a ray's part in the volume is a near-straight line over the
    // grid, whose extent its points at 5 % steps hold to within a step (its end on the ground
    // is visited itself, the data's edges by the extent lattice), and the box is widened by a
    // sixteenth below; 2.5 times fewer steps (4.7 ms a choice of bricks for a 2000 × 2000 grid
    // before).
    const geo::Camera camera = inGridAxes(v.camera, v.placement);  // the grid's lon/lat
    walkRays(camera, v.placement, k, 65, 37, false, add, 1.05);
    visitExtentLattice(camera, v.placement, k, add);
    if (insideVolume(camera.positionMeters(), v.placement, k)) add(camera.positionMeters(), 0.0);
  }
  if (xs.empty()) return std::nullopt;
  std::sort(xs.begin(), xs.end());
  const double n = double(fine.longitude().size());
  VisibleBox box{xs.front(), xs.back(), y0, y1};
  if (fine.longitude().wraps) std::tie(box.x0, box.x1) = geo::shortestArc(xs, n);
  const double wx = std::max((box.x1 - box.x0) / 16.0, 1.0), wy = std::max((y1 - y0) / 16.0, 1.0);
  box.x0 -= wx;
  box.x1 += wx;
  box.y0 -= wy;
  box.y1 += wy;
  return box;
}

std::optional<data::ColumnWindow> windowAtLevel(const VisibleBox& box, const data::LevelGrid& g) {
  const auto span = [](const data::LevelAxis& a, double lo, double hi, std::size_t& first,
                       std::size_t& count) {
    // The level's points whose cells the box touches, and one more each side.
    using Index = long long;
    auto i0 = Index(std::floor(lo / a.spacing)) - 1, i1 = Index(std::ceil(hi / a.spacing)) + 1;
    const auto n = Index(a.points);
    if (a.wraps && i1 - i0 + 1 < n) {
      first = std::size_t(((i0 % n) + n) % n);
      count = std::size_t(i1 - i0 + 1);
      return;
    }
    if (a.wraps) i0 = 0, i1 = n - 1;
    i0 = std::clamp(i0, Index(0), n - 1);
    i1 = std::clamp(i1, i0, n - 1);
    first = std::size_t(i0);
    count = std::size_t(i1 - i0 + 1);
  };
  data::ColumnWindow w;
  span(g.x, box.x0, box.x1, w.x0, w.nx);
  span(g.y, box.y0, box.y1, w.y0, w.ny);
  if (w.nx < 2 || w.ny < 2 || (w.nx == g.x.points && w.ny == g.y.points)) return std::nullopt;
  return w;
}

double voxelPixels(const data::LevelGrid& g, const VolumePlacement& placement,
                   const geo::Camera& camera, double k, const NearestPoint& at) {
  const auto cells = [](const data::LevelAxis& a) {
    return double(std::max<std::size_t>(a.wraps ? a.points : a.points - 1, 1));
  };
  // The mean cell of each axis (a non-uniform axis' cells are near it: Gaussian latitudes,
  // stretched levels within a few times), east at the point's latitude.
  const double r = geo::kEarthRadiusMeters;
  double east = r * std::cos(at.latitudeRadians) * placement.extent.widthRadians() / cells(g.x);
  double north = r * placement.extent.heightRadians() / cells(g.y);
  if (const auto& l = placement.lattice) {  // the plane's cell at the map scale there
    const double scale = l->planePerMetre(at.latitudeRadians, r);
    east = (l->x1 - l->x0) / cells(g.x) / scale;
    north = (l->y1 - l->y0) / cells(g.y) / scale;
  }
  const double up = (placement.topMeters - placement.bottomMeters) * k / cells(g.z);
  const double size = std::max({east, north, up});
  const double pixelRadians = 2.0 * std::tan(0.5 * camera.verticalFovRadians()) / camera.heightPx();
  return size / (std::max(at.meters, 1e-3) * pixelRadians);
}

Result<LevelChoice> chooseLevel(const data::Dataset& fine, const LevelLimits& limits,
                                const std::optional<ViewNeed>& view) {
  return chooseLevel(fine, limits, view ? std::vector<ViewNeed>{*view} : std::vector<ViewNeed>{});
}

Result<LevelChoice> chooseLevel(const data::Dataset& fine, const LevelLimits& limits,
                                const std::vector<ViewNeed>& views) {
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
  // picture it always was; the views are not even looked at (a view coarsens only what could
  // not be drawn whole).
  if (views.empty() || c.finestFitting == 0) {
    c.grid = data::LevelGrid::of(fine, c.level);
    return c;
  }
  // The finest level any view wants: the coarsest whose voxel, where that view is nearest, is
  // still within its error (each level coarser grows it); the nearest of those views is said.
  c.wanted = coarsest;  // what a view that sees none of the volume wants
  std::optional<NearestPoint> nearest;
  const ViewNeed* nearestView = nullptr;
  for (const ViewNeed& view : views) {
    const auto near = nearestVisiblePoint(view.camera, view.placement, view.exaggeration);
    if (!near) continue;
    int wanted = 0;
    for (int level = 1; level <= coarsest; ++level) {
      const double px = voxelPixels(data::LevelGrid::of(fine, level), view.placement,
                                    view.camera, view.exaggeration, *near);
      if (px > view.pixelError) break;
      wanted = level;
    }
    if (!nearest || wanted < c.wanted || (wanted == c.wanted && near->meters < nearest->meters)) {
      nearest = near;
      nearestView = &view;
    }
    c.wanted = std::min(c.wanted, wanted);
  }
  c.level = std::max(c.level, c.wanted);
  // Finer than the finest whole level, over the part in view: the finest level from the one
  // wanted on whose window fits.
  const bool windows = std::all_of(views.begin(), views.end(), [](const ViewNeed& v) { return v.window; });
  if (nearest && windows && c.wanted < c.finestFitting)
    if (const auto box = visibleBox(fine, views))
      for (int level = c.wanted; level < c.finestFitting; ++level) {
        const data::LevelGrid g = data::LevelGrid::of(fine, level);
        const auto w = windowAtLevel(*box, g);
        if (w && limits.fits(w->nx, w->ny, g.z.points)) {
          c.level = level;
          c.window = w;
          break;
        }
      }
  if (nearest) {
    c.nearestMeters = nearest->meters;
    c.voxelPixels = voxelPixels(data::LevelGrid::of(fine, c.level), nearestView->placement,
                                nearestView->camera, nearestView->exaggeration, *nearest);
  }
  c.grid = data::LevelGrid::of(fine, c.level);
  return c;
}

std::string LevelChoice::describe(const data::Dataset& fine) const {
  const std::string drawn = fmt::format("{}x{}x{}", grid.x.points, grid.y.points, grid.z.points);
  const std::string file = fmt::format("{}x{}x{}", fine.longitude().size(), fine.latitude().size(),
                                       fine.vertical().size());
  if (level == 0 && !window)
    return fmt::format("{}: drawn at level 0, the file's {} points", fine.source(), file);
  const std::string why =
      forced ? std::string("the level --level asks for")
      : level == wanted && level == 0
          ? fmt::format("the file's own points, as the view at {:.0f} m wants", nearestMeters)
      : level == wanted ? fmt::format("the coarsest whose voxels are within the pixel error at "
                                      "{:.0f} m",
                                      nearestMeters)
      : window        ? "the finest whose part in view fits the memory budget and texture limit"
                      : "the finest whole level within the memory budget and texture limit";
  const std::string part =
      window ? fmt::format(", over the {}x{} of its columns in view from column {}, row {}",
                           window->nx, window->ny, window->x0, window->y0)
             : std::string();
  return fmt::format("{}: drawn at level {} ({} points of the file's {}{}): {}{}", fine.source(),
                     level, drawn, file, part, why,
                     voxelPixels > 0.0
                         ? fmt::format("; its voxels are {:.2f} px where nearest", voxelPixels)
                         : std::string());
}

Result<LevelledDataset> datasetAtLevel(std::shared_ptr<const data::Dataset> fine,
                                       const LevelLimits& limits,
                                       const std::vector<ViewNeed>& views,
                                       std::optional<int> forced) {
  LevelChoice choice;
  if (forced) {
    choice.level = choice.finestFitting = *forced;
    choice.forced = true;
    choice.grid = data::LevelGrid::of(*fine, *forced);
    // Over the part of it the views see, where that is not all of it.
    const bool windows =
        std::all_of(views.begin(), views.end(), [](const ViewNeed& v) { return v.window; });
    if (!views.empty() && windows)
      if (const auto box = visibleBox(*fine, views)) choice.window = windowAtLevel(*box, choice.grid);
  } else {
    auto chosen = chooseLevel(*fine, limits, views);
    if (!chosen) return chosen.error();
    choice = std::move(chosen.value());
  }
  auto levelled = data::levelDataset(std::move(fine), choice.level);
  if (!levelled) return levelled.error();
  std::shared_ptr<const data::Dataset> drawn = levelled.value();
  if (choice.window) {
    auto part = data::windowDataset(drawn, *choice.window);
    if (!part) return part.error();
    drawn = std::move(part.value());
  }
  return LevelledDataset{std::move(drawn), std::move(levelled.value()), std::move(choice)};
}

}  // namespace atmo::volume
