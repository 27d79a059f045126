#include "atmoglobe/volume/slice.hpp"

#include <algorithm>
#include <cmath>

#include "atmoglobe/geo/earth.hpp"

namespace atmo::volume {

double groundAt(const std::vector<float>& g, std::size_t nx, std::size_t ny, bool wrap, double fx,
                double fy) {
  const double cellsX = double(wrap ? nx : nx - 1);
  fx = wrap ? fx - std::floor(fx / cellsX) * cellsX : std::clamp(fx, 0.0, cellsX);
  fy = std::clamp(fy, 0.0, double(ny - 1));
  const std::size_t i0 = std::min(std::size_t(fx), wrap ? nx - 1 : nx - 2);
  const std::size_t j0 = std::min(std::size_t(fy), ny - 2);
  const std::size_t i1 = wrap ? (i0 + 1) % nx : i0 + 1, j1 = j0 + 1;
  const double tx = fx - double(i0), ty = fy - double(j0);
  auto at = [&](std::size_t i, std::size_t j) { return double(g[i + nx * j]); };
  return (1.0 - ty) * ((1.0 - tx) * at(i0, j0) + tx * at(i1, j0)) +
         ty * ((1.0 - tx) * at(i0, j1) + tx * at(i1, j1));
}

GroundMesh buildGroundMesh(const VolumePlacement& p, const std::vector<float>& ground,
                           double heightMeters, double k) {
  GroundMesh m;
  m.exaggeration = k;
  m.heightMeters = heightMeters;
  const bool wrap = p.wraps();
  const double R = geo::kEarthRadiusMeters;
  m.originMeters = geo::toCartesian(
      {p.extent.centerLongitudeRadians(), p.extent.centerLatitudeRadians(), 0.0}, 1.0);
  // The columns used along each axis: every stride-th, and the last (for wrap: index nx, the
  // first column again at the end of the extent).
  auto columns = [](std::size_t n, std::size_t last) {
    const std::size_t stride = (n + kGroundMeshSide - 1) / kGroundMeshSide;
    std::vector<std::size_t> out;
    for (std::size_t i = 0; i < last; i += std::max<std::size_t>(stride, 1)) out.push_back(i);
    out.push_back(last);
    return out;
  };
  const std::vector<std::size_t> is = columns(p.nx, wrap ? p.nx : p.nx - 1);
  const std::vector<std::size_t> js = columns(p.ny, p.ny - 1);
  const double cellsX = double(wrap ? p.nx : p.nx - 1), cellsY = double(p.ny - 1);
  for (std::size_t j : js)
    for (std::size_t i : is) {
      const double u = p.axes[0].empty() ? double(i) / cellsX : p.axes[0].positions()[i];
      const double v = p.axes[1].empty() ? double(j) / cellsY : p.axes[1].positions()[j];
      // In the grid's axes (a rotated grid's mesh is turned back by the shader).
      const geo::Cartographic c = gridAxesAt(p, u, v, 0.0);
      const double lon = c.longitudeRadians, lat = c.latitudeRadians;
      const double g = double(ground[(i % p.nx) + p.nx * j]);
      const glm::dvec3 at = geo::surfaceNormal(lon, lat) * (R + (g + heightMeters) * k);
      m.positions.push_back(glm::vec3(at - m.originMeters));
    }
  const auto w = std::uint32_t(is.size());
  for (std::uint32_t b = 0; b + 1 < js.size(); ++b)
    for (std::uint32_t a = 0; a + 1 < w; ++a) {
      const std::uint32_t v00 = a + w * b, v10 = v00 + 1, v01 = v00 + w, v11 = v01 + 1;
      m.indices.insert(m.indices.end(), {v00, v10, v11, v00, v11, v01});
    }
  return m;
}

}  // namespace atmo::volume
