#pragma once
/** @file
 * A benchmark configuration and its label, the one codec for both directions: `--only`,
 * summary.md, passes.csv, pareto.csv and results.csv's `configuration` column all use label(),
 * and parseConfiguration() reads exactly what label() writes. No GL here.
 *
 * Labels: paper/N, cartesian/SCALE, or
 * adaptive/STEP[/r16f|/r8][/no-skip][/no-preint][/whole-mesh][/no-early-stop][/half][/no-faces]
 * [/iso|/iso-only] (the workload's isosurfaces with the volume, or alone).
 */
#include <string>
#include <vector>

#include "atmoglobe/core/parse.hpp"
#include "atmoglobe/core/result.hpp"
#include "atmoglobe/volume/prepared_volume.hpp"
#include "atmoglobe/volume/ray_cast_settings.hpp"

namespace atmo::bench {

/** @brief Voxel scale of the Cartesian-resampling baseline. */
inline constexpr Limits<double> kCartesianScaleLimits{0.25, 16.0};
/** @brief Frames measured per view (bench --frames). */
inline constexpr Limits<int> kMeasuredFramesLimits{1, 1000};
/** @brief Camera distances of the fig13 views, km (bench --distances): from a city to a planet. */
inline constexpr Limits<double> kDistanceKmLimits{10.0, 100000.0};

/** @brief One way of drawing the volume that the benchmark measures. */
struct Configuration {
  volume::Method method = volume::Method::Adaptive;
  /** @brief Samples (paper), step in voxels (adaptive) or voxel scale (Cartesian). */
  double setting = 0.5;
  volume::TextureFormat format = volume::TextureFormat::R32F;
  bool cartesian = false;      ///< the Cartesian-resampling baseline
  bool skipping = true;        ///< adaptive: empty-space skipping
  bool preintegrated = true;   ///< adaptive: pre-integrated segments
  bool visibleBounds = true;   ///< adaptive: entry/exit from the visible part's mesh
  bool earlyStop = true;       ///< adaptive: early ray termination
  bool half = false;           ///< the viewer's half-size frame while moving, scaled up
  bool faceStops = true;       ///< adaptive: stop at levels and faces (off: /no-faces)
  bool iso = false;            ///< adaptive: the workload's isosurfaces too (/iso)
  bool isoOnly = false;        ///< adaptive: the isosurfaces without the volume (/iso-only)
  /** @brief The volume cast on 1/reduction of the width and height and upsampled against the
   * G-buffer (/rN; FrameSettings::volumeReduction). */
  int reduction = 1;
  /** @brief The viewer's frame while the camera moves: the default adaptive/0.5 drawn through
   * scene::whileMoving at MovingQuality's defaults (label `moving`). */
  bool moving = false;

  /** @brief The label (parseConfiguration's input). */
  std::string label() const;
  /** @brief results.csv's `method` column: paper, cartesian, or adaptive with -noskip,
   * -nopreint, -wholemesh, -noearlystop, -half, -nofaces, -iso, -isoonly where those apply. */
  std::string methodColumn() const;
  /** @brief How the ray caster marches for this configuration, drawing @p surfaces where it
   * has /iso or /iso-only. */
  volume::RayCastSettings rayCast(const std::vector<volume::IsoSurface>& surfaces = {}) const;
  bool operator==(const Configuration&) const = default;
};

/** @brief A configuration from its label; errors name the label and list the forms. */
Result<Configuration> parseConfiguration(const std::string& label);
/** @brief The protocol's configurations: --quick's three, or the full twelve. */
std::vector<std::string> protocolLabels(bool quick);

}  // namespace atmo::bench
