#pragma once
/** @file
 * Decoded time steps kept in memory within a budget, with the next steps read ahead on a
 * worker thread while the current one is shown. tryGet() never waits: the frame loop asks,
 * and either has the step or draws the last one it had while the worker catches up.
 */
#include <condition_variable>
#include <cstddef>
#include <deque>
#include <list>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "atmoglobe/data/dataset.hpp"

namespace atmo::data {

class TimeStepCache {
 public:
  struct Options {
    /** @brief Bytes of decoded steps to keep; 0 means a quarter of the machine's memory. */
    std::size_t budgetBytes = 0;
    /** @brief Steps to read ahead of the current one, in the playing direction. */
    std::size_t prefetch = 4;
    /** @brief Playback wraps from the last step to the first (for read-ahead). */
    bool loop = true;
  };
  struct Stats {
    std::size_t hits = 0;       ///< tryGet found the step decoded
    std::size_t misses = 0;     ///< tryGet had to ask for it: the frame would have waited
    std::size_t reads = 0;      ///< steps the worker decoded
    std::size_t discarded = 0;  ///< reads thrown away because the variable changed meanwhile
    std::size_t bytes = 0;      ///< decoded bytes held now
  };

  TimeStepCache(std::shared_ptr<const Dataset> dataset, Options options);
  ~TimeStepCache();
  TimeStepCache(const TimeStepCache&) = delete;
  TimeStepCache& operator=(const TimeStepCache&) = delete;

  /** @brief Switches variable: drops held steps and cancels queued and running work. */
  void setVariable(const std::string& variable);
  /** @brief The step shown now and the playing direction (+1, −1); queues the read-ahead. */
  void setCurrent(std::size_t step, int direction = +1);
  /** @brief The step if decoded (never waits); otherwise queues it first and returns null. */
  std::shared_ptr<const Field> tryGet(std::size_t step);
  /** @brief Waits for the step (for headless rendering); the error is the reader's. */
  Result<std::shared_ptr<const Field>> get(std::size_t step);
  Stats stats() const;
  /** @brief The default budget: a quarter of physical memory. */
  static std::size_t defaultBudget();

 private:
  void worker();
  void queueLocked(std::size_t step, bool front);
  void evictLocked();
  /** The current step and its read-ahead window (mutex held). */
  std::vector<std::size_t> windowLocked() const;

  std::shared_ptr<const Dataset> dataset_;
  Options options_;
  mutable std::mutex mutex_;
  std::condition_variable wake_, done_;
  std::string variable_;
  std::size_t generation_ = 0;
  std::size_t current_ = 0;
  int direction_ = 1;
  std::map<std::size_t, std::shared_ptr<const Field>> held_;
  std::list<std::size_t> recency_;  // most recent first
  std::map<std::size_t, Error> errors_;
  std::deque<std::size_t> queue_;
  std::optional<std::size_t> reading_;
  std::size_t readingGeneration_ = 0;
  Stats stats_;
  bool stop_ = false;
  std::thread thread_;
};

}  // namespace atmo::data
