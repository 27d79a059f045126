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

/**
 * @brief Once at process start, before any NetCDF-C call: HDF5 (under NetCDF-C's netCDF-4
 * files) does not clean up at exit. A netCDF-4 file whose close failed half way (a full disk)
 * leaves HDF5 holding it, and HDF5's exit handler closing it again crashed (SIGSEGV after the
 * error line, exit 139); the operating system frees what HDF5 held.
 */
void prepareNetcdfProcess();

/**
 * @brief On a thread other than the one that first called NetCDF-C, before its first call:
 * HDF5's error stacks are per thread, and NetCDF-C silences only its first thread's, so a
 * worker's harmless lookups (netCDF 4.9 asks each variable for its quantize attribute) printed
 * pages of "HDF5-DIAG: Error detected" to stderr.
 */
void quietNetcdfThread();

}  // namespace atmo::data
