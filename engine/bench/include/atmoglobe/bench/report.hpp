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
  std::string workload, suite, view;  ///< the workload's name and suite, the view's name
  std::size_t viewIndex = 0;          ///< the view's number in the run (one per view)
  /** @brief The setting as run (the Cartesian baseline's voxel scale may have grown). */
  double setting = 0.0;
  double distanceKm = 0.0, exaggeration = 1.0;  ///< range from the camera's target; k
  double headingDeg = 0.0, pitchDeg = -90.0;
  int widthPx = 0, heightPx = 0;                    ///< the compared size
  double msMedian = 0.0, msMin = 0.0, msMax = 0.0;  ///< GPU time of all passes per frame
  std::size_t coveredPixels = 0;                    ///< pixels where the GPU's rays took samples
  double samplesPerPixel = 0.0;
  /** @brief Against the CPU reference, 8-bit units, over the picture and over the pixels the
   * volume covers in the reference. */
  reference::ImageError error;
  std::vector<std::pair<std::string, double>> passes;  ///< median GPU ms per pass
};

/** @brief The Cartesian baseline resampled for one exaggeration. */
struct Baseline {
  std::string workload;
  double exaggeration = 1.0;
  std::size_t nx = 0, ny = 0, nz = 0;
  double scale = 1.0, seconds = 0.0;
};

/** @brief A workload as it ran. */
struct WorkloadInfo {
  std::string name, suite, field, transfer;
  std::size_t views = 0;
  std::size_t nx = 0, ny = 0, nz = 0;  ///< the spherical grid
};

/** @brief The reference's own error at one view: its 1/8-voxel picture against 1/32. */
struct Convergence {
  std::string workload, view;
  double exaggeration = 1.0;
  reference::ImageError error;
};

/** @brief A whole run and what it ran on. */
struct Results {
  std::vector<Measurement> rows;
  std::vector<Baseline> baselines;
  std::vector<WorkloadInfo> workloads;
  std::vector<Convergence> convergence;
  int frames = 0;
  std::string renderer, version;  ///< GL strings
};

/**
 * @brief A configuration's medians over one workload's views, its worst cases, and whether it
 * is on that workload's Pareto front of (GPU time, error): no other configuration is at least
 * as fast and as accurate, and better in one. The error is rmse_covered where every
 * configuration of the workload covered enough pixels at every view, else the whole-picture
 * RMSE (errorName() says which): one error for the whole workload, so the front and the curves
 * compare like with like.
 */
struct ConfigurationSummary {
  std::string workload, label;
  Configuration config;  ///< what the label names
  double ms = 0.0, msWorst = 0.0;
  double rmse = 0.0, maxErr = 0.0, maxErrWorst = 0.0, samplesPerPixel = 0.0;
  /** @brief Over the views that covered enough pixels (NaN where none did). */
  double rmseCovered = 0.0, rmseCoveredWorst = 0.0, p99 = 0.0, p99Worst = 0.0;
  std::size_t views = 0, coveredViews = 0;
  /** @brief The workload's error is rmse_covered (see above). */
  bool covered = false;
  bool onFront = false;
  /** @brief The error the front and the curves use. */
  double error() const { return covered ? rmseCovered : rmse; }
  const char* errorName() const { return covered ? "rmse_covered" : "rmse"; }
};

/**
 * @brief Where a configuration sits on paper's curve of one workload (its paper/N
 * summaries, interpolated in log time and log error between settings):
 * timeRatio = paper's time at this configuration's error ÷ its time ("at equal error it is
 * N× faster"), errorRatio = paper's error at its time ÷ its error ("at equal time paper has
 * M× its error"). Beyond the curve's ends, the end's value with timeNote / errorNote "at
 * least " or "at most "; NaN where paper has fewer than two settings.
 */
struct Standing {
  double timeRatio = 0.0, errorRatio = 0.0;
  std::string timeNote, errorNote;  ///< e.g. "at least" when beyond paper/1024
};
Standing standingOnPaperCurve(const std::vector<ConfigurationSummary>& workload,
                              const ConfigurationSummary& configuration);

/** @brief The median of @p values (precondition: not empty). */
double median(std::vector<double> values);
/** @brief Every workload's configurations, in run order. */
std::vector<ConfigurationSummary> summarize(const Results& results);

std::string resultsCsv(const Results& results);
std::string passesCsv(const Results& results);
/** @brief The summaries by time; @p frontOnly: only those on the front (its line, in order). */
std::string paretoCsv(const std::vector<ConfigurationSummary>& summaries, bool frontOnly = false);
std::string summaryMarkdown(const Results& results,
                            const std::vector<ConfigurationSummary>& summaries);
/** @brief Frames per second against distance on the fig13 views, a named column per
 * (configuration, k) for the default and paper/128 (fps_vs_distance.png, like Fig. 13). */
std::string fpsCsv(const Results& results);
/** @brief The curves: every workload's configuration medians, by workload, then family
 * (paper, adaptive, other), then setting, so that each curve's rows are contiguous. */
std::string curvesCsv(const std::vector<ConfigurationSummary>& summaries);
/** @brief The gnuplot script of the plots (fps_vs_distance.png, error_vs_time.png,
 * pareto.png and curve_WORKLOAD.png for each workload); it reads the files above by column
 * name. */
std::string gnuplotScript(const std::filesystem::path& folder, const Results& results);

}  // namespace atmo::bench
