#pragma once
/** @file
 * Closing a global grid to the poles it stops short of: which poles, the ring-mean row added
 * at each, and the ground on the closed grid (docs/RENDERING.md, "Polar caps").
 */
#include <memory>
#include <optional>
#include <vector>

#include "atmoglobe/data/dataset.hpp"
#include "atmoglobe/geo/extent.hpp"

namespace atmo::volume {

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

}  // namespace atmo::volume
