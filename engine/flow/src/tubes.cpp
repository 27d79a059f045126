#include "atmoglobe/flow/tubes.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <glm/geometric.hpp>
#include <glm/mat4x4.hpp>
#include <glm/matrix.hpp>
#include <limits>

#include "atmoglobe/flow/seeds.hpp"
#include "atmoglobe/io/srgb.hpp"
#include "atmoglobe/volume/transfer_function.hpp"

namespace atmo::flow {

using glm::dvec3;

namespace {

// The colour map as a texture of 2 + 256 texels: texel 0 grey (missing values), 1..256 the map.
constexpr int kRampTexels = volume::TransferFunction::kEntries;
constexpr int kTexels = kRampTexels + 2;

Result<io::Image> rampImage(const std::string& name) {
  const auto* stops = volume::TransferFunction::colormap(name);
  if (stops == nullptr) return makeUsageError(fmt::format("colour map '{}': unknown", name));
  const auto tf = volume::TransferFunction::fromStops(*stops, {{0.0, 1.0}, {1.0, 1.0}}, 0.0, 1.0);
  io::Image image(kTexels, 1);
  for (int x = 0; x < kTexels; ++x) {
    const int i = std::clamp(x - 1, 0, kRampTexels - 1);
    const glm::vec4 c = x == 0 ? glm::vec4(0.35f, 0.35f, 0.35f, 1.0f) : tf.table()[std::size_t(i)];
    std::uint8_t* p = image.at(x, 0);
    for (int k = 0; k < 3; ++k) p[k] = io::srgbByte(double(c[k]));
    p[3] = 255;
  }
  return image;
}

// The texture coordinate of @p value on the ramp (a texel's centre; missing: texel 0's).
float rampU(double value, const TubeStyle& s) {
  if (!std::isfinite(value)) return 0.5f / float(kTexels);
  const double span = s.maxValue - s.minValue;
  const double t = span > 0.0 ? std::clamp((value - s.minValue) / span, 0.0, 1.0) : 0.5;
  return float((1.5 + t * double(kRampTexels - 1)) / double(kTexels));
}

// The distance from @p p to the segment @p a–@p b.
double toSegment(const dvec3& p, const dvec3& a, const dvec3& b) {
  const dvec3 ab = b - a;
  const double len2 = glm::dot(ab, ab);
  const double t = len2 > 0.0 ? std::clamp(glm::dot(p - a, ab) / len2, 0.0, 1.0) : 0.0;
  return glm::length(p - (a + t * ab));
}

// One line's centres at exaggeration k, each kept point's index with it: the points a tube
// needs, every point dropped within kThinning of the radius of the chord between the kept ones
// around it (a greedy pass: a straight stretch of many steps becomes one segment).
constexpr double kThinning = 0.1;
std::vector<std::pair<dvec3, std::size_t>> centres(const TraceLine& l, double k, double radius) {
  std::vector<dvec3> all;
  for (const TracePoint& p : l.points) all.push_back(geo::toCartesian(geo::toCartographic(p.positionMeters), k));
  std::vector<std::pair<dvec3, std::size_t>> out;
  if (all.empty()) return out;
  out.push_back({all[0], 0});
  std::size_t a = 0;
  for (std::size_t b = 2; b <= all.size(); ++b) {
    bool fits = b < all.size();
    for (std::size_t i = a + 1; fits && i < b; ++i)
      fits = toSegment(all[i], all[a], all[b]) <= kThinning * radius;
    if (!fits && glm::length(all[b - 1] - all[a]) > 0.01 * radius) {
      out.push_back({all[b - 1], b - 1});
      a = b - 1;
    }
  }
  return out;
}

// A unit vector across @p t (any, stable: away from the axis t is nearest).
dvec3 across(const dvec3& t) {
  const dvec3 a = std::abs(t.x) < 0.9 ? dvec3(1, 0, 0) : dvec3(0, 1, 0);
  return glm::normalize(glm::cross(t, a));
}

struct Builder {
  const TubeStyle& style;
  glm::dmat4 fromScene;  // scene metres → the model's frame
  globe::ModelPrimitive prim;

