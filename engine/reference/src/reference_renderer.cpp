#include "atmoglobe/reference/reference_renderer.hpp"

#include <fmt/format.h>
#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <algorithm>
#include <cassert>
#include <cmath>
#include <glm/geometric.hpp>
#include <limits>
#include <optional>
#include <vector>

#include "atmoglobe/io/srgb.hpp"
#include "model_hits.hpp"

namespace atmo::reference {

namespace {

using glm::dvec3;
using volume::IsoSurface;

struct Interval {
  double t0, t1;
};

// Both roots of |o + t d|² = r² (d unit), or none. Uses the cancellation-free pair q, c/q.
bool sphereRoots(const dvec3& o, const dvec3& d, double r, double& t0, double& t1) {
  const double len = glm::length(o);
  const double b = glm::dot(o, d);
  const double c = (len - r) * (len + r);
  const double disc = b * b - c;
  if (disc < 0.0) return false;
  const double q = b > 0.0 ? -b - std::sqrt(disc) : -b + std::sqrt(disc);
  if (q == 0.0) {
    t0 = t1 = 0.0;
    return true;
  }
  t0 = c / q;
  t1 = q;
  if (t0 > t1) std::swap(t0, t1);
  return true;
}

class Marcher {
 public:
  // @p camera: where the models are seen from (their minimum size on screen); none, no models.
  Marcher(const ReferenceScene& s, double exaggeration, const ReferenceOptions& o,
          const geo::Camera* camera = nullptr)
      : s_(s), o_(o), k_(exaggeration) {
    if (camera && !s.models.empty()) models_.emplace(s.models, *camera, exaggeration);
    // The values the GPU's texture holds: the step's own as float (no copy: a probe of every
    // wind component at two steps would otherwise double the memory), quantized otherwise.
    const volume::ValueRange norm = s.steps.normalization();
    const auto stored = [&](const volume::PreparedVolume& step, std::vector<float>& own) -> const float* {
      if (s.format == volume::TextureFormat::R32F) return step.values().data();
      own = step.quantized(s.format, norm);
      return own.data();
    };
    values_ = stored(*s.steps.current, ownValues_);
    fraction_ = s.steps.next ? s.steps.fraction : 0.0;
    if (s.steps.next) nextValues_ = stored(*s.steps.next, ownNextValues_);
    const auto& p = s.placement;
    wrap_ = p.wraps();
    cells_ = dvec3(double(wrap_ ? p.nx : p.nx - 1), double(p.ny - 1), double(p.nz - 1));
    if (p.columns) {
      heights_ = s.steps.current->heights().get();
      if (fraction_ > 0.0) nextHeights_ = s.steps.next->heights().get();
      assert(heights_ && (fraction_ == 0.0 || nextHeights_));
    }
    rBottom_ = geo::kEarthRadiusMeters + p.bottomMeters * k_;
    rTop_ = geo::kEarthRadiusMeters + p.topMeters * k_;
    valueQuantum_ = s.transfer ? 0.5 * (s.transfer->maxValue() - s.transfer->minValue()) /
                                     double(volume::TransferFunction::kEntries - 1)
                               : std::numeric_limits<double>::infinity();
    if (s.slice && s.slice->groundMeters) {
      const auto& g = *s.slice->groundMeters;
      groundMin_ = double(*std::min_element(g.begin(), g.end()));
      groundMax_ = double(*std::max_element(g.begin(), g.end()));
      // The smallest cell, a cell's width taken no farther poleward than 80°.
      const double R = geo::kEarthRadiusMeters;
      const double lat = std::min(std::max(std::abs(p.extent.southRadians()),
                                           std::abs(p.extent.northRadians())),
                                  geo::radians(80.0));
      double cx = 1.0 / cells_.x, cy = 1.0 / cells_.y;
      if (!p.axes[0].empty()) cx = p.axes[0].minCellSize();
      if (!p.axes[1].empty()) cy = p.axes[1].minCellSize();
      groundCellMeters_ = std::min(cx * p.extent.widthRadians() * R * std::cos(lat),
                                   cy * p.extent.heightRadians() * R);
      if (const auto& l = p.lattice)  // the plane's cell over the largest map scale on it
        groundCellMeters_ =
            std::min(cx * (l->x1 - l->x0), cy * (l->y1 - l->y0)) / l->planePerMetreRange(R).second;
    }
    // A transfer function with no opacity anywhere and no surfaces: the volume adds nothing,
    // the march can be left out (a slice or curtain drawn alone).
    clear_ = s.iso.empty() &&
             (!s.transfer || std::all_of(s.transfer->table().begin(), s.transfer->table().end(),
                                         [](const glm::vec4& e) { return e.w == 0.0f; }));
  }

  // The value at a geographic point (heights not exaggerated: the marcher of k = 1), located
  // in the grid's own longitude and latitude.
  ProbeValue probe(double geoLon, double geoLat, double h) const {
    const auto& pl = s_.placement;
    const glm::dvec2 uv = volume::gridCoordinates(pl, geoLon, geoLat);
    dvec3 q(uv.x, uv.y, (h - pl.bottomMeters) / (pl.topMeters - pl.bottomMeters));
    // A point on the grid's edge counts, where its coordinates round just beyond (a node of
    // the last column, found through the projection: 1e-16 past 1).
    for (int a = 0; a < 3; ++a)
      if (q[a] > -1e-12 && q[a] < 1.0 + 1e-12) q[a] = std::clamp(q[a], 0.0, 1.0);
    if (!inside(q)) return {};
    double value, validity;
    sample(q, value, validity);
    if (validity < 0.5) return {ProbeValue::Status::Missing, 0.0};
    return {ProbeValue::Status::Value, value};
  }

