#include "atmoglobe/globe/line_cells.hpp"

#include <algorithm>
#include <cmath>

#include <glm/geometric.hpp>

#include "atmoglobe/geo/earth.hpp"

namespace atmo::globe {

static_assert(LineCells::kCellsAcross * LineCells::kCellDegrees == 360.0 &&
              LineCells::kCellsUp * LineCells::kCellDegrees == 180.0);

namespace {

// The cell's ground rectangle's bounding sphere at the sphere's radius: what lineLevelOf
// measures the cell's distance from, the same for every resolution.
struct CellSphere {
  glm::dvec3 centre;
  double radius;
};

CellSphere computeCellSphere(int cell) {
  const double d = geo::radians(LineCells::kCellDegrees);
  const double west = (cell % LineCells::kCellsAcross) * d - geo::kPi;
  const double south = (cell / LineCells::kCellsAcross) * d - 0.5 * geo::kPi;
  CellSphere s{geo::kEarthRadiusMeters * geo::surfaceNormal(west + 0.5 * d, south + 0.5 * d), 0.0};
  for (int a = 0; a <= 2; ++a)
    for (int b = 0; b <= 2; ++b)
      s.radius = std::max(
          s.radius, glm::length(geo::kEarthRadiusMeters *
                                    geo::surfaceNormal(west + 0.5 * a * d, south + 0.5 * b * d) -
                                s.centre));
  s.radius *= 1.05;  // the edges bulge between the nine points
  return s;
}

const CellSphere& cellSphere(int cell) {
  static const std::vector<CellSphere> table = [] {
    std::vector<CellSphere> t;
    for (int c = 0; c < LineCells::kCellsAcross * LineCells::kCellsUp; ++c)
      t.push_back(computeCellSphere(c));
    return t;
  }();
  return table[std::size_t(cell)];
}

}  // namespace

int LineCells::cellOf(const glm::vec3& a, const glm::vec3& b) {
  const glm::dvec3 mid = glm::dvec3(a) + glm::dvec3(b);  // (its direction is the middle's)
  const double lon = geo::degrees(std::atan2(mid.y, mid.x));
  const double lat = geo::degrees(std::atan2(mid.z, std::hypot(mid.x, mid.y)));
  const int i = std::clamp(int(std::floor((lon + 180.0) / kCellDegrees)), 0, kCellsAcross - 1);
  const int j = std::clamp(int(std::floor((lat + 90.0) / kCellDegrees)), 0, kCellsUp - 1);
  return j * kCellsAcross + i;
}

LineCells LineCells::group(std::vector<LineVertex>& segments) {
  LineCells out;
  std::vector<std::pair<int, std::size_t>> order;  // (cell, first vertex)
  order.reserve(segments.size() / 2);
  for (std::size_t i = 0; i + 1 < segments.size(); i += 2)
    order.emplace_back(cellOf(segments[i].up, segments[i + 1].up), i);
  std::stable_sort(order.begin(), order.end(),
                   [](const auto& a, const auto& b) { return a.first < b.first; });
  std::vector<LineVertex> sorted;
  sorted.reserve(order.size() * 2);
  for (const auto& [cell, i] : order) {
    if (out.cells_.empty() || out.cells_.back().index != cell) {
      Cell c;
      c.index = cell;
      c.first = int(sorted.size());
      out.cells_.push_back(c);
    }
    sorted.push_back(segments[i]);
    sorted.push_back(segments[i + 1]);
    out.cells_.back().count += 2;
  }
  segments = std::move(sorted);
  for (Cell& c : out.cells_) {
    const auto begin = segments.begin() + c.first, end = begin + c.count;
    glm::dvec3 sum(0.0);
    c.minHeight = c.maxHeight = double(begin->height);
    for (auto v = begin; v != end; ++v) {
      sum += glm::normalize(glm::dvec3(v->up));
      c.minHeight = std::min(c.minHeight, double(v->height));
      c.maxHeight = std::max(c.maxHeight, double(v->height));
    }
    c.direction = glm::normalize(sum);  // a cell's segments lie within a few degrees
    for (auto v = begin; v != end; ++v)
      c.angularRadius = std::max(
          c.angularRadius,
          std::acos(std::clamp(glm::dot(glm::normalize(glm::dvec3(v->up)), c.direction), -1.0, 1.0)));
    // A straight segment's points point between its ends' directions, so inside the cap of
    // its ends; 1e-6 rad covers the float directions' rounding (1e-7 rad).
    c.angularRadius += 1e-6;
    out.maxHeight_ = std::max(out.maxHeight_, c.maxHeight);
  }
  return out;
}

bool LineCells::visible(const Cell& c, const ViewCuller& culler, double k) {
  // A straight segment between ends at radius r dips to r·cos(θ/2) at its middle: the lower
  // radius takes that dip for segments up to 1° (the renderer tessellates to 0.5°).
  const double rLo = (geo::kEarthRadiusMeters + k * c.minHeight) * std::cos(geo::radians(0.5));
  const double rHi = geo::kEarthRadiusMeters + k * c.maxHeight;
  return culler.test(capBound(c.direction, c.angularRadius, rLo, rHi)) == Culled::No;
}

std::size_t lineLevelOf(const std::vector<double>& tolerances, int cell,
                        const glm::dvec3& cameraMeters, double pixelsPerRadian) {
  if (tolerances.size() <= 1) return 0;
  const CellSphere& sphere = cellSphere(cell);
  const double distance = std::max(glm::length(sphere.centre - cameraMeters) - sphere.radius, 0.0);
  for (std::size_t i = tolerances.size() - 1; i > 0; --i)
    if (tolerances[i] * pixelsPerRadian <= kLineErrorPx * distance) return i;
  return 0;
}

}  // namespace atmo::globe
