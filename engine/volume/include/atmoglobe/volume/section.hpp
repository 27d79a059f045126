#pragma once
/** @file
 * A vertical section of the volume along a path of great-circle segments: drawn as a curtain
 * from the bottom to the top of the data at R + h·k (volume::RayCaster::renderCurtain), sampled
 * along the path for export (`atmoglobe section`) and by the CPU reference. Plain data and
 * geometry, no GL. docs/RENDERING.md, "Curtains".
 *
 * A great-circle segment and the radial lines through it lie in one plane through the Earth's
 * centre, so each segment's curtain is a flat piece of that plane: a mesh whose vertices lie
 * in the plane draws it exactly (only the mesh's outline is approximate, and the fragments
 * outside the data are discarded), and the reference meets it with an exact ray-plane test.
 */
#include <cstddef>
#include <string>
#include <vector>

#include <glm/vec3.hpp>

#include "atmoglobe/core/result.hpp"
#include "atmoglobe/volume/bounding_mesh.hpp"
#include "atmoglobe/volume/transfer_function.hpp"

namespace atmo::volume {

/** @brief A point of a section's path on the ground. */
struct SectionPoint {
  double longitudeRadians = 0.0;
  double latitudeRadians = 0.0;
  bool operator==(const SectionPoint&) const = default;
};

/** @brief Points a path may have (2 .. this). */
inline constexpr std::size_t kMaxSectionPoints = 64;
/** @brief Samples along a path at most (a path that needs more is refused). */
inline constexpr std::size_t kMaxSectionSamples = 200000;

struct Section {
  std::vector<SectionPoint> points;  ///< ≥ 2; a great-circle segment joins each to the next
  TransferFunction transfer;         ///< its colours and value range (opacity unused)
  double opacity = 1.0;              ///< below 1: translucent (kSliceOpacityLimits)
  bool operator==(const Section&) const = default;
};

/**
 * @brief Path points from "LON,LAT;LON,LAT;..." (degrees): 2 .. kMaxSectionPoints, latitudes
 * within ±90, longitudes within ±360, no two neighbours the same point or antipodal (the great
 * circle between them is then not one). Errors name @p option and the bad part.
 */
Result<std::vector<SectionPoint>> parseSectionPoints(const std::string& option,
                                                     const std::string& text);
/** @brief The points as parseSectionPoints reads them back: degrees to 17 significant digits
 * (exact), or to @p decimals places (4: about 10 m, for people to read). */
std::string formatSectionPoints(const std::vector<SectionPoint>& points, int decimals = -1);

/** @brief Unit vector from the Earth's centre through a point (scene axes). */
glm::dvec3 unitVector(const SectionPoint& p);
/** @brief Angle between two points seen from the Earth's centre, radians (atan2 form: exact
 * for near and for far points alike). */
double centralAngle(const SectionPoint& a, const SectionPoint& b);
/** @brief Length of the path along the sphere of radius R (sea level), metres. */
double pathLengthMeters(const std::vector<SectionPoint>& points);

/** @brief A point along a path. */
struct PathSample {
  double longitudeRadians = 0.0;  ///< within −π .. π
  double latitudeRadians = 0.0;
  double distanceMeters = 0.0;    ///< along the path at sea level from its first point
};

/** @brief The point at @p distanceMeters along the path (clamped to its ends). */
PathSample pointAlong(const std::vector<SectionPoint>& points, double distanceMeters);

/**
 * @brief Points along the path no farther apart than the grid's cells: at each point the step
 * is 1 / (|e|/dx + |n|/dy) for the path's east and north components e, n and the cell's width
 * dx and height dy there (non-uniform axes included), so at least one sample falls in every
 * cell the path crosses. Every path point is a sample. Refused beyond kMaxSectionSamples.
 */
Result<std::vector<PathSample>> samplePath(const std::vector<SectionPoint>& points,
                                           const VolumePlacement& placement);

/** @brief Whether any sample lies on @p placement's extent. */
bool pathTouchesExtent(const std::vector<PathSample>& samples, const VolumePlacement& placement);

/** @brief The GPU's curtain: triangles in the segments' planes, relative to an origin. */
struct CurtainMesh {
  glm::dvec3 originMeters{0.0};      ///< scene space: the first point at radius R
  std::vector<glm::vec3> positions;  ///< triangle list, relative to the origin, metres
  double exaggeration = 1.0;
};

/** @brief Largest angle one mesh column spans (its outline's chord stays within ~60 m of the
 * arc at R; the outline only bounds what is drawn, the fragments find the data exactly). */
inline constexpr double kCurtainColumnRadians = 0.5 * 3.14159265358979323846 / 180.0;

/**
 * @brief The curtain from the bottom to the top of @p placement's data at R + h·@p exaggeration:
 * per segment, columns of at most kCurtainColumnRadians whose bottom edge lies on the bottom
 * shell's chord and whose top edge is pushed out so its chord stays above the top shell, with
 * radial sides. Every vertex lies in its segment's plane.
 */
CurtainMesh buildCurtainMesh(const std::vector<SectionPoint>& points,
                             const VolumePlacement& placement, double exaggeration);

}  // namespace atmo::volume
