// View culling and the grouping of overlay lines by cell, without GL: the culler never drops
// a piece of the globe the camera sees (checked by sampling points of the pieces against the
// camera's own projection and the occluding sphere), yet drops most of the world from a
// regional view; every segment lands in exactly one cell; each cell's resolution stays within
// a pixel where a coarser one would not.
#include <catch2/catch.hpp>
#include <algorithm>
#include <cmath>
#include <random>

#include <glm/geometric.hpp>

#include "atmoglobe/geo/camera.hpp"
#include "atmoglobe/geo/earth.hpp"
#include "atmoglobe/globe/culling.hpp"
#include "atmoglobe/globe/line_cells.hpp"
#include "atmoglobe/globe/vectors.hpp"

using namespace atmo;

namespace {

// Whether the camera sees point p: in front, inside the picture, and not behind the sphere of
// radius `occluder` (the segment from the eye to p does not pass through it).
bool sees(const geo::Camera& camera, const glm::dvec3& p, double occluder) {
  const glm::dvec3 px = camera.projectToPixel(p);
  if (!(px.z > 0.0) || px.x < 0.0 || px.y < 0.0 || px.x > camera.widthPx() ||
      px.y > camera.heightPx())
    return false;
  const glm::dvec3 eye = camera.positionMeters(), d = p - eye;
  const double len = glm::length(d);
  const glm::dvec3 u = d / len;
  const double b = glm::dot(eye, u), c = glm::dot(eye, eye) - occluder * occluder;
  const double disc = b * b - c;
  if (disc <= 0.0) return true;
  const double t0 = -b - std::sqrt(disc), t1 = -b + std::sqrt(disc);
  return !(t1 > 0.0 && t0 < len * (1.0 - 1e-9));  // hit before reaching p
}

// A random direction within `angle` of `axis`.
glm::dvec3 inCap(std::mt19937& rng, const glm::dvec3& axis, double angle) {
  std::uniform_real_distribution<double> u(0.0, 1.0);
  const double cosA = 1.0 - u(rng) * (1.0 - std::cos(angle));
  const double phi = 2.0 * geo::kPi * u(rng);
  const glm::dvec3 t = glm::normalize(glm::cross(axis, std::abs(axis.z) < 0.9 ? glm::dvec3(0, 0, 1) : glm::dvec3(1, 0, 0)));
  const glm::dvec3 b = glm::cross(axis, t);
  const double s = std::sqrt(1.0 - cosA * cosA);
  return glm::normalize(axis * cosA + (t * std::cos(phi) + b * std::sin(phi)) * s);
}

// A random direction exactly `angle` from `axis`.
glm::dvec3 rim(std::mt19937& rng, const glm::dvec3& axis, double angle) {
  std::uniform_real_distribution<double> u(0.0, 2.0 * geo::kPi);
  const double phi = u(rng);
  const glm::dvec3 t = glm::normalize(glm::cross(axis, std::abs(axis.z) < 0.9 ? glm::dvec3(0, 0, 1) : glm::dvec3(1, 0, 0)));
  const glm::dvec3 b = glm::cross(axis, t);
  return glm::normalize(axis * std::cos(angle) + (t * std::cos(phi) + b * std::sin(phi)) * std::sin(angle));
}

geo::Camera randomCamera(std::mt19937& rng) {
  std::uniform_real_distribution<double> lon(-180.0, 180.0), lat(-70.0, 70.0), range(50.0, 20000.0),
      heading(0.0, 360.0), pitch(-90.0, -5.0);
  const auto lookAt =
      geo::LookAt::fromDegrees(lon(rng), lat(rng), range(rng), heading(rng), pitch(rng)).value();
  return geo::Camera::fromLookAt(lookAt, 640, 360, geo::radians(45.0), 1.0);
}

}  // namespace

