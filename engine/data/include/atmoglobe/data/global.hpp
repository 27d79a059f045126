#pragma once
/** @file
 * A synthetic global model of any size ("synthetic:global", `atmoglobe make-global`): the
 * data a 0.1° global run gives (3600×1800 columns), to try the levels of detail on
 * (data/levels.hpp). Deterministic, each level generated on demand in parallel.
 *
 * Cloud water (QCLOUD, kg/kg) in three regimes of large-scale structure: the deep convection of
 * the ITCZ (1-14 km, meandering about 5°N), the mid-latitude storm tracks (1-9 km, about
 * ±45°, broken by planetary waves of wavenumber 5) and subtropical stratocumulus (0.5-2 km,
 * east of each ocean's basin at ±20°); each drifts east as the steps go on. Over them, grid-scale
 * detail in index space (value noise of wavelengths 2 and 8 cells), so that every level of
 * detail differs from the next. Temperature (T, K) from a lapse rate of 6.5 K/km up to 11 km and
 * isothermal above, colder to the poles, with the same detail at 1 K. Longitudes wrap (−180° +
 * i·360°/nx), latitudes are cell centres (the poles are not nodes, as in most global grids),
 * heights 0-20 km evenly.
 */
#include <cstddef>
#include <memory>

#include "atmoglobe/core/result.hpp"
#include "atmoglobe/data/dataset.hpp"

namespace atmo::data::global {

/** @brief Steps of the synthetic global model: six-hourly over two days. */
inline constexpr std::size_t kSteps = 8;
inline constexpr double kTopMeters = 20000.0;

/** @brief The synthetic global model on @p grid (nx around, ny pole to pole, nz levels). */
std::unique_ptr<Dataset> openSynthetic(const GridSize& grid);

}  // namespace atmo::data::global
