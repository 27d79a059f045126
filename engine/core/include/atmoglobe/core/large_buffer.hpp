#pragma once
/** @file
 * Buffers of a whole step (100 MB for a 500×500×100 Isabel variable) in transparent huge pages
 * where the kernel offers them. In 4 KiB pages such a buffer takes ~25 000 page faults when it
 * is first written; on this project's 2-core VM that was most of the time to read a raw step
 * (docs/DEVELOPING.md, "Memory"): 0.9 s against 0.3 s for `probe` on one step.
 */
#include <cstddef>
#include <memory>
#include <vector>

namespace atmo {

/** @brief Buffers at least this large are asked for huge pages (smaller ones gain nothing). */
inline constexpr std::size_t kLargeBufferBytes = std::size_t(8) << 20;

/** @brief Asks the kernel to back [p, p + bytes) with huge pages (madvise MADV_HUGEPAGE on the
 * 2 MiB-aligned part); nothing where it cannot. Call before the memory is first written. */
void adviseHugePages(void* p, std::size_t bytes);

/** @brief @p n zero floats, in huge pages where large (kLargeBufferBytes). */
std::vector<float> zeroedFloats(std::size_t n);

/** @brief @p n floats, not initialised, in huge pages where large. */
std::unique_ptr<float[]> uninitialisedFloats(std::size_t n);

}  // namespace atmo