  // The colour along the ray from @p sceneOrigin in direction @p sceneDirection (scene axes):
  // worked out in the grid's axes (a rotated pole's turn, the identity otherwise), in which the
  // sphere, the shells and the slice are the same and the grid is a lon/lat grid.
  glm::dvec3 shade(const dvec3& sceneOrigin, const dvec3& sceneDirection,
                   IsoHit* first = nullptr) const {
    // The models in scene axes (a distance along the ray is the same in the grid's).
    const ModelReach models = models_ ? models_->trace(sceneOrigin, sceneDirection) : ModelReach{};
    const geo::GridRotation& turn = s_.placement.rotation;
    const dvec3 origin = turn.gridOf(sceneOrigin), d = turn.gridOf(sceneDirection);
    const glm::dvec3 colour = shadeInGrid(origin, d, models, first);
    if (first && first->distance > 0.0) first->normal = turn.earthOf(first->normal);
    return colour;
  }

 private:
  // A translucent surface where the ray crosses it: its distance and premultiplied colour.
  struct Crossing {
    double t;
    glm::dvec4 colour;
  };

  glm::dvec3 shadeInGrid(const dvec3& origin, const dvec3& d, const ModelReach& models,
                         IsoHit* first) const {
    const double tGlobe = geo::intersectSphere(origin, d, geo::kEarthRadiusMeters);
    const bool clearGlobe = s_.globeOpacity < 1.0;
    double tMax = tGlobe >= 0.0 && !clearGlobe ? tGlobe : std::numeric_limits<double>::infinity();
    dvec3 background = tGlobe >= 0.0 && !clearGlobe ? s_.sphereLinear : s_.skyLinear;
    // An opaque model nearer than the globe is the surface; each BLEND hit a layer.
    if (models.opaqueT >= 0.0 && models.opaqueT < tMax) {
      tMax = models.opaqueT;
      background = models.opaqueColour;
    }
    // Opaque, the curtain and the slice are the surface the volume is drawn over (the curtain
    // first: an opaque slice is over it, the GPU's order); translucent, every crossing of each
    // is composited with the volume at its distance, in order.
    std::vector<Crossing> crossings;
    for (const ModelReach::Layer& l : models.blends) crossings.push_back({l.t, l.colour});
    // A translucent globe: a layer where the ray first meets it, the ray going on through.
    if (tGlobe >= 0.0 && clearGlobe)
      crossings.push_back({tGlobe, glm::dvec4(s_.globeOpacity * s_.sphereLinear, s_.globeOpacity)});
    if (s_.section) curtain(origin, d, tMax, background, crossings);
    if (s_.slice) slice(origin, d, tMax, background, crossings);
    std::erase_if(crossings, [&](const Crossing& c) { return !(c.t < tMax); });
    std::sort(crossings.begin(), crossings.end(),
              [](const Crossing& a, const Crossing& b) { return a.t < b.t; });
    glm::dvec4 acc(0.0);
    double from = 0.0;
    for (const Crossing& c : crossings) {
      marchBetween(origin, d, from, c.t, acc, first);
      acc += (1.0 - acc.w) * c.colour;
      from = c.t;
    }
    marchBetween(origin, d, from, tMax, acc, first);
    return dvec3(acc) + (1.0 - acc.w) * background;
  }

  // The volume along the ray over [lo, hi): the part of it between the shells.
  void marchBetween(const dvec3& origin, const dvec3& d, double lo, double hi, glm::dvec4& acc,
                    IsoHit* first) const {
    double a0, a1;
    if (clear_ || hi <= lo || acc.w > 1.0 - 1e-9 || !sphereRoots(origin, d, rTop_, a0, a1)) return;
    std::vector<Interval> parts;
    double b0, b1;
    if (sphereRoots(origin, d, rBottom_, b0, b1)) {
      parts.push_back({a0, std::min(b0, a1)});
      parts.push_back({std::max(b1, a0), a1});
    } else {
      parts.push_back({a0, a1});
    }
    for (auto part : parts) {
      part.t0 = std::max({part.t0, lo, 0.0});
      part.t1 = std::min(part.t1, hi);
      if (part.t1 > part.t0) march(origin, d, part, acc, first);
      if (acc.w > 1.0 - 1e-9) break;
    }
  }

  // A surface's points on the ray, (t, value), coloured by @p tf at opacity @p a: opaque, the
  // nearest before tMax becomes the background and tMax; translucent, each is a crossing.
  static void addHits(const std::vector<std::pair<double, double>>& hits,
                      const volume::TransferFunction& tf, double a, double& tMax,
                      dvec3& background, std::vector<Crossing>& crossings) {
    for (const auto& [t, value] : hits) {
      const dvec3 colour(tf.evaluate(std::clamp(value, tf.minValue(), tf.maxValue())));
      if (a < 1.0) {
        crossings.push_back({t, glm::dvec4(a * colour, a)});
      } else if (t < tMax) {
        background = colour;
        tMax = t;
      }
    }
  }

  // The curtain: every point of it the ray meets before tMax.
  void curtain(const dvec3& o, const dvec3& d, double& tMax, dvec3& background,
               std::vector<Crossing>& crossings) const {
    addHits(curtainHits(o, d, tMax), s_.section->transfer, volume::surfaceOpacity(s_.section->opacity),
            tMax, background, crossings);
  }

  // The slice: opaque, where it is met first (outside its sphere the near root); translucent,
  // at each root of its sphere (or each crossing of the surface above the ground) on the data.
  void slice(const dvec3& o, const dvec3& d, double& tMax, dvec3& background,
             std::vector<Crossing>& crossings) const {
    const bool translucent = volume::isTranslucent(s_.slice->opacity);
    std::vector<std::pair<double, double>> hits;
    if (s_.slice->groundMeters) {
      hits = groundSliceHits(o, d, tMax, translucent);
    } else {
      double t0, t1, value;
      const double r = geo::kEarthRadiusMeters + s_.slice->heightMeters * k_;
      if (sphereRoots(o, d, r, t0, t1)) {
        // From outside the near root is met first, translucent the far one too; from inside
        // the far one alone.
        const bool outside = glm::length(o) > r;
        for (const double t : outside ? (translucent ? std::vector{t0, t1} : std::vector{t0})
                                      : std::vector{t1})
          if (t > 0.0 && t < tMax && sliceValue(o + t * d, value)) hits.push_back({t, value});
      }
    }
    addHits(hits, s_.slice->transfer, volume::surfaceOpacity(s_.slice->opacity), tMax, background,
            crossings);
  }

