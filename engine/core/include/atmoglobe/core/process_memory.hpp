#pragma once
/** @file
 * This process's memory and age as the kernel counts them (Linux /proc), for --stats, the
 * viewer's budget and the benchmark's rows.
 */
#include <cstdint>

namespace atmo {

/** @brief This process's resident memory (/proc/self/statm), bytes; 0 where it cannot be read. */
std::uint64_t residentBytes();
/** @brief The most resident memory this process has had (VmHWM in /proc/self/status), bytes; 0
 * where it cannot be read. */
std::uint64_t peakResidentBytes();
/** @brief Seconds since this process started (its start in /proc/self/stat against
 * /proc/uptime, to the kernel's clock tick, 10 ms); negative where they cannot be read. */
double processSeconds();

}  // namespace atmo
