#pragma once
/** @file
 * Lines in the scene: streamlines or trajectories as lit tubes, a glTF-like model
 * (globe::Model) that the GPU's model pass draws into the G-buffer and the CPU reference
 * intersects exactly (so the volume, translucent surfaces and the tubes meet by depth as every
 * other opaque surface does), coloured by a variable through a colour map texture, their
 * centres at R + h·k like everything else exaggerated (rebuilt when k changes; the tube's radius
 * is not exaggerated).
 */
#include <memory>
#include <string>
#include <vector>

#include "atmoglobe/core/parse.hpp"
#include "atmoglobe/core/result.hpp"
#include "atmoglobe/data/dataset.hpp"
#include "atmoglobe/flow/data_wind.hpp"
#include "atmoglobe/flow/trace.hpp"
#include "atmoglobe/geo/earth.hpp"
#include "atmoglobe/globe/model.hpp"

namespace atmo::flow {

/** @brief How tubes look. */
struct TubeStyle {
  double radiusMeters = 3000.0;
  int sides = 8;  ///< around a tube (lit smoothly between them)
  std::string colormap = "viridis";  ///< a transfer function's colour map (volume presets)
  double minValue = 0.0, maxValue = 1.0;  ///< the colour map's range
};
/** @brief `--tube-km`'s range. */
inline constexpr Limits<double> kTubeKmLimits{0.001, 1000.0};

/**
 * @brief @p lines as tubes at exaggeration @p k, each point coloured by its @p values (one per
 * point of every line in order; NaN: grey) over the style's range. Lines with fewer than two
 * distinct points are left out. The model's origin stands at sea level under the first point
 * (its placement in the result), its vertices in that frame's metres. Errors where no line is
 * long enough to draw, or the colour map is unknown.
 */
Result<globe::PlacedModel> tubeModel(const std::vector<TraceLine>& lines,
                                     const std::vector<double>& values, const TubeStyle& style,
                                     double k);

/** @brief Lines in the scene, as a picture or the window asks for them. */
struct SceneLinesRequest {
  std::vector<geo::Cartographic> seeds;
  bool pathlines = false;  ///< trajectories from the frame's time (else streamlines at it)
  TraceSettings trace;
  std::string wind;    ///< "U,V[,W]"; empty: findWind's own
  /** @brief The variable the tubes are coloured by; empty: the wind's speed. */
  std::string colourBy;
  double tubeKm = 0.0;  ///< 0: the data's extent's diagonal / 400
};

/** @brief The lines traced and what they are coloured by. */
struct SceneLines {
  SampledLines sampled;
  std::vector<double> colourValues;  ///< per point
  std::string colourName, colourUnits;
  TubeStyle style;
  /** @brief The upward wind found but left out (WindVariables::leftOut), for the log. */
  std::string windLeftOut;
};

/** @brief Traces @p request's lines through @p dataset's wind from its (fractional) @p step and
 * samples their colour; errors name the option (--streamlines, --wind, --line-colour) and
 * what was expected (a seed outside the data among them). */
Result<SceneLines> traceSceneLines(std::shared_ptr<const data::Dataset> dataset,
                                   const SceneLinesRequest& request, double step);

}  // namespace atmo::flow
