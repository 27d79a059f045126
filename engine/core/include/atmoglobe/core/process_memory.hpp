#pragma once
/** @file
 * This process's memory as the kernel counts it (Linux /proc), for --stats, the viewer's
 * budget and the benchmark's rows.
 */
#include <cstdint>

namespace atmo {

/** @brief This process's resident memory (/proc/self/statm), bytes; 0 where it cannot be read. */
std::uint64_t residentBytes();
/** @brief The most resident memory this process has had (VmHWM in /proc/self/status), bytes; 0
 * where it cannot be read. */
std::uint64_t peakResidentBytes();

}  // namespace atmo
