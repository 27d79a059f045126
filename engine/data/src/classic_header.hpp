#pragma once
// The exact size a classic NetCDF file (CDF-1, CDF-2, CDF-5) must have, read from its header:
// NetCDF-C reads past the end of a truncated file as zeros without an error, so truncation is
// checked against this before any data is trusted.
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace atmo::data {

/** @brief True when the file starts with a classic NetCDF magic number ("CDF" 1, 2 or 5). */
bool isClassicNetcdf(const std::string& path);

/**
 * @brief Bytes the data needs (largest begin + size), or nothing if the header is corrupt: a
 * count that the remaining header bytes cannot hold, a name longer than NC_MAX_NAME, an unknown
 * type. NetCDF-C 4.9.0 crashes on such headers (it sizes a hash map by the count), so they are
 * refused before nc_open sees them; and a variable whose recorded size contradicts its
 * dimensions' lengths (a length changed under it: NetCDF-C would read it with the wrong stride).
 */
std::optional<std::uint64_t> classicRequiredSize(const std::string& path);
/** @brief The same for a file's first bytes (up to 16 MiB): what the fuzzer feeds it
 * (tests/fuzz/fuzz_classic_header.cpp). */
std::optional<std::uint64_t> classicRequiredSize(std::vector<unsigned char> header);

}  // namespace atmo::data
