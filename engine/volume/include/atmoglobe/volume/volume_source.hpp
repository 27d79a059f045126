#pragma once
/** @file
 * "A volume in a scene", the engine side every front end uses (command line, state file, panel,
 * benchmark): a typed request, parsed and checked once at the edge; the placement a dataset
 * gives it; the transfer function's defaults; and the one cache that streams its steps, read and
 * prepared on a worker (no GL here).
 *
 * The path of a voxel value: data::Dataset::readStep (on StepStream's worker) →
 * PreparedVolume::prepare (the values moved in, not copied) → StepStream holds it →
 * scene::Renderer::setVolume → VolumeTexture::upload (GL). docs/ARCHITECTURE.md draws it.
 */
#include <memory>
#include <optional>
#include <string>

#include "atmoglobe/core/result.hpp"
#include "atmoglobe/data/dataset.hpp"
#include "atmoglobe/data/time_step_cache.hpp"
#include "atmoglobe/geo/extent.hpp"
#include "atmoglobe/volume/bounding_mesh.hpp"
#include "atmoglobe/volume/prepared_volume.hpp"
#include "atmoglobe/volume/ray_cast_settings.hpp"
#include "atmoglobe/volume/section.hpp"
#include "atmoglobe/volume/slice.hpp"
#include "atmoglobe/volume/transfer_function.hpp"

namespace atmo::volume {

/** @brief Which transfer function, over which values. */
struct TransferRequest {
  /** @brief A preset name (TransferFunction::presetNames()); empty: by variable. */
  std::string preset;
  /** @brief A JSON file (docs/RENDERING.md); wins over the preset. */
  std::string file;
  /** @brief An inline JSON transfer function (a state file's); wins over both. */
  std::string json;
  /** @brief The value range; empty: the step's valid range (symmetric for diverging). */
  std::optional<ValueRange> range;
};

/**
 * @brief The poles a global grid is closed to (docs/RENDERING.md, "Polar caps"). A global grid
 * whose edge row stops short of a pole by at most one cell (the spacing to its neighbour row),
 * as every Gaussian or cell-centred grid does, leaves a cone around the Earth's axis that holds
 * nothing and reads as a seam. Closing it adds a row at the pole holding the ring mean of the
 * edge row: the pole gets one value, and the cap's cells interpolate from the edge row to it.
 */
struct PolarCaps {
  bool south = false, north = false;
  std::size_t count() const { return std::size_t(south) + std::size_t(north); }
  bool operator==(const PolarCaps&) const = default;
};

/** @brief The poles to close for @p dataset placed on @p extent (its own when empty): those
 * where the placed grid wraps in longitude and its edge row lies within one cell of the pole,
 * short of it. */
PolarCaps polarCapsFor(const data::Dataset& dataset,
                       const std::optional<geo::GeoExtent>& extent = std::nullopt);

/**
 * @brief @p field with a row added at each pole of @p caps: per level, the mean of the edge
 * row's valid values, missing where fewer than half of that row is valid (the renderers'
 * rule for an interpolated validity).
 */
data::Field closePoles(const data::Field& field, PolarCaps caps);

/** @brief @p dataset's ground (data::Dataset::groundHeight) on the placed grid closed to the
 * poles of @p caps; null where the data has none. */
std::shared_ptr<const std::vector<float>> groundFor(const data::Dataset& dataset, PolarCaps caps);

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
   * the step's valid range). */
  TransferRequest transfer;
};

/** @brief A vertical section to draw as a curtain (volume::Section): its path and colours. */
struct SectionRequest {
  std::vector<SectionPoint> points;
  /** @brief Its colours and range (preset empty: viridis; range empty: the step's range). */
  TransferRequest transfer;
  /** @brief The options that gave the path and the colours, for errors (`section` names them
   * --points and --tf). */
  std::string pathOption = "--section", coloursOption = "--section-tf";
};

