#pragma once
/** @file
 * How far a picture is from the reference's, in 8-bit units: over the whole picture, and over
 * the pixels the volume covers (where methods differ; docs/BENCHMARKS.md).
 */
#include <cstddef>

#include "atmoglobe/core/result.hpp"
#include "atmoglobe/io/image.hpp"

namespace atmo::reference {

/** @brief Fewer covered pixels than this and the covered errors mean little: a 99th
 * percentile of fewer than 100 pixels is their maximum. */
inline constexpr std::size_t kMinCoveredPixels = 100;

/**
 * @brief Error between two images of the same size, RGB, in 8-bit units: over the whole
 * picture, and over the pixels the volume covers in the reference (where the reference
 * differs from the same view without the volume by at least one 8-bit level in a channel).
 * Sky and ground are identical by construction, so the whole-picture RMSE shrinks with the
 * volume's share of the picture; the covered errors do not.
 */
struct ImageError {
  double rmse = 0.0;
  double maxError = 0.0;  ///< over the whole picture (so also stray pixels off the data)
  double psnr = 0.0;      ///< dB; infinite for identical images
  bool coverageMeasured = false;  ///< false: no background was given, the covered fields are 0
  std::size_t coveredPixels = 0;
  double coveredFraction = 0.0;  ///< of the picture's pixels
  double rmseCovered = 0.0;      ///< RMSE over the covered pixels' channels
  double p99Covered = 0.0;  ///< 99th percentile (nearest rank) of the per-pixel max channel error
  double maxCovered = 0.0;
  /** @brief Whether enough pixels were covered for the covered errors to mean something. */
  bool enoughCoverage() const { return coverageMeasured && coveredPixels >= kMinCoveredPixels; }
};
/** @brief @p image against @p reference; with @p background (the reference's view without
 * the volume, same size) also the covered errors. */
Result<ImageError> compare(const io::Image& image, const io::Image& reference,
                           const io::Image* background = nullptr);

}  // namespace atmo::reference