  // The points of the curtain along the ray before @p tMax, (t, value) (exact: each segment's
  // curtain is a piece of the plane through the Earth's centre and the segment's ends).
  std::vector<std::pair<double, double>> curtainHits(const dvec3& o, const dvec3& d,
                                                     double tMax) const {
    const auto& pts = s_.section->points;
    std::vector<std::pair<double, double>> hits;
    for (std::size_t i = 0; i + 1 < pts.size(); ++i) {
      // The segment's ends in the grid's axes, as the ray is (shade()).
      const geo::GridRotation& turn = s_.placement.rotation;
      const dvec3 a = turn.gridOf(volume::unitVector(pts[i]));
      const dvec3 b = turn.gridOf(volume::unitVector(pts[i + 1]));
      const dvec3 n = glm::normalize(glm::cross(a, b));
      const double dn = glm::dot(n, d);
      if (dn == 0.0) continue;  // along the plane
      const double t = -glm::dot(n, o) / dn;
      if (!(t > 0.0 && t < tMax)) continue;
      const dvec3 p = o + t * d;
      // Between a and b (the wedge of the short way round, less than π wide).
      if (glm::dot(glm::cross(a, p), n) < 0.0 || glm::dot(glm::cross(p, b), n) < 0.0) continue;
      double rho, lat;
      const dvec3 q = uvs(p, rho, lat);
      if (!inside(q)) continue;
      const double v = clampedValue(q);
      if (!std::isfinite(v)) continue;  // missing: a hole
      hits.push_back({t, v});
    }
    return hits;
  }

  // Where the ray before @p tMax passes from above to below the surface H above the ground (g
  // bilinear in index space, as the GPU's fragments take it), on the data and valid, (t,
  // value): the first such point, or with @p every each crossing either way. Steps of a
  // quarter of the smallest cell or of the surface's band, then bisection to 1e-9 of a step.
  std::vector<std::pair<double, double>> groundSliceHits(const dvec3& o, const dvec3& d,
                                                         double tMax, bool every) const {
    std::vector<std::pair<double, double>> hits;
    const auto& pl = s_.placement;
    const double H = s_.slice->heightMeters, R = geo::kEarthRadiusMeters;
    double a0, a1;
    if (!sphereRoots(o, d, R + (groundMax_ + H) * k_ + 1.0, a0, a1)) return hits;
    const double t0 = std::max(a0, 0.0), t1 = std::min(a1, tMax);
    const double band = (groundMax_ - groundMin_) * k_ + 2.0;
    const double dt = 0.25 * std::min(groundCellMeters_, band);
    // Height above the surface at t, and the surface's normalised point; NaN off the extent.
    auto above = [&](double t, dvec3& q) {
      double rho, lat;
      q = uvs(o + t * d, rho, lat);
      if (q.x < 0.0 || q.x > 1.0 || q.y < 0.0 || q.y > 1.0)
        return std::numeric_limits<double>::quiet_NaN();
      const dvec3 f = indexOf(q);
      const double surface =
          volume::groundAt(*s_.slice->groundMeters, pl.nx, pl.ny, wrap_, f.x, f.y) + H;
      const double h = pl.bottomMeters + q.z * (pl.topMeters - pl.bottomMeters);
      q.z = (surface - pl.bottomMeters) / (pl.topMeters - pl.bottomMeters);
      return h - surface;
    };
    dvec3 q;
    double fa = above(t0, q);
    for (double ta = t0; ta < t1;) {
      const double tb = std::min(ta + dt, t1);
      const double fb = above(tb, q);
      const bool down = fa > 0.0 && fb <= 0.0, up = fa <= 0.0 && fb > 0.0;
      if (down || (every && up)) {
        double lo = ta, hi = tb;
        for (int i = 0; i < 60 && hi - lo > 1e-9 * dt; ++i) {
          const double mid = 0.5 * (lo + hi);
          const double fm = above(mid, q);
          ((fm > 0.0 || std::isnan(fm)) == down ? lo : hi) = mid;
        }
        const double t = 0.5 * (lo + hi);
        (void)above(t, q);
        if (q.z >= 0.0 && q.z <= 1.0) {
          const double v = clampedValue(q);
          if (std::isfinite(v)) {
            hits.push_back({t, v});
            if (!every) return hits;
          }
        }
      }
      ta = tb;
      fa = fb;
    }
    return hits;
  }

  // The value at a point of the slice's sphere, when it lies on the data and is valid.
  bool sliceValue(const dvec3& p, double& value) const {
    double rho, lat;
    const dvec3 q = uvs(p, rho, lat);
    if (q.x < 0.0 || q.x > 1.0 || q.y < 0.0 || q.y > 1.0) return false;
    value = clampedValue(q);
    return std::isfinite(value);
  }

  // The value at normalised coordinates clamped onto the data (NaN where missing).
  double clampedValue(const dvec3& q) const {
    double value, validity;
    sample(glm::clamp(q, dvec3(0.0), dvec3(1.0)), value, validity);
    return validity >= 0.5 ? value : std::numeric_limits<double>::quiet_NaN();
  }

  // Normalised (u, v, s) of a scene point (double, Eq. 2 and 3 in atan2 form).
  dvec3 uvs(const dvec3& p, double& rho, double& lat) const {
    const auto& pl = s_.placement;
    const geo::Cartographic c = geo::toCartographic(p, k_);
    rho = glm::length(p);
    lat = c.latitudeRadians;
    const glm::dvec2 uv = volume::gridAxesCoordinates(pl, c.longitudeRadians, lat);
    return {uv.x, uv.y, (c.heightMeters - pl.bottomMeters) / (pl.topMeters - pl.bottomMeters)};
  }

  static bool inside(const dvec3& q) {
    return q.x >= 0.0 && q.x <= 1.0 && q.y >= 0.0 && q.y <= 1.0 && q.z >= 0.0 && q.z <= 1.0;
  }

  bool insideAt(const dvec3& o, const dvec3& d, double t) const {
    double rho, lat;
    return inside(uvs(o + t * d, rho, lat));
  }

