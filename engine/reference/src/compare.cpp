#include "atmoglobe/reference/compare.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

namespace atmo::reference {

Result<ImageError> compare(const io::Image& a, const io::Image& b, const io::Image* background) {
  const auto sameSize = [](const io::Image& x, const io::Image& y) {
    return x.width == y.width && x.height == y.height;
  };
  if (!sameSize(a, b))
    return makeError(fmt::format("images differ in size: {}x{} vs {}x{}", a.width, a.height,
                                 b.width, b.height));
  if (background && !sameSize(*background, b))
    return makeError(fmt::format("the background is {}x{}, the images {}x{}", background->width,
                                 background->height, b.width, b.height));
  double sum = 0.0, worst = 0.0, coveredSum = 0.0;
  std::vector<double> coveredWorst;  // per covered pixel, its largest channel error
  const std::size_t n = std::size_t(a.width) * std::size_t(a.height);
  for (std::size_t i = 0; i < n; ++i) {
    double pixelSum = 0.0, pixelWorst = 0.0;
    bool covered = false;
    for (std::size_t c = 0; c < 3; ++c) {
      const double e = double(a.rgba[4 * i + c]) - double(b.rgba[4 * i + c]);
      pixelSum += e * e;
      pixelWorst = std::max(pixelWorst, std::abs(e));
      covered = covered || (background && background->rgba[4 * i + c] != b.rgba[4 * i + c]);
    }
    sum += pixelSum;
    worst = std::max(worst, pixelWorst);
    if (covered) {
      coveredSum += pixelSum;
      coveredWorst.push_back(pixelWorst);
    }
  }
  ImageError r;
  r.rmse = std::sqrt(sum / double(3 * n));
  r.maxError = worst;
  r.psnr =
      r.rmse > 0.0 ? 20.0 * std::log10(255.0 / r.rmse) : std::numeric_limits<double>::infinity();
  r.coverageMeasured = background != nullptr;
  r.coveredPixels = coveredWorst.size();
  r.coveredFraction = double(r.coveredPixels) / double(n);
  if (!coveredWorst.empty()) {
    r.rmseCovered = std::sqrt(coveredSum / double(3 * coveredWorst.size()));
    // Nearest rank: the smallest error that at least 99 % of the covered pixels do not exceed.
    const std::size_t rank = std::size_t(std::ceil(0.99 * double(coveredWorst.size()))) - 1;
    std::nth_element(coveredWorst.begin(), coveredWorst.begin() + std::ptrdiff_t(rank),
                     coveredWorst.end());
    r.p99Covered = coveredWorst[rank];
    r.maxCovered = *std::max_element(coveredWorst.begin(), coveredWorst.end());
  }
  return r;
}

}  // namespace atmo::reference
