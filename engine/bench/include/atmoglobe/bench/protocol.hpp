#pragma once
/** @file
 * The benchmark's protocol: which workloads a suite runs (fields, transfer functions, views,
 * configurations, frame counts, reference steps), built from what `atmoglobe bench` was asked
 * (docs/BENCHMARKS.md). The app only parses the options and writes the report.
 */
#include <optional>
#include <string>
#include <vector>

#include "atmoglobe/bench/runner.hpp"
#include "atmoglobe/data/dataset.hpp"
#include "atmoglobe/geo/extent.hpp"
#include "atmoglobe/volume/volume_source.hpp"

namespace atmo::bench {

/** @brief The exploration and stability suites' real global field (Debian's libncarg-data):
 * ECHAM5 temperature on a Gaussian grid, 192 × 96 × 17 pressure levels. */
inline constexpr const char* kEchamFile = "/usr/share/ncarg/data/nug/rectilinear_grid_3D.nc";
/** The preset ECHAM5's `t` is measured with: its default until the default came to follow the
 * variable's units (volume::defaultTransferName gives temperatures "thermal"); kept so that the
 * workloads stay the ones measured in docs/BENCHMARKS.md. */
inline constexpr const char* kEchamPreset = "viridis";

/** @brief The reference's step on the stability suite: long grazing paths through coarse cells,
 * where the default 1/8 voxel is not converged (tests/volume/test_stability.cpp). */
inline constexpr double kStabilityReferenceStepVoxels = 1.0 / 32.0;

/** @brief A field of the stability suite: the dataset (with the synthetic grid), the variable
 * at its step, the extent it is placed on (none: its own) and its transfer function. */
struct StabilityField {
  std::string tag, spec, grid, variable, transfer;
  std::optional<geo::GeoExtent> extent;
  double time = 23.0;
};

/**
 * @brief The stability suite's fields (tests/volume/test_stability.cpp draws the same): the
 * ECHAM5 file closed to its poles with its own transfer function (when @p withEcham); a coarse
 * global synthetic field whose edge rows lie on the poles, and the storm's cloud placed as a
 * cap over the north pole (its columns wrap round the pole), both with the strong transfer
 * function.
 */
std::vector<StabilityField> stabilityFields(bool withEcham);

/**
 * @brief --workloads: which of the suite's workloads to build. Every name the suite offers is
 * recorded, built or not, so that an unknown name is answered with the whole list; a field
 * none of whose workloads is asked for is not loaded.
 */
struct WorkloadFilter {
  std::vector<std::string> asked;    ///< empty: all
  std::vector<std::string> offered;  ///< in the suite's order

  bool wants(const std::string& name) const;
  /** @brief Records @p name as offered; true if it is to be built. */
  bool offer(const std::string& name);
  /** @brief Every asked name offered; otherwise a usage error naming it and the list. */
  Status check(const std::string& suite) const;
};

/** @brief What the benchmark was asked: the suite and the options that shape it. */
struct ProtocolRequest {
  std::string suite = "all";  ///< one of kSuites
  bool quick = false;
  int frames = 0;                     ///< 0: the protocol's (10; quick 3)
  std::vector<Configuration> only;    ///< empty: each suite's own configurations
  std::vector<double> distancesKm;    ///< empty: the fig13 suite's own
  std::vector<double> exaggerations;  ///< empty: each suite's own
  int widthPx = 320, heightPx = 240;
  double verticalFovRadians = 0.0;
  /** DATA as given, and how it opens (the synthetic grid, for the extra fields too). */
  std::string dataSpec = "synthetic:isabel";
  data::OpenOptions open;
  /** The real WRF run of the exploration suite (a file in the source tree); empty: none. */
  std::string katrinaFile;
};

/**
 * @brief The workloads of the request's suite on @p field (DATA's loaded volume) and, for the
 * exploration suite with the default DATA, on the other fields (the storm with grid-scale
 * detail, ECHAM5 and Katrina where present), with --workloads (@p filter) applied.
 */
Result<Protocol> buildProtocol(const ProtocolRequest& request,
                               std::shared_ptr<const volume::LoadedVolume> field,
                               const volume::VolumeRequest& volume, WorkloadFilter& filter);

}  // namespace atmo::bench
