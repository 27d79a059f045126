#include <unistd.h>
#include <zlib.h>
#include <catch2/catch.hpp>
#include <cmath>
#include <filesystem>
#include <fstream>

#include "atmoglobe/data/isabel.hpp"
#include "fields.hpp"

namespace fs = std::filesystem;
using namespace atmo::data;

namespace {

fs::path freshFolder(const std::string& name) {
  const fs::path p = fs::temp_directory_path() / ("atmo_raw_" + std::to_string(::getpid())) / name;
  fs::remove_all(p);
  fs::create_directories(p);
  return p;
}

void gzipFile(const fs::path& from, const fs::path& to) {
  std::ifstream in(from, std::ios::binary);
  std::vector<char> bytes((std::istreambuf_iterator<char>(in)), {});
  gzFile gz = gzopen(to.c_str(), "wb1");
  gzwrite(gz, bytes.data(), unsigned(bytes.size()));
  gzclose(gz);
}

const GridSize kGrid{40, 30, 12};

}  // namespace

TEST_CASE("raw bricks round-trip exactly, plain and gzip", "[data][raw]") {
  const auto synth = isabel::openSynthetic(kGrid);
  const fs::path dir = freshFolder("roundtrip");
  REQUIRE(isabel::writeRaw(*synth, dir, {"QCLOUD", "TC"}, 2, 4).ok());
  REQUIRE(fs::file_size(dir / "QCLOUDf03.bin") == 40 * 30 * 12 * 4);
  // Big-endian 1.0e35 (79 9a 13 0c) below ground: the grid's first voxel (83°W 23.7°N, 35 m)
  // is in Florida's interior, so it is land.
  {
    std::ifstream in(dir / "TCf03.bin", std::ios::binary);
    unsigned char b[4] = {0, 0, 0, 0};
    in.read(reinterpret_cast<char*>(b), 4);
    REQUIRE(b[0] == 0x79);
    REQUIRE(b[1] == 0x9a);
    REQUIRE(b[2] == 0x13);
    REQUIRE(b[3] == 0x0c);
  }
  gzipFile(dir / "TCf05.bin", dir / "TCf05.bin.gz");
  fs::remove(dir / "TCf05.bin");

  auto opened = isabel::openRawFolder(dir);
  REQUIRE(opened.ok());
  const Dataset& d = *opened.value();
  REQUIRE(d.time().size() == 3);
  REQUIRE(d.timeLabels().front() == "hour 03");
  REQUIRE(d.longitude().size() == 40);
  REQUIRE(d.variables().size() == 2);
  REQUIRE(d.variable("TC").value()->units == "degC");
  atmo::test::requireSameField(d.readStep("QCLOUD", 0).value(),
                               synth->readStep("QCLOUD", 2).value());
  atmo::test::requireSameField(d.readStep("TC", 2).value(),
                               synth->readStep("TC", 4).value());  // from .gz
  REQUIRE(computeStats(d.readStep("TC", 0).value()).missingFraction > 0.0);
}

TEST_CASE("a raw folder with U and V serves the horizontal wind speed wspd", "[data][raw]") {
  const auto synth = isabel::openSynthetic(kGrid);
  const fs::path dir = freshFolder("wspd");
  REQUIRE(isabel::writeRaw(*synth, dir, {"U", "V", "W"}, 0, 1).ok());
  auto opened = isabel::openRawFolder(dir);
  REQUIRE(opened.ok());
  const Dataset& d = *opened.value();
  REQUIRE(d.variable("wspd").ok());
  REQUIRE(d.variable("wspd").value()->units == "m/s");
  const Field u = d.readStep("U", 1).value(), v = d.readStep("V", 1).value();
  const Field s = d.readStep("wspd", 1).value();
  REQUIRE(s.values.size() == u.values.size());
  std::size_t missing = 0;
  for (std::size_t i = 0; i < s.values.size(); ++i) {
    if (std::isnan(u.values[i]) || std::isnan(v.values[i])) {
      REQUIRE(std::isnan(s.values[i]));  // below ground in either: missing
      ++missing;
      continue;
    }
    // float hypot of the two stored floats: exact to one rounding (half an ulp, 6e-8 relative).
    const double a = double(u.values[i]), b = double(v.values[i]);
    const double want = std::sqrt(a * a + b * b);
    REQUIRE(double(s.values[i]) == Approx(want).epsilon(1e-7));
  }
  REQUIRE(missing > 0);  // the synthetic terrain puts some of the grid below ground
  // Without V there is no wind speed to derive.
  fs::remove(dir / "Vf01.bin");
  fs::remove(dir / "Vf02.bin");
  REQUIRE_FALSE(isabel::openRawFolder(dir).value()->variable("wspd").ok());
}

