#pragma once
/** @file
 * Buffers of a whole step (100 MB for a 500×500×100 Isabel variable) in transparent huge pages
 * where the kernel offers them. In 4 KiB pages such a buffer takes ~25 000 page faults when it
 * is first written; on this project's 2-core VM that was most of the time to read a raw step
 * (docs/DEVELOPING.md, "Memory"): 0.9 s against 0.3 s for `probe` on one step. Fresh pages are
 * zeroed by the kernel even so, so a step's buffer let go (a prepared step the stream evicts)
 * is kept for the next step read (its gain alone was within this machine's noise; the NetCDF
 * playback's 1.0 → 1.6 steps/s came with tuneAllocatorForStreaming()).
 */
#include <cstddef>
#include <memory>
#include <vector>

namespace atmo {

/** @brief Buffers at least this large are asked for huge pages (smaller ones gain nothing). */
inline constexpr std::size_t kLargeBufferBytes = std::size_t(8) << 20;

/**
 * @brief Tunes the allocator for a process that streams steps (call first thing in main()):
 * buffers up to 32 MiB (HDF5's chunk buffers, 10 MB for an Isabel NetCDF file) come from the
 * heap and are reused, and up to 32 MiB of freed heap (per arena) is kept rather than handed back. With
 * glibc's defaults each step's chunks were fresh mappings of fresh pages (46 heaps of 128 MB
 * made and dropped in 150 frames of playback), and a 12-step NetCDF file played at 1.0 steps/s;
 * with these, 1.6 (docs/DEVELOPING.md, "Memory").
 */
void tuneAllocatorForStreaming();

/** @brief Asks the kernel to back [p, p + bytes) with huge pages (madvise MADV_HUGEPAGE on the
 * 2 MiB-aligned part); nothing where it cannot. Call before the memory is first written. */
void adviseHugePages(void* p, std::size_t bytes);

/** @brief @p n zero floats, in huge pages where large (kLargeBufferBytes). */
std::vector<float> zeroedFloats(std::size_t n);

/** @brief @p n floats whose values are unspecified (the caller writes every one): a buffer given
 * back by recycleFloats() where one of this size is kept, else fresh (huge pages where large). */
std::vector<float> reusableFloats(std::size_t n);

/** @brief Keeps @p v (if large) for the next reusableFloats() of its size: one buffer at most,
 * the step a reader fills while the stream lets another go. */
void recycleFloats(std::vector<float>&& v);

/** @brief Frees the buffer recycleFloats() keeps, if any (after a read of a size no later one
 * repeats: the scale benchmark's reference at the file's own points). */
void dropRecycledFloats();
/** @brief @p n floats, not initialised, in huge pages where large. */
std::unique_ptr<float[]> uninitialisedFloats(std::size_t n);

}  // namespace atmo