  // The grid's axes on the ground at a point p (radius rho, latitude lat): east and north, or
  // a lattice's +x and +y; and the scene metres one normalised unit spans along each.
  struct Axes {
    dvec3 x, y, up, metres;
  };
  Axes axesAt(const dvec3& p, double rho, double lat) const {
    const auto& pl = s_.placement;
    Axes a;
    a.up = p / rho;
    const double h = std::hypot(a.up.x, a.up.y);
    const dvec3 east = h > 0.0 ? dvec3(-a.up.y, a.up.x, 0.0) / h : dvec3(0.0, 1.0, 0.0);
    const dvec3 north = glm::cross(a.up, east);
    const volume::GroundAxes g = volume::groundAxes(pl, std::atan2(p.y, p.x), lat, rho, 1e-4);
    a.x = g.u.x * east + g.u.y * north;
    a.y = g.v.x * east + g.v.y * north;
    a.metres = dvec3(g.metresPerUnit, (pl.topMeters - pl.bottomMeters) * k_);
    return a;
  }

  // Length of ray that crosses one voxel, at a point p (its uvs() q, radius and latitude).
  double voxelLength(const dvec3& p, const dvec3& q, const dvec3& d, double rho,
                     double lat) const {
    const auto& pl = s_.placement;
    const Axes axes = axesAt(p, rho, lat);
    dvec3 cell = 1.0 / cells_;
    for (int a = 0; a < 3; ++a)
      if (!pl.axes[a].empty()) cell[a] = pl.axes[a].cellSize(q[a]);
    if (heights_) {  // the layer of the point's column
      double layer = 0.0;
      (void)indexOf(q, &layer);
      cell.z = layer / (pl.topMeters - pl.bottomMeters);
    }
    const dvec3 size = cell * axes.metres;
    const dvec3 local(glm::dot(d, axes.x) / size.x, glm::dot(d, axes.y) / size.y,
                      glm::dot(d, axes.up) / size.z);
    const double metric = 1.0 / std::max(glm::length(local), 1e-300);
    if (!heights_) return metric;
    // Column levels tilt with the terrain (by k, drawn): the voxels a ray crosses are the
    // length of its path in grid index, as the GPU's march counts them (its segments' index
    // length), here by a central difference over a hundredth of the untilted voxel.
    const double dt = 1e-2 * metric;
    double r, l;
    const dvec3 a = indexOf(uvs(p - dt * d, r, l)), b = indexOf(uvs(p + dt * d, r, l));
    dvec3 step = b - a;
    // Across a wrapping grid's seam the column index runs on from the last cell to the first.
    if (wrap_) step.x = std::remainder(step.x, cells_.x);
    return 2.0 * dt / std::max(glm::length(step), 1e-300);
  }

  // Fractional grid index of normalised coordinates; with column levels the level is the
  // column's (columnLevel), and @p layer, where asked, its layer's height.
  dvec3 indexOf(const dvec3& q, double* layer = nullptr) const {
    const auto& pl = s_.placement;
    dvec3 f = q * cells_;
    for (int a = 0; a < 3; ++a)
      if (!pl.axes[a].empty()) f[a] = pl.axes[a].index(std::clamp(q[a], 0.0, 1.0));
    if (heights_) {
      double thickness;
      f.z = columnLevel(f.x, f.y, pl.bottomMeters + q.z * (pl.topMeters - pl.bottomMeters),
                        thickness);
      if (layer) *layer = thickness;
    }
    return f;
  }

  // Column levels (VolumePlacement::columns): level k's height at the fractional column
  // (fx, fy), bilinear in the nodes' heights and blended in time as the values are.
  double levelHeight(double fx, double fy, std::size_t k) const {
    const auto& pl = s_.placement;
    const std::size_t nx = pl.nx, ny = pl.ny;
    fy = std::clamp(fy, 0.0, double(ny - 1));
    std::size_t i0, i1;
    if (wrap_) {  // a wrapping longitude's last cell joins its last column to its first
      fx = std::fmod(fx, double(nx));
      if (fx < 0.0) fx += double(nx);
      i0 = std::min(std::size_t(fx), nx - 1);
      i1 = (i0 + 1) % nx;
    } else {
      fx = std::clamp(fx, 0.0, double(nx - 1));
      i0 = std::min(std::size_t(fx), nx - 2);
      i1 = i0 + 1;
    }
    const std::size_t j0 = std::min(std::size_t(fy), ny - 2);
    const double tx = fx - double(i0), ty = fy - double(j0);
    const auto bilinear = [&](const std::vector<float>& z) {
      const auto v = [&](std::size_t i, std::size_t j) { return double(z[i + nx * (j + ny * k)]); };
      return (1.0 - ty) * ((1.0 - tx) * v(i0, j0) + tx * v(i1, j0)) +
             ty * ((1.0 - tx) * v(i0, j0 + 1) + tx * v(i1, j0 + 1));
    };
    const double h = bilinear(*heights_);
    return fraction_ > 0.0 ? h + fraction_ * (bilinear(*nextHeights_) - h) : h;
  }

  // The fractional level at height @p h in the column at (fx, fy), linear in height between
  // levels, and its layer's height: beyond the first and last levels the end layers go on
  // (outside [0, cells] there is no data, sampleIndex). The rule of
  // shaders/common_volume.glsl's columnLevel, found by bisection in double.
  double columnLevel(double fx, double fy, double h, double& layer) const {
    const std::size_t n = s_.placement.nz - 1;
    const double lo = levelHeight(fx, fy, 0), hi = levelHeight(fx, fy, n);
    if (h <= lo) {
      layer = levelHeight(fx, fy, 1) - lo;
      return (h - lo) / layer;
    }
    if (h >= hi) {
      layer = hi - levelHeight(fx, fy, n - 1);
      return double(n) + (h - hi) / layer;
    }
    std::size_t a = 0, b = n;
    double ha = lo, hb = hi;
    while (b - a > 1) {
      const std::size_t m = (a + b) / 2;
      const double hm = levelHeight(fx, fy, m);
      (hm <= h ? a : b) = m;
      (hm <= h ? ha : hb) = hm;
    }
    layer = hb - ha;
    return double(a) + (h - ha) / layer;
  }

