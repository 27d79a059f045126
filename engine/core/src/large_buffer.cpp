#include "atmoglobe/core/large_buffer.hpp"

#include <malloc.h>
#include <sys/mman.h>

#include <cstdint>
#include <mutex>

namespace atmo {

void tuneAllocatorForStreaming() {
  (void)::mallopt(M_MMAP_THRESHOLD, 32 << 20);
  (void)::mallopt(M_TRIM_THRESHOLD, 32 << 20);
}

void adviseHugePages(void* p, std::size_t bytes) {
  if (p == nullptr || bytes < kLargeBufferBytes) return;
  constexpr std::uintptr_t kHuge = std::uintptr_t(2) << 20;
  const auto begin = (reinterpret_cast<std::uintptr_t>(p) + kHuge - 1) & ~(kHuge - 1);
  const auto end = (reinterpret_cast<std::uintptr_t>(p) + bytes) & ~(kHuge - 1);
  // Advice only: a kernel without transparent huge pages says no, and the 4 KiB pages serve.
  if (end > begin) (void)::madvise(reinterpret_cast<void*>(begin), end - begin, MADV_HUGEPAGE);
}

std::vector<float> zeroedFloats(std::size_t n) {
  std::vector<float> v;
  v.reserve(n);  // allocated, not yet written: the advice comes before the first fault
  adviseHugePages(v.data(), n * sizeof(float));
  v.resize(n);
  return v;
}

namespace {
std::mutex& poolMutex() {
  static std::mutex m;
  return m;
}
std::vector<float>& pooled() {
  static std::vector<float> v;
  return v;
}
}  // namespace

std::vector<float> reusableFloats(std::size_t n) {
  {
    std::lock_guard lock(poolMutex());
    if (pooled().size() == n && n > 0) return std::move(pooled());
  }
  return zeroedFloats(n);
}

void recycleFloats(std::vector<float>&& v) {
  if (v.size() * sizeof(float) < kLargeBufferBytes) return;
  std::vector<float> old;
  {
    std::lock_guard lock(poolMutex());
    old = std::move(pooled());  // freed outside the lock
    pooled() = std::move(v);
  }
}

void dropRecycledFloats() {
  std::vector<float> old;
  {
    std::lock_guard lock(poolMutex());
    old = std::move(pooled());  // freed outside the lock
  }
}

std::unique_ptr<float[]> uninitialisedFloats(std::size_t n) {
  std::unique_ptr<float[]> p(new float[n]);
  adviseHugePages(p.get(), n * sizeof(float));
  return p;
}

}  // namespace atmo
