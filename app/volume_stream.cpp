#include "volume_stream.hpp"

#include <fmt/format.h>

#include <chrono>

namespace atmo::app {

namespace {
// Prepared steps kept: the current, the next and a little history for scrubbing back.
constexpr std::size_t kKeep = 4;
}  // namespace

VolumeStream::VolumeStream(std::shared_ptr<const data::Dataset> dataset, const std::string& variable)
    : dataset_(std::move(dataset)), variable_(variable), cache_(dataset_, {}) {
  cache_.setVariable(variable);
}

VolumeStream::~VolumeStream() {
  if (job_.valid()) job_.wait();
}

void VolumeStream::setVariable(const std::string& variable) {
  if (job_.valid()) job_.wait();
  job_ = {};
  jobStep_.reset();
  prepared_.clear();
  variable_ = variable;
  cache_.setVariable(variable);
}

void VolumeStream::seed(std::size_t step, std::shared_ptr<const volume::PreparedVolume> prepared) {
  prepared_[step] = std::move(prepared);
}

void VolumeStream::collect() {
  if (!job_.valid() || job_.wait_for(std::chrono::seconds(0)) != std::future_status::ready) return;
  auto result = job_.get();
  if (result)
    prepared_[*jobStep_] =
        std::make_shared<const volume::PreparedVolume>(std::move(result.value()));
  else
    error_ = result.error().message;
  jobStep_.reset();
}

std::shared_ptr<const volume::PreparedVolume> VolumeStream::get(std::size_t step, int direction) {
  collect();
  cache_.setCurrent(step, direction);
  const std::size_t steps = std::max<std::size_t>(dataset_->time().size(), 1);
  auto found = prepared_.find(step);
  std::shared_ptr<const volume::PreparedVolume> out;
  if (found != prepared_.end()) {
    out = found->second;
    ++hits_;
  } else {
    ++misses_;
  }
  // Keep the worker busy: the step asked for first, then the next in the playing direction.
  if (!job_.valid()) {
    const std::size_t next = (step + steps + std::size_t(direction >= 0 ? 1 : steps - 1)) % steps;
    for (std::size_t want : {step, next}) {
      if (prepared_.count(want)) continue;
      auto field = cache_.tryGet(want);
      if (!field) break;  // being read: ask again next frame
      jobStep_ = want;
      const std::string label = fmt::format("{} {} step {}", dataset_->source(), variable_, want);
      job_ = std::async(std::launch::async, [field, label] {
        return volume::PreparedVolume::prepare(*field, label);
      });
      break;
    }
  }
  // Evict the prepared steps farthest from the current one.
  while (prepared_.size() > kKeep) {
    auto farthest = prepared_.begin();
    for (auto it = prepared_.begin(); it != prepared_.end(); ++it) {
      const auto d = [&](std::size_t s) { return s > step ? s - step : step - s; };
      if (d(it->first) > d(farthest->first)) farthest = it;
    }
    prepared_.erase(farthest);
  }
  return out;
}

}  // namespace atmo::app
