#pragma once
/** @file
 * A vertical section's values: every sample along the path (no coarser than the grid,
 * volume::samplePath) at every level of the grid, probed as the renderers sample
 * (reference::Probe), and the table as the section command writes it (CSV; NetCDF through
 * data/section_file.hpp).
 */
#include <string>
#include <vector>

#include "atmoglobe/core/result.hpp"
#include "atmoglobe/data/section_file.hpp"
#include "atmoglobe/reference/reference_renderer.hpp"
#include "atmoglobe/volume/section.hpp"
#include "atmoglobe/volume/volume_source.hpp"

namespace atmo::reference {

/** @brief The section's table and what the probe found at each of its points. */
struct SectionSamples {
  /** Distances, positions, levels and values (NaN where missing or outside). */
  data::SectionTable table;
  /** What was found at sample i, level k: probes[k * samples + i]. */
  std::vector<ProbeValue> probes;
  std::size_t samples() const { return table.distanceKm.size(); }
};

/**
 * @brief Samples @p section of the loaded volume @p v (named @p source in the table) at every
 * level; an error where the path cannot be sampled (volume::samplePath).
 */
Result<SectionSamples> sampleSection(const Probe& probe, const volume::LoadedVolume& v,
                                     const volume::Section& section, const std::string& source);

/**
 * @brief The table as CSV: distance_km,lon_deg,lat_deg,alt_m,VARIABLE, one row per sample and
 * level, the value as "missing" or "outside" where there is none; full precision.
 */
std::string sectionCsv(const SectionSamples& samples);

}  // namespace atmo::reference
