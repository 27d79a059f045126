#pragma once
/** @file
 * A dataset's grid placed about a rotated pole (CF rotated_latitude_longitude): the same values
 * on the same lattice, its longitudes and latitudes shifted so that its extent's centre is the
 * grid's (0, 0), then counted about the pole. `make-isabel --rotated-pole` writes the synthetic
 * storm this way, in CORDEX's layout (data/isabel.hpp's writeNetcdf), so that the native
 * sampling of such grids (geo/grid_rotation.hpp) has data of any size to be tried on.
 */
#include <memory>

#include "atmoglobe/core/result.hpp"
#include "atmoglobe/data/dataset.hpp"
#include "atmoglobe/geo/grid_rotation.hpp"

namespace atmo::data {

/** @brief @p dataset about @p rotation's pole. Errors: a global grid (it has no centre to
 * move), or one already rotated. */
Result<std::unique_ptr<Dataset>> aboutRotatedPole(std::shared_ptr<const Dataset> dataset,
                                                  const geo::GridRotation& rotation);

}  // namespace atmo::data
