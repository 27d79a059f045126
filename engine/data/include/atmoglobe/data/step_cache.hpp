#pragma once
/** @file
 * Time steps kept in memory within a budget, with the next steps loaded ahead on a worker thread
 * while the current one is shown. tryGet() never waits: the frame loop asks, and either has the
 * step or draws the last one it had while the worker catches up.
 *
 * What a step is depends on the loader: the volume module's StepStream
 * (volume/volume_source.hpp) holds steps decoded and prepared for drawing, so a step is read
 * and prepared once on one worker; tests/data/test_step_cache.cpp caches decoded fields.
 */
#include <condition_variable>
#include <cstddef>
#include <deque>
#include <functional>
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

/** @brief The cache's machinery, over type-erased items; use StepCache<T>. */
class StepCacheBase {
 public:
  struct Options {
    /** @brief Bytes of steps to keep; 0 means a quarter of the machine's memory. */
    std::size_t budgetBytes = 0;
    /** @brief Steps to load ahead of the current one, in the playing direction; fewer where
     * the budget holds fewer (the current step and this many must fit it, at least one ahead). */
    std::size_t prefetch = 4;
    /** @brief Playback wraps from the last step to the first (for read-ahead). */
    bool loop = true;
  };
  struct Stats {
    std::size_t hits = 0;       ///< tryGet found the step loaded
    std::size_t misses = 0;     ///< tryGet had to ask for it: the frame would have waited
    std::size_t reads = 0;      ///< steps the worker loaded
    std::size_t discarded = 0;  ///< loads thrown away because the variable changed meanwhile
    std::size_t bytes = 0;      ///< bytes of loaded steps held now
    std::size_t stepBytes = 0;  ///< the largest step loaded so far
    std::size_t aheadSteps = 0; ///< steps read ahead now (Options::prefetch within the budget)
    std::size_t backgroundReads = 0;  ///< reads by the background worker (setBackground)
    double readSeconds = 0.0;     ///< wall time of every read (the loader), summed
    double readCpuSeconds = 0.0;  ///< the reading thread's CPU time over the same reads
  };
  /** @brief A loaded step and the bytes it holds. */
  struct Loaded {
    std::shared_ptr<const void> item;
    std::size_t bytes = 0;
  };
  /** @brief Loads one step of one variable (runs on the worker, without the lock). */
  using Loader = std::function<Result<Loaded>(const std::string& variable, std::size_t step)>;

  StepCacheBase(std::size_t stepCount, Loader loader, Options options);
  ~StepCacheBase();
  StepCacheBase(const StepCacheBase&) = delete;
  StepCacheBase& operator=(const StepCacheBase&) = delete;

  /** @brief Switches variable: drops held steps and cancels queued and running work. */
  void setVariable(const std::string& variable);
  /** @brief A new budget and read-ahead: held steps beyond it are let go, the window queued. */
  void setBudget(std::size_t budgetBytes, std::size_t prefetch);
  /**
   * @brief Reads in the background (true: by a second worker that runs only when a core is
   * idle, Linux's SCHED_IDLE) or as any thread (false, the default). Two workers, one read at a
   * time: an unprivileged thread cannot leave SCHED_IDLE once in it. The viewer reads ahead in the background
   * while nothing plays, so that a still view's converged frame has the cores, and as any
   * thread while playing, which must keep up.
   */
  void setBackground(bool background);
  /** @brief The budget and read-ahead asked for. */
  Options options() const;
  /** @brief The step shown now and the playing direction (+1, −1); queues the read-ahead. */
  void setCurrent(std::size_t step, int direction = +1);
  Stats stats() const;
  /** @brief The newest load error of the current variable ("" if none), for the viewer. */
  std::string lastError() const;
  /** @brief Steps of the dataset. */
  std::size_t stepCount() const { return stepCount_; }
  /** @brief The default budget: a quarter of physical memory. */
  static std::size_t defaultBudget();
  /** @brief How error lines name the budget: "the memory budget of 6.32 GB
   * (ATMOGLOBE_MEMORY_BUDGET_BYTES, or a quarter of this machine's memory)". */
  static std::string describeBudget();

 protected:
  std::shared_ptr<const void> tryGetItem(std::size_t step);
  std::shared_ptr<const void> peekItem(std::size_t step) const;
  Result<std::shared_ptr<const void>> getItem(std::size_t step);

 private:
  // Reads queued steps; @p idle: the background worker, at Linux's SCHED_IDLE.
  void worker(bool idle);
  void queueLocked(std::size_t step, bool front);
  void evictLocked();
  /** The current step and its read-ahead window (mutex held). */
  std::vector<std::size_t> windowLocked() const;
  /** Steps read ahead: the prefetch asked for, as many as the budget holds (mutex held). */
  std::size_t aheadLocked() const;

  std::size_t stepCount_;
  Loader loader_;
  Options options_;
  mutable std::mutex mutex_;
  std::condition_variable wake_, done_;
  std::string variable_;
  std::size_t generation_ = 0;
  std::size_t current_ = 0;
  int direction_ = 1;
  struct Held {
    std::shared_ptr<const void> item;
    std::size_t bytes = 0;
  };
  std::map<std::size_t, Held> held_;
  std::list<std::size_t> recency_;  // most recent first
  std::map<std::size_t, Error> errors_;
  std::string lastError_;
  std::deque<std::size_t> queue_;
  std::optional<std::size_t> reading_;
  std::size_t readingGeneration_ = 0;
  Stats stats_;
  bool stop_ = false;
  bool background_ = false;
  std::thread thread_, idleThread_;
};

/** @brief Steps of type T, loaded by the loader given (which makes `Loaded::item` a T). */
template <typename T>
class StepCache : public StepCacheBase {
 public:
  using StepCacheBase::StepCacheBase;
  /** @brief The step if loaded (never waits); otherwise queues it first and returns null. */
  std::shared_ptr<const T> tryGet(std::size_t step) {
    return std::static_pointer_cast<const T>(tryGetItem(step));
  }
  /** @brief The step if loaded; never queues it, not counted in stats() (the viewer's look
   * ahead to what playback shows next). */
  std::shared_ptr<const T> peek(std::size_t step) const {
    return std::static_pointer_cast<const T>(peekItem(step));
  }
  /** @brief Waits for the step (for headless rendering); the error is the loader's. */
  Result<std::shared_ptr<const T>> get(std::size_t step) {
    auto item = getItem(step);
    if (!item) return item.error();
    return std::static_pointer_cast<const T>(item.value());
  }
};

}  // namespace atmo::data
