#include <fmt/format.h>
#include <iterator>
#include <sstream>
#include <fstream>
#include <filesystem>
#include <atomic>
#include <catch2/catch.hpp>
#include <chrono>
#include <condition_variable>
#include <mutex>
#include <thread>

#include "atmoglobe/data/step_cache.hpp"

using namespace atmo;
using namespace atmo::data;

namespace {

// A dataset of 48 tiny steps whose reads take a while (or wait on a latch the test holds).
// Step s of variable "a" is filled with s, of "b" with 1000 + s; step 7 of "bad" fails.
class FakeDataset final : public Dataset {
 public:
  explicit FakeDataset(std::chrono::milliseconds delay) : delay_(delay) {
    source_ = "fake";
    time_.values.resize(48);
    variables_ = {
        {"a", "", "", {}, 0, 1, "", ""}, {"b", "", "", {}, 0, 1, "", ""}, {"bad", "", "", {}, 0, 1, "", ""}};
  }
  Result<Field> readStep(const std::string& name, std::size_t step) const override {
    {
      std::unique_lock lock(latchMutex_);
      ++started_;
      latchChanged_.notify_all();
      latchChanged_.wait(lock, [&] { return !latched_; });
    }
    std::this_thread::sleep_for(delay_);
    if (name == "bad" && step == 7) {
      ++badReads_;
      return makeError("fake: step 7 is corrupt");
    }
    Field f{4, 4, 4, std::vector<float>(64, float(step) + (name == "b" ? 1000.0f : 0.0f))};
    return f;
  }
  /** Reads of the corrupt step so far. */
  int badReads() const { return badReads_; }
  void latch(bool on) {
    std::lock_guard lock(latchMutex_);
    latched_ = on;
    latchChanged_.notify_all();
  }
  void waitStarted(int n) const {
    std::unique_lock lock(latchMutex_);
    latchChanged_.wait(lock, [&] { return started_ >= n; });
  }

 private:
  mutable std::atomic<int> badReads_{0};
  std::chrono::milliseconds delay_;
  mutable std::mutex latchMutex_;
  mutable std::condition_variable latchChanged_;
  mutable int started_ = 0;
  bool latched_ = false;
};

// The generic cache over decoded fields: each step read from the dataset as it is.
class TimeStepCache : public StepCache<Field> {
 public:
  TimeStepCache(std::shared_ptr<const Dataset> dataset, Options options)
      : StepCache<Field>(
            dataset->time().size(),
            [dataset](const std::string& variable, std::size_t step) -> Result<Loaded> {
              auto field = dataset->readStep(variable, step);
              if (!field) return field.error();
              const std::size_t bytes = field->values.size() * sizeof(float);
              return Loaded{std::make_shared<const Field>(std::move(field.value())), bytes};
            },
            options) {}
};

}  // namespace

TEST_CASE("a 48-step play-through waits on no read once prefetch is warm", "[data][cache]") {
  // Reads take 25 ms, frames come every 60 ms: with 4 steps of read-ahead the worker stays
  // ahead, so after warm-up no frame finds its step missing. This measures the design, not
  // the machine: the margin is 2.4x on the read time and the reads do not use the CPU.
  auto d = std::make_shared<FakeDataset>(std::chrono::milliseconds(25));
  TimeStepCache cache(d, {std::size_t(64) << 20, 4, true});
  cache.setVariable("a");
  cache.setCurrent(0);
  REQUIRE(cache.get(0).ok());
  std::this_thread::sleep_for(std::chrono::milliseconds(200));  // warm: steps 1..4 read ahead
  const auto before = cache.stats();
  for (std::size_t frame = 0; frame < 48; ++frame) {
    const std::size_t step = frame;
    cache.setCurrent(step);
    const auto f = cache.tryGet(step);
    REQUIRE(f != nullptr);
    REQUIRE(f->values[0] == float(step));
    std::this_thread::sleep_for(std::chrono::milliseconds(60));
  }
  const auto after = cache.stats();
  REQUIRE(after.misses - before.misses == 0);
  REQUIRE(after.hits - before.hits == 48);
}

TEST_CASE("tryGet never waits for a read in progress", "[data][cache]") {
  auto d = std::make_shared<FakeDataset>(std::chrono::milliseconds(0));
  TimeStepCache cache(d, {std::size_t(64) << 20, 2, true});
  d->latch(true);
  cache.setVariable("a");
  cache.setCurrent(5);
  d->waitStarted(1);  // the worker is inside readStep, held by the latch
  // If tryGet waited on the read this would hang (and the test time out).
  REQUIRE(cache.tryGet(5) == nullptr);
  REQUIRE(cache.tryGet(9) == nullptr);
  d->latch(false);
  REQUIRE(cache.get(5).value()->values[0] == 5.0f);
  REQUIRE(cache.get(9).value()->values[0] == 9.0f);  // asked for first by tryGet, then read
}

TEST_CASE("changing variable cancels work in flight", "[data][cache]") {
  auto d = std::make_shared<FakeDataset>(std::chrono::milliseconds(0));
  TimeStepCache cache(d, {std::size_t(64) << 20, 3, true});
  d->latch(true);
  cache.setVariable("a");
  cache.setCurrent(10);
  d->waitStarted(1);
  cache.setVariable("b");  // the read of a/10 is running: its result must not be kept
  cache.setCurrent(10);
  d->latch(false);
  const auto f = cache.get(10);
  REQUIRE(f.ok());
  REQUIRE(f.value()->values[0] == 1010.0f);
  REQUIRE(cache.stats().discarded >= 1);
}

