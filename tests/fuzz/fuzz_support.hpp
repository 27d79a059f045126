#pragma once
// What the fuzz targets share: a private scratch path per process and a file written whole.
#include <unistd.h>

#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>

namespace atmo::fuzz {

/** A path in this process's own scratch folder (the fuzzer may run several processes). */
inline std::filesystem::path scratch(const std::string& name) {
  static const std::filesystem::path dir = [] {
    auto d = std::filesystem::temp_directory_path() / ("atmo_fuzz_" + std::to_string(::getpid()));
    std::filesystem::create_directories(d);
    return d;
  }();
  return dir / name;
}

inline void write(const std::filesystem::path& p, const std::uint8_t* data, std::size_t size) {
  std::ofstream out(p, std::ios::binary | std::ios::trunc);
  out.write(reinterpret_cast<const char*>(data), std::streamsize(size));
}

/** Small limits, so a header that declares huge sizes is refused quickly, not allocated. */
inline void smallLimits() {
  ::setenv("ATMOGLOBE_MEMORY_BUDGET_BYTES", "67108864", 1);  // 64 MiB
  ::setenv("ATMOGLOBE_NETCDF4_PROBE_SECONDS", "5", 1);
}

}  // namespace atmo::fuzz
