#pragma once
/** @file
 * The conformal map projections regional models put their grids on (WRF's MAP_PROJ 1 Lambert
 * conformal, 2 polar stereographic, 3 Mercator, 6 plain lat-lon), on a sphere: forward (lon/lat
 * → metres on the map plane) and the closed-form inverse. A grid is a lattice on this plane,
 * x0 + i·dx, y0 + j·dy, so a grid node's longitude and latitude follow from its indices.
 *
 * Map-plane origin: the cone's apex (Lambert, polar stereographic: the pole of the projection's
 * hemisphere), or the equator at the standard longitude (Mercator, lat-lon). x grows east and
 * y north at the standard longitude. Angles are radians throughout.
 */
#include <string>

#include "atmoglobe/core/result.hpp"

namespace atmo::geo {

/** @brief WRF's sphere (module_model_constants: EARTH_RADIUS_M), metres. */
inline constexpr double kWrfEarthRadiusMeters = 6370000.0;

class MapProjection {
 public:
  enum class Kind { LambertConformal, PolarStereographic, Mercator, LatLon };

  /** @brief Map-plane position, metres. */
  struct Point {
    double x = 0.0, y = 0.0;
  };
  /** @brief Longitude and latitude, radians. */
  struct LonLat {
    double lon = 0.0, lat = 0.0;
  };

  /**
   * @brief Lambert conformal tangent (one true latitude) or secant (two): the cone constant
   * from the true latitudes as WRF's map_utils computes it (the two-latitude form when they
   * differ by more than 0.1°, else sin|truelat1|). The hemisphere is truelat1's sign. Errors:
   * true latitudes of different signs, at the equator or a pole.
   */
  static Result<MapProjection> lambert(double truelat1, double truelat2, double standLon,
                                       double radius = kWrfEarthRadiusMeters);
  /** @brief Polar stereographic true at @p truelat1 (its sign picks the hemisphere). */
  static Result<MapProjection> polarStereographic(double truelat1, double standLon,
                                                  double radius = kWrfEarthRadiusMeters);
  /** @brief Mercator true at @p truelat1 (|truelat1| < 90°). */
  static Result<MapProjection> mercator(double truelat1, double standLon,
                                        double radius = kWrfEarthRadiusMeters);
  /** @brief Plain latitude-longitude (cylindrical equidistant): x = R·Δlon, y = R·lat. */
  static MapProjection latLon(double standLon, double radius = kWrfEarthRadiusMeters);

  Kind kind() const { return kind_; }
  /** @brief "Lambert conformal", "polar stereographic", "Mercator" or "lat-lon". */
  const char* name() const;
  /** @brief The parameters in words, degrees, e.g. "true latitudes 30° and 60°, standard
   * longitude −98°". */
  std::string describe() const;
  double radius() const { return radius_; }
  double standardLongitude() const { return standLon_; }
  /** @brief The cone constant n (1 for polar stereographic; unused by the cylinders). */
  double cone() const { return cone_; }

  /** @brief Map-plane position of (lon, lat); longitude taken the short way from standLon. */
  Point forward(LonLat p) const;
  /** @brief The inverse of forward; longitude in [standLon − π, standLon + π). */
  LonLat inverse(Point p) const;
  /** @brief The map scale factor at latitude @p lat (1 on the true latitudes). */
  double scaleFactor(double lat) const;
  /** @brief True for the cylinders (Mercator, lat-lon): x depends on lon only, y on lat only,
   * so a lattice on the plane is a lon/lat grid (uniform lon, non-uniform lat for Mercator). */
  bool separable() const { return kind_ == Kind::Mercator || kind_ == Kind::LatLon; }

 private:
  Kind kind_ = Kind::LatLon;
  double truelat1_ = 0.0, truelat2_ = 0.0, standLon_ = 0.0, radius_ = kWrfEarthRadiusMeters;
  double hemi_ = 1.0;  // +1 northern, −1 southern (Lambert, polar stereographic)
  double cone_ = 1.0;
  double scale_ = 1.0;  // R·cos(truelat1) for Mercator; R·(1 + hemi·sin tl1) polar
  // Lambert: rm = lambertK_ · tan(chi/2)^cone with chi the colatitude from the hemisphere's pole.
  double lambertK_ = 0.0;
};

/** @brief Angle wrapped into [−π, π). */
double wrapAngle(double radians);

}  // namespace atmo::geo
