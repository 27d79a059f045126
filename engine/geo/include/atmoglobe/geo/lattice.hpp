#pragma once
/** @file
 * A grid whose columns lie on a conic projection's plane (WRF's MAP_PROJ 1 Lambert conformal and
 * 2 polar stereographic, CF's lambert_conformal_conic and polar_stereographic): nodes at
 * x0 + i·dx, y0 + j·dy on the plane, which are neither meridians nor parallels on the globe.
 * Such a grid is kept as the model wrote it and every point is taken to the lattice through
 * the projection (docs/RENDERING.md, "Grids on a projection's lattice"): its normalised
 * coordinates (u, v) = ((x − x0)/(x1 − x0), (y − y0)/(y1 − y0)) play the part the longitude and
 * latitude offsets play for a lon/lat grid, and the grid's index space is the same.
 *
 * The cylinders (Mercator, lat-lon) and a rotated lat-lon grid are lon/lat grids already
 * (MapProjection::separable, GridRotation) and are not lattices here.
 */
#include <glm/vec2.hpp>
#include <glm/vec3.hpp>
#include <string>
#include <utility>

#include "atmoglobe/geo/earth.hpp"
#include "atmoglobe/geo/extent.hpp"
#include "atmoglobe/geo/map_projection.hpp"

namespace atmo::geo {

struct Lattice {
  /** @brief A cone: Lambert conformal or polar stereographic (isCone()). */
  MapProjection projection;
  /** @brief The plane's coordinates of the first and last nodes, metres (x1 > x0, y1 > y0). */
  double x0 = 0.0, y0 = 0.0, x1 = 1.0, y1 = 1.0;

  /** @brief True for the projections a lattice is kept for (the cones). */
  static bool isCone(const MapProjection& p) {
    return p.kind() == MapProjection::Kind::LambertConformal ||
           p.kind() == MapProjection::Kind::PolarStereographic;
  }
  /** @brief Normalised (u, v) of a geographic longitude/latitude (radians). */
  glm::dvec2 coordinatesOf(double lon, double lat) const;
  /** @brief The geographic longitude/latitude (radians) at normalised (u, v). */
  MapProjection::LonLat lonLatAt(double u, double v) const;
  /** @brief The geographic point at normalised (u, v) and height @p h (not exaggerated). */
  Cartographic at(double u, double v, double h) const;
  /**
   * @brief Plane metres per metre on a sphere of radius @p rho at latitude @p lat: the map
   * scale factor (which is on the projection's sphere) times its radius over @p rho. A
   * conformal map: the same along x and y.
   */
  double planePerMetre(double lat, double rho) const;
  /** @brief The least and the most of planePerMetre over the lattice (on a sphere of radius
   * @p rho): what bounds a cell's size on the ground, at its smallest and largest. */
  std::pair<double, double> planePerMetreRange(double rho) const;
  /**
   * @brief The ground directions of the lattice's +x and +y at longitude @p lon, as
   * (east, north) components: x along (cos a, −h·sin a), y along (h·sin a, cos a), with
   * a = n·(lon − standLon) the meridians' convergence and h the hemisphere's sign.
   */
  glm::dvec2 xDirection(double lon) const;
  glm::dvec2 yDirection(double lon) const;
  /** @brief The geographic box of the lattice's outline (geo::outlineBounds: 256 points an
   * edge, widened by a thousandth of the lattice's span; the pole where the lattice holds it). */
  GeoExtent geographicBounds() const;
  /** @brief "Lambert conformal (true latitudes …) lattice, 10x8 nodes 30 km apart". */
  std::string describe(std::size_t nx, std::size_t ny) const;

  bool operator==(const Lattice&) const = default;
};

}  // namespace atmo::geo