  // The height of fractional level @p k in the column at (fx, fy), linear between levels.
  double columnHeight(double fx, double fy, double k) const {
    const std::size_t n = s_.placement.nz - 1;
    const std::size_t k0 = std::min(std::size_t(std::max(k, 0.0)), n - 1);
    const double h0 = levelHeight(fx, fy, k0);
    return h0 + (k - double(k0)) * (levelHeight(fx, fy, k0 + 1) - h0);
  }

  // Trilinear value and validity in index space.
  void sample(const dvec3& q, double& value, double& validity) const {
    sampleIndex(indexOf(q), value, validity);
  }

  void sampleIndex(const dvec3& f, double& value, double& validity) const {
    const auto& pl = s_.placement;
    const std::size_t nx = pl.nx, ny = pl.ny, nz = pl.nz;
    // Below or above its column: nothing (a point on its first or last level, found through
    // heights that round by 1e-16 of their own, still counts).
    if (heights_ && !(f.z >= -1e-9 && f.z <= double(nz - 1) + 1e-9)) {
      value = 0.0;
      validity = 0.0;
      return;
    }
    double fx = f.x, fy = std::clamp(f.y, 0.0, double(ny - 1)),
           fz = std::clamp(f.z, 0.0, double(nz - 1));
    std::size_t i0, i1;
    double tx;
    if (wrap_) {
      fx = std::fmod(fx, double(nx));
      if (fx < 0.0) fx += double(nx);
      i0 = std::min(std::size_t(fx), nx - 1);
      i1 = (i0 + 1) % nx;
      tx = fx - double(i0);
    } else {
      fx = std::clamp(fx, 0.0, double(nx - 1));
      i0 = std::min(std::size_t(fx), nx - 2);
      i1 = i0 + 1;
      tx = fx - double(i0);
    }
    const std::size_t j0 = std::min(std::size_t(fy), ny - 2),
                      k0 = std::min(std::size_t(fz), nz - 2);
    const double ty = fy - double(j0), tz = fz - double(k0);
    // Each step trilinear, then blended as the shaders' storedValue does: weighed by each
    // step's validity there (shaders/common_volume.glsl).
    double va = 0.0, ga = 0.0, vb = 0.0, gb = 0.0;
    const volume::PreparedVolume& cur = *s_.steps.current;
    const volume::PreparedVolume* nxt = s_.steps.next.get();
    for (int c = 0; c < 8; ++c) {
      const std::size_t i = (c & 1) ? i1 : i0, j = j0 + std::size_t((c >> 1) & 1),
                        k = k0 + std::size_t((c >> 2) & 1);
      const double w =
          ((c & 1) ? tx : 1.0 - tx) * ((c & 2) ? ty : 1.0 - ty) * ((c & 4) ? tz : 1.0 - tz);
      const std::size_t at = i + nx * (j + ny * k);
      va += w * double(values_[at]);
      ga += w * double(cur.validityAt(i, j, k));
      if (fraction_ > 0.0) {
        vb += w * double(nextValues_[at]);
        gb += w * double(nxt->validityAt(i, j, k));
      }
    }
    value = va;
    validity = ga;
    if (fraction_ > 0.0) {
      const double wa = ga * (1.0 - fraction_), wb = gb * fraction_;
      validity = wa + wb;
      if (validity > 0.0) value = (va * wa + vb * wb) / validity;
    }
  }

  void integrate(const dvec3& o, const dvec3& d, double t0, double t1, glm::dvec4& acc) const {
    const double tm = 0.5 * (t0 + t1);
    const dvec3 p = o + tm * d;
    double rho, lat;
    const dvec3 q = uvs(p, rho, lat);
    if (!inside(q)) return;
    double value, validity;
    sample(q, value, validity);
    if (validity < 0.5) return;
    const glm::dvec4 tf = s_.transfer->evaluate(value);
    if (tf.w <= 0.0) return;
    const double alpha =
        1.0 - std::pow(1.0 - tf.w, (t1 - t0) / voxelLength(p, q, d, rho, lat));
    acc += glm::dvec4((1.0 - acc.w) * alpha * dvec3(tf), (1.0 - acc.w) * alpha);
  }

  // A point of the ray, found once: its uvs() coordinates, radius and latitude, whether it is
  // inside the data, and its value (NaN outside or where missing).
  struct RayPoint {
    dvec3 p, q;
    double rho = 0.0, lat = 0.0;
    bool in = false;
    double value = 0.0;
  };
  RayPoint pointAt(const dvec3& o, const dvec3& d, double t) const {
    RayPoint r;
    r.p = o + t * d;
    r.q = uvs(r.p, r.rho, r.lat);
    r.in = inside(r.q);
    r.value = std::numeric_limits<double>::quiet_NaN();
    if (r.in) {
      double value, validity;
      sample(r.q, value, validity);
      if (validity >= 0.5) r.value = value;
    }
    return r;
  }

  void march(const dvec3& o, const dvec3& d, const Interval& part, glm::dvec4& acc,
             IsoHit* first) const {
    double t = part.t0;
    RayPoint a = pointAt(o, d, t);  // carried from step to step
    while (t < part.t1 && acc.w < 1.0 - 1e-9) {
      const double dt =
          std::min(o_.stepVoxels * voxelLength(a.p, a.q, d, a.rho, a.lat), part.t1 - t);
      const double t1 = t + dt;
      const RayPoint b = pointAt(o, d, t1);
      // A wall crossing inside the step: split there, so the boundary is exact.
      if (a.in != b.in) {
        double lo = t, hi = t1;
        for (int i = 0; i < 40 && hi - lo > 1e-9 * dt; ++i) {
          const double mid = 0.5 * (lo + hi);
          (insideAt(o, d, mid) == a.in ? lo : hi) = mid;
        }
        const double cut = 0.5 * (lo + hi);
        // The value on the wall itself: the cut's coordinates clamped onto it (the cut may
        // round to just outside, where the value would read as missing and a surface
        // reaching the wall would lose its last sliver).
        double rho, lat;
        const double atCut = clampedValue(uvs(o + cut * d, rho, lat));
        integrateStep(o, d, t, cut, a.value, atCut, acc, first);
        integrateStep(o, d, cut, t1, atCut, b.value, acc, first);
      } else if (!s_.iso.empty() && a.in) {
        integrateAcrossFaces(o, d, t, t1, a, b, acc, first);
      } else {
        integrateStep(o, d, t, t1, a.value, b.value, acc, first);
      }
      t = t1;
      a = b;
    }
  }

