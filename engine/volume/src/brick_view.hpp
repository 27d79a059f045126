#pragma once
// How a view sees a grid's level-0 bricks (engine/volume/src/bricks.cpp), shared by the pixel
// rule (volume::choosePages) and the refinement by detail (engine/volume/src/page_refinement.cpp).
#include <cstdint>
#include <vector>

#include "atmoglobe/volume/bricks.hpp"

namespace atmo::volume::detail {

// Where a level-0 brick lies and how its cells look from the camera.
struct BrickView {
  bool inView = false;
  double meters = 0.0;    // nearest point's distance
  double cellMeters = 0;  // the file's largest horizontal cell there, metres
};

// Per level-0 brick (x fastest).
std::vector<BrickView> viewBricks(const PageLayout& layout, const data::Dataset& fine,
                                  const ViewNeed& view);
// The angle a pixel spans at the centre of the view.
double pixelRadians(const ViewNeed& view);
// Level @p level's cells at @p v, in pixels.
double cellPixels(const PageLayout& layout, const BrickView& v, int level, double pixelRadians);
// Every brick that sampling reads under @p levelOf (per level-0 brick), the whole coarsest
// level included; sorted, step 0.
std::vector<BrickKey> bricksOf(const PageLayout& layout, const std::vector<std::uint8_t>& levelOf);

}  // namespace atmo::volume::detail
