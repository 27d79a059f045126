#pragma once
// Comparing two pictures of the same size, as the command-line tests compare what a command
// drew with and without something.
#include <cstdlib>

#include "atmoglobe/io/image.hpp"

namespace atmo::test {

/** Whether pixel (x, y) differs by more than @p levels (8-bit) in any channel. */
inline bool pixelDiffers(const io::Image& a, const io::Image& b, int x, int y, int levels) {
  for (int c = 0; c < 3; ++c)
    if (std::abs(int(a.at(x, y)[c]) - int(b.at(x, y)[c])) > levels) return true;
  return false;
}

/** The share of the picture's pixels that differ by more than @p levels in a channel. */
inline double differingShare(const io::Image& a, const io::Image& b, int levels) {
  std::size_t n = 0;
  for (int y = 0; y < a.height; ++y)
    for (int x = 0; x < a.width; ++x) n += pixelDiffers(a, b, x, y, levels) ? 1 : 0;
  return double(n) / double(a.width * a.height);
}

}  // namespace atmo::test
