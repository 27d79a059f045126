#pragma once
// Private to engine/data: the WRF reader's entry points, called by the NetCDF reader once a file
// is open (engine/data/src/netcdf_reader.cpp).
#include <memory>
#include <string>
#include <vector>

#include "atmoglobe/data/dataset.hpp"

namespace atmo::data {

/** True when open file @p ncid is WRF output: a MAP_PROJ global attribute, Times and XLAT. */
bool looksLikeWrf(int ncid);

/** Reads open WRF file @p ncid (the dataset closes it, also on error); the caller holds
 * netcdfMutex(). Assumptions go to @p warnings. With @p surface, its 2D fields on the mass
 * points (T2, PSFC, RAINNC, HGT …) as one level at the ground, placed on the same lon/lat
 * axes as its volume (openSurfaceNetcdf). A grid on a cone's lattice (Lambert, polar
 * stereographic) is kept on it (Dataset::lattice()), or with @p resample (and always
 * for the 2D fields) resampled onto lon/lat axes. */
Result<std::unique_ptr<Dataset>> openWrf(int ncid, const std::string& path,
                                         std::vector<std::string>& warnings, bool surface = false,
                                         bool resample = false);

}  // namespace atmo::data
