#pragma once
/** @file
 * The Earth model every layer shares: one sphere, so terrain, imagery, vectors and volume align
 * exactly. Earth-centred Cartesian axes: +x at (lon 0, lat 0), +y at (lon 90°E, lat 0), +z north.
 * Vertical exaggeration k draws a point of height h at radius R + h·k (the paper's Eq. 3; docs/RENDERING.md, "The mapping").
 */
#include <glm/vec3.hpp>
#include <numbers>

namespace atmo::geo {

/** @brief Mean Earth radius (IUGG R1), metres. */
inline constexpr double kEarthRadiusMeters = 6371008.8;
inline constexpr double kPi = std::numbers::pi;
inline constexpr double kTwoPi = 2.0 * std::numbers::pi;
/** @brief The largest vertical exaggeration k any front end accepts (k > 0 and at most this). */
inline constexpr double kMaxExaggeration = 1000.0;
/** @brief Whether @p k is a vertical exaggeration any front end accepts: 0 < k ≤ kMaxExaggeration. */
inline constexpr bool isValidExaggeration(double k) { return k > 0.0 && k <= kMaxExaggeration; }

/** @brief Degrees → radians. */
constexpr double radians(double degrees) { return degrees * (kPi / 180.0); }
/** @brief Radians → degrees. */
constexpr double degrees(double radians) { return radians * (180.0 / kPi); }

/** @brief A geographic position: angles in radians, height above the sphere in metres. */
struct Cartographic {
  double longitudeRadians = 0.0;
  double latitudeRadians = 0.0;
  double heightMeters = 0.0;

  /** @brief Builds from degrees (the CLI/UI edge); height in metres. */
  static Cartographic fromDegrees(double lonDeg, double latDeg, double heightMeters = 0.0) {
    return {radians(lonDeg), radians(latDeg), heightMeters};
  }
};

/** @brief Wraps an angle into [-π, π). */
double wrapLongitude(double longitudeRadians);

/** @brief Unit vector from the Earth's centre through (lon, lat). */
glm::dvec3 surfaceNormal(double longitudeRadians, double latitudeRadians);

/**
 * @brief Scene position of a geographic point, metres, at radius R + h·k.
 * @param exaggeration vertical exaggeration k (> 0); 1 draws true heights.
 */
glm::dvec3 toCartesian(const Cartographic& position, double exaggeration = 1.0);

/**
 * @brief Inverse of toCartesian, numerically stable everywhere (the paper's Eq. 2 as atan2 forms).
 *
 * Longitude is atan2(y, x); latitude is atan2(z, hypot(x, y)), which keeps full precision at the
 * poles where asin(z/r) does not. At the poles longitude is 0; at the centre the result is the
 * point at lon 0, lat 0 with height −R/k.
 */
Cartographic toCartographic(const glm::dvec3& positionMeters, double exaggeration = 1.0);

/** @brief East, north and up unit vectors of the local tangent frame at (lon, lat). */
struct LocalFrame {
  glm::dvec3 east;
  glm::dvec3 north;
  glm::dvec3 up;
};
LocalFrame localFrame(double longitudeRadians, double latitudeRadians);

}  // namespace atmo::geo
