// The classic NetCDF header validator (engine/data/src/classic_header.hpp) on arbitrary bytes:
// it answers with a size or "corrupt", never reads out of bounds (it runs before NetCDF-C,
// which crashes on some corrupt headers).
#include <cstdint>
#include <vector>

#include "classic_header.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  (void)atmo::data::classicRequiredSize(std::vector<unsigned char>(data, data + size));
  return 0;
}
