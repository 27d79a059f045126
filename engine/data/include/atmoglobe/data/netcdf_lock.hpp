#pragma once
/** @file
 * NetCDF-C (and the HDF5 under it) is not thread-safe, yet the viewer reads steps on a worker
 * while the main thread reads coastlines or opens another file. Every call into the library,
 * in any module, is made holding this one process-wide lock. It is recursive: opening a file
 * reads steps while it holds it.
 */
#include <mutex>

namespace atmo::data {

/** @brief The lock every NetCDF-C call is made under. */
std::recursive_mutex& netcdfMutex();

}  // namespace atmo::data
