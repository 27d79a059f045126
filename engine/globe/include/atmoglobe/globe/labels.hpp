#pragma once
/** @file
 * Screen-space labels without pile-ups: candidates in priority order, each placed beside its
 * anchor unless its box would overlap one already placed (then the next side is tried, and the
 * label is dropped when every side is taken).
 */
#include <cstddef>
#include <vector>

#include <glm/vec2.hpp>

namespace atmo::globe {

/** @brief A label to place: anchor in pixels (origin top-left), its text box size. */
struct LabelCandidate {
  glm::dvec2 anchorPx;
  glm::dvec2 sizePx;
  int priority = 0;  ///< higher is placed first
  std::size_t id = 0;
  /** @brief A background label (the graticule's): only right-above its anchor, so labels along
   * a line stay on one side of it, and half its height clear of every label placed, so those
   * along lines that converge on screen (parallels near the limb) thin out instead of
   * crowding. */
  bool sparse = false;
};

/** @brief A placed label: the top-left corner of its box. */
struct PlacedLabel {
  std::size_t id = 0;
  glm::dvec2 cornerPx;
};

/**
 * @brief Places labels greedily by priority (ties keep their order), boxes at least
 * @p paddingPx apart and inside the @p widthPx × @p heightPx viewport.
 */
std::vector<PlacedLabel> placeLabels(std::vector<LabelCandidate> candidates, double paddingPx,
                                     int widthPx, int heightPx);

}  // namespace atmo::globe
