#pragma once
/** @file
 * What a benchmark run measured, as structured rows, and every file made from them: results.csv
 * and passes.csv (one row per measurement), the per-configuration medians and their Pareto
 * front (pareto.csv), summary.md, and the plots' data and gnuplot script. Computed here once;
 * the command only writes what these return. No GL here.
 */
#include <cstddef>
#include <filesystem>
#include <string>
#include <utility>
#include <vector>

#include "atmoglobe/bench/configuration.hpp"
#include "atmoglobe/reference/reference_renderer.hpp"

namespace atmo::bench {

/** @brief One configuration at one view. */
struct Measurement {
  Configuration config;
  /** @brief The setting as run (the Cartesian baseline's voxel scale may have grown). */
  double setting = 0.0;
  double distanceKm = 0.0, exaggeration = 1.0;
  int widthPx = 0, heightPx = 0;  ///< the compared size
  double msMedian = 0.0, msMin = 0.0, msMax = 0.0;  ///< GPU time of all passes per frame
  std::size_t coveredPixels = 0;
  double samplesPerPixel = 0.0;
  reference::ImageError error;  ///< against the CPU reference, 8-bit units
  std::vector<std::pair<std::string, double>> passes;  ///< median GPU ms per pass
};

/** @brief The Cartesian baseline resampled for one exaggeration. */
struct Baseline {
  double exaggeration = 1.0;
  std::size_t nx = 0, ny = 0, nz = 0;
  double scale = 1.0, seconds = 0.0;
};

/** @brief A whole run and what it ran on. */
struct Results {
  std::vector<Measurement> rows;
  std::vector<Baseline> baselines;
  std::vector<double> distancesKm, exaggerations;
  int frames = 0;
  std::string renderer, version;  ///< GL strings
  std::string variable, timeLabel;
  std::size_t nx = 0, ny = 0, nz = 0;  ///< the spherical grid
};

/** @brief A configuration's medians over the views, and whether it is on the Pareto front of
 * (GPU time, RMSE): no other configuration is at least as fast and as accurate, and better in
 * one. */
struct ConfigurationSummary {
  std::string label;
  double ms = 0.0, rmse = 0.0, maxErr = 0.0, samplesPerPixel = 0.0;
  bool onFront = false;
};

/** @brief The median of @p values (precondition: not empty). */
double median(std::vector<double> values);
std::vector<ConfigurationSummary> summarize(const Results& results);

std::string resultsCsv(const Results& results);
std::string passesCsv(const Results& results);
/** @brief The summaries by time; @p frontOnly: only those on the front (its line, in order). */
std::string paretoCsv(const std::vector<ConfigurationSummary>& summaries, bool frontOnly = false);
std::string summaryMarkdown(const Results& results,
                            const std::vector<ConfigurationSummary>& summaries);
/** @brief Frames per second against distance, a named column per (configuration, k) for the
 * default and paper/128 (fps_vs_distance.png, like the paper's Fig. 13). */
std::string fpsCsv(const Results& results);
/** @brief The gnuplot script of the three plots; it reads the files above by column name. */
std::string gnuplotScript(const std::filesystem::path& folder, const Results& results);

}  // namespace atmo::bench
