#pragma once
/** @file
 * A grid whose longitude and latitude are counted about a rotated pole (CF's
 * rotated_latitude_longitude, CORDEX's rlon/rlat; WRF's MAP_PROJ 6 about a pole other than the
 * North Pole) is a plain longitude/latitude grid in axes turned about the Earth's centre. The
 * turn is a rotation, so distances, radii and heights (and the vertical exaggeration, radial)
 * are the same in both axes: the renderers and the probe sample such a grid exactly where the
 * model put its points by taking a point into the grid's axes (one 3×3 product) and locating
 * it there as they locate any point of a lon/lat grid. Nothing is resampled.
 */
#include <string>

#include <glm/mat3x3.hpp>
#include <glm/vec3.hpp>

#include "atmoglobe/core/result.hpp"
#include "atmoglobe/geo/earth.hpp"
#include "atmoglobe/geo/extent.hpp"

namespace atmo::geo {

struct GridRotation {
  /** @brief Earth-centred axes (z to the North Pole, x to longitude 0) → the grid's (rows: the
   * grid's (λ′, φ′) = (0, 0) direction, (90°, 0) and its pole). The identity: a plain grid. */
  glm::dmat3 toGrid{1.0};

  /**
   * @brief The grid about @p gridPole (a unit vector, Earth-centred axes), its longitude
   * counted so that the geographic North Pole lies at λ′ = @p northPoleGridLon (radians).
   * Errors: a pole that is not a unit vector, or a geographic pole (that grid is not rotated).
   */
  static Result<GridRotation> aboutPole(const glm::dvec3& gridPole, double northPoleGridLon);
  /**
   * @brief CF's rotated_latitude_longitude: the grid's North Pole at geographic
   * (@p poleLon, @p poleLat), the geographic North Pole at grid longitude
   * @p northPoleGridLon (CF's north_pole_grid_longitude, 0 where a file leaves it out), radians.
   * CORDEX's EUR-11 (pole at 162° W, 39.25° N) puts grid (0, 0) at 18° E, 50.75° N. A pole on
   * the North Pole turns longitudes only (λ = λ′ + poleLon + 180°: the identity for
   * poleLon = 180°, as CORDEX's files of geographic fields write it); one on the South Pole is
   * refused.
   */
  static Result<GridRotation> fromCf(double poleLon, double poleLat, double northPoleGridLon = 0.0);

  bool isIdentity() const { return toGrid == glm::dmat3(1.0); }
  /** @brief A vector (a position from the Earth's centre, a direction) in the grid's axes. */
  glm::dvec3 gridOf(const glm::dvec3& v) const { return toGrid * v; }
  /** @brief A vector in the grid's axes back in Earth-centred ones. */
  glm::dvec3 earthOf(const glm::dvec3& v) const { return glm::transpose(toGrid) * v; }
  /** @brief A geographic position's grid longitude and latitude (height kept). */
  Cartographic gridOf(const Cartographic& geographic) const;
  /** @brief A grid position's geographic longitude and latitude (height kept). */
  Cartographic earthOf(const Cartographic& grid) const;
  /** @brief The grid's pole, Earth-centred unit vector. */
  glm::dvec3 pole() const { return glm::transpose(toGrid)[2]; }
  /** @brief The grid's pole's geographic longitude and latitude (CF's grid_north_pole_*),
   * radians. */
  double poleLongitude() const;
  double poleLatitude() const;
  /** @brief The North Pole's grid longitude (CF's north_pole_grid_longitude), radians; 0 where
   * it is within rounding of 0. */
  double northPoleGridLongitude() const;
  /** @brief "grid pole at 162° W, 39.25° N" (or "no rotation"), for `info` and messages. */
  std::string describe() const;

  bool operator==(const GridRotation&) const = default;
};

/**
 * @brief The geographic longitude/latitude box holding @p gridExtent (counted about
 * @p rotation's pole): @p gridExtent itself where the grid is not rotated. From 256 points an
 * edge of the outline (a rotated box's extremes lie on its outline unless it holds a pole,
 * which then bounds it), the shortest arc of longitudes holding them, widened by a thousandth
 * of the box each way for the chords between the points. What a camera frames and `info`
 * reports as where the data lies.
 */
GeoExtent geographicBounds(const GeoExtent& gridExtent, const GridRotation& rotation);

}  // namespace atmo::geo