TEST_CASE("view culling keeps every piece the camera sees and drops most of the rest",
          "[globe][culling]") {
  std::mt19937 rng(20261221);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  int seen = 0, culled = 0, trials = 0;
  for (int c = 0; c < 60; ++c) {
    const geo::Camera camera = randomCamera(rng);
    const double k = 1.0 + 19.0 * u(rng);
    const double occluder = geo::kEarthRadiusMeters;
    const globe::ViewCuller culler(camera, occluder);
    for (int piece = 0; piece < 150; ++piece) {
      const glm::dvec3 axis = inCap(rng, glm::dvec3(0, 0, 1), geo::kPi);
      const double angle = geo::radians(0.05 + 5.0 * u(rng));
      const double rLo = occluder + k * 1000.0 * u(rng);
      const double rHi = rLo + k * 8000.0 * u(rng);
      const globe::SurfaceBound bound = globe::capBound(axis, angle, rLo, rHi);
      const globe::Culled verdict = culler.test(bound);
      bool anySeen = false;
      for (int s = 0; s < 300 && !anySeen; ++s) {
        const double r = rLo + (rHi - rLo) * u(rng);
        // Points on the cap's rim too: they are the first to show.
        const glm::dvec3 dir = s % 3 == 0 ? rim(rng, axis, angle) : inCap(rng, axis, angle);
        anySeen = sees(camera, dir * r, occluder);
      }
      ++trials;
      seen += anySeen ? 1 : 0;
      culled += verdict != globe::Culled::No ? 1 : 0;
      INFO("camera " << c << " piece " << piece);
      if (anySeen) REQUIRE(verdict == globe::Culled::No);
    }
  }
  INFO(seen << " of " << trials << " pieces seen, " << culled << " culled");
  // From these views most of the globe is out of the picture or beyond the horizon; a culler
  // that kept everything (or nothing) would fail one of these.
  CHECK(seen > trials / 50);
  CHECK(culled > trials / 2);
}

TEST_CASE("a cap's bound holds the cap's points", "[globe][culling]") {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  for (int i = 0; i < 500; ++i) {
    const glm::dvec3 axis = inCap(rng, glm::dvec3(0, 0, 1), geo::kPi);
    const double angle = geo::radians(u(rng) < 0.1 ? 95.0 : 0.01 + 30.0 * u(rng));
    const double rLo = geo::kEarthRadiusMeters - 1e4 + 2e4 * u(rng), rHi = rLo + 2e5 * u(rng);
    const globe::SurfaceBound b = globe::capBound(axis, angle, rLo, rHi);
    for (int s = 0; s < 50; ++s) {
      const glm::dvec3 p = inCap(rng, axis, angle) * (rLo + (rHi - rLo) * u(rng));
      INFO("cap of " << geo::degrees(angle) << "°");
      REQUIRE(glm::length(p - b.centre) <= b.radius);
    }
  }
}

