#include "atmoglobe/data/step_cache.hpp"

#include "atmoglobe/data/netcdf_lock.hpp"

#include <fmt/format.h>

#include <pthread.h>
#include <sched.h>
#include <unistd.h>
#include <algorithm>
#include <chrono>
#include <ctime>
#include <cstdlib>

#include "atmoglobe/core/parse.hpp"

namespace atmo::data {

namespace {

// CPU time of the calling thread: with the wall time of a read, how much of it waited for a core.
double threadCpuSeconds() {
  timespec t{};
  ::clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
  return double(t.tv_sec) + 1e-9 * double(t.tv_nsec);
}

}  // namespace

std::size_t StepCacheBase::defaultBudget() {
  // ATMOGLOBE_MEMORY_BUDGET_BYTES sets it (a shared machine; tests of the limits).
  if (const char* set = std::getenv("ATMOGLOBE_MEMORY_BUDGET_BYTES"))
    if (const auto n = parseInteger(set); n && *n > 0) return std::size_t(*n);
  const long pages = ::sysconf(_SC_PHYS_PAGES), size = ::sysconf(_SC_PAGESIZE);
  if (pages <= 0 || size <= 0) return std::size_t(1) << 30;
  return std::size_t(pages) * std::size_t(size) / 4;
}

std::string StepCacheBase::describeBudget() {
  return fmt::format("the memory budget of {:.2f} GB (ATMOGLOBE_MEMORY_BUDGET_BYTES, or a "
                     "quarter of this machine's memory)",
                     double(defaultBudget()) / 1e9);
}

StepCacheBase::StepCacheBase(std::size_t stepCount, Loader loader, Options options)
    : stepCount_(stepCount), loader_(std::move(loader)), options_(options) {
  if (options_.budgetBytes == 0) options_.budgetBytes = defaultBudget();
  thread_ = std::thread([this] { worker(false); });
  idleThread_ = std::thread([this] { worker(true); });
}

StepCacheBase::~StepCacheBase() {
  {
    std::lock_guard lock(mutex_);
    stop_ = true;
  }
  wake_.notify_all();
  thread_.join();
  idleThread_.join();
}

void StepCacheBase::setVariable(const std::string& variable) {
  std::lock_guard lock(mutex_);
  if (variable == variable_) return;
  variable_ = variable;
  ++generation_;  // a read in progress finishes, then is discarded
  held_.clear();
  recency_.clear();
  errors_.clear();
  lastError_.clear();
  queue_.clear();
  stats_.bytes = 0;
  stats_.stepBytes = 0;  // (another variable may be another size)
}

std::string StepCacheBase::lastError() const {
  std::lock_guard lock(mutex_);
  return lastError_;
}

void StepCacheBase::queueLocked(std::size_t step, bool front) {
  // A read in progress counts only if it is for the current variable.
  if (held_.count(step) || errors_.count(step) ||
      (reading_ == step && readingGeneration_ == generation_))
    return;
  auto it = std::find(queue_.begin(), queue_.end(), step);
  if (it != queue_.end()) {
    if (!front) return;
    queue_.erase(it);
  }
  if (front)
    queue_.push_front(step);
  else
    queue_.push_back(step);
}

std::size_t StepCacheBase::aheadLocked() const {
  if (options_.prefetch == 0 || stats_.stepBytes == 0) return options_.prefetch;
  // The current step and those ahead within the budget; one ahead at least (a blend's pair).
  const std::size_t fit = options_.budgetBytes / stats_.stepBytes;
  return std::clamp<std::size_t>(fit > 0 ? fit - 1 : 0, 1, options_.prefetch);
}

std::vector<std::size_t> StepCacheBase::windowLocked() const {
  // The current step, then up to aheadLocked() steps ahead in the playing direction, wrapping
  // around the ends only when playback loops.
  const long long n = static_cast<long long>(stepCount_);
  std::vector<std::size_t> window{current_};
  for (long long k = 1; k <= static_cast<long long>(aheadLocked()) && k < n; ++k) {
    long long next = static_cast<long long>(current_) + direction_ * k;
    if (next < 0 || next >= n) {
      if (!options_.loop) break;
      next = (next % n + n) % n;
    }
    window.push_back(std::size_t(next));
  }
  return window;
}

void StepCacheBase::setBudget(std::size_t budgetBytes, std::size_t prefetch) {
  {
    std::lock_guard lock(mutex_);
    options_.budgetBytes = budgetBytes > 0 ? budgetBytes : defaultBudget();
    options_.prefetch = prefetch;
    evictLocked();
    queue_.clear();
    for (std::size_t s : windowLocked()) queueLocked(s, false);
  }
  wake_.notify_all();
}

void StepCacheBase::setBackground(bool background) {
  {
    std::lock_guard lock(mutex_);
    if (background_ == background) return;
    background_ = background;
  }
  wake_.notify_all();
}

StepCacheBase::Options StepCacheBase::options() const {
  std::lock_guard lock(mutex_);
  return options_;
}

void StepCacheBase::setCurrent(std::size_t step, int direction) {
  {
    std::lock_guard lock(mutex_);
    current_ = step;
    direction_ = direction >= 0 ? 1 : -1;
    // Drop queued read-ahead that is no longer ahead, then queue the new window in order.
    queue_.clear();
    for (std::size_t s : windowLocked()) queueLocked(s, false);
  }
  wake_.notify_all();
}

std::shared_ptr<const void> StepCacheBase::tryGetItem(std::size_t step) {
  std::unique_lock lock(mutex_);
  auto it = held_.find(step);
  if (it != held_.end()) {
    ++stats_.hits;
    recency_.remove(step);
    recency_.push_front(step);
    return it->second.item;
  }
  ++stats_.misses;
  queueLocked(step, true);
  lock.unlock();
  wake_.notify_all();
  return nullptr;
}

std::shared_ptr<const void> StepCacheBase::peekItem(std::size_t step) const {
  std::lock_guard lock(mutex_);
  auto it = held_.find(step);
  return it != held_.end() ? it->second.item : nullptr;
}

Result<std::shared_ptr<const void>> StepCacheBase::getItem(std::size_t step) {
  std::unique_lock lock(mutex_);
  queueLocked(step, true);
  wake_.notify_all();
  done_.wait(lock, [&] { return held_.count(step) || errors_.count(step) || stop_; });
  if (auto e = errors_.find(step); e != errors_.end()) return e->second;
  if (stop_) return makeError("time step cache stopped");
  recency_.remove(step);
  recency_.push_front(step);
  return held_.at(step).item;
}

StepCacheBase::Stats StepCacheBase::stats() const {
  std::lock_guard lock(mutex_);
  Stats s = stats_;
  s.aheadSteps = aheadLocked();
  return s;
}

void StepCacheBase::evictLocked() {
  // Least recently used first, but never the current step or the read-ahead window.
  const std::vector<std::size_t> window = windowLocked();
  auto protectedStep = [&](std::size_t s) {
    return std::find(window.begin(), window.end(), s) != window.end();
  };
  for (auto it = recency_.end(); stats_.bytes > options_.budgetBytes && it != recency_.begin();) {
    --it;
    if (protectedStep(*it)) continue;
    stats_.bytes -= held_.at(*it).bytes;
    held_.erase(*it);
    it = recency_.erase(it);
  }
}

void StepCacheBase::worker(bool idle) {
  quietNetcdfThread();  // steps may be read from netCDF-4 files
  if (idle) {
    // Open to any thread (sched(7)); the way back is not without privilege, hence two workers.
    // Where the system refuses, this one reads at the normal policy.
    const sched_param none{};
    (void)::pthread_setschedparam(::pthread_self(), SCHED_IDLE, &none);
  }
  std::unique_lock lock(mutex_);
  while (true) {
    // One read at a time, by the worker of the mode asked for.
    wake_.wait(lock, [&] {
      return stop_ || (!queue_.empty() && !variable_.empty() && !reading_ && background_ == idle);
    });
    if (stop_) return;
    const std::size_t step = queue_.front();
    queue_.pop_front();
    const std::size_t generation = generation_;
    const std::string variable = variable_;
    reading_ = step;
    readingGeneration_ = generation;
    lock.unlock();
    // The read runs without the lock: tryGet() never waits on it.
    const auto wallStart = std::chrono::steady_clock::now();
    const double cpuStart = threadCpuSeconds();
    auto loaded = loader_(variable, step);
    const double cpu = threadCpuSeconds() - cpuStart;
    const double wall =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - wallStart).count();
    lock.lock();
    stats_.readSeconds += wall;
    stats_.readCpuSeconds += cpu;
    reading_.reset();
    wake_.notify_all();  // the other worker may take the next read
    ++stats_.reads;
    if (idle) ++stats_.backgroundReads;
    if (generation != generation_) {
      ++stats_.discarded;
      continue;
    }
    if (!loaded) {
      errors_.emplace(step, loaded.error());
      lastError_ = loaded.error().message;
    } else {
      stats_.bytes += loaded->bytes;
      stats_.stepBytes = std::max(stats_.stepBytes, loaded->bytes);
      held_[step] = {std::move(loaded->item), loaded->bytes};
      recency_.remove(step);
      recency_.push_front(step);
      evictLocked();
    }
    done_.notify_all();
  }
}

}  // namespace atmo::data
