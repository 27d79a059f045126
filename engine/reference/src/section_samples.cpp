#include "atmoglobe/reference/section_samples.hpp"

#include <fmt/format.h>
#include <tbb/parallel_for.h>

#include <iterator>
#include <limits>

#include "atmoglobe/geo/earth.hpp"

namespace atmo::reference {

Result<SectionSamples> sampleSection(const Probe& probe, const volume::LoadedVolume& v,
                                     const volume::Section& section, const std::string& source) {
  auto path = volume::samplePath(section.points, v.placement);
  if (!path) return path.error();
  const auto& s = path.value();
  const auto& pl = v.placement;
  SectionSamples out;
  data::SectionTable& table = out.table;
  table.variable = v.variable;
  table.units = v.units;
  if (auto info = v.stream->dataset().variable(v.variable); info)
    table.longName = info.value()->longName;
  table.source = source;
  table.timeLabel = v.timeLabel;
  table.path = volume::formatSectionPoints(section.points);
  for (const auto& p : s) {
    table.distanceKm.push_back(p.distanceMeters / 1000.0);
    table.longitudeDeg.push_back(geo::degrees(p.longitudeRadians));
    table.latitudeDeg.push_back(geo::degrees(p.latitudeRadians));
  }
  for (std::size_t k = 0; k < pl.nz; ++k)
    table.altitudeMeters.push_back(pl.bottomMeters + volume::gridPosition(pl, 2, k, pl.nz) *
                                                         (pl.topMeters - pl.bottomMeters));
  out.probes.resize(s.size() * pl.nz);
  tbb::parallel_for(std::size_t(0), pl.nz, [&](std::size_t k) {
    for (std::size_t i = 0; i < s.size(); ++i)
      out.probes[k * s.size() + i] =
          probe.at(s[i].longitudeRadians, s[i].latitudeRadians, table.altitudeMeters[k]);
  });
  table.values.reserve(out.probes.size());
  for (const ProbeValue& pv : out.probes)
    table.values.push_back(pv.status == ProbeValue::Status::Value
                               ? float(pv.value)
                               : std::numeric_limits<float>::quiet_NaN());
  return out;
}

std::string sectionCsv(const SectionSamples& samples) {
  const data::SectionTable& t = samples.table;
  const std::size_t n = samples.samples();
  std::string csv = fmt::format("distance_km,lon_deg,lat_deg,alt_m,{}\n", t.variable);
  for (std::size_t i = 0; i < n; ++i)
    for (std::size_t k = 0; k < t.altitudeMeters.size(); ++k) {
      const ProbeValue& pv = samples.probes[k * n + i];
      fmt::format_to(std::back_inserter(csv), "{:.17g},{:.17g},{:.17g},{:.17g},{}\n",
                     t.distanceKm[i], t.longitudeDeg[i], t.latitudeDeg[i], t.altitudeMeters[k],
                     pv.status == ProbeValue::Status::Value     ? fmt::format("{:.9g}", pv.value)
                     : pv.status == ProbeValue::Status::Missing ? std::string("missing")
                                                                : std::string("outside"));
    }
  return csv;
}

}  // namespace atmo::reference
