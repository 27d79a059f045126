// An Isabel raw folder whose one brick (plain, or gzip when the input starts with gzip's
// magic) holds arbitrary bytes, on an 8x8x4 grid (isabel-grid.txt): opened and read.
#include <cstdint>
#include <fstream>

#include "atmoglobe/data/isabel.hpp"
#include "fuzz_support.hpp"

extern "C" int LLVMFuzzerInitialize(int*, char***) {
  atmo::fuzz::smallLimits();
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  namespace fs = std::filesystem;
  static const fs::path dir = [] {
    const fs::path d = atmo::fuzz::scratch("isabel");
    fs::create_directories(d);
    std::ofstream(d / "isabel-grid.txt") << "8 8 4\n";
    return d;
  }();
  const bool gz = size >= 2 && data[0] == 0x1f && data[1] == 0x8b;
  std::error_code ec;
  fs::remove(dir / "QCLOUDf01.bin", ec);
  fs::remove(dir / "QCLOUDf01.bin.gz", ec);
  atmo::fuzz::write(dir / (gz ? "QCLOUDf01.bin.gz" : "QCLOUDf01.bin"), data, size);
  auto d = atmo::data::isabel::openRawFolder(dir);
  if (d) (void)d.value()->readStep("QCLOUD", 0);
  return 0;
}
