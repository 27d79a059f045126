#pragma once
/** @file
 * The benchmark's workloads and their run. A workload is a field, a transfer function and a
 * set of views; every configuration runs at every view side by side on one GL device, each
 * time with its error against the CPU reference of the same view.
 *
 * Three suites: `fig13`, the paper's Fig. 13 views (13 distances from 17 832 km to 2 000 km,
 * k = 1 … 25, straight down on the data's centre), and `explore`, the views users fly
 * (oblique views from 300 to 3 000 km at pitch −25° to −60°, a view from inside the volume and
 * one grazing its top, k = 1, 5, 20) with transfer functions that have edges;
 * `stability`, the numerical stability sweep (k = 1 … 1000, at the equator, the pole, grazing
 * and inside, on global grids and over a pole); and `iso`, isosurfaces at the exploration
 * views.
 */
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "atmoglobe/bench/configuration.hpp"
#include "atmoglobe/bench/report.hpp"
#include "atmoglobe/geo/camera.hpp"
#include "atmoglobe/gl/context.hpp"
#include "atmoglobe/scene/renderer.hpp"
#include "atmoglobe/volume/volume_source.hpp"

namespace atmo::bench {

/** @brief One camera of a workload, at one exaggeration. */
struct View {
  std::string name;  ///< e.g. "2000 km", "oblique 1200 km", "inside", "grazing top"
  geo::LookAt look;
  double exaggeration = 1.0;
};

/** @brief What a workload draws and from where. */
struct Workload {
  std::string name;   ///< unique in a run; also a file name (plots)
  std::string suite;  ///< "fig13", "explore", "stability" or "iso"
  std::string field;  ///< what the field is, e.g. "synthetic:isabel QCLOUD hour 24"
  std::shared_ptr<const volume::LoadedVolume> volume;
  std::string transferName;  ///< "default", "sharp" or "opaque"
  volume::TransferFunction transfer;
  std::vector<View> views;
  std::vector<Configuration> configurations;
  /** @brief The reference's step, voxels (the stability suite's long grazing paths need 1/32). */
  double referenceStepVoxels = 0.125;
  /** @brief The surfaces configurations with /iso or /iso-only draw (workloadIso()). */
  std::vector<volume::IsoSurface> iso = {};
  /** @brief What the reference draws, where it is not `volume`: the file's own grid, for a
   * volume served resampled from it (`--resample`), so that its error includes the
   * resampling's. */
  std::shared_ptr<const volume::LoadedVolume> truth = nullptr;
};

/** @brief What to measure. */
struct Protocol {
  std::vector<Workload> workloads;
  int frames = 10;  ///< measured frames per configuration and view, after 2 warm-up frames
  int widthPx = 320, heightPx = 240;
  double verticalFovRadians = 0.0;
  /** @brief Also the reference's own error at each workload's middle view (1/8 against 1/32
   * voxel steps). */
  bool referenceConvergence = true;
};

/** @brief The suites `--suite` names. */
inline const std::vector<std::string> kSuites = {"fig13", "explore", "stability", "iso", "all"};

/**
 * @brief The isosurface a workload on @p variable draws: the 0.1 g/kg boundary of cloud water
 * or ice (QCLOUD, QICE, ...: 1e-4 kg/kg, what meteorologists call the cloud's edge), else the
 * middle of @p like's range; white, 0.6 opaque, so the volume shows through.
 */
std::vector<volume::IsoSurface> workloadIso(const std::string& variable,
                                            const volume::TransferFunction& like);
/** @brief The isosurface suite's configurations: the surface alone and with the volume at
 * steps 0.5 and 2, and the volume alone at 0.5 beside them (quick: 0.5 only). */
std::vector<std::string> isoLabels(bool quick);

/** @brief The paper's Fig. 13 views: straight down on the extent's centre. */
std::vector<View> fig13Views(const volume::VolumePlacement& placement,
                             const std::vector<double>& distancesKm,
                             const std::vector<double>& exaggerations);
/** @brief The Fig. 13 distances and exaggerations (quick: 2 × 2). */
std::vector<double> fig13Distances(bool quick);
std::vector<double> fig13Exaggerations(bool quick);

/** @brief The exploration views around the extent's centre at each k (quick: the oblique
 * 1200 km view only). */
std::vector<View> explorationViews(const volume::VolumePlacement& placement,
                                   const std::vector<double>& exaggerations, bool quick);
/** @brief The exploration exaggerations: 1, 5, 20 (quick: 20). */
std::vector<double> explorationExaggerations(bool quick);

/**
 * @brief The stability suite's views at each k (docs/RENDERING.md, "Numerical stability"),
 * framed by the exaggerated top shell: straight down on the extent's centre and on the north
 * pole, oblique over the pole, level just under the top shell, and level from inside at
 * mid-height. tests/volume/test_stability.cpp runs the same views at a small size.
 */
std::vector<View> stabilityViews(const volume::VolumePlacement& placement,
                                 const std::vector<double>& exaggerations);
/** @brief The stability exaggerations: 1, 5, 20, 50, 100, 300, 1000. */
std::vector<double> stabilityExaggerations();

/**
 * @brief The transfer functions with edges, over @p like's range: "sharp", two narrow
 * opacity peaks of 0.9 per voxel (viridis); "opaque", a near-opaque step to 0.95 per voxel
 * above 30 % of the range (magma), close to an isosurface; "strong", opacity rising to 0.25
 * per voxel over viridis (nothing below 8 % of the range), so that errors in geometry show
 * instead of fading into haze; "default" is @p like itself.
 */
Result<volume::TransferFunction> workloadTransfer(const std::string& name,
                                                  const volume::TransferFunction& like);
/** @brief The transfer function names of the exploration suite. */
inline const std::vector<std::string> kExplorationTransfers = {"default", "sharp", "opaque"};

/** @brief The configurations of the exploration suite: the curves of paper (32 … 1024
 * samples) and adaptive (steps 0.125 … 2) and the default's variants (quick: paper/128 and
 * adaptive/0.5). */
std::vector<std::string> explorationLabels(bool quick);

/** @brief Told after each view: its number (1-based), the views in all, its workload and name. */
using Progress = std::function<void(std::size_t view, std::size_t views, const Workload& workload,
                                    const View& v)>;

/** @brief Runs @p protocol with @p renderer (the comparison scene). */
Result<Results> run(gl::Device& device, scene::Renderer& renderer, const Protocol& protocol,
                    const Progress& progress);

}  // namespace atmo::bench
