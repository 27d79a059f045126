#include "atmoglobe/volume/cartesian.hpp"

#include <fmt/format.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <glm/geometric.hpp>
#include <limits>

#include "atmoglobe/geo/earth.hpp"

namespace atmo::volume {

namespace {
// The grids the baseline resamples: uniform geographic longitude/latitude grids.
Status resamplable(const VolumePlacement& p) {
  for (int a = 0; a < 3; ++a)
    if (!p.axes[a].empty())
      return makeError("Cartesian resampling: non-uniform axes are not supported");
  if (p.lattice)
    return makeError(
        "Cartesian resampling: a grid on a map projection's lattice is not supported (the "
        "baseline resamples longitude/latitude grids; open the data with --resample)");
  if (!p.rotation.isIdentity())
    return makeError(
        "Cartesian resampling: a grid about a rotated pole is not supported (the "
        "baseline resamples geographic longitude/latitude grids)");
  return Ok{};
}
}  // namespace

// Longer than a screen (84 lines): the box's frame, its voxel size, the refusal of a box over
// the budget and the parallel resampling loop share the frame's axes and the box's corner; the
// loop is half of it and reads them all.
Result<CartesianVolume> resampleCartesian(const PreparedVolume& v, const VolumePlacement& p,
                                          double k, double voxelScale, std::size_t maxVoxels) {
  const auto start = std::chrono::steady_clock::now();
  if (auto s = resamplable(p); !s) return s.error();
  const geo::GeoExtent& e = p.extent;
  const double lonC = e.centerLongitudeRadians(), latC = e.centerLatitudeRadians();
  const geo::LocalFrame f = geo::localFrame(lonC, latC);
  const glm::dvec3 centre = geo::toCartesian({lonC, latC, 0.0}, 1.0);
  // The box around the exaggerated shell: its edges sampled at both radii, and the top at the
  // centre (the shell bulges above its edges' plane).
  glm::dvec3 lo(std::numeric_limits<double>::infinity()), hi(-lo);
  for (int j = 0; j <= 16; ++j)
    for (int i = 0; i <= 16; ++i)
      for (double h : {p.bottomMeters, p.topMeters}) {
        const double lon = e.westRadians() + e.widthRadians() * i / 16.0;
        const double lat = e.southRadians() + e.heightRadians() * j / 16.0;
        const glm::dvec3 q = geo::toCartesian({lon, lat, h}, k) - centre;
        const glm::dvec3 l(glm::dot(q, f.east), glm::dot(q, f.north), glm::dot(q, f.up));
        lo = glm::min(lo, l);
        hi = glm::max(hi, l);
      }
  const double nxCells = double(v.nx() - 1), nyCells = double(v.ny() - 1),
               nzCells = double(std::max<std::size_t>(v.nz() - 1, 1));
  const glm::dvec3 voxel =
      voxelScale * glm::dvec3(e.widthRadians() / nxCells * geo::kEarthRadiusMeters * std::cos(latC),
                              e.heightRadians() / nyCells * geo::kEarthRadiusMeters,
                              (p.topMeters - p.bottomMeters) / nzCells * k);
  const glm::dvec3 size = hi - lo;
  CartesianVolume out;
  CartesianBox& b = out.box;
  b.nx = std::size_t(std::ceil(size.x / voxel.x));
  b.ny = std::size_t(std::ceil(size.y / voxel.y));
  b.nz = std::size_t(std::ceil(size.z / voxel.z));
  const double voxels = double(b.nx) * double(b.ny) * double(b.nz);
  if (voxels > double(maxVoxels))
    return makeError(fmt::format("Cartesian resampling: {}x{}x{} voxels exceed the limit of {}",
                                 b.nx, b.ny, b.nz, maxVoxels));
  b.voxelMeters = voxel;
  b.sizeMeters = glm::dvec3(double(b.nx), double(b.ny), double(b.nz)) * voxel;
  b.axes = glm::dmat3(f.east, f.north, f.up);
  b.cornerMeters = centre + b.axes * lo;

  data::Field field{b.nx, b.ny, b.nz, std::vector<float>(b.nx * b.ny * b.nz)};
  const auto& values = v.values();
  const std::size_t sx = 1, sy = v.nx(), sz = v.nx() * v.ny();
  tbb::parallel_for(std::size_t(0), b.nz, [&](std::size_t kz) {
    for (std::size_t jy = 0; jy < b.ny; ++jy) {
      for (std::size_t ix = 0; ix < b.nx; ++ix) {
        const glm::dvec3 l = lo + (glm::dvec3(double(ix), double(jy), double(kz)) + 0.5) * voxel;
        const geo::Cartographic c = geo::toCartographic(centre + b.axes * l, k);
        float result = std::numeric_limits<float>::quiet_NaN();
        const double u = e.longitudeOffsetRadians(c.longitudeRadians) / e.widthRadians();
        const double w = (c.latitudeRadians - e.southRadians()) / e.heightRadians();
        const double s = (c.heightMeters - p.bottomMeters) / (p.topMeters - p.bottomMeters);
        if (u >= 0.0 && u <= 1.0 && w >= 0.0 && w <= 1.0 && s >= 0.0 && s <= 1.0) {
          // Trilinear in index space, value and validity apart (as the spherical texture does).
          const double fx = u * nxCells, fy = w * nyCells, fz = s * nzCells;
          const std::size_t x0 = std::min(std::size_t(fx), v.nx() - 2);
          const std::size_t y0 = std::min(std::size_t(fy), v.ny() - 2);
          const std::size_t z0 = v.nz() > 1 ? std::min(std::size_t(fz), v.nz() - 2) : 0;
          const double tx = fx - double(x0), ty = fy - double(y0), tz = v.nz() > 1 ? fz - double(z0) : 0.0;
          double value = 0.0, validity = 0.0;
          for (int corner = 0; corner < 8; ++corner) {
            const int dx = corner & 1, dy = (corner >> 1) & 1, dz = (corner >> 2) & 1;
            if (dz && v.nz() == 1) continue;
            const double weight = (dx ? tx : 1.0 - tx) * (dy ? ty : 1.0 - ty) * (dz ? tz : 1.0 - tz);
            const std::size_t at = (x0 + std::size_t(dx)) * sx + (y0 + std::size_t(dy)) * sy +
                                   (z0 + std::size_t(dz)) * sz;
            value += weight * double(values[at]);
            validity += weight * double(v.validityAt(x0 + std::size_t(dx), y0 + std::size_t(dy), z0 + std::size_t(dz)));
          }
          if (validity >= 0.5) result = float(value);
        }
        field.values[ix + b.nx * (jy + b.ny * kz)] = result;
      }
    }
  });
  auto prepared = PreparedVolume::prepare(std::move(field), "Cartesian resampling");
  if (!prepared) return prepared.error();
  out.volume = std::make_shared<const PreparedVolume>(std::move(prepared.value()));
  out.seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return out;
}

}  // namespace atmo::volume
