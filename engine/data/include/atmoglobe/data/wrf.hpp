#pragma once
/** @file
 * WRF output (wrfout_d0N_...) read natively: the grid on its map projection (geo::MapProjection,
 * from MAP_PROJ, TRUELAT1/2, STAND_LON, DX, DY, placed by and checked against XLAT/XLONG of every
 * step, moving nests included), heights from geopotential on terrain-following levels, staggered
 * variables brought to mass points, and the derived variables wrf-python's getvar names first.
 * docs/DATA.md ("WRF output") says what is served and the error of serving it.
 */
#include <cstddef>
#include <string>
#include <vector>

#include "atmoglobe/core/result.hpp"
#include "atmoglobe/data/dataset.hpp"
#include "atmoglobe/geo/map_projection.hpp"

namespace atmo::data {

namespace wrf {
// wrf-python's constants (wrf/constants.py, from WRF's module_model_constants).
inline constexpr double kGravity = 9.81;         ///< m s-2 (G)
inline constexpr double kRd = 287.0;             ///< J kg-1 K-1, dry air (RD)
inline constexpr double kCp = 7.0 * kRd / 2.0;   ///< J kg-1 K-1 (CP = 7·RD/2)
inline constexpr double kP1000 = 100000.0;       ///< Pa, the reference of theta (P1000MB)
inline constexpr double kThetaBase = 300.0;      ///< K, T is theta − 300 (T_BASE)

/** @brief Potential temperature, K, from WRF's perturbation T: T + 300 (getvar "theta"). */
double theta(double t);
/** @brief Full pressure in hPa from P + PB, Pa (getvar "pressure"). */
double pressureHpa(double p, double pb);
/** @brief Temperature, K: theta · ((P + PB) / 100000)^(RD/CP) (getvar "tk"; wrf-python's
 * computetk). */
double temperatureK(double t, double p, double pb);
/**
 * @brief Relative humidity, %, from the water vapour mixing ratio (kg/kg, negatives as 0),
 * full pressure (Pa) and temperature (K), as wrf-python's computerh (NCL's wrf_user.f): the
 * saturation vapour pressure es = 6.112·exp(17.67·(T − 273.15)/(T − 29.65)) hPa, the
 * saturation mixing ratio qvs = 0.622·es / (0.01·p − 0.378·es), rh = 100·clamp(qv/qvs, 0, 1).
 */
double relativeHumidity(double qv, double pPa, double tk);
}  // namespace wrf

/**
 * @brief A WRF file as a Dataset. Its grid is served on longitude/latitude axes: exactly for
 * the cylinders (Mercator, lat-lon: the lattice is a lon/lat grid) and for a rotated lat-lon
 * grid (on its own (λ′, φ′), placed by Dataset::gridRotation()), resampled bilinearly for
 * Lambert and polar stereographic (horizontalResampling() gives the error); the union of every
 * step's placement, so a moving nest's steps each sit where they were (missing elsewhere). The
 * terrain-following levels are resampled per column onto one fixed altitude axis, no coarser
 * than the thinnest layer at each height (verticalResampling() gives the error).
 */
class WrfDataset : public Dataset {
 public:
  /** @brief Mass points of one step of the file's grid. */
  std::size_t nativeNx() const { return nx_; }
  std::size_t nativeNy() const { return ny_; }
  std::size_t nativeNz() const { return nz_; }
  const geo::MapProjection& projection() const { return projection_; }
  /** @brief The file's MAP_PROJ. */
  int mapProj() const { return mapProj_; }

  /**
   * @brief A variable (a file's or a derived one) on the file's own mass points at @p step,
   * before any resampling: nativeNx·nativeNy·nativeNz values, x fastest.
   */
  virtual Result<Field> readNative(const std::string& name, std::size_t step) const = 0;
  /** @brief Longitude and latitude (radians) of mass point (i, j) at @p step, by the
   * projection and the step's placement. */
  virtual geo::MapProjection::LonLat nodeLonLat(double i, double j, std::size_t step) const = 0;

 protected:
  std::size_t nx_ = 0, ny_ = 0, nz_ = 0;
  geo::MapProjection projection_ = geo::MapProjection::latLon(0.0);
  int mapProj_ = 0;
};

}  // namespace atmo::data
