#pragma once
/** @file
 * What a command or the viewer asks to draw, typed and checked: the variable at a time, its
 * transfer function, the ray-cast settings, and the slice, section and isosurfaces with it.
 */
#include <optional>
#include <string>

#include "atmoglobe/core/parse.hpp"
#include "atmoglobe/geo/extent.hpp"
#include "atmoglobe/volume/prepared_volume.hpp"
#include "atmoglobe/volume/ray_cast_settings.hpp"
#include "atmoglobe/volume/section.hpp"
#include "atmoglobe/volume/slice.hpp"

namespace atmo::volume {

/** @brief Which transfer function, over which values. */
struct TransferRequest {
  /** @brief A preset name (TransferFunction::presetNames()); empty: by variable. */
  std::string preset;
  /** @brief A JSON file (docs/RENDERING.md); wins over the preset. */
  std::string file;
  /** @brief An inline JSON transfer function (a state file's); wins over both. */
  std::string json;
  /** @brief The value range; empty: from the values shown (transfer_defaults.hpp), symmetric
   * about 0 for diverging. */
  std::optional<ValueRange> range;
  /** @brief Where no range is asked for: the default range of the values shown (the
   * 1st–99th percentile rule), or the step's whole valid range (the benchmark's workloads,
   * which keep the range they were measured with). */
  enum class Default { Percentiles, WholeRange } defaultRange = Default::Percentiles;
};

/** @brief A horizontal slice to draw (volume::Slice): its height, opacity and colours. */
struct SliceRequest {
  double heightMeters = 5000.0;
  /** @brief Set: the slice lies at this pressure level (hPa) instead, at its altitude in the
   * standard atmosphere the data's pressure levels were placed by; the data's vertical axis
   * must be pressure. */
  std::optional<double> pressureHpa;
  /** @brief The height is above the data's ground (data::Dataset::groundHeight) instead. */
  bool aboveGround = false;
  double opacity = 1.0;
  /** @brief Its transfer function's colours and range (preset empty: viridis; range empty:
   * from the values on the slice). */
  TransferRequest transfer;
};

/** @brief A vertical section to draw as a curtain (volume::Section): its path and colours. */
struct SectionRequest {
  std::vector<SectionPoint> points;
  /** @brief Its colours and range (preset empty: viridis; range empty: from the values along
   * the path). */
  TransferRequest transfer;
  double opacity = 1.0;  ///< below 1: a translucent curtain (kSliceOpacityLimits)
  /** @brief The options that gave the path and the colours, for errors (`section` names them
   * --points and --tf). */
  std::string pathOption = "--section", coloursOption = "--section-tf";
};

/** @brief The opacities a 2D field may be drawn with over the ground. */
inline constexpr Limits<double> kFieldOpacityLimits{0.0, 1.0};

/** @brief Which 2D field to drape, and how. */
struct FieldRequest {
  /** @brief A 2D variable of the file; empty: data::defaultVariable of its 2D fields. */
  std::string variable;
  /** @brief Its colours and range (empty preset: by variable; empty range: the 1st–99th
   * percentile of the step's values). */
  TransferRequest transfer;
  double opacity = 1.0;
};

/** @brief What to draw and how: typed, every value already checked against its limits. */
struct VolumeRequest {
  std::string variable = "QCLOUD";
  /** @brief 0-based step; a fraction blends two steps. */
  double time = 0.0;
  /** @brief Set: the time is this date of the data's time axis instead (resolveDate in
   * volume_source.hpp; the error names --time). */
  std::string date;
  /** @brief Place the data on this extent instead of its own. */
  std::optional<geo::GeoExtent> extent;
  TransferRequest transfer;
  TextureFormat format = TextureFormat::R32F;
  RayCastSettings rayCast;
  /** @brief Close a global grid to the poles (polarCapsFor); false shows the gap as it is. */
  bool closePoles = true;
  std::optional<SliceRequest> slice;
  std::optional<SectionRequest> section;
  /** @brief The level of detail to draw (data/levels.hpp); nullopt: chosen
   * (level_choice.hpp). */
  std::optional<int> level;
  /** @brief Drawn from the brick pool (--level bricks, volume/bricks.hpp): each part of the view
   * at the level its screen-space error needs; `level` is then unset. */
  bool bricks = false;
  /** @brief The screen-space error a picture's level is chosen by, pixels. */
  double pixelError = 1.0;
  /** @brief With bricks: finer where the transfer function shows detail over a brick's values
   * (volume/page_refinement.hpp, --brick-rule detail); false: the pixel rule alone. */
  bool refineByDetail = true;
  /** @brief A 2D field of the same file to drape over the ground (field_source.hpp). */
  std::optional<FieldRequest> field;
};

}  // namespace atmo::volume
