#pragma once
// The exact size a classic NetCDF file (CDF-1, CDF-2, CDF-5) must have, read from its header:
// NetCDF-C reads past the end of a truncated file as zeros without an error, so truncation is
// checked against this before any data is trusted.
#include <cstdint>
#include <optional>
#include <string>

namespace atmo::data {

/** @brief Bytes the data needs (largest begin + size), or nothing if the header is unreadable. */
std::optional<std::uint64_t> classicRequiredSize(const std::string& path);

}  // namespace atmo::data
