#include "atmoglobe/flow/barbs.hpp"

#include <algorithm>
#include <cmath>
#include <glm/geometric.hpp>
#include <set>

namespace atmo::flow {

using glm::dvec2;
using glm::dvec3;

BarbShape barbShape(double speedKnots) {
  BarbShape s;
  if (!(speedKnots >= 2.5)) {
    s.calm = true;
    return s;
  }
  int rest = 5 * int(std::floor(speedKnots / 5.0 + 0.5));
  s.pennants = rest / 50;
  rest %= 50;
  s.barbs = rest / 10;
  s.halves = (rest % 10) / 5;
  return s;
}

Strokes barbStrokes(double east, double north, double length, bool southern) {
  const double speed = std::hypot(east, north);
  const BarbShape shape = barbShape(speed / kMetresPerSecondPerKnot);
  Strokes out;
  if (shape.calm) {
    std::vector<dvec2> circle;
    for (int i = 0; i <= 16; ++i) {
      const double a = 2.0 * geo::kPi * i / 16.0;
      circle.push_back(0.2 * length * dvec2(std::cos(a), std::sin(a)));
    }
    out.push_back(std::move(circle));
    return out;
  }
  const dvec2 d = -dvec2(east, north) / speed;  // along the staff: towards where it comes from
  // The feathers' side: the staff's right looking out along it (towards low pressure) in the
  // north, its left in the south; each feather leans out towards the staff's end.
  const dvec2 side = (southern ? -1.0 : 1.0) * dvec2(d.y, -d.x);
  const dvec2 feather = 0.38 * length * side + 0.12 * length * d;
  const double gap = 0.13 * length;
  out.push_back({dvec2(0.0), length * d});
  double s = length;
  for (int i = 0; i < shape.pennants; ++i) {
    out.push_back({s * d, s * d + feather, (s - gap) * d, s * d});
    s -= gap * 1.2;
  }
  if (shape.pennants == 0 && shape.barbs == 0) s -= gap;  // a lone half barb stands off the end
  for (int i = 0; i < shape.barbs; ++i, s -= gap) out.push_back({s * d, s * d + feather});
  if (shape.halves) out.push_back({s * d, s * d + 0.5 * feather});
  return out;
}

Strokes arrowStrokes(double east, double north, double metresPerSpeed) {
  const double speed = std::hypot(east, north);
  if (!(speed > 0.0)) return {};
  const dvec2 dir = dvec2(east, north) / speed;
  const dvec2 tip = speed * metresPerSpeed * dir;
  const double head = 0.25 * speed * metresPerSpeed;
  const dvec2 back = -dir, across(-dir.y, dir.x);
  const double c = std::cos(geo::radians(25.0)), sn = std::sin(geo::radians(25.0));
  return {{dvec2(0.0), tip},
          {tip + head * (c * back + sn * across), tip, tip + head * (c * back - sn * across)}};
}

std::vector<globe::Polyline> onSphere(const Strokes& strokes, const geo::Cartographic& point) {
  const geo::LocalFrame f = geo::localFrame(point.longitudeRadians, point.latitudeRadians);
  const dvec3 base = geo::toCartesian(point);
  std::vector<globe::Polyline> out;
  for (const auto& stroke : strokes) {
    globe::Polyline line;
    for (const dvec2& v : stroke) {
      const geo::Cartographic c = geo::toCartographic(base + v.x * f.east + v.y * f.north);
      line.points.push_back({geo::degrees(c.longitudeRadians), geo::degrees(c.latitudeRadians),
                             point.heightMeters});
    }
    out.push_back(std::move(line));
  }
  return out;
}

GroundWind groundWindOf(const WindField& field, double t) {
  return [&field, t](const geo::Cartographic& c) -> std::optional<dvec2> {
    const WindSample s = field.at(geo::toCartesian(c), t);
    if (s.status != WindSample::Status::Value) return std::nullopt;
    const geo::LocalFrame f = geo::localFrame(c.longitudeRadians, c.latitudeRadians);
    return dvec2(glm::dot(s.velocity, f.east), glm::dot(s.velocity, f.north));
  };
}

namespace {

// Pixels per metre at @p distance from the camera.
double pixelsPerMetre(const geo::Camera& camera, double distance) {
  return 0.5 * double(camera.heightPx()) / std::tan(0.5 * camera.verticalFovRadians()) / distance;
}

// Whether the sea-level sphere hides @p p from @p eye (the segment between them crosses it).
bool behindHorizon(const dvec3& eye, const dvec3& p) {
  const dvec3 v = p - eye;
  const double a = glm::dot(v, v), b = 2.0 * glm::dot(eye, v);
  const double c = glm::dot(eye, eye) - geo::kEarthRadiusMeters * geo::kEarthRadiusMeters;
  const double disc = b * b - 4.0 * a * c;
  if (disc <= 0.0) return false;
  const double t = (-b - std::sqrt(disc)) / (2.0 * a);
  return t > 1e-9 && t < 1.0 - 1e-9;
}

// The lattice's spacing, degrees: 0.01° × 2^n, the finest at least @p spacingPx apart where
// the level (radius @p rho) is nearest the camera.
double latticeDegrees(const geo::Camera& camera, double rho, double spacingPx) {
  const double nearest = std::max(glm::length(camera.positionMeters()) - rho, camera.nearMeters());
  const double metres = spacingPx / pixelsPerMetre(camera, nearest);
  const double degrees = geo::degrees(metres / geo::kEarthRadiusMeters);
  const double n = std::max(0.0, std::ceil(std::log2(degrees / 0.01)));
  return 0.01 * std::exp2(n);
}

}  // namespace

ViewGlyphs glyphsForView(const geo::Camera& camera, double k, const geo::GeoExtent& extent,
                         const GlyphLayout& layout, const GroundWind& wind, std::size_t maxGlyphs) {
  ViewGlyphs out;
  const double rho = geo::kEarthRadiusMeters + layout.heightMeters * k;
  double step = latticeDegrees(camera, rho, layout.spacingPx);
  // Never more nodes over the data than a few times the glyphs asked for: a close view of a
  // wide extent coarsens the lattice (the thinning on screen does the rest).
  const double widthDeg = geo::degrees(extent.widthRadians()), heightDeg = geo::degrees(extent.heightRadians());
  while ((widthDeg / step) * (heightDeg / step) > 400.0 * double(maxGlyphs)) step *= 2.0;
  out.latticeDegrees = step;
  const double S = layout.spacingPx;
  std::set<std::pair<long, long>> taken;  // screen cells of the spacing holding a glyph
  const double west = geo::degrees(extent.westRadians()), south = geo::degrees(extent.southRadians());
  const double lat0 = std::ceil(south / step) * step, lon0 = std::ceil(west / step) * step;
  for (double lat = lat0; lat <= south + heightDeg + 1e-9; lat += step) {
    for (double lon = lon0; lon <= west + widthDeg + 1e-9; lon += step) {
      if (out.glyphs >= maxGlyphs) return out;
      const geo::Cartographic c = geo::Cartographic::fromDegrees(lon, lat, layout.heightMeters);
      const dvec3 p = geo::toCartesian(c, k);
      const dvec3 px = camera.projectToPixel(p);
      if (px.z < 0.0 || px.x < -S || px.y < -S || px.x > camera.widthPx() + S ||
          px.y > camera.heightPx() + S || behindHorizon(camera.positionMeters(), p))
        continue;
      const std::pair<long, long> cell{long(std::floor(px.x / S)), long(std::floor(px.y / S))};
      if (taken.count(cell)) continue;
      const auto uv = wind(c);
      if (!uv) continue;
      taken.insert(cell);
      const double metres = 0.8 * S / pixelsPerMetre(camera, glm::length(p - camera.positionMeters()));
      const Strokes strokes = layout.style == GlyphStyle::Barbs
                                  ? barbStrokes(uv->x, uv->y, metres, lat < 0.0)
                                  : arrowStrokes(uv->x, uv->y, metres / layout.arrowFullSpeed);
      for (auto& l : onSphere(strokes, c)) out.lines.push_back(std::move(l));
      ++out.glyphs;
    }
  }
  return out;
}

}  // namespace atmo::flow
