#pragma once
#include <memory>
#include <string>
#include <vector>

#include "atmoglobe/data/dataset.hpp"

namespace atmo::data {
/** Opens a CF NetCDF file; assumptions it makes are appended to @p warnings. With
 * @p resample, a WRF grid on a cone's lattice is resampled onto lon/lat axes. */
Result<std::unique_ptr<Dataset>> openNetcdf(const std::string& path,
                                            std::vector<std::string>& warnings,
                                            bool resample = false);
/** Opens the 2D lon/lat fields of a CF NetCDF file (terrain), served as one level at 0 m. */
Result<std::unique_ptr<Dataset>> openNetcdfSurface(const std::string& path,
                                                   std::vector<std::string>& warnings);
}  // namespace atmo::data
