#pragma once
// Films through ffmpeg (Debian's ffmpeg): H.264 in MP4, yuv420p (what every player plays),
// written to a temporary file next to the target and renamed into place when complete, so a
// failed or killed encode leaves nothing. Frames are streamed to the encoder as they are
// rendered, never all held in memory.
#include <memory>
#include <string>
#include <sys/types.h>

#include "atmoglobe/core/parse.hpp"
#include "atmoglobe/core/result.hpp"
#include "atmoglobe/io/image.hpp"
#include "atmoglobe/io/interrupt.hpp"

namespace atmo::app {

/** @brief x264's constant rate factor: 0 lossless .. 51 worst; 18-23 look clean. */
inline constexpr Limits<int> kCrfLimits{0, 51};

class Mp4Encoder {
 public:
  /** @brief Starts ffmpeg reading @p width × @p height RGBA frames (both even) at @p fps. */
  static Result<Mp4Encoder> start(const std::string& outPath, int width, int height, double fps,
                                  int crf);
  Mp4Encoder(Mp4Encoder&& other) noexcept;
  Mp4Encoder& operator=(Mp4Encoder&&) = delete;
  Mp4Encoder(const Mp4Encoder&) = delete;
  ~Mp4Encoder();
  /** @brief One frame, of the size started with. */
  Status write(const io::Image& frame);
  /** @brief Ends the stream, waits for ffmpeg and renames the film into place. */
  Status finish();

 private:
  Mp4Encoder() = default;
  std::string out_, tmp_, log_;
  int width_ = 0, height_ = 0;
  int pipe_ = -1;
  pid_t pid_ = -1;
  // Interrupted (Ctrl-C, a batch system's SIGTERM): the film so far and ffmpeg's log go, and
  // ffmpeg is stopped.
  std::unique_ptr<io::InterruptGuard> tmpGuard_, logGuard_;
};

/**
 * @brief Encodes the PNG frames `frame_000000.png` .. of @p folder (@p count of them, all
 * present, one size, both even) into @p outPath at @p fps.
 */
Status encodeFolder(const std::string& folder, std::size_t count, double fps, int crf,
                    const std::string& outPath);

}  // namespace atmo::app