  // With isosurfaces, a step is also cut where it crosses a cell face or level: the trilinear
  // field kinks there, and a field whose maximum along the ray sits on a face and only just
  // reaches an iso value has its sliver of surface there, between two samples (the GPU's
  // march stops at every face). Each crossing by the secant of the index along the step,
  // refined twice on the ray.
  void integrateAcrossFaces(const dvec3& o, const dvec3& d, double t0, double t1,
                            const RayPoint& a, const RayPoint& b, glm::dvec4& acc,
                            IsoHit* first) const {
    const dvec3 fa = indexOf(a.q);
    dvec3 fb = indexOf(b.q);
    const double nx = cells_.x;
    if (wrap_ && std::abs(fb.x - fa.x) > 0.5 * nx) fb.x += fb.x < fa.x ? nx : -nx;
    std::vector<double> cuts;
    for (int axis = 0; axis < 3; ++axis) {
      const double lo = std::min(fa[axis], fb[axis]), hi = std::max(fa[axis], fb[axis]);
      for (double n = std::floor(lo) + 1.0; n < hi; n += 1.0) {
        double u = (n - fa[axis]) / (fb[axis] - fa[axis]);
        for (int it = 0; it < 2; ++it) {
          double rho, lat;
          double at = indexOf(uvs(o + (t0 + u * (t1 - t0)) * d, rho, lat))[axis];
          if (axis == 0 && wrap_) at += nx * std::round((fa.x + u * (fb.x - fa.x) - at) / nx);
          u = std::clamp(u - (at - n) / (fb[axis] - fa[axis]), 0.0, 1.0);
        }
        cuts.push_back(t0 + u * (t1 - t0));
      }
    }
    std::sort(cuts.begin(), cuts.end());
    double prevT = t0, prevV = a.value;
    for (double c : cuts) {
      if (c <= prevT || c >= t1) continue;
      const double v = pointAt(o, d, c).value;
      if (first) faceGraze(o, d, c, v, 1e-6 * (t1 - t0), *first);
      integrateStep(o, d, prevT, c, prevV, v, acc, first);
      prevT = c;
      prevV = v;
    }
    integrateStep(o, d, prevT, t1, prevV, b.value, acc, first);
  }

  // One step from t0 to t1 with the isosurfaces it crosses: where f − v changes sign between
  // the step's valid ends, the root found by bisection on the trilinear field along the ray
  // (to 1e-12 of the distance), the volume's part up to each root (when shown), the surface
  // composited (kIsoAmbient headlight shading, as the GPU), the rest after the last root.
  void integrateStep(const dvec3& o, const dvec3& d, double t0, double t1, double v0,
                     double v1, glm::dvec4& acc, IsoHit* first) const {
    const auto& iso = s_.iso;
    if (iso.empty()) {
      integrateResolved(o, d, t0, t1, v0, v1, acc);
      return;
    }
    struct Hit {
      double t;
      std::size_t surface;
    };
    std::vector<Hit> hits;
    if (std::isfinite(v0) && std::isfinite(v1))
      for (std::size_t i = 0; i < iso.surfaces.size(); ++i) {
        const double v = iso.surfaces[i].value;
        if ((v0 - v < 0.0) != (v1 - v < 0.0)) {
          hits.push_back({isoRoot(o, d, t0, t1, v0 - v < 0.0, v), i});
        } else if (const Graze g = grazeAt(o, d, t0, t1, v0, v1, v); g.t > 0.0) {
          if (first) first->grazeMeters = std::min(first->grazeMeters, g.missMeters);
          if (g.crosses) {
            hits.push_back({isoRoot(o, d, t0, g.t, v0 - v < 0.0, v), i});
            hits.push_back({isoRoot(o, d, g.t, t1, v0 - v >= 0.0, v), i});
          }
        }
      }
    std::sort(hits.begin(), hits.end(), [](const Hit& a, const Hit& b) { return a.t < b.t; });
    double prevT = t0, prevV = v0;
    for (const Hit& h : hits) {
      if (acc.w >= 1.0 - 1e-9) return;
      const IsoSurface& surface = iso.surfaces[h.surface];
      if (iso.showVolume) integrateResolved(o, d, prevT, h.t, prevV, surface.value, acc);
      const dvec3 n = isoNormal(o + h.t * d, d);
      const double light = volume::kIsoAmbient + (1.0 - volume::kIsoAmbient) * std::abs(glm::dot(n, d));
      const double alpha = surface.opacity;
      acc += (1.0 - acc.w) * glm::dvec4(surface.colorLinear * light * alpha, alpha);
      if (first && first->distance == 0.0) {
        first->distance = h.t;
        first->normal = n;
        first->surface = int(h.surface);
      }
      prevT = h.t;
      prevV = surface.value;
    }
    if (iso.showVolume) integrateResolved(o, d, prevT, t1, prevV, v1, acc);
  }

  // The root of f − v between lo and hi, where f − v is negative at lo when @p loNegative: by
  // bisection on the trilinear field along the ray, to 1e-12 of the distance.
  double isoRoot(const dvec3& o, const dvec3& d, double lo, double hi, bool loNegative,
                 double v) const {
    for (int it = 0; it < 200 && hi - lo > 1e-12 * std::max(std::abs(hi), 1.0); ++it) {
      const double mid = 0.5 * (lo + hi);
      const double g = pointAt(o, d, mid).value - v;  // NaN (missing): not negative
      ((g < 0.0) == loNegative ? lo : hi) = mid;
    }
    return 0.5 * (lo + hi);
  }

