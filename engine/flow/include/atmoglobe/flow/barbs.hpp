#pragma once
/** @file
 * Wind barbs and arrows (no GL): the WMO barb of a wind (a staff from the point towards where
 * the wind comes from, at its outer end a pennant a 50 kt, a barb a 10 kt, a half barb 5 kt,
 * the speed rounded to 5 kt; calm under 2.5 kt a circle; the feathers on the staff's right
 * looking out along it in the northern hemisphere, towards low pressure, on its left in the
 * southern), or an arrow along the wind as long as its speed; laid on the ground's east and
 * north at a height, as overlay lines; and the points a view draws them at, a geographic lattice
 * whose spacing follows the view so that they stay put as the camera moves, thinned to a
 * spacing on screen.
 */
#include <functional>
#include <glm/vec2.hpp>
#include <optional>
#include <vector>

#include "atmoglobe/core/parse.hpp"
#include "atmoglobe/geo/camera.hpp"
#include "atmoglobe/geo/earth.hpp"
#include "atmoglobe/geo/extent.hpp"
#include "atmoglobe/flow/wind.hpp"
#include "atmoglobe/globe/vectors.hpp"

namespace atmo::flow {

inline constexpr double kMetresPerSecondPerKnot = 1852.0 / 3600.0;

/** @brief What a barb of @p speedKnots carries: the speed rounded to the nearest 5 kt, then
 * pennants (50), barbs (10) and at most one half barb (5); calm below 2.5 kt. */
struct BarbShape {
  int pennants = 0, barbs = 0, halves = 0;
  bool calm = false;
  bool operator==(const BarbShape&) const = default;
};
BarbShape barbShape(double speedKnots);

/** @brief A glyph as strokes on the ground's plane: x east, y north, metres from its point. */
using Strokes = std::vector<std::vector<glm::dvec2>>;

/** @brief The barb of the wind (@p east, @p north) m/s, its staff @p lengthMeters long; the
 * strokes are the staff, then each pennant (a closed triangle), barb and half barb from the
 * outer end in, or for calm a circle of a fifth of the length. */
Strokes barbStrokes(double east, double north, double lengthMeters, bool southern);
/** @brief An arrow along the wind (@p east, @p north) m/s from its point, @p metresPerSpeed
 * metres long per m/s, its head a quarter of its length. */
Strokes arrowStrokes(double east, double north, double metresPerSpeed);

/** @brief @p strokes around @p point laid on the sphere at its height (each vertex on R + h),
 * as overlay lines. */
std::vector<globe::Polyline> onSphere(const Strokes& strokes, const geo::Cartographic& point);

/** @brief The wind there, (east, north) m/s, or none (outside the data, missing). */
using GroundWind = std::function<std::optional<glm::dvec2>(const geo::Cartographic&)>;

/** @brief @p field's wind at time @p timeSeconds on the ground's east and north (its upward part
 * dropped): what barbs and arrows show. The field must be prepared at that time. */
GroundWind groundWindOf(const WindField& field, double timeSeconds);

enum class GlyphStyle { Barbs, Arrows };

/** @brief How a view's glyphs are placed. */
struct GlyphLayout {
  double heightMeters = 0.0;  ///< the level they stand on (true metres above sea level)
  double spacingPx = 40.0;    ///< about this far apart on screen, and their length (0.8 of it)
  GlyphStyle style = GlyphStyle::Barbs;
  /** @brief Arrows: the speed an arrow of the spacing's length stands for, m/s. */
  double arrowFullSpeed = 50.0;
};
/** @brief `--barb-spacing`'s range, pixels. */
inline constexpr Limits<double> kBarbSpacingLimits{8.0, 400.0};

/** @brief The glyphs one view draws and how they were placed. */
struct ViewGlyphs {
  std::vector<globe::Polyline> lines;
  std::size_t glyphs = 0;
  double latticeDegrees = 0.0;  ///< the lattice's spacing the view chose
};

/**
 * @brief Glyphs over @p extent (the data's) as @p camera at exaggeration @p k sees the level
 * @p layout.heightMeters: on the nodes of a lattice of 2^n × 0.01° (the finest whose nodes are
 * at least the spacing apart on screen where the level is nearest the camera), those in front
 * of the camera and above the horizon, each kept only where no kept one lies within the
 * spacing on screen (so the far side of an oblique view is thinned too), sampled by @p wind.
 * At most @p maxGlyphs.
 */
ViewGlyphs glyphsForView(const geo::Camera& camera, double k, const geo::GeoExtent& extent,
                         const GlyphLayout& layout, const GroundWind& wind,
                         std::size_t maxGlyphs = 4000);

}  // namespace atmo::flow
