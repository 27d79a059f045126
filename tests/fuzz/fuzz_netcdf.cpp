// The NetCDF reader (CF and WRF, classic and netCDF-4) on a file of arbitrary bytes, opened
// through openDataset as a user's file is: every variable's first steps are read. Refusals
// are fine; a crash, a leak or a sanitizer report is not. netCDF-4 inputs go through the
// forked metadata probe (docs/RELIABILITY.md) as in the program.
#include <cstdint>

#include "atmoglobe/data/dataset.hpp"
#include "fuzz_support.hpp"

extern "C" int LLVMFuzzerInitialize(int*, char***) {
  atmo::fuzz::smallLimits();
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const auto file = atmo::fuzz::scratch("input.nc");
  atmo::fuzz::write(file, data, size);
  auto d = atmo::data::openDataset(file.string());
  if (!d) return 0;
  for (const auto& v : d.value()->variables())
    for (std::size_t s = 0; s < std::min<std::size_t>(d.value()->time().size(), 2); ++s)
      (void)d.value()->readStep(v.name, s);
  return 0;
}
