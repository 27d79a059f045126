#pragma once
/** @file
 * A longitude/latitude rectangle that may cross the antimeridian (west > east) or span 360°, and
 * the normalised coordinates (u, v, s) of the paper's Eq. 3 over it.
 */
#include <functional>
#include <glm/vec2.hpp>
#include <glm/vec3.hpp>
#include <string>
#include <utility>
#include <vector>

#include "atmoglobe/core/result.hpp"
#include "atmoglobe/geo/earth.hpp"

namespace atmo::geo {

/**
 * @brief West/south/east/north rectangle, radians.
 *
 * Stored as the west edge in [-π, π) and a width in (0, 2π], so "west > east" (crossing the
 * antimeridian) and "global" need no special cases. Latitudes satisfy −π/2 ≤ south < north ≤ π/2.
 */
class GeoExtent {
 public:
  /**
   * @brief Validated construction from degrees. West and east may be given in −180…180 or 0…360
   * (or past 360); west > east after wrapping means the extent crosses the antimeridian; a span of
   * exactly 360° (e.g. −180…180 or 0…360) is global.
   */
  static Result<GeoExtent> fromDegrees(double westDeg, double southDeg, double eastDeg,
                                       double northDeg);
  /** @brief The whole globe. */
  static GeoExtent global();

  double westRadians() const { return westRadians_; }
  /** @brief East edge wrapped into (-π, π]. */
  double eastRadians() const;
  double southRadians() const { return southRadians_; }
  double northRadians() const { return northRadians_; }
  double widthRadians() const { return widthRadians_; }
  double heightRadians() const { return northRadians_ - southRadians_; }

  /** @brief True when the extent crosses ±180° (and is not global). */
  bool crossesAntimeridian() const;
  /** @brief True when the extent spans all 360° of longitude. */
  bool isGlobal() const;
  /** @brief Centre longitude (wrapped into [-π, π)) and latitude. */
  double centerLongitudeRadians() const;
  double centerLatitudeRadians() const { return 0.5 * (southRadians_ + northRadians_); }

  /**
   * @brief Longitude offset east of the west edge, unwrapped so it is continuous across the
   * antimeridian and across the wrap of a global extent. Inside: [0, width]. Points outside map to
   * whichever side of the extent is nearer (negative west of it, > width east of it), so the
   * mapping is continuous at both edges.
   */
  double longitudeOffsetRadians(double longitudeRadians) const;

  /** @brief True when (lon, lat) lies in the extent (edges included). */
  bool contains(double longitudeRadians, double latitudeRadians) const;

  /** @brief "W,S,E,N" in degrees, for messages. */
  std::string toString() const;

  bool operator==(const GeoExtent&) const = default;

 private:
  GeoExtent(double west, double south, double width, double north)
      : westRadians_(west), southRadians_(south), northRadians_(north), widthRadians_(width) {}
  double westRadians_;
  double southRadians_;
  double northRadians_;
  double widthRadians_;
};

/**
 * @brief The shortest arc of a circle of @p period (2π for longitudes, a wrapping grid's
 * columns for indices) that holds every one of @p sorted (ascending, within one period, at
 * least one): all of the circle but the widest gap between neighbours. {start, end}: end ≥
 * start, past the last value by a period where the arc runs over the seam.
 */
std::pair<double, double> shortestArc(const std::vector<double>& sorted, double period);

/**
 * @brief The geographic box of a grid's outline: @p lonLatAt(u, v) (radians) at 256 points an
 * edge of the unit square of its normalised coordinates (a box's extremes lie on its outline
 * unless it holds a pole, which then bounds it), the shortest arc of their longitudes, widened
 * by @p margin radians each way for the chords between the points. Where @p northPole or
 * @p southPole (the grid holds it) the box runs to it round every longitude, as it does round
 * every longitude for @p allLongitudes (a grid global in its own axes). What a camera frames
 * and `info` reports for a rotated grid (geographicBounds) and a lattice's.
 */
GeoExtent outlineBounds(const std::function<glm::dvec2(double u, double v)>& lonLatAt,
                        double margin, bool northPole, bool southPole, bool allLongitudes = false);

/**
 * @brief The paper's Eq. 3: normalised texture coordinates of a scene point.
 *
 * u = lon offset / width, v = (lat − south)/(north − south), s = (h − bottom)/(top − bottom),
 * with h recovered from the radius as (|p| − R)/k so the texture never changes with k.
 */
struct VolumeMapping {
  GeoExtent extent;
  double bottomMeters = 0.0;
  double topMeters = 1.0;

  /** @brief (u, v, s) of a scene-space point, metres from the Earth's centre, drawn at
   * R + h·@p exaggeration. */
  glm::dvec3 normalizedCoordinates(const glm::dvec3& positionMeters, double exaggeration) const;
  /** @brief Scene-space point of normalised (u, v, s) at @p exaggeration: the inverse map. */
  glm::dvec3 positionMeters(const glm::dvec3& uvs, double exaggeration) const;
};

}  // namespace atmo::geo
