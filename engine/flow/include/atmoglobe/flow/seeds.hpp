#pragma once
/** @file
 * Where lines start: points along a great circle, or a box of longitudes, latitudes and heights
 * (a trace's `--seed-line` and `--seed-box`), as Earth-centred points.
 */
#include <cstddef>
#include <glm/vec3.hpp>
#include <vector>

#include "atmoglobe/geo/earth.hpp"

namespace atmo::flow {

/** @brief @p count points (≥ 1) from @p a to @p b along the great circle between them, evenly
 * spaced, the height linear in the distance (one point: the middle). */
std::vector<geo::Cartographic> seedsAlong(const geo::Cartographic& a, const geo::Cartographic& b,
                                          std::size_t count);
/** @brief A grid of @p nx × @p ny × @p nz points (each ≥ 1) over the box from corner @p a to
 * corner @p b, evenly spaced in longitude, latitude and height, corners included (one point on
 * an axis: its middle). */
std::vector<geo::Cartographic> seedsInBox(const geo::Cartographic& a, const geo::Cartographic& b,
                                          std::size_t nx, std::size_t ny, std::size_t nz);
/** @brief The Earth-centred points (true heights) of @p seeds. */
std::vector<glm::dvec3> toCartesian(const std::vector<geo::Cartographic>& seeds);

}  // namespace atmo::flow