  glm::vec3 local(const dvec3& p) const { return glm::vec3(dvec3(fromScene * glm::dvec4(p, 1.0))); }
  glm::vec3 localDir(const dvec3& d) const {
    return glm::vec3(glm::normalize(dvec3(fromScene * glm::dvec4(d, 0.0))));
  }

  // Rings around each centre, the frame carried along the line (parallel transport: no twist),
  // quads between rings and a fan over each end.
  void add(const std::vector<std::pair<dvec3, std::size_t>>& c, const std::vector<double>& values,
           std::size_t first) {
    const auto n = c.size(), sides = std::size_t(style.sides);
    const auto base = std::uint32_t(prim.vertices.size());
    dvec3 normal{0.0};
    for (std::size_t i = 0; i < n; ++i) {
      const dvec3 t = glm::normalize(c[std::min(i + 1, n - 1)].first - c[i > 0 ? i - 1 : 0].first);
      normal = i == 0 ? across(t) : glm::normalize(normal - glm::dot(normal, t) * t);
      const dvec3 b = glm::cross(t, normal);
      const float u = rampU(values[first + c[i].second], style);
      for (std::size_t s = 0; s < sides; ++s) {
        const double a = 2.0 * geo::kPi * double(s) / double(sides);
        const dvec3 r = std::cos(a) * normal + std::sin(a) * b;
        prim.vertices.push_back({local(c[i].first + style.radiusMeters * r), localDir(r), {u, 0.5f}});
      }
    }
    for (std::size_t i = 0; i + 1 < n; ++i)
      for (std::size_t s = 0; s < sides; ++s) {
        const auto a = base + std::uint32_t(i * sides + s), b2 = base + std::uint32_t(i * sides + (s + 1) % sides);
        const auto a1 = a + std::uint32_t(sides), b1 = b2 + std::uint32_t(sides);
        prim.indices.insert(prim.indices.end(), {a, b2, b1, a, b1, a1});
      }
    for (int end = 0; end < 2; ++end) {
      const std::size_t i = end == 0 ? 0 : n - 1;
      const dvec3 t = glm::normalize(c[end == 0 ? 1 : n - 1].first - c[end == 0 ? 0 : n - 2].first);
      const auto centre = std::uint32_t(prim.vertices.size());
      const float u = rampU(values[first + c[i].second], style);
      prim.vertices.push_back({local(c[i].first), localDir(end == 0 ? -t : t), {u, 0.5f}});
      for (std::size_t s = 0; s < sides; ++s) {
        const auto a = base + std::uint32_t(i * sides + s), b2 = base + std::uint32_t(i * sides + (s + 1) % sides);
        if (end == 0)
          prim.indices.insert(prim.indices.end(), {centre, b2, a});
        else
          prim.indices.insert(prim.indices.end(), {centre, a, b2});
      }
    }
  }
};

}  // namespace

Result<globe::PlacedModel> tubeModel(const std::vector<TraceLine>& lines,
                                     const std::vector<double>& values, const TubeStyle& style,
                                     double k) {
  std::size_t points = 0;
  for (const auto& l : lines) points += l.points.size();
  if (values.size() != points)
    return makeError(fmt::format("{} values for the lines' {} points", values.size(), points));
  auto ramp = rampImage(style.colormap);
  if (!ramp) return ramp.error();
  const TraceLine* firstLine = nullptr;
  for (const auto& l : lines)
    if (!l.points.empty()) {
      firstLine = &l;
      break;
    }
  if (firstLine == nullptr) return makeError("no lines to draw");
  const geo::Cartographic anchor = geo::toCartographic(firstLine->points.front().positionMeters);
  globe::PlacedModel placed;
  placed.placement.longitudeDeg = geo::degrees(anchor.longitudeRadians);
  placed.placement.latitudeDeg = geo::degrees(anchor.latitudeRadians);
  Builder b{style, glm::inverse(globe::modelToScene(placed.placement, k)), {}};
  b.prim.texture = 0;
  b.prim.doubleSided = false;  // closed tubes, wound outward
  std::size_t first = 0, drawn = 0;
  for (const auto& l : lines) {
    const auto c = centres(l, k, style.radiusMeters);
    if (c.size() >= 2) {
      b.add(c, values, first);
      ++drawn;
    }
    first += l.points.size();
  }
  if (drawn == 0) return makeError("no line is long enough to draw (each stopped at its seed)");
  auto model = std::make_shared<globe::Model>();
  model->path = "lines";
  model->boundsMin = dvec3(std::numeric_limits<double>::max());
  model->boundsMax = dvec3(std::numeric_limits<double>::lowest());
  for (const auto& v : b.prim.vertices) {
    model->boundsMin = glm::min(model->boundsMin, dvec3(v.position));
    model->boundsMax = glm::max(model->boundsMax, dvec3(v.position));
  }
  model->triangles = b.prim.indices.size() / 3;
  model->primitives.push_back(std::move(b.prim));
  model->textures.push_back(std::move(ramp.value()));
  placed.model = std::move(model);
  return placed;
}

}  // namespace atmo::flow