  // A graze: the field along a step whose ends lie on one side of v turning back between
  // them, at t (0: none), past v or not, and how far the ray passes from the surface there
  // (|f − v| over the gradient's length).
  struct Graze {
    double t = 0.0;
    bool crosses = false;
    double missMeters = std::numeric_limits<double>::infinity();
  };
  // Where the field along a step whose ends lie on one side of @p v reaches v and comes back
  // between them (a sliver of surface no sample meets, the GPU's cubic finds: it solves the
  // cell's trilinear along the ray). Only in a cell whose nodes' values bracket v (the
  // trilinear field within a cell lies between them); there, where the field's slope has
  // opposite signs at the step's ends, its extremum between them by bisection on the slope's
  // sign. A step lies in one cell here (integrateAcrossFaces cuts at faces).
  Graze grazeAt(const dvec3& o, const dvec3& d, double t0, double t1, double v0, double v1,
                double v) const {
    if (!cellBrackets(pointAt(o, d, 0.5 * (t0 + t1)).q, v)) return {};
    const double h = 1e-6 * (t1 - t0);
    const auto slope = [&](double t) { return pointAt(o, d, t + h).value - pointAt(o, d, t - h).value; };
    const double s0 = pointAt(o, d, t0 + h).value - v0, s1 = v1 - pointAt(o, d, t1 - h).value;
    if (!std::isfinite(s0) || !std::isfinite(s1) || (s0 < 0.0) == (s1 < 0.0)) return {};
    double lo = t0 + h, hi = t1 - h;
    for (int it = 0; it < 60 && hi - lo > 4.0 * h; ++it) {
      const double mid = 0.5 * (lo + hi);
      const double s = slope(mid);
      if (!std::isfinite(s)) return {};
      ((s < 0.0) == (s0 < 0.0) ? lo : hi) = mid;
    }
    Graze g;
    g.t = 0.5 * (lo + hi);
    const double ge = pointAt(o, d, g.t).value - v;
    if (!std::isfinite(ge)) return {};
    g.crosses = (ge < 0.0) != (v0 - v < 0.0);
    g.missMeters = std::abs(ge) / std::max(glm::length(isoGradient(o + g.t * d)), 1e-300);
    return g;
  }

  // The field's kink at a cell face (at t, value @p v there) as a graze (grazeAt's, at a face):
  // where the value along the ray turns back at the face, how far the ray passes from each
  // isosurface there, into @p hit's grazeMeters.
  void faceGraze(const dvec3& o, const dvec3& d, double t, double v, double h, IsoHit& hit) const {
    const double before = pointAt(o, d, t - h).value, after = pointAt(o, d, t + h).value;
    if (!std::isfinite(v) || !std::isfinite(before) || !std::isfinite(after) ||
        (v - before < 0.0) == (after - v < 0.0))
      return;
    double gradient = -1.0;
    for (const IsoSurface& surface : s_.iso.surfaces) {
      if (gradient < 0.0) gradient = std::max(glm::length(isoGradient(o + t * d)), 1e-300);
      hit.grazeMeters = std::min(hit.grazeMeters, std::abs(v - surface.value) / gradient);
    }
  }

  // Whether the stored values at the nodes of the cell holding normalised point @p q (both
  // steps' where time is blended) bracket @p v.
  bool cellBrackets(const dvec3& q, double v) const {
    const auto& pl = s_.placement;
    const dvec3 f = indexOf(q);
    const std::size_t nx = pl.nx, ny = pl.ny, nz = pl.nz;
    double fx = f.x;
    if (wrap_) fx -= double(nx) * std::floor(fx / double(nx));
    const std::size_t i0 = std::min(std::size_t(std::clamp(fx, 0.0, double(nx - 1))), wrap_ ? nx - 1 : nx - 2);
    const std::size_t i1 = wrap_ ? (i0 + 1) % nx : i0 + 1;
    const std::size_t j0 = std::min(std::size_t(std::clamp(f.y, 0.0, double(ny - 1))), ny - 2);
    const std::size_t k0 = std::min(std::size_t(std::clamp(f.z, 0.0, double(nz - 1))), nz - 2);
    double lo = std::numeric_limits<double>::infinity(), hi = -lo;
    for (int c = 0; c < 8; ++c) {
      const std::size_t at = ((c & 1) ? i1 : i0) + nx * (j0 + std::size_t((c >> 1) & 1) +
                                                         ny * (k0 + std::size_t((c >> 2) & 1)));
      lo = std::min(lo, double(values_[at]));
      hi = std::max(hi, double(values_[at]));
      if (fraction_ > 0.0) {
        lo = std::min(lo, double(nextValues_[at]));
        hi = std::max(hi, double(nextValues_[at]));
      }
    }
    return lo <= v && v <= hi;
  }

  // Normalised position of fractional index x on axis a (a wrapping axis counts turns).
  double axisPosition(int a, double x) const {
    const auto& axis = s_.placement.axes[a];
    if (axis.empty()) return x / cells_[a];
    const double cells = cells_[a];
    const double turns = a == 0 && wrap_ ? std::floor(x / cells) : 0.0;
    const double xr = std::clamp(x - turns * cells, 0.0, cells);
    const auto& pos = axis.positions();
    const std::size_t i0 = std::min(std::size_t(xr), pos.size() - 2);
    return pos[i0] + (xr - double(i0)) * (pos[i0 + 1] - pos[i0]) + turns;
  }

  // The unit normal of the isosurface through p, facing the camera (against d): central
  // differences one cell either side in index space (one-sided at the grid's edges), each over
  // the physical distance it spans at the frame's exaggeration (as the GPU, in double).
  dvec3 isoNormal(const dvec3& p, const dvec3& d) const {
    dvec3 n = isoGradient(p);
    const double len = glm::length(n);
    n = len > 0.0 ? n / len : -d;
    return glm::dot(n, d) > 0.0 ? -n : n;
  }

