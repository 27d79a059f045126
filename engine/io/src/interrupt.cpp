#include "atmoglobe/io/interrupt.hpp"

#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <atomic>
#include <csignal>
#include <cstring>

namespace atmo::io {

namespace {

constexpr int kSlots = 32;
constexpr std::size_t kPathBytes = 4096;

// A slot is claimed (state 1) while its path is written, then published (2); the handler reads
// only published slots. Static storage: nothing is allocated in the handler.
struct Slot {
  std::atomic<int> state{0};
  std::atomic<pid_t> child{-1};
  char path[kPathBytes] = {0};
};
Slot gSlots[kSlots];

extern "C" void onInterrupt(int sig) {
  // Children first, and for good: ffmpeg finishes its file on SIGTERM, after we are gone.
  for (Slot& s : gSlots) {
    const pid_t child = s.state.load() == 2 ? s.child.load() : -1;
    if (child <= 0) continue;
    (void)::kill(child, SIGKILL);
    (void)::waitpid(child, nullptr, 0);
  }
  for (Slot& s : gSlots)
    if (s.state.load() == 2) (void)::unlink(s.path);
  // End the way the signal would have: default action, raised again.
  (void)std::signal(sig, SIG_DFL);
  (void)std::raise(sig);
}

}  // namespace

void installInterruptCleanup() {
  static std::atomic<bool> installed{false};
  if (installed.exchange(true)) return;
  struct sigaction a {};
  a.sa_handler = onInterrupt;
  sigemptyset(&a.sa_mask);
  a.sa_flags = 0;
  for (int sig : {SIGINT, SIGTERM, SIGHUP}) (void)::sigaction(sig, &a, nullptr);
}

InterruptGuard::InterruptGuard(const std::string& path, pid_t child) {
  if (path.size() >= kPathBytes) return;
  for (int i = 0; i < kSlots; ++i) {
    int expected = 0;
    if (!gSlots[i].state.compare_exchange_strong(expected, 1)) continue;
    std::memcpy(gSlots[i].path, path.c_str(), path.size() + 1);
    gSlots[i].child.store(child);
    gSlots[i].state.store(2);
    slot_ = i;
    return;
  }
}

InterruptGuard::~InterruptGuard() {
  if (slot_ >= 0) gSlots[slot_].state.store(0);
}

void InterruptGuard::forgetChild() {
  if (slot_ >= 0) gSlots[slot_].child.store(-1);
}

}  // namespace atmo::io
