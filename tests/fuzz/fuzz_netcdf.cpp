// The NetCDF reader (CF and WRF, classic and netCDF-4) on a file of arbitrary bytes, opened
// through openDataset as a user's file is: every variable's first steps are read. Refusals
// are fine; a crash, a leak or a sanitizer report is not. netCDF-4 inputs go through the
// forked metadata probe (docs/RELIABILITY.md) as in the program.
//
// Built three ways (tests/fuzz/CMakeLists.txt): fuzz_netcdf takes the bytes as they come;
// fuzz_netcdf_classic puts the classic magic "CDF" in front of them and fuzz_netcdf4 HDF5's
// signature, so that every input of those two is a file of that format and the campaign of
// each is counted on its own (a netCDF-4 input costs a fork, a classic one does not).
#include <cstdint>
#include <string_view>
#include <vector>

#include "atmoglobe/data/dataset.hpp"
#include "fuzz_support.hpp"

extern "C" int LLVMFuzzerInitialize(int*, char***) {
  atmo::fuzz::smallLimits();
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const auto file = atmo::fuzz::scratch("input.nc");
#if defined(ATMO_FUZZ_FORMAT)
#if ATMO_FUZZ_FORMAT == 1
  static constexpr std::string_view magic{"CDF", 3};
#else
  static constexpr std::string_view magic{"\x89HDF\r\n\x1a\n", 8};
#endif
  std::vector<std::uint8_t> bytes(magic.begin(), magic.end());
  bytes.insert(bytes.end(), data, data + size);
  atmo::fuzz::write(file, bytes.data(), bytes.size());
#else
  atmo::fuzz::write(file, data, size);
#endif
  auto d = atmo::data::openDataset(file.string());
  if (!d) return 0;
  for (const auto& v : d.value()->variables())
    for (std::size_t s = 0; s < std::min<std::size_t>(d.value()->time().size(), 2); ++s)
      (void)d.value()->readStep(v.name, s);
  return 0;
}
