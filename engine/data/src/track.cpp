#include "atmoglobe/data/track.hpp"

#include <fmt/format.h>

#include <cmath>
#include <limits>

#include "atmoglobe/geo/earth.hpp"

namespace atmo::data {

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
    std::size_t bi = 0, bj = 0;
    for (std::size_t j = 0; j < f.ny; ++j) {
      for (std::size_t i = 0; i < f.nx; ++i) {
        for (std::size_t k = 0; k < f.nz; ++k) {
          const float v = f.values[i + f.nx * (j + f.ny * k)];
          if (std::isnan(v)) continue;  // below the terrain: try the level above
          if (double(v) < best) {
            best = double(v);
            bi = i;
            bj = j;
          }
          break;
        }
      }
    }
    TrackPoint& p = track.points[step];
    p.step = step;
    p.value = best;
    p.longitudeDeg = geo::degrees(dataset.longitude().values[bi]);
    p.latitudeDeg = geo::degrees(dataset.latitude().values[bj]);
    p.label = step < dataset.timeLabels().size() ? dataset.timeLabels()[step] : "";
  }
  for (const auto& p : track.points)
    if (!std::isfinite(p.value))
      return makeError(fmt::format("{}: '{}' is missing everywhere at step {}", dataset.source(),
                                   track.variable, p.step));
  return track;
}

}  // namespace atmo::data
