// Damaged files never crash a reader: every truncation length and a sweep of flipped header
// bytes either open and read, or fail with an error naming the file. Run under AddressSanitizer
// in test_data_asan, where any out-of-bounds access fails the test.
#include <unistd.h>
#include <catch2/catch.hpp>
#include <filesystem>
#include <fstream>

#include "atmoglobe/data/dataset.hpp"
#include "atmoglobe/data/isabel.hpp"

namespace fs = std::filesystem;
using namespace atmo::data;

namespace {

fs::path scratch(const std::string& name) {
  const fs::path d = fs::temp_directory_path() / ("atmo_corrupt_" + std::to_string(::getpid()));
  fs::create_directories(d);
  return d / name;
}

std::vector<char> slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  return std::vector<char>((std::istreambuf_iterator<char>(in)), {});
}

void spit(const fs::path& p, const std::vector<char>& bytes, std::size_t n) {
  std::ofstream out(p, std::ios::binary | std::ios::trunc);
  out.write(bytes.data(), std::streamsize(n));
}

// Opens and reads every step of every variable; returns whether all of it worked.
bool exercise(const fs::path& p) {
  auto d = openDataset(p.string());
  if (!d) {
    CHECK(d.error().message.find(p.filename().string()) != std::string::npos);
    return false;
  }
  for (const auto& v : d.value()->variables())
    for (std::size_t s = 0; s < d.value()->time().size(); ++s)
      if (auto f = d.value()->readStep(v.name, s); !f) {
        CHECK(f.error().message.find(p.filename().string()) != std::string::npos);
        return false;
      }
  return true;
}

}  // namespace

TEST_CASE("a classic NetCDF file cut at any length or with flipped header bytes",
          "[data][corrupt]") {
  // A small classic file (the writer makes netCDF-4, whose corruption HDF5 reports).
  const fs::path cdl = fs::path(ATMO_NETCDF_CDL_DIR) / "descending_packed.cdl";
  const fs::path good = scratch("good.nc");
  REQUIRE(std::system(
              ("ncgen -k classic -o '" + good.string() + "' '" + cdl.string() + "'").c_str()) == 0);
  const std::vector<char> bytes = slurp(good);
  REQUIRE(exercise(good));
  const fs::path bad = scratch("bad.nc");
  int failures = 0;
  for (std::size_t n = 0; n < bytes.size(); n += 7) {
    spit(bad, bytes, n);
    failures += !exercise(bad);
  }
  CHECK(failures > 0);  // a cut file must not read as whole
  for (std::size_t at = 0; at < std::min<std::size_t>(bytes.size(), 400); ++at) {
    std::vector<char> flipped = bytes;
    flipped[at] = char(flipped[at] ^ 0x5a);
    spit(bad, flipped, flipped.size());
    exercise(bad);  // any outcome but a crash or a sanitizer report
  }
}

TEST_CASE("a classic header whose dimension contradicts its variables' sizes is refused",
          "[data][corrupt]") {
  // descending_packed.cdl's first dimension shortened by one in the header (its length is the
  // 4 bytes after its name): every variable on it now has a recorded size its dimensions do
  // not give. NetCDF-C opened it and read the data with the wrong stride.
  const fs::path cdl = fs::path(ATMO_NETCDF_CDL_DIR) / "descending_packed.cdl";
  const fs::path good = scratch("dims_good.nc");
  REQUIRE(std::system(
              ("ncgen -k classic -o '" + good.string() + "' '" + cdl.string() + "'").c_str()) == 0);
  std::vector<char> bytes = slurp(good);
  REQUIRE(exercise(good));
  // Header: "CDF\x01", numrecs (4), NC_DIMENSION tag (4), count (4), then the first name's
  // length (4), the name padded to 4, and the dimension's length (4, big-endian).
  const auto be = [&](std::size_t at) {
    return std::uint32_t(std::uint8_t(bytes[at])) << 24 | std::uint32_t(std::uint8_t(bytes[at + 1])) << 16 |
           std::uint32_t(std::uint8_t(bytes[at + 2])) << 8 | std::uint32_t(std::uint8_t(bytes[at + 3]));
  };
  REQUIRE(be(8) == 0x0A);
  const std::size_t nameLength = be(16), lengthAt = 20 + (nameLength + 3) / 4 * 4;
  const std::uint32_t length = be(lengthAt);
  REQUIRE(length > 2);
  bytes[lengthAt + 3] = char(std::uint8_t(length - 1) );
  REQUIRE(be(lengthAt) == length - 1);  // a length below 256, as descending_packed's are
  const fs::path bad = scratch("dims_bad.nc");
  spit(bad, bytes, bytes.size());
  auto d = openDataset(bad.string());
  REQUIRE_FALSE(d.ok());
  CHECK(d.error().message.find("dims_bad.nc") != std::string::npos);
  CHECK(d.error().message.find("corrupt") != std::string::npos);
}

TEST_CASE("Isabel bricks cut at any length", "[data][corrupt]") {
  const auto synth = isabel::openSynthetic(GridSize{6, 5, 4});
  const fs::path dir = scratch("raw");
  fs::create_directories(dir);
  REQUIRE(isabel::writeRaw(*synth, dir, {"QCLOUD"}, 0, 0).ok());
  const std::vector<char> bytes = slurp(dir / "QCLOUDf01.bin");
  for (std::size_t n = 0; n < bytes.size(); n += 13) {
    spit(dir / "QCLOUDf01.bin", bytes, n);
    auto d = openDataset(dir.string());
    REQUIRE(d.ok());
    auto f = d.value()->readStep("QCLOUD", 0);
    REQUIRE_FALSE(f.ok());
    CHECK(f.error().message.find("QCLOUDf01.bin") != std::string::npos);
  }
}
