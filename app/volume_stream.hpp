#pragma once
// The viewer's steps: decoded by data::TimeStepCache on its worker, prepared (missing-value
// fill, bricks) on a second worker, handed to the frame loop without ever blocking it.
#include <future>
#include <map>
#include <memory>
#include <optional>
#include <string>

#include "atmoglobe/data/dataset.hpp"
#include "atmoglobe/data/time_step_cache.hpp"
#include "atmoglobe/volume/prepared_volume.hpp"

namespace atmo::app {

class VolumeStream {
 public:
  VolumeStream(std::shared_ptr<const data::Dataset> dataset, const std::string& variable);
  ~VolumeStream();
  /** Drops every held step and starts over with another variable. */
  void setVariable(const std::string& variable);
  /** Seeds a step prepared elsewhere (the first one, loaded before the window opened). */
  void seed(std::size_t step, std::shared_ptr<const volume::PreparedVolume> prepared);
  /**
   * The prepared step if ready, else null; asks for it (and reads ahead in @p direction).
   * Never waits.
   */
  std::shared_ptr<const volume::PreparedVolume> get(std::size_t step, int direction);
  /** Steps the frame asked for that were not ready (playback would have waited). */
  std::size_t misses() const { return misses_; }
  std::size_t hits() const { return hits_; }
  const data::Dataset& dataset() const { return *dataset_; }
  const std::string& variable() const { return variable_; }
  /** The last preparation error, if any (shown in the panel). */
  const std::string& error() const { return error_; }

 private:
  void collect();
  std::shared_ptr<const data::Dataset> dataset_;
  std::string variable_;
  data::TimeStepCache cache_;
  std::map<std::size_t, std::shared_ptr<const volume::PreparedVolume>> prepared_;
  std::optional<std::size_t> jobStep_;
  std::future<Result<volume::PreparedVolume>> job_;
  std::size_t misses_ = 0, hits_ = 0;
  std::string error_;
};

}  // namespace atmo::app
