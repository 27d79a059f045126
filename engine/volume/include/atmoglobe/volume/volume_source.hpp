#pragma once
/** @file
 * "A volume in a scene", the engine side every front end uses (command line, state file, panel,
 * benchmark): the placement a dataset gives a request, the transfer function's defaults, and
 * loadVolume, which makes both and the stream of steps. The request itself is request.hpp, the
 * poles a global grid is closed to polar_caps.hpp, the stream step_stream.hpp (no GL here).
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
#include "atmoglobe/geo/extent.hpp"
#include "atmoglobe/volume/bounding_mesh.hpp"
#include "atmoglobe/volume/polar_caps.hpp"
#include "atmoglobe/volume/request.hpp"
#include "atmoglobe/volume/step_stream.hpp"
#include "atmoglobe/volume/prepared_volume.hpp"
#include "atmoglobe/volume/transfer_defaults.hpp"
#include "atmoglobe/volume/transfer_function.hpp"

namespace atmo::volume {

/**
 * @brief Where @p dataset's grid sits: its extent (or @p extent), altitude range, grid size and
 * the lookup maps of its non-uniform axes; with @p caps, the grid closed to those poles (the
 * extent reaches them, the latitude axis gains a row at each, so it is non-uniform).
 */
VolumePlacement placementFor(const data::Dataset& dataset,
                             const std::optional<geo::GeoExtent>& extent = std::nullopt,
                             PolarCaps caps = {});

/** @brief @p request's date (VolumeRequest::date), where it has one, made its step on
 * @p dataset's time axis (data::stepOfDate) and cleared; a usage error naming --time where
 * the date is not on the axis. loadVolume does this itself; a caller that needs the step before
 * loading (a recording's keys, the viewer's time) calls it first. */
Status resolveDate(VolumeRequest& request, const data::Dataset& dataset);

/** @brief A request loaded: what both renderers need to agree on, and the stream it came from. */
struct LoadedVolume {
  std::shared_ptr<StepStream> stream;
  VolumeSteps steps;
  TransferFunction transfer;
  VolumePlacement placement;
  TextureFormat format = TextureFormat::R32F;
  RayCastSettings rayCast;
  /** @brief The slice asked for, its transfer function made over its own values' range. */
  std::optional<Slice> slice;
  /** @brief The section asked for, its transfer function made over its own values' range. */
  std::optional<Section> section;
  std::string variable, units, timeLabel;
  /** @brief The 0-based (fractional) step drawn: the request's, or its date's. */
  double time = 0.0;
  /** @brief Largest |stored − true| of the format over the drawn steps (data units). */
  double quantizationError = 0.0;
};

/**
 * @brief Opens @p request's variable of @p dataset, waits for the step(s) at its time, and makes
 * the placement and the transfer function. Errors name the variable, the time or the file.
 * @p stream: the stream's options (the viewer reads ahead; a picture needs only its steps).
 */
Result<LoadedVolume> loadVolume(std::shared_ptr<const data::Dataset> dataset,
                                const VolumeRequest& request,
                                const data::StepCacheBase::Options& stream = kNoReadAhead);

}  // namespace atmo::volume
