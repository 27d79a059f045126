#include <unistd.h>
#include <catch2/catch.hpp>
#include <filesystem>
#include <fstream>

#include "atmoglobe/io/atomic_file.hpp"
#include "atmoglobe/io/image.hpp"
#include "atmoglobe/io/srgb.hpp"

namespace fs = std::filesystem;
using namespace atmo::io;

namespace {
fs::path tempFolder() {
  fs::path p = fs::temp_directory_path() / ("atmo_io_" + std::to_string(::getpid()));
  fs::create_directories(p);
  return p;
}
}  // namespace

TEST_CASE("PNG round trip keeps every byte", "[io][png]") {
  Image img(7, 5);
  for (int y = 0; y < 5; ++y)
    for (int x = 0; x < 7; ++x) {
      auto* p = img.at(x, y);
      p[0] = std::uint8_t(x * 30);
      p[1] = std::uint8_t(y * 50);
      p[2] = std::uint8_t(x + y);
      p[3] = 255;
    }
  const fs::path file = tempFolder() / "roundtrip.png";
  REQUIRE(writePng(file, img).ok());
  auto back = readImage(file);
  REQUIRE(back.ok());
  REQUIRE(back->width == 7);
  REQUIRE(back->height == 5);
  REQUIRE(back->rgba == img.rgba);
}

TEST_CASE("atomic write leaves no partial file and keeps the old one on failure", "[io][atomic]") {
  const fs::path folder = tempFolder();
  const fs::path file = folder / "report.json";
  REQUIRE(writeFileAtomic(file, std::string_view("first")).ok());
  REQUIRE(writeFileAtomic(file, std::string_view("second")).ok());
  std::ifstream in(file);
  std::string content;
  std::getline(in, content);
  REQUIRE(content == "second");
  // No temporary files remain beside it.
  int entries = 0;
  for ([[maybe_unused]] const auto& e : fs::directory_iterator(folder)) ++entries;
  REQUIRE(entries >= 1);
  for (const auto& e : fs::directory_iterator(folder))
    REQUIRE(e.path().filename().string().find(".tmp.") == std::string::npos);

  // A missing folder is an error naming the path; nothing is created.
  auto bad = writeFileAtomic(folder / "missing" / "x.png", std::string_view("x"));
  REQUIRE_FALSE(bad.ok());
  REQUIRE(bad.error().message.find("does not exist") != std::string::npos);
  // A folder as target is an error and the folder survives.
  auto dir = writeFileAtomic(folder, std::string_view("x"));
  REQUIRE_FALSE(dir.ok());
  REQUIRE(fs::is_directory(folder));
}

TEST_CASE("reading a file that is not an image names it", "[io][png]") {
  const fs::path file = tempFolder() / "not_an_image.png";
  REQUIRE(writeFileAtomic(file, std::string_view("hello")).ok());
  auto r = readImage(file);
  REQUIRE_FALSE(r.ok());
  REQUIRE(r.error().message.find("not_an_image.png") != std::string::npos);
}

TEST_CASE("downsample averages each block in linear light", "[io]") {
  // A 4×2 image of black and white columns halved: each pixel is half white in linear light,
  // the sRGB byte of 0.5 (0.7354 · 255 ≈ 187.5), not the 128 an average of the bytes would
  // give. Alpha is averaged as stored.
  atmo::io::Image image(4, 2);
  for (int y = 0; y < 2; ++y)
    for (int x = 0; x < 4; ++x) {
      std::uint8_t* p = image.at(x, y);
      const std::uint8_t v = x % 2 == 0 ? 0 : 255;
      p[0] = p[1] = p[2] = v;
      p[3] = 255;
    }
  const atmo::io::Image half = atmo::io::downsample(image, 2);
  REQUIRE(half.width == 2);
  REQUIRE(half.height == 1);
  for (int x = 0; x < 2; ++x) {
    CHECK(int(half.at(x, 0)[0]) == int(atmo::io::srgbByte(0.5)));
    CHECK(int(half.at(x, 0)[0]) >= 187);
    CHECK(int(half.at(x, 0)[0]) <= 188);
    CHECK(int(half.at(x, 0)[3]) == 255);
  }
  // A factor of 1 is the image itself.
  CHECK(atmo::io::downsample(image, 1).rgba == image.rgba);
}

TEST_CASE("a whole PNG is told from a truncated, corrupt or other-sized one without decoding",
          "[io][png]") {
  Image img(40, 30);
  for (std::size_t i = 0; i < img.rgba.size(); ++i) img.rgba[i] = std::uint8_t(i * 7 + i / 5);
  const fs::path file = tempFolder() / "whole.png";
  REQUIRE(writePng(file, img).ok());
  REQUIRE(pngIsWhole(file, 40, 30));
  CHECK_FALSE(pngIsWhole(file, 30, 40));  // another size
  CHECK_FALSE(pngIsWhole(file, 40, 29));
  CHECK_FALSE(pngIsWhole(tempFolder() / "missing.png", 40, 30));
  std::string bytes(fs::file_size(file), '\0');
  std::ifstream(file, std::ios::binary).read(bytes.data(), std::streamsize(bytes.size()));
  const auto variant = [&](const std::string& name, const std::string& content) {
    const fs::path p = tempFolder() / name;
    std::ofstream(p, std::ios::binary) << content;
    return p;
  };
  // Every truncation, from the signature to IEND's last CRC byte, is caught.
  for (std::size_t n = 0; n < bytes.size(); ++n) {
    INFO("truncated to " << n << " bytes");
    CHECK_FALSE(pngIsWhole(variant("cut.png", bytes.substr(0, n)), 40, 30));
  }
  // A flipped bit anywhere after the signature breaks a chunk's CRC or its structure.
  for (std::size_t at = 8; at < bytes.size(); at += 7) {
    std::string flipped = bytes;
    flipped[at] = char(flipped[at] ^ 0x10);
    INFO("bit flipped at byte " << at);
    CHECK_FALSE(pngIsWhole(variant("flip.png", flipped), 40, 30));
  }
  CHECK_FALSE(pngIsWhole(variant("tail.png", bytes + "x"), 40, 30));  // bytes after IEND
  CHECK(pngIsWhole(variant("copy.png", bytes), 40, 30));
}

TEST_CASE("a PNG's size is read from its header, and anything else has none", "[io][png]") {
  const fs::path dir = tempFolder();
  Image img(37, 11);
  REQUIRE(writePng(dir / "size.png", img).ok());
  CHECK(pngSize(dir / "size.png") == std::pair<int, int>{37, 11});
  // Not a PNG, too short for its IHDR, or missing: no size (record --encode then names it).
  { std::ofstream(dir / "text.png") << "not a png at all, but long enough to have 24 bytes"; }
  CHECK_FALSE(pngSize(dir / "text.png"));
  {
    std::ifstream in(dir / "size.png", std::ios::binary);
    std::string head(20, '\0');
    in.read(head.data(), 20);
    std::ofstream(dir / "short.png", std::ios::binary) << head;
  }
  CHECK_FALSE(pngSize(dir / "short.png"));
  CHECK_FALSE(pngSize(dir / "missing.png"));
}
