#pragma once
#include <memory>
#include <string>
#include <vector>

#include "atmoglobe/data/dataset.hpp"

namespace atmo::data {
/** Opens a CF NetCDF file; assumptions it makes are appended to @p warnings. */
Result<std::unique_ptr<Dataset>> openNetcdf(const std::string& path,
                                            std::vector<std::string>& warnings);
}  // namespace atmo::data
