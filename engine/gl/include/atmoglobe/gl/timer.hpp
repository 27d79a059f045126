#pragma once
/** @file GPU time per pass from timestamp queries. */
#include <string>
#include <vector>

#include "atmoglobe/gl/objects.hpp"

namespace atmo::gl {

/** @brief GPU milliseconds one pass took in one frame. */
struct PassTime {
  std::string pass;
  double milliseconds = 0.0;
};

/**
 * @brief Measures named passes with GL_TIMESTAMP query pairs.
 *
 * Frames rotate through a few query sets, so the viewer reads results that are already available
 * (latest()) and never stalls; headless rendering waits for the frame it just drew (waitLast()).
 */
class PassTimer {
 public:
  PassTimer();
  void beginFrame();
  void beginPass(const std::string& pass);
  void endPass();
  void endFrame();
  /** @brief Times of the newest frame whose results have arrived (empty until one has). */
  const std::vector<PassTime>& latest();
  /** @brief Blocks until the frame just ended has its times, and returns them. */
  const std::vector<PassTime>& waitLast();

 private:
  struct Query {
    std::string pass;
    Object<QueryTraits> begin, end;
  };
  struct FrameSlot {
    std::vector<Query> queries;
    std::size_t used = 0;
    bool pending = false;
  };
  bool collect(FrameSlot& slot, bool wait);
  static constexpr std::size_t kSlots = 4;
  FrameSlot slots_[kSlots];
  std::size_t current_ = 0;
  std::size_t lastEnded_ = kSlots;
  std::vector<PassTime> latest_;
};

}  // namespace atmo::gl
