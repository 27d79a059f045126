#include "atmoglobe/globe/labels.hpp"

#include <algorithm>

namespace atmo::globe {

std::vector<PlacedLabel> placeLabels(std::vector<LabelCandidate> candidates, double paddingPx,
                                     int widthPx, int heightPx) {
  std::stable_sort(candidates.begin(), candidates.end(),
                   [](const auto& a, const auto& b) { return a.priority > b.priority; });
  struct Box {
    glm::dvec2 lo, hi;
  };
  std::vector<Box> taken;
  std::vector<PlacedLabel> placed;
  const double gap = 4.0;  // pixels between the anchor and the box
  for (const auto& c : candidates) {
    // Right-above, right-below, left-above, left-below of the anchor.
    const glm::dvec2 corners[4] = {
        {c.anchorPx.x + gap, c.anchorPx.y - gap - c.sizePx.y},
        {c.anchorPx.x + gap, c.anchorPx.y + gap},
        {c.anchorPx.x - gap - c.sizePx.x, c.anchorPx.y - gap - c.sizePx.y},
        {c.anchorPx.x - gap - c.sizePx.x, c.anchorPx.y + gap},
    };
    const double pad = c.sparse ? std::max(paddingPx, 0.5 * c.sizePx.y) : paddingPx;
    for (int k = 0; k < (c.sparse ? 1 : 4); ++k) {
      const glm::dvec2& corner = corners[k];
      const Box b{corner, corner + c.sizePx};
      if (b.lo.x < 0.0 || b.lo.y < 0.0 || b.hi.x > widthPx || b.hi.y > heightPx) continue;
      const bool overlaps = std::any_of(taken.begin(), taken.end(), [&](const Box& t) {
        return b.lo.x < t.hi.x + pad && t.lo.x < b.hi.x + pad && b.lo.y < t.hi.y + pad &&
               t.lo.y < b.hi.y + pad;
      });
      if (overlaps) continue;
      taken.push_back(b);
      placed.push_back({c.id, corner});
      break;
    }
  }
  return placed;
}

}  // namespace atmo::globe
