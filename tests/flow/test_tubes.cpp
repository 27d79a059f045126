// Lines as tubes (engine/flow/tubes.hpp): a straight line's tube is a cylinder of the radius
// asked for about its centres at R + h·k, its triangles facing out, coloured along the ramp by
// the values, missing values grey; lines stopped at their seed are left out.
#include <catch2/catch.hpp>
#include <algorithm>
#include <cmath>
#include <glm/geometric.hpp>
#include <glm/matrix.hpp>
#include <limits>

#include "atmoglobe/flow/tubes.hpp"
#include "atmoglobe/geo/earth.hpp"

using namespace atmo;
using glm::dvec3;

namespace {

// A line from (-70, 25) eastward, @p n points 10 km apart at height @p h, zigzagging ±@p zigDeg
// of latitude (0: along the latitude).
flow::TraceLine eastward(std::size_t n, double h, double zigDeg = 0.05) {
  flow::TraceLine l;
  for (std::size_t i = 0; i < n; ++i)
    l.points.push_back({double(i) * 60.0, geo::toCartesian(geo::Cartographic::fromDegrees(
                                              -70.0 + 0.1 * double(i), 25.0 + (i % 2 ? zigDeg : 0.0), h))});
  return l;
}

}  // namespace

TEST_CASE("a line's tube is a cylinder about its exaggerated centres, facing out", "[flow]") {
  const double k = 20.0, h = 3000.0;
  flow::TraceLine line = eastward(12, h);
  std::vector<double> values;
  for (std::size_t i = 0; i < 12; ++i) values.push_back(double(i));
  values[5] = std::numeric_limits<double>::quiet_NaN();
  flow::TubeStyle style;
  style.radiusMeters = 2000.0;
  style.minValue = 0.0;
  style.maxValue = 11.0;
  // The second line, stopped at its seed, is left out; its one value follows the first's 12.
  values.push_back(0.0);
  auto placed = flow::tubeModel({line, flow::TraceLine{{line.points.front()}, flow::LineEnd::MissingWind}},
                           values, style, k);
  REQUIRE(placed);
  const globe::Model& m = *placed->model;
  REQUIRE(m.primitives.size() == 1);
  const auto& p = m.primitives[0];
  const std::size_t sides = std::size_t(style.sides);
  CHECK(p.vertices.size() == 12 * sides + 2);         // rings and the two caps' centres
  CHECK(m.triangles == 11 * sides * 2 + 2 * sides);  // quads between rings, two fans
  const glm::dmat4 toScene = globe::modelToScene(placed->placement, k);
  const auto scene = [&](const glm::vec3& v) { return dvec3(toScene * glm::dvec4(dvec3(v), 1.0)); };
  // Every ring vertex is the radius from its centre at R + h·k (float vertices relative to an
  // origin under the line: 1e-2 m of 1e6 m), its normal the way from the centre.
  for (std::size_t i = 0; i < 12; ++i) {
    const dvec3 c = geo::toCartesian(geo::toCartographic(line.points[i].positionMeters), k);
    for (std::size_t s = 0; s < sides; ++s) {
      const auto& v = p.vertices[i * sides + s];
      const dvec3 q = scene(v.position);
      CHECK(glm::length(q - c) == Approx(style.radiusMeters).margin(0.05));
      const dvec3 n = glm::normalize(dvec3(toScene * glm::dvec4(dvec3(v.normal), 0.0)));
      CHECK(glm::dot(n, glm::normalize(q - c)) > 0.999);
    }
  }
  // Every triangle faces out: its winding's normal along the vertices' own.
  for (std::size_t t = 0; t < p.indices.size(); t += 3) {
    const auto& a = p.vertices[p.indices[t]], &b = p.vertices[p.indices[t + 1]], &c = p.vertices[p.indices[t + 2]];
    const glm::vec3 face = glm::cross(b.position - a.position, c.position - a.position);
    CHECK(glm::dot(face, a.normal + b.normal + c.normal) > 0.0f);
  }
  // The colour: the ramp's texture coordinate grows with the value; missing is texel 0 (grey).
  CHECK(p.vertices[0].uv.x < p.vertices[11 * sides].uv.x);
  const float missingU = p.vertices[5 * sides].uv.x;
  CHECK(missingU < p.vertices[0].uv.x);
  const io::Image& ramp = m.textures.at(0);
  CHECK(ramp.at(0, 0)[0] == ramp.at(0, 0)[1]);  // grey
  CHECK(ramp.at(0, 0)[1] == ramp.at(0, 0)[2]);
}

TEST_CASE("a tube drops the points its axis does not need, within a tenth of its radius", "[flow]") {
  // Along a latitude in 10 km steps the line bends by under 2 m a step: within the 0.1 × 5 km
  // allowed, few of its 40 points remain rings (4 here); every point of the line stays within
  // 0.1 r of the axis drawn.
  const flow::TraceLine line = eastward(40, 2000.0, 0.0);
  flow::TubeStyle style;
  style.radiusMeters = 5000.0;
  auto placed = flow::tubeModel({line}, std::vector<double>(40, 1.0), style, 1.0);
  REQUIRE(placed);
  const auto& p = placed->model->primitives[0];
  const std::size_t sides = std::size_t(style.sides), rings = (p.vertices.size() - 2) / sides;
  INFO(rings << " rings");
  CHECK(rings >= 2);
  CHECK(rings < 10);
  // The axis: each ring's centre (the mean of its vertices), in scene metres.
  const glm::dmat4 toScene = globe::modelToScene(placed->placement, 1.0);
  std::vector<dvec3> axis;
  for (std::size_t r = 0; r < rings; ++r) {
    dvec3 c{0.0};
    for (std::size_t v = 0; v < sides; ++v) c += dvec3(p.vertices[r * sides + v].position);
    axis.push_back(dvec3(toScene * glm::dvec4(c / double(sides), 1.0)));
  }
  for (const auto& pt : line.points) {
    double nearest = 1e30;
    for (std::size_t r = 0; r + 1 < axis.size(); ++r) {
      const dvec3 ab = axis[r + 1] - axis[r];
      const double t = std::clamp(glm::dot(pt.positionMeters - axis[r], ab) / glm::dot(ab, ab), 0.0, 1.0);
      nearest = std::min(nearest, glm::length(pt.positionMeters - (axis[r] + t * ab)));
    }
    // 0.1 r, and float vertices (1e-2 m) averaged into the centres.
    CHECK(nearest <= 0.1 * style.radiusMeters + 0.05);
  }
}

TEST_CASE("tubes refuse lines too short to draw and an unknown colour map", "[flow]") {
  flow::TubeStyle style;
  const flow::TraceLine one{{{0.0, geo::toCartesian(geo::Cartographic::fromDegrees(-70, 25, 0))}},
                            flow::LineEnd::MissingWind};
  const auto none = flow::tubeModel({one}, {1.0}, style, 1.0);
  REQUIRE_FALSE(none);
  CHECK(none.error().message == "no line is long enough to draw (each stopped at its seed)");
  style.colormap = "nope";
  const auto bad = flow::tubeModel({eastward(3, 0.0)}, {1, 2, 3}, style, 1.0);
  REQUIRE_FALSE(bad);
  CHECK(bad.error().message == "colour map 'nope': unknown");
}