TEST_CASE("held steps stay within the memory budget", "[data][cache]") {
  auto d = std::make_shared<FakeDataset>(std::chrono::milliseconds(0));
  const std::size_t stepBytes = 64 * sizeof(float);
  TimeStepCache cache(d, {6 * stepBytes, 2, false});
  cache.setVariable("a");
  for (std::size_t s = 0; s < 48; ++s) {
    cache.setCurrent(s);
    REQUIRE(cache.get(s).ok());
    REQUIRE(cache.stats().bytes <= 6 * stepBytes);
  }
}

TEST_CASE("the read-ahead shrinks to what the budget holds, and follows a new budget",
          "[data][cache]") {
  // A budget of 3 steps holds the current step and 2 ahead though 4 are asked for; a new budget
  // (the viewer's plan) lets held steps beyond it go and widens the read-ahead again.
  auto d = std::make_shared<FakeDataset>(std::chrono::milliseconds(0));
  const std::size_t stepBytes = 64 * sizeof(float);
  TimeStepCache cache(d, {3 * stepBytes, 4, false});
  cache.setVariable("a");
  cache.setCurrent(0);
  REQUIRE(cache.get(0).ok());
  CHECK(cache.stats().stepBytes == stepBytes);
  CHECK(cache.stats().aheadSteps == 2);
  const auto settle = [&](std::size_t bytes) {  // the read-ahead lands (no read takes long)
    const auto until = std::chrono::steady_clock::now() + std::chrono::seconds(10);
    while (cache.stats().bytes != bytes) {
      REQUIRE(std::chrono::steady_clock::now() < until);
      std::this_thread::sleep_for(std::chrono::milliseconds(1));
    }
  };
  settle(3 * stepBytes);
  CHECK(cache.peek(2) != nullptr);
  CHECK(cache.peek(3) == nullptr);  // beyond the budget: never read
  cache.setBudget(6 * stepBytes, 4);
  CHECK(cache.stats().aheadSteps == 4);
  settle(5 * stepBytes);
  CHECK(cache.peek(4) != nullptr);
  cache.setBudget(2 * stepBytes, 4);  // smaller: what is held beyond it goes
  CHECK(cache.stats().aheadSteps == 1);
  CHECK(cache.stats().bytes == 2 * stepBytes);  // the window (0, 1) is what stays
  cache.setCurrent(1);
  const auto until = std::chrono::steady_clock::now() + std::chrono::seconds(10);
  while (cache.peek(2) == nullptr) {
    REQUIRE(std::chrono::steady_clock::now() < until);
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
  CHECK(cache.stats().bytes == 2 * stepBytes);  // step 0, behind, went for step 2
  CHECK(cache.peek(0) == nullptr);
  // A budget under two steps still reads the next one (a blend's pair): at least one ahead.
  cache.setBudget(stepBytes, 4);
  CHECK(cache.stats().aheadSteps == 1);
}

TEST_CASE("reading in the background still reads, on an idle-priority worker",
          "[data][cache]") {
  // The viewer reads ahead in the background while nothing plays: a second worker at Linux's
  // SCHED_IDLE policy (policy 5 in /proc/self/task/*/stat) takes the reads then, and the
  // normal one again when asked.
  const auto idleThreads = [] {
    int n = 0;
    for (const auto& task : std::filesystem::directory_iterator("/proc/self/task")) {
      std::ifstream in(task.path() / "stat");
      std::string stat;
      std::getline(in, stat);
      // Fields after the command's closing parenthesis; the policy is field 41 (of 52).
      std::istringstream rest(stat.substr(stat.rfind(')') + 2));
      std::string field;
      for (int i = 3; i <= 41 && rest >> field; ++i) {
      }
      n += field == "5" ? 1 : 0;
    }
    return n;
  };
  const int before = idleThreads();
  auto d = std::make_shared<FakeDataset>(std::chrono::milliseconds(0));
  TimeStepCache cache(d, {std::size_t(64) << 20, 2, false});
  cache.setVariable("a");
  REQUIRE(cache.get(0).ok());
  CHECK(cache.stats().backgroundReads == 0);
  cache.setBackground(true);
  REQUIRE(cache.get(5).ok());
  CHECK(cache.stats().backgroundReads == 1);
  CHECK(idleThreads() == before + 1);
  cache.setBackground(false);
  REQUIRE(cache.get(9).ok());
  CHECK(cache.stats().backgroundReads == 1);
}

TEST_CASE("a failed read is reported, not retried forever", "[data][cache]") {
  auto d = std::make_shared<FakeDataset>(std::chrono::milliseconds(0));
  TimeStepCache cache(d, {std::size_t(64) << 20, 2, false});
  cache.setVariable("bad");
  auto r = cache.get(7);
  REQUIRE_FALSE(r.ok());
  REQUIRE(r.error().message.find("step 7") != std::string::npos);
  // The cache goes on (step 6 reads, and reads ahead over 7) but does not keep trying the
  // corrupt step: its reads stop growing. 300 ms is many times a fake read (no delay), so a
  // cache that retried in a loop would have read it dozens of times.
  REQUIRE(cache.get(6).ok());
  std::this_thread::sleep_for(std::chrono::milliseconds(300));
  const int settled = d->badReads();
  CHECK(settled >= 1);
  CHECK(settled <= 3);  // the failed get, at most once ahead of 6, and once more on demand
  std::this_thread::sleep_for(std::chrono::milliseconds(300));
  CHECK(d->badReads() == settled);
  REQUIRE(TimeStepCache::defaultBudget() > 0);
}