  // The field's gradient at p, value per scene metre (isoNormal's differences).
  dvec3 isoGradient(const dvec3& p) const {
    double rho, lat;
    const dvec3 f = indexOf(uvs(p, rho, lat));
    const Axes axes = axesAt(p, rho, lat);
    const dvec3 metres = axes.metres;
    dvec3 g;
    for (int a = 0; a < 3; ++a) {
      dvec3 lo = f, hi = f;
      lo[a] -= 1.0;
      hi[a] += 1.0;
      if (a != 0 || !wrap_) {
        lo[a] = std::max(lo[a], 0.0);
        hi[a] = std::min(hi[a], cells_[a]);
      }
      double vlo, vhi, w;
      sampleIndex(lo, vlo, w);
      sampleIndex(hi, vhi, w);
      double span = (axisPosition(a, hi[a]) - axisPosition(a, lo[a])) * metres[a];
      if (heights_ && a == 2)  // (the level's tilt left out, as on the GPU)
        span = (columnHeight(f.x, f.y, hi.z) - columnHeight(f.x, f.y, lo.z)) * k_;
      g[a] = (vhi - vlo) / std::max(span, 1e-300);
    }
    return g.x * axes.x + g.y * axes.y + g.z * axes.up;
  }

  // One step from t0 to t1 (where the values are @p v0 and @p v1), cut into pieces that each
  // change the value by at most half a transfer function table entry: a narrow opacity band (a
  // few entries wide) is then resolved whatever the data's gradient, as the step bound alone
  // would not be (docs/RENDERING.md).
  void integrateResolved(const dvec3& o, const dvec3& d, double t0, double t1, double v0,
                         double v1, glm::dvec4& acc) const {
    int pieces = 1;
    if (std::isfinite(v0) && std::isfinite(v1))
      pieces = int(std::clamp(std::ceil(std::abs(v1 - v0) / valueQuantum_), 1.0, 256.0));
    const double dt = (t1 - t0) / pieces;
    for (int i = 0; i < pieces && acc.w < 1.0 - 1e-9; ++i)
      integrate(o, d, t0 + i * dt, i + 1 == pieces ? t1 : t0 + (i + 1) * dt, acc);
  }

  const ReferenceScene& s_;
  const ReferenceOptions& o_;
  double k_;  // vertical exaggeration
  std::optional<ModelTriangles> models_;
  const float* values_ = nullptr;
  const float* nextValues_ = nullptr;
  std::vector<float> ownValues_, ownNextValues_;  // quantized copies, where the format is not float
  // Column levels' heights of both steps (VolumePlacement::columns); null otherwise.
  const std::vector<float>* heights_ = nullptr;
  const std::vector<float>* nextHeights_ = nullptr;
  double fraction_ = 0.0;
  bool wrap_ = false;
  dvec3 cells_{1.0};
  double rBottom_ = 0.0, rTop_ = 0.0;
  double valueQuantum_ = 0.0;  // half a transfer function table entry, data units
  bool clear_ = false;         // nothing to march: no opacity, no surfaces
  double groundMin_ = 0.0, groundMax_ = 0.0, groundCellMeters_ = 1.0;  // a slice above ground
};

}  // namespace

ReferenceScene sceneOf(const volume::LoadedVolume& v, const volume::TransferFunction* transfer) {
  ReferenceScene scene;
  scene.placement = v.placement;
  scene.steps = v.steps;
  scene.format = v.format;
  scene.transfer = transfer;
  scene.iso = v.rayCast.iso;
  scene.slice = v.slice;
  scene.section = v.section;
  return scene;
}

struct Probe::Impl {
  ReferenceScene scene;
  ReferenceOptions options;
  Marcher marcher;
  explicit Impl(const ReferenceScene& s) : scene(s), marcher(scene, 1.0, options) {}
};

Probe::Probe(const ReferenceScene& scene) : impl_(std::make_unique<Impl>(scene)) {}
Probe::~Probe() = default;

ProbeValue Probe::at(double longitudeRadians, double latitudeRadians, double heightMeters) const {
  return impl_->marcher.probe(longitudeRadians, latitudeRadians, heightMeters);
}

// @p each(x, y, origin, direction) for every pixel of the camera's viewport, on all cores.
template <typename Each>
void forEachPixel(const geo::Camera& camera, const Each& each) {
  const int w = camera.widthPx(), h = camera.heightPx();
  tbb::parallel_for(tbb::blocked_range<int>(0, h), [&](const tbb::blocked_range<int>& rows) {
    for (int y = rows.begin(); y != rows.end(); ++y)
      for (int x = 0; x < w; ++x)
        each(x, y, camera.positionMeters(), camera.rayDirection(x + 0.5, y + 0.5));
  });
}

// Every pixel of the camera's viewport from @p shade(origin, direction), on all cores.
template <typename Shade>
io::Image renderPixels(const geo::Camera& camera, const Shade& shade) {
  io::Image image(camera.widthPx(), camera.heightPx());
  forEachPixel(camera, [&](int x, int y, const dvec3& o, const dvec3& d) {
    const dvec3 c = shade(o, d);
    std::uint8_t* px = image.at(x, y);
    for (int i = 0; i < 3; ++i) px[i] = io::srgbByte(c[i]);
    px[3] = 255;
  });
  return image;
}

io::Image render(const geo::Camera& camera, const ReferenceScene& scene, double exaggeration,
                 const ReferenceOptions& options) {
  assert(exaggeration > 0.0);
  const Marcher marcher(scene, exaggeration, options, &camera);
  return renderPixels(camera,
                      [&](const dvec3& o, const dvec3& d) { return marcher.shade(o, d); });
}

std::vector<IsoHit> firstIsoHits(const geo::Camera& camera, const ReferenceScene& scene,
                                 double exaggeration, const ReferenceOptions& options) {
  assert(exaggeration > 0.0);
  const Marcher marcher(scene, exaggeration, options, &camera);
  const auto w = std::size_t(camera.widthPx());
  std::vector<IsoHit> hits(w * std::size_t(camera.heightPx()));
  forEachPixel(camera, [&](int x, int y, const dvec3& o, const dvec3& d) {
    marcher.shade(o, d, &hits[std::size_t(y) * w + std::size_t(x)]);
  });
  return hits;
}

io::Image renderBackground(const geo::Camera& camera, const ReferenceScene& scene) {
  return renderPixels(camera, [&](const dvec3& o, const dvec3& d) {
    if (geo::intersectSphere(o, d, geo::kEarthRadiusMeters) < 0.0) return scene.skyLinear;
    const double a = std::min(scene.globeOpacity, 1.0);
    return a * scene.sphereLinear + (1.0 - a) * scene.skyLinear;
  });
}

}  // namespace atmo::reference
