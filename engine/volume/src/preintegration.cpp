#include "atmoglobe/volume/preintegration.hpp"

#include <algorithm>
#include <cassert>
#include <cmath>
#include <cstdlib>

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

namespace atmo::volume {

namespace {

// Opacity per voxel length below 1, so its extinction stays finite.
constexpr double kMaxOpacity = 1.0 - 1e-7;

}  // namespace

PreintegrationTable preintegrate(const TransferFunction& tf, double segmentVoxels) {
  assert(segmentVoxels > 0.0);
  const int n = TransferFunction::kEntries;
  const std::vector<glm::vec4>& texels = tf.table();
  // Extinction and colour per texel; between texel centres the opacity is linear (as the
  // GPU's filtered lookup and TransferFunction::evaluate read it), so extinction is taken
  // from the interpolated opacity at each sub-step, not interpolated itself.
  PreintegrationTable table;
  table.size = n;
  table.segmentVoxels = segmentVoxels;
  table.entries.assign(std::size_t(n) * std::size_t(n), glm::vec4(0.0f));
  auto at = [&](double f) {  // f: fractional texel index, clamped like the texture's edge
    f = std::clamp(f, 0.0, double(n - 1));
    const int i = std::min(int(f), n - 2);
    const double t = f - double(i);
    return glm::dvec4(texels[std::size_t(i)]) * (1.0 - t) + glm::dvec4(texels[std::size_t(i) + 1]) * t;
  };
  tbb::parallel_for(tbb::blocked_range<int>(0, n), [&](const tbb::blocked_range<int>& rows) {
    for (int j = rows.begin(); j != rows.end(); ++j)  // back value
      for (int i = 0; i < n; ++i) {                   // front value
        // Texel centres are at fractional index i; x = (i + ½) / n.
        const int steps = std::abs(j - i) + 1;
        const double ds = segmentVoxels / steps;
        double transmittance = 1.0;
        glm::dvec3 colour(0.0);
        for (int s = 0; s < steps; ++s) {
          const double f = double(i) + double(j - i) * (double(s) + 0.5) / double(steps);
          const glm::dvec4 v = at(f);
          const double a = std::clamp(v.w, 0.0, kMaxOpacity);
          if (a <= 0.0) continue;
          // The sub-step's own opacity: exact for its midpoint's extinction over its length.
          const double alpha = 1.0 - std::pow(1.0 - a, ds);
          colour += transmittance * alpha * glm::dvec3(v);
          transmittance *= 1.0 - alpha;
        }
        table.entries[std::size_t(j) * std::size_t(n) + std::size_t(i)] =
            glm::vec4(glm::vec3(colour), float(1.0 - transmittance));
      }
  });
  return table;
}

glm::dvec4 lookup(const PreintegrationTable& table, double front, double back) {
  const int n = table.size;
  auto coord = [&](double x, int& i0, double& t) {
    const double f = std::clamp(x * n - 0.5, 0.0, double(n - 1));
    i0 = std::min(int(f), n - 2);
    t = f - double(i0);
  };
  int i, j;
  double ti, tj;
  coord(front, i, ti);
  coord(back, j, tj);
  auto e = [&](int a, int b) {
    return glm::dvec4(table.entries[std::size_t(b) * std::size_t(n) + std::size_t(a)]);
  };
  return (e(i, j) * (1.0 - ti) + e(i + 1, j) * ti) * (1.0 - tj) +
         (e(i, j + 1) * (1.0 - ti) + e(i + 1, j + 1) * ti) * tj;
}

}  // namespace atmo::volume