TEST_CASE("overlay segments fall into exactly one cell, and culled cells hide nothing seen",
          "[globe][culling]") {
  // The graticule at 5° tessellated to 0.5°, raised 3 km (as lines on mountains at k = 1) so
  // the heights matter: every segment lands in its middle's cell, nothing lost or doubled.
  std::vector<globe::LineVertex> segments =
      globe::tessellateLines(globe::graticuleLines(5.0), nullptr, 0.5);
  for (auto& v : segments) v.height = 3000.0f;
  const std::vector<globe::LineVertex> original = segments;
  const globe::LineCells cells = globe::LineCells::group(segments);
  REQUIRE(segments.size() == original.size());
  auto key = [](const globe::LineVertex& a, const globe::LineVertex& b) {
    return std::tuple(a.up.x, a.up.y, a.up.z, b.up.x, b.up.y, b.up.z);
  };
  std::vector<std::tuple<float, float, float, float, float, float>> before, after;
  for (std::size_t i = 0; i < original.size(); i += 2) before.push_back(key(original[i], original[i + 1]));
  for (std::size_t i = 0; i < segments.size(); i += 2) after.push_back(key(segments[i], segments[i + 1]));
  std::sort(before.begin(), before.end());
  std::sort(after.begin(), after.end());
  REQUIRE(before == after);
  int covered = 0;
  for (std::size_t c = 0; c < cells.cells().size(); ++c) {
    const auto& cell = cells.cells()[c];
    if (c > 0) REQUIRE(cell.index > cells.cells()[c - 1].index);
    REQUIRE(cell.first == covered);
    for (int v = cell.first; v < cell.first + cell.count; v += 2)
      REQUIRE(globe::LineCells::cellOf(segments[std::size_t(v)].up, segments[std::size_t(v) + 1].up) ==
              cell.index);
    covered += cell.count;
  }
  REQUIRE(covered == int(segments.size()));

  // From random cameras at k = 20: a segment with a point the camera sees is in a kept range.
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  const double k = 20.0;
  std::size_t drawn = 0, total = 0;
  for (int c = 0; c < 40; ++c) {
    const geo::Camera camera = randomCamera(rng);
    const globe::ViewCuller culler(camera, geo::kEarthRadiusMeters);
    const auto ranges = cells.visibleRanges(culler, k, [](int) { return true; });
    std::vector<bool> kept(segments.size() / 2, false);
    for (std::size_t r = 0; r < ranges.size(); ++r) {
      if (r > 0) REQUIRE(ranges[r].first > ranges[r - 1].first + ranges[r - 1].second);  // merged
      for (int v = ranges[r].first; v < ranges[r].first + ranges[r].second; v += 2) kept[std::size_t(v / 2)] = true;
    }
    for (std::size_t s = 0; s < kept.size(); ++s) {
      ++total;
      drawn += kept[s] ? 1 : 0;
      if (kept[s]) continue;
      const auto& a = segments[2 * s];
      const auto& b = segments[2 * s + 1];
      const glm::dvec3 pa = glm::dvec3(a.up) * (geo::kEarthRadiusMeters + k * double(a.height));
      const glm::dvec3 pb = glm::dvec3(b.up) * (geo::kEarthRadiusMeters + k * double(b.height));
      for (double t = 0.0; t <= 1.0; t += 0.125) {
        INFO("camera " << c << ", segment " << s << " at t = " << t);
        REQUIRE_FALSE(sees(camera, pa + (pb - pa) * t, geo::kEarthRadiusMeters));
      }
    }
  }
  INFO(drawn << " of " << total << " segment draws kept");
  CHECK(drawn < total / 2);  // most of the world is out of any one view
}

TEST_CASE("each cell takes the coarsest resolution within a pixel there", "[globe][culling]") {
  // GSHHG's tolerances (engine/globe/src/vectors.cpp): intermediate, low, crude.
  const std::vector<double> tolerances = {1e3, 5e3, 25e3};
  const double ppr = 0.5 * 360.0 / std::tan(geo::radians(22.5));  // 640×360, 45°
  const int cell = globe::LineCells::cellOf(glm::vec3(geo::surfaceNormal(geo::radians(-75.0), geo::radians(30.0))),
                                            glm::vec3(geo::surfaceNormal(geo::radians(-75.1), geo::radians(30.1))));
  const glm::dvec3 up = geo::surfaceNormal(geo::radians(-76.25), geo::radians(31.25));  // the cell's middle
  std::size_t previous = 0;
  for (double height = 1e3; height < 1e8; height *= 1.3) {
    const glm::dvec3 eye = up * (geo::kEarthRadiusMeters + height);
    const std::size_t level = globe::lineLevelOf(tolerances, cell, eye, ppr);
    INFO("camera " << height / 1e3 << " km above the cell: level " << level);
    REQUIRE(level >= previous);  // never finer farther away
    previous = level;
    // The nearest point is at most `height` away: the chosen level is within a pixel there,
    // and the next coarser one would not be within a pixel at the camera's height above the
    // middle (the cell's nearest point is no farther than that).
    if (level > 0) REQUIRE(tolerances[level] / height * ppr <= globe::kLineErrorPx * 1.0001);
    if (level + 1 < tolerances.size())
      REQUIRE(tolerances[level + 1] / (height + 3.2e5) * ppr > globe::kLineErrorPx * 0.5);
  }
  REQUIRE(previous == 2);  // far enough, the crude level
  REQUIRE(globe::lineLevelOf({0.0}, cell, up * 1e9, ppr) == 0);  // one level: always it
}
