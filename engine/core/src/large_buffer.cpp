#include "atmoglobe/core/large_buffer.hpp"

#include <sys/mman.h>

#include <cstdint>

namespace atmo {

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

std::unique_ptr<float[]> uninitialisedFloats(std::size_t n) {
  std::unique_ptr<float[]> p(new float[n]);
  adviseHugePages(p.get(), n * sizeof(float));
  return p;
}

}  // namespace atmo
