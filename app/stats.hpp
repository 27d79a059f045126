#pragma once
// The --stats JSON report: GL renderer strings, image size, GPU ms per pass, total ms.
#include <string>
#include <vector>

#include "atmoglobe/core/result.hpp"
#include "atmoglobe/gl/context.hpp"
#include "atmoglobe/gl/timer.hpp"

namespace atmo::app {

struct FrameStats {
  gl::GlInfo gl;
  int widthPx = 0;
  int heightPx = 0;
  std::vector<gl::PassTime> passes;
  double totalMs = 0.0;  // wall-clock time of the frame on the CPU, GPU work included
  int frames = 1;
};

/** Writes @p stats as JSON to @p path atomically. */
Status writeStats(const std::string& path, const FrameStats& stats);

}  // namespace atmo::app