namespace atmo::flow {

namespace {

// The data's size across: its extent's diagonal on the sphere, metres.
double extentDiagonalMeters(const data::Dataset& d) {
  const geo::GeoExtent& e = d.extent();
  const double w = e.widthRadians() * std::cos(e.centerLatitudeRadians()), h = e.heightRadians();
  return geo::kEarthRadiusMeters * std::hypot(w, h);
}

// The colour along the lines: @p by's values, or the wind's speed (the first 2 or 3 columns).
std::vector<double> colourValues(const SampledLines& s, bool bySpeed) {
  if (!bySpeed) return s.values.back();
  std::vector<double> out(s.values[0].size());
  for (std::size_t i = 0; i < out.size(); ++i) {
    double sum = 0.0;
    for (std::size_t c = 0; c < s.values.size(); ++c) sum += s.values[c][i] * s.values[c][i];
    out[i] = std::sqrt(sum);
  }
  return out;
}

}  // namespace

Result<SceneLines> traceSceneLines(std::shared_ptr<const data::Dataset> d,
                                   const SceneLinesRequest& r, double step) {
  auto names = findWind(*d, r.wind, "--wind");
  if (!names) return names.error();
  if (!r.colourBy.empty())
    if (auto v = d->variable(r.colourBy); !v) return makeUsageError("--line-colour: " + v.error().message);
  const double start = timeOfStep(*d, step);
  DataWind wind(d, names.value());
  if (auto s = checkSeeds(wind, r.seeds, start, *d); !s) return s.error();
  FrozenWind frozen(wind, start);
  WindField& field = r.pathlines ? static_cast<WindField&>(wind) : frozen;
  auto lines = trace(field, toCartesian(r.seeds), start, r.trace);
  if (!lines) return lines.error();
  std::vector<std::string> columns;
  if (r.colourBy.empty()) {
    columns = {names->u, names->v};
    if (!names->w.empty()) columns.push_back(names->w);
  } else {
    columns = {r.colourBy};
  }
  auto sampled = sampleAlong(d, std::move(lines.value()), columns, start, !r.pathlines);
  if (!sampled) return sampled.error();
  SceneLines out;
  out.windLeftOut = names->leftOut;
  out.colourValues = colourValues(sampled.value(), r.colourBy.empty());
  out.colourName = r.colourBy.empty() ? "wind speed" : r.colourBy;
  out.colourUnits = r.colourBy.empty() ? "m/s" : sampled->units.front();
  out.sampled = std::move(sampled.value());
  out.style.radiusMeters = r.tubeKm > 0.0 ? r.tubeKm * 1000.0 : std::max(100.0, extentDiagonalMeters(*d) / 400.0);
  double lo = std::numeric_limits<double>::infinity(), hi = -lo;
  for (double v : out.colourValues)
    if (std::isfinite(v)) {
      lo = std::min(lo, v);
      hi = std::max(hi, v);
    }
  out.style.minValue = std::isfinite(lo) ? lo : 0.0;
  out.style.maxValue = std::isfinite(hi) && hi > lo ? hi : out.style.minValue + 1.0;
  return out;
}

}  // namespace atmo::flow
