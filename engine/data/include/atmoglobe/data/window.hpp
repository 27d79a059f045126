#pragma once
/** @file
 * A dataset seen through a window of its columns (no GL): the part of a grid a view needs.
 *
 * A window keeps the grid's own points (no resampling): its axes are the dataset's between the
 * window's first and last points, its vertical is the dataset's, and each step is read as the
 * window only (Dataset::readWindow: a NetCDF hyperslab, the level cache's rows). A window of a
 * wrapping longitude may run over the seam; its longitudes then go on past 180° so they stay
 * ascending, and the window does not wrap.
 */
#include <memory>

#include "atmoglobe/core/result.hpp"
#include "atmoglobe/data/dataset.hpp"

namespace atmo::data {

/**
 * @brief @p whole seen through @p window (at least two points each way, within the grid);
 * @p whole itself where the window is the whole grid.
 */
Result<std::shared_ptr<const Dataset>> windowDataset(std::shared_ptr<const Dataset> whole,
                                                     const ColumnWindow& window);

}  // namespace atmo::data
