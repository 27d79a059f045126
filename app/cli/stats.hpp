#pragma once
// The --stats JSON report: GL renderer strings, image size, GPU ms per pass, total ms.
#include <cstdint>
#include <string>
#include <vector>

#include <optional>
#include "atmoglobe/core/process_memory.hpp"
#include "atmoglobe/core/result.hpp"
#include "atmoglobe/gl/context.hpp"
#include "atmoglobe/gl/timer.hpp"
#include "atmoglobe/reference/reference_renderer.hpp"
#include "atmoglobe/volume/level_choice.hpp"
#include "atmoglobe/volume/memory_plan.hpp"

namespace atmo::app {

struct FrameStats {
  gl::GlInfo gl;
  int widthPx = 0;
  int heightPx = 0;
  std::vector<gl::PassTime> passes;
  double totalMs = 0.0;  // wall-clock time of the frame on the CPU, GPU work included
  int frames = 1;
  bool volume = false;
  std::string variable, timeLabel, format, method;
  double quantizationError = 0.0;
  std::size_t coveredPixels = 0;
  double samplesPerPixel = 0.0;
  std::optional<reference::ImageError> comparison;
  /** The viewer's playback: steps shown, and frames that had to wait for a step. */
  struct Playback {
    double firstTime = 0.0, lastTime = 0.0;
    std::size_t waitedFrames = 0, hits = 0, misses = 0;
    std::size_t waitedAfterFirstSecond = 0;  ///< frames that waited after 1 s of playing
    double playingSeconds = 0.0, stepsPlayed = 0.0;  ///< steps/s = stepsPlayed / playingSeconds
    std::size_t reads = 0;  ///< steps the stream read (and prepared)
    double readSeconds = 0.0, readCpuSeconds = 0.0;  ///< summed over those reads
  };
  std::optional<Playback> playback;
  /** The viewer's memory along the run (every 25th frame): what a soak plots. */
  struct MemorySample {
    int frame = 0;
    double seconds = 0.0, dataTime = 0.0;
    std::uint64_t residentBytes = 0, gpuBytes = 0;
    std::uint64_t stepsBytes = 0;  ///< prepared steps the stream holds
  };
  std::vector<MemorySample> memory;
  /** The viewer's frames one by one: how each was drawn and what it cost. */
  enum class FrameKind { Moving, Converged, Reused };
  struct FrameTime {
    FrameKind kind = FrameKind::Converged;
    double wallMs = 0.0;     ///< the whole loop iteration: events to the swap's return
    double prepareMs = 0.0;  ///< CPU before any GL: events, camera, data time, panel
    double drawMs = 0.0;     ///< the engine's frame and the panel submitted (CPU)
    double swapMs = 0.0;     ///< the swap (on llvmpipe: waiting for the frame to finish)
    int reduction = 1;       ///< the volume's reduction in this frame
    /** GPU ms per pass of the newest frame the timers had finished when this one was drawn
     * (the same frame on llvmpipe, which finishes each before the swap returns). */
    std::vector<gl::PassTime> passes;
  };
  std::vector<FrameTime> frameTimes;
  /** The first second's frames are left out of the percentiles (shaders compile, the first
   * steps load); they are counted in frameTimes. */
  double warmupSeconds = 1.0;
  std::uint64_t peakResidentBytes = 0;
  /** The viewer: seconds from the process's start (the command line read, the data opened) to
   * its first frame on the screen; 0 where not known. */
  double firstFrameSeconds = 0.0;
  /** The viewer: the same to its first final frame (every brick and detail it wanted there, no
   * step awaited); 0 where none was final. */
  double firstFinalSeconds = 0.0;
  /** The viewer's memory budget and how it was shared out (none: no volume, or it failed). */
  std::uint64_t memoryBudgetBytes = 0;
  std::optional<volume::MemoryPlan> memoryPlan;
  /** The volume's level of detail (volume/level_choice.hpp), when one is loaded. */
  std::optional<volume::LevelChoice> level;
  /** The viewer: the detail its last frame showed (a still view's finer level), if any. */
  std::optional<volume::LevelChoice> detail;
};

/** The @p q quantile (0..1) of @p values, linear between order statistics; NaN when empty. */
double quantile(std::vector<double> values, double q);

/** Writes @p stats as JSON to @p path atomically. */
Status writeStats(const std::string& path, const FrameStats& stats);

}  // namespace atmo::app
