#pragma once
// Private to engine/data: a CF grid mapping whose axes lie on a projection's plane (CF 1.11
// appendix F: lambert_conformal_conic, polar_stereographic, mercator) read as a
// geo::MapProjection on a sphere, and where the file's projection_x/y_coordinate values lie on
// that projection's plane. The reader serves such a grid as the model wrote it: the cones as a
// lattice (geo/lattice.hpp), Mercator as a lon/lat grid (its rows are parallels).
#include <string>

#include "atmoglobe/core/result.hpp"
#include "atmoglobe/geo/map_projection.hpp"

namespace atmo::data {

struct CfPlane {
  geo::MapProjection projection;
  /** Where the file's x = y = 0 lies on MapProjection's plane (metres): the projection's
   * natural origin (latitude_of_projection_origin at the central meridian) less the false
   * easting and northing. A file's (x, y) is MapProjection's (x + originX, y + originY). */
  double originX = 0.0, originY = 0.0;
  std::string mapping;  ///< the grid mapping variable's name
  std::string kind;     ///< its grid_mapping_name (lower case)
  /** True when the mapping gives no earth shape and kAssumedEarthRadius was taken. */
  bool radiusAssumed = false;
};

/** The sphere taken where a grid mapping gives no earth shape: GRIB 2's shape 6 (6 371 229 m),
 * the NWP centres' sphere that most CF files of their output are on. */
inline constexpr double kAssumedEarthRadius = 6371229.0;

/** True for the grid_mapping_names readCfPlane reads. */
bool isCfPlane(const std::string& kind);

/**
 * The projection grid mapping variable @p var of @p group (named @p name, of kind @p kind)
 * of file @p source. Errors, one line naming the mapping and the attribute: a required
 * attribute missing or not one finite number, parameters that contradict each other (a polar
 * stereographic origin off the pole, a standard parallel in the other hemisphere, a scale
 * factor no parallel has), or an ellipsoidal earth (the formulas here are spherical).
 */
Result<CfPlane> readCfPlane(const std::string& source, int group, int var,
                            const std::string& name, const std::string& kind);

}  // namespace atmo::data
