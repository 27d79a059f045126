#pragma once
/** @file
 * The map projections regional models put their grids on (WRF's MAP_PROJ 1 Lambert conformal,
 * 2 polar stereographic, 3 Mercator, 6 lat-lon, plain or about a rotated pole), on a sphere:
 * forward (lon/lat → metres on the map plane) and the closed-form inverse. A grid is a lattice on this plane,
 * x0 + i·dx, y0 + j·dy, so a grid node's longitude and latitude follow from its indices.
 *
 * Map-plane origin: the cone's apex (Lambert, polar stereographic: the pole of the projection's
 * hemisphere), or the equator at the standard longitude (Mercator, lat-lon), or the grid's own
 * equator and prime meridian (rotated lat-lon: x = R·λ', y = R·φ' in the grid's coordinates).
 * x grows east and y north at the standard longitude. Angles are radians throughout.
 */
#include <glm/mat3x3.hpp>
#include <glm/vec3.hpp>
#include <string>
#include <vector>

#include "atmoglobe/core/result.hpp"
#include "atmoglobe/geo/grid_rotation.hpp"

namespace atmo::geo {

/** @brief WRF's sphere (module_model_constants: EARTH_RADIUS_M), metres. */
inline constexpr double kWrfEarthRadiusMeters = 6370000.0;

class MapProjection {
 public:
  enum class Kind { LambertConformal, PolarStereographic, Mercator, LatLon, RotatedLatLon };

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
  /**
   * @brief Lat-lon about a rotated pole: the grid's coordinates (λ', φ') are longitude and
   * latitude about @p gridPole (a unit vector in Earth-centred axes: z to the North Pole, x to
   * longitude 0), with λ' counted so that the geographic North Pole lies at λ' =
   * @p northPoleGridLon (WRF's POLE_LON). The map plane is x = R·λ', y = R·φ', centred on
   * @p centre (the domain's middle, geographic): forward() takes λ' within π of the centre's
   * and inverse() gives longitudes within π of its longitude, so that neither side of the
   * domain wraps. Errors: a pole that is not a unit vector, or at the geographic poles (that
   * is the plain lat-lon grid).
   */
  static Result<MapProjection> rotatedLatLon(const glm::dvec3& gridPole, double northPoleGridLon,
                                             LonLat centre, double radius = kWrfEarthRadiusMeters);

  Kind kind() const { return kind_; }
  /** @brief "Lambert conformal", "polar stereographic", "Mercator", "lat-lon" or "rotated
   * lat-lon". */
  const char* name() const;
  /** @brief The parameters in words, degrees, e.g. "true latitudes 30° and 60°, standard
   * longitude −98°". */
  std::string describe() const;
  double radius() const { return radius_; }
  double standardLongitude() const { return standLon_; }
  /** @brief The cone constant n (1 for polar stereographic; unused by the cylinders). */
  double cone() const { return cone_; }
  /** @brief The cones' plane radius of a colatitude χ from the hemisphere's pole is
   * coneScale()·tan(χ/2)^cone() (Lambert's K, polar stereographic's R·(1 + h·sin tl1)). */
  double coneScale() const { return kind_ == Kind::LambertConformal ? lambertK_ : scale_; }
  /** @brief +1 for a cone about the North Pole, −1 about the South Pole. */
  double hemisphere() const { return hemi_; }
  bool operator==(const MapProjection&) const = default;
  /** @brief Rotated lat-lon: the grid's pole, Earth-centred unit vector (else +z). */
  glm::dvec3 gridPole() const { return rotation_.pole(); }
  /** @brief Rotated lat-lon: Earth-centred axes → the grid's (the identity otherwise). */
  const GridRotation& rotation() const { return rotation_; }
  /** @brief The map-plane coordinates' own longitude and latitude (λ', φ'), radians: the
   * geographic ones, except for a rotated lat-lon grid. */
  LonLat toGrid(LonLat geographic) const;
  LonLat fromGrid(LonLat grid) const;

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
  // A projection of @p kind with the fields every kind has.
  static MapProjection made(Kind kind, double truelat1, double standLon, double radius);
  Kind kind_ = Kind::LatLon;
  double truelat1_ = 0.0, truelat2_ = 0.0, standLon_ = 0.0, radius_ = kWrfEarthRadiusMeters;
  double hemi_ = 1.0;  // +1 northern, −1 southern (Lambert, polar stereographic)
  double cone_ = 1.0;
  double scale_ = 1.0;  // R·cos(truelat1) for Mercator; R·(1 + hemi·sin tl1) polar
  // Lambert: rm = lambertK_ · tan(chi/2)^cone with chi the colatitude from the hemisphere's pole.
  double lambertK_ = 0.0;
  // Rotated lat-lon: Earth-centred axes → the grid's axes (rows: its x, y and pole), and the
  // grid longitude the map plane is centred on.
  GridRotation rotation_;
  double centreGridLon_ = 0.0;
};

/**
 * @brief The pole of a rotated lat-lon lattice from its nodes' geographic positions (@p lonDeg,
 * @p latDeg, degrees, @p nx × @p ny, row-major from the south-west corner): the pole every
 * column's great circle passes through (a column is one of the grid's meridians), oriented so
 * that the grid's latitude grows with the row. The columns meet there at the domain's width
 * apart, so the pole is sharp across them and blurred along them (by the nodes' error over
 * the domain's width and height in radians: float degrees on a 1.6° × 1.2° domain, 4e-5 rad;
 * tests/geo/test_map_projection.cpp). Errors: fewer than two rows or columns, or columns on
 * one great circle.
 */
Result<glm::dvec3> fitGridPole(const std::vector<float>& lonDeg, const std::vector<float>& latDeg,
                               std::size_t nx, std::size_t ny);
/**
 * @brief As fitGridPole, with the pole's latitude given (@p poleLat, radians: WRF's POLE_LAT,
 * the angle between the two poles): the point of that parallel nearest, in least squares, to
 * every column's great circle, found from the free fit by Newton's method. Sharp wherever the
 * columns cross that parallel at an angle (the free fit's blur is along them).
 */
Result<glm::dvec3> fitGridPole(const std::vector<float>& lonDeg, const std::vector<float>& latDeg,
                               std::size_t nx, std::size_t ny, double poleLat);

/** @brief Angle wrapped into [−π, π). */
double wrapAngle(double radians);

}  // namespace atmo::geo
