#include "atmoglobe/data/track.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>

#include "atmoglobe/geo/earth.hpp"

namespace atmo::data {

namespace {

// The mean of @p f's valid values at level @p k on the ring of columns between @p inner and
// @p outer cells (index distance, square rings) from (i0, j0); NaN where none is valid.
double ringMean(const Field& f, std::size_t i0, std::size_t j0, std::size_t k, std::size_t inner,
                std::size_t outer) {
  double sum = 0.0;
  std::size_t n = 0;
  const auto lo = [](std::size_t c, std::size_t r) { return c > r ? c - r : 0; };
  for (std::size_t j = lo(j0, outer); j <= std::min(j0 + outer, f.ny - 1); ++j)
    for (std::size_t i = lo(i0, outer); i <= std::min(i0 + outer, f.nx - 1); ++i) {
      const std::size_t d = std::max(i > i0 ? i - i0 : i0 - i, j > j0 ? j - j0 : j0 - j);
      const float v = f.values[i + f.nx * (j + f.ny * k)];
      if (d < inner || std::isnan(v)) continue;
      sum += double(v);
      ++n;
    }
  return n > 0 ? sum / double(n) : std::numeric_limits<double>::quiet_NaN();
}

}  // namespace

Result<StormTrack> computeTrack(const Dataset& dataset, const std::string& variable,
                                std::size_t levels) {
  StormTrack track;
  if (!variable.empty()) {
    if (auto v = dataset.variable(variable); !v) return v.error();
    track.variable = variable;
  } else {
    for (const auto& name : kTrackPressureNames)
      if (dataset.variable(name)) {
        track.variable = name;
        break;
      }
    if (track.variable.empty())
      return makeError(fmt::format("{}: no pressure variable for the storm track (looked for {})",
                                   dataset.source(), fmt::join(kTrackPressureNames, ", ")));
  }
  const std::size_t steps = std::max<std::size_t>(dataset.time().size(), 1);
  const std::size_t count = std::min(levels, dataset.vertical().size());
  track.points.resize(steps);
  // One step after another: a Dataset reads from one thread at a time, and the reads are the
  // work (the search below is a few microseconds per level).
  for (std::size_t step = 0; step < steps; ++step) {
    auto field = dataset.readLevels(track.variable, step, 0, count);
    if (!field) return field.error();
    const Field& f = field.value();
    double best = std::numeric_limits<double>::infinity();
    std::size_t bi = 0, bj = 0, bk = 0;
    for (std::size_t j = 0; j < f.ny; ++j) {
      for (std::size_t i = 0; i < f.nx; ++i) {
        for (std::size_t k = 0; k < f.nz; ++k) {
          const float v = f.values[i + f.nx * (j + f.ny * k)];
          if (std::isnan(v)) continue;  // below the terrain: try the level above
          if (double(v) < best) {
            best = double(v);
            bi = i;
            bj = j;
            bk = k;
          }
          break;
        }
      }
    }
    TrackPoint& p = track.points[step];
    p.step = step;
    p.value = best;
    const std::size_t side = std::min(f.nx, f.ny);
    p.depth = ringMean(f, bi, bj, bk, std::max<std::size_t>(side / 8, 1),
                       std::max<std::size_t>(side / 4, 2)) -
              best;
    // Geographic, where the axes are a rotated grid's own or a lattice's.
    const geo::Cartographic at = dataset.columnAt(bi, bj);
    p.longitudeDeg = geo::degrees(at.longitudeRadians);
    p.latitudeDeg = geo::degrees(at.latitudeRadians);
    p.label = step < dataset.timeLabels().size() ? dataset.timeLabels()[step] : "";
  }
  std::size_t deep = 0;
  double deepest = 0.0;
  for (const auto& p : track.points) {
    if (!std::isfinite(p.value))
      return makeError(fmt::format("{}: '{}' is missing everywhere at step {}", dataset.source(),
                                   track.variable, p.step));
    deep += p.depth >= kTrackMinDepthPa ? 1 : 0;
    if (p.depth > deepest) deepest = p.depth;
  }
  if (2 * deep < track.points.size())
    return makeError(fmt::format(
        "{}: no storm in '{}': its lowest values lie at most {:.1f} hPa below their "
        "surroundings (a storm's centre, {:.0f} hPa or more, at half of the steps or more)",
        dataset.source(), track.variable, deepest / 100.0, kTrackMinDepthPa / 100.0));
  return track;
}

}  // namespace atmo::data