TEST_CASE("1.0e35 and non-finite values in a file read as missing", "[data][raw]") {
  const fs::path dir = freshFolder("markers");
  std::ofstream grid(dir / "isabel-grid.txt");
  grid << "2 2 2\n";
  grid.close();
  // Big-endian float32: 1.0, 1.0e35, NaN, +inf, -2.5, 1.0e30, 0, 3.
  const unsigned char bytes[] = {0x3f, 0x80, 0,    0, 0x79, 0x9a, 0x13, 0x0c, 0x7f, 0xc0, 0,
                                 0,    0x7f, 0x80, 0, 0,    0xc0, 0x20, 0,    0,    0x71, 0x49,
                                 0xf2, 0xca, 0,    0, 0,    0,    0x40, 0x40, 0,    0};
  std::ofstream out(dir / "Wf01.bin", std::ios::binary);
  out.write(reinterpret_cast<const char*>(bytes), sizeof bytes);
  out.close();
  const Field f = isabel::openRawFolder(dir).value()->readStep("W", 0).value();
  REQUIRE(f.values[0] == 1.0f);
  REQUIRE(std::isnan(f.values[1]));
  REQUIRE(std::isnan(f.values[2]));
  REQUIRE(std::isnan(f.values[3]));
  REQUIRE(f.values[4] == -2.5f);
  REQUIRE(std::isnan(f.values[5]));
  REQUIRE(f.values[6] == 0.0f);
  REQUIRE(f.values[7] == 3.0f);
}

TEST_CASE("bad raw input: one clear error each", "[data][raw][errors]") {
  const auto synth = isabel::openSynthetic(kGrid);
  const fs::path dir = freshFolder("bad");
  REQUIRE(isabel::writeRaw(*synth, dir, {"QRAIN"}, 0, 1).ok());

  SECTION("truncated .bin") {
    fs::resize_file(dir / "QRAINf01.bin", 1000);
    auto r = isabel::openRawFolder(dir).value()->readStep("QRAIN", 0);
    REQUIRE_FALSE(r.ok());
    REQUIRE(r.error().message.find("QRAINf01.bin") != std::string::npos);
    REQUIRE(r.error().message.find("only 1000 bytes") != std::string::npos);
    REQUIRE(r.error().message.find("40x30x12") != std::string::npos);
  }
  SECTION("file too long") {
    std::ofstream(dir / "QRAINf02.bin", std::ios::app) << "extra";
    auto r = isabel::openRawFolder(dir).value()->readStep("QRAIN", 1);
    REQUIRE_FALSE(r.ok());
    REQUIRE(r.error().message.find("more than") != std::string::npos);
  }
  SECTION("truncated .gz") {
    gzipFile(dir / "QRAINf01.bin", dir / "QRAINf01.bin.gz");
    fs::remove(dir / "QRAINf01.bin");
    fs::resize_file(dir / "QRAINf01.bin.gz", fs::file_size(dir / "QRAINf01.bin.gz") / 2);
    auto r = isabel::openRawFolder(dir).value()->readStep("QRAIN", 0);
    REQUIRE_FALSE(r.ok());
    REQUIRE(r.error().message.find("QRAINf01.bin.gz") != std::string::npos);
  }
  SECTION("not gzip at all") {
    std::ofstream(dir / "Uf01.bin.gz") << "this is not gzip";
    auto r = isabel::openRawFolder(dir).value()->readStep("U", 0);
    REQUIRE_FALSE(r.ok());
    REQUIRE(r.error().message.find("Uf01.bin.gz") != std::string::npos);
  }
  SECTION("missing step of a partial set") {
    std::ofstream(dir / "Vf02.bin") << "x";
    auto d = isabel::openRawFolder(dir).value();
    auto r = d->readStep("V", 0);
    REQUIRE_FALSE(r.ok());
    REQUIRE(r.error().message.find("Vf01.bin") != std::string::npos);
  }
  SECTION("unknown variable lists the valid ones") {
    auto r = isabel::openRawFolder(dir).value()->readStep("QSNOW", 0);
    REQUIRE_FALSE(r.ok());
    REQUIRE(r.error().message.find("QRAIN") != std::string::npos);
  }
  SECTION("bad grid file") {
    std::ofstream(dir / "isabel-grid.txt") << "40 thirty 12";
    auto r = isabel::openRawFolder(dir);
    REQUIRE_FALSE(r.ok());
    REQUIRE(r.error().message.find("isabel-grid.txt") != std::string::npos);
  }
}

TEST_CASE("opening: empty folder, missing path, NetCDF not yet", "[data][open][errors]") {
  const fs::path empty = freshFolder("empty");
  auto e = openDataset(empty.string());
  REQUIRE_FALSE(e.ok());
  REQUIRE(e.error().message.find("no Isabel files") != std::string::npos);
  auto m = openDataset("/no/such/thing.nc");
  REQUIRE_FALSE(m.ok());
  REQUIRE(m.error().message.find("/no/such/thing.nc") != std::string::npos);
  REQUIRE_FALSE(openDataset("synthetic:nothing").ok());
  REQUIRE(openDataset("synthetic:isabel", {GridSize{8, 8, 4}}).ok());
}
