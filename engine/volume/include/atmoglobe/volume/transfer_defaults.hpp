#pragma once
/** @file
 * What a variable gets when the user names no colours and no range: the preset by what the
 * variable is (its name, units and CF standard name), and the range from the values of the step
 * shown (the 1st–99th percentile, with a rule for fields that are mostly one value). The volume,
 * a slice and a section each take their range from their own values. docs/RENDERING.md,
 * "Default colours and range", states the rules.
 */
#include <span>
#include <string>
#include <vector>

#include "atmoglobe/core/result.hpp"
#include "atmoglobe/data/dataset.hpp"
#include "atmoglobe/volume/bounding_mesh.hpp"
#include "atmoglobe/volume/prepared_volume.hpp"
#include "atmoglobe/volume/request.hpp"
#include "atmoglobe/volume/transfer_function.hpp"

namespace atmo::volume {

/**
 * @brief The preset a variable gets by default, by the first rule that matches its name,
 * CF standard name, units or long name: cloud, precipitation and moisture → "cloud"; signed
 * fields (wind components, vertical velocity, vorticity, divergence, perturbations, anomalies,
 * tendencies) → "diverging"; temperatures → "thermal"; anything else → "viridis".
 */
std::string defaultTransferName(const data::Variable& variable);

/** @brief At most this many values are sampled (evenly strided) for the default range. */
inline constexpr std::size_t kPercentileSample = std::size_t(1) << 20;

/** @brief Values within this fraction of the span above the lowest count as absent (clear air)
 * for defaultRange. */
inline constexpr double kAbsentFraction = 1.0e-3;

/**
 * @brief The default range of @p values: their 1st–99th percentile; where more than half of
 * them lie within kAbsentFraction of the span above their lowest value (cloud water is 0, or
 * nearly, over most of a grid), from that lowest value to the 99th percentile of the values
 * above that, so that a sparse field's range is that of where it is present. Non-finite
 * values (missing) are left out; an empty range (NaN) when no value is left.
 */
ValueRange defaultRange(std::vector<float> values);
/** @brief The finite values of @p values, evenly strided to at most kPercentileSample: what a
 * default range is taken over (a 2D field's step). */
std::vector<float> percentileSample(std::span<const float> values);
/** @brief defaultRange of @p volume's valid voxels (at most kPercentileSample of them). */
ValueRange defaultRange(const PreparedVolume& volume);

/**
 * @brief The valid values a horizontal slice at @p heightMeters shows (above @p ground where
 * given: one height a column), interpolated between the levels around it, at most
 * kPercentileSample columns evenly strided.
 */
std::vector<float> sliceValues(const PreparedVolume& volume, const VolumePlacement& placement,
                               double heightMeters, const std::vector<float>* ground);
/** @brief The valid values of the columns nearest a section's @p samples (samplePath), every
 * level. */
std::vector<float> sectionValues(const PreparedVolume& volume, const VolumePlacement& placement,
                                 const std::vector<PathSample>& samples);

/**
 * @brief The transfer function @p request asks for over its range; where it names none, over
 * @p shown (the default range of the values shown, or the whole valid range where the request's
 * rule says so), symmetric about 0 for diverging, never empty. The preset by default is
 * defaultTransferName(@p variable). An unknown preset is a usage error naming @p option.
 */
Result<TransferFunction> makeTransfer(const TransferRequest& request,
                                      const data::Variable& variable, ValueRange shown,
                                      const std::string& option = "--tf");

}  // namespace atmo::volume
