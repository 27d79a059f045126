#pragma once
/** @file
 * The benchmark's protocol and its run: the paper's Fig. 13 views (13 distances from 17 832 km
 * to 2 000 km, k = 1 … 25, straight down on the data's centre) for every configuration, side by
 * side on one GL device, each time with its error against the CPU reference of the same view.
 */
#include <functional>
#include <vector>

#include "atmoglobe/bench/configuration.hpp"
#include "atmoglobe/bench/report.hpp"
#include "atmoglobe/gl/context.hpp"
#include "atmoglobe/scene/renderer.hpp"
#include "atmoglobe/volume/volume_source.hpp"

namespace atmo::bench {

/** @brief What to measure. */
struct Protocol {
  std::vector<Configuration> configurations;
  std::vector<double> distancesKm, exaggerations;
  int frames = 10;  ///< measured frames per configuration and view, after 2 warm-up frames
  int widthPx = 320, heightPx = 240;
  double verticalFovRadians = 0.0;
};

/** @brief The paper's protocol (quick: 2 distances × 2 exaggerations, 3 frames, 3 configurations). */
Protocol defaultProtocol(bool quick);

/** @brief Told after each view: its number (1-based), the views in all, its k and distance. */
using Progress = std::function<void(std::size_t view, std::size_t views, double k, double km)>;

/** @brief Runs @p protocol on @p volume with @p renderer (the comparison scene). */
Result<Results> run(gl::Device& device, scene::Renderer& renderer,
                    const volume::LoadedVolume& volume, const Protocol& protocol,
                    const Progress& progress);

}  // namespace atmo::bench