/** @brief What to draw and how: typed, every value already checked against its limits. */
struct VolumeRequest {
  std::string variable = "QCLOUD";
  /** @brief 0-based step; a fraction blends two steps. */
  double time = 0.0;
  /** @brief Place the data on this extent instead of its own. */
  std::optional<geo::GeoExtent> extent;
  TransferRequest transfer;
  TextureFormat format = TextureFormat::R32F;
  RayCastSettings rayCast;
  /** @brief Close a global grid to the poles (polarCapsFor); false shows the gap as it is. */
  bool closePoles = true;
  std::optional<SliceRequest> slice;
  std::optional<SectionRequest> section;
};

/**
 * @brief Where @p dataset's grid sits: its extent (or @p extent), altitude range, grid size and
 * the lookup maps of its non-uniform axes; with @p caps, the grid closed to those poles (the
 * extent reaches them, the latitude axis gains a row at each, so it is non-uniform).
 */
VolumePlacement placementFor(const data::Dataset& dataset,
                             const std::optional<geo::GeoExtent>& extent = std::nullopt,
                             PolarCaps caps = {});

/** @brief The preset a variable gets by default (cloud water: "cloud", winds: "diverging"). */
std::string defaultTransferName(const std::string& variable);
/**
 * @brief The transfer function @p request asks for, over its range or the default range of the
 * preset for @p valid (symmetric about 0 for diverging; never empty). An unknown preset is a
 * usage error naming @p option.
 */
Result<TransferFunction> makeTransfer(const TransferRequest& request, const std::string& variable,
                                      ValueRange valid, const std::string& option = "--tf");

/**
 * @brief The prepared steps of one variable, streamed: read and prepared on one worker within a
 * memory budget, the next steps ahead of the current one (data::StepCache). The frame loop asks
 * with tryGet() and never waits; headless commands wait with get().
 */
class StepStream : public data::StepCache<PreparedVolume> {
 public:
  /** @brief Steps of @p variable, each closed to the poles of @p caps (closePoles). */
  StepStream(std::shared_ptr<const data::Dataset> dataset, const std::string& variable,
             Options options = {}, PolarCaps caps = {});
  const data::Dataset& dataset() const { return *dataset_; }
  PolarCaps caps() const { return caps_; }

 private:
  std::shared_ptr<const data::Dataset> dataset_;
  PolarCaps caps_;
};

/** @brief A request loaded: what both renderers need to agree on, and the stream it came from. */
struct LoadedVolume {
  std::shared_ptr<StepStream> stream;
  VolumeSteps steps;
  TransferFunction transfer;
  VolumePlacement placement;
  TextureFormat format = TextureFormat::R32F;
  RayCastSettings rayCast;
  /** @brief The slice asked for, its transfer function made over the step's range. */
  std::optional<Slice> slice;
  /** @brief The section asked for, its transfer function made over the step's range. */
  std::optional<Section> section;
  std::string variable, units, timeLabel;
  /** @brief Largest |stored − true| of the format over the drawn steps (data units). */
  double quantizationError = 0.0;
};

/** @brief A stream that reads only the steps asked for: what a headless command needs. */
inline constexpr data::StepCacheBase::Options kNoReadAhead{.prefetch = 0};

/**
 * @brief Opens @p request's variable of @p dataset, waits for the step(s) at its time, and makes
 * the placement and the transfer function. Errors name the variable, the time or the file.
 * @p stream: the stream's options (the viewer reads ahead; a picture needs only its steps).
 */
Result<LoadedVolume> loadVolume(std::shared_ptr<const data::Dataset> dataset,
                                const VolumeRequest& request,
                                const data::StepCacheBase::Options& stream = kNoReadAhead);

/** @brief The steps to draw at fractional @p time (0 ≤ time ≤ last step), waiting for them
 * (headless commands: a picture never shows a stale step). */
Result<VolumeSteps> stepsAt(StepStream& stream, double time);

/** @brief The steps to draw at fractional @p time (0 ≤ time ≤ last step), if the stream has
 * them (never waits); the next step is asked for only when the fraction is above 1e-6. */
std::optional<VolumeSteps> tryStepsAt(StepStream& stream, double time, int direction);

}  // namespace atmo::volume
