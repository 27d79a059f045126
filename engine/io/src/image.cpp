#include "atmoglobe/io/image.hpp"

#include <zlib.h>

#include <array>
#include <cmath>
#include <cstring>
#include <fstream>

#include "atmoglobe/io/srgb.hpp"

#include <fmt/format.h>
#include <stb_image.h>
#include <stb_image_write.h>

#include "atmoglobe/io/atomic_file.hpp"

namespace atmo::io {

namespace {
void appendBytes(void* context, void* data, int size) {
  auto* out = static_cast<std::vector<unsigned char>*>(context);
  const auto* bytes = static_cast<const unsigned char*>(data);
  out->insert(out->end(), bytes, bytes + size);
}
}  // namespace

Status writePng(const std::filesystem::path& path, const Image& image) {
  if (image.width <= 0 || image.height <= 0 ||
      image.rgba.size() != std::size_t(image.width) * std::size_t(image.height) * 4u)
    return makeError(
        fmt::format("{}: image is empty or its pixel buffer has the wrong size", path.string()));
  std::vector<unsigned char> encoded;
  if (stbi_write_png_to_func(appendBytes, &encoded, image.width, image.height, 4, image.rgba.data(),
                             image.width * 4) == 0)
    return makeError(fmt::format("{}: PNG encoding failed", path.string()));
  return writeFileAtomic(path, encoded);
}

std::optional<std::pair<int, int>> imageSize(const std::filesystem::path& path) {
  int w = 0, h = 0, channels = 0;
  if (stbi_info(path.c_str(), &w, &h, &channels) == 0) return std::nullopt;
  return std::pair{w, h};
}

Result<Image> readImage(const std::filesystem::path& path) {
  int w = 0, h = 0, channels = 0;
  unsigned char* data = stbi_load(path.c_str(), &w, &h, &channels, 4);
  if (data == nullptr)
    return makeError(
        fmt::format("{}: cannot read image: {}", path.string(), stbi_failure_reason()));
  Image image(w, h);
  std::copy(data, data + image.rgba.size(), image.rgba.begin());
  stbi_image_free(data);
  return image;
}

Image downsample(const Image& image, int factor) {
  if (factor <= 1) return image;
  Image out(image.width / factor, image.height / factor);
  const double n = double(factor * factor);
  for (int y = 0; y < out.height; ++y)
    for (int x = 0; x < out.width; ++x) {
      double sum[4] = {0.0, 0.0, 0.0, 0.0};
      for (int dy = 0; dy < factor; ++dy)
        for (int dx = 0; dx < factor; ++dx) {
          const std::uint8_t* p = image.at(x * factor + dx, y * factor + dy);
          for (int c = 0; c < 3; ++c) sum[c] += srgbDecode(double(p[c]) / 255.0);
          sum[3] += double(p[3]);
        }
      std::uint8_t* q = out.at(x, y);
      for (int c = 0; c < 3; ++c) q[c] = srgbByte(sum[c] / n);
      q[3] = std::uint8_t(std::lround(sum[3] / n));
    }
  return out;
}

namespace {

constexpr std::array<unsigned char, 8> kPngSignature = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n'};

std::uint32_t bigEndian32(const unsigned char* p) {
  return (std::uint32_t(p[0]) << 24) | (std::uint32_t(p[1]) << 16) | (std::uint32_t(p[2]) << 8) |
         std::uint32_t(p[3]);
}

}  // namespace

std::optional<std::pair<int, int>> pngSize(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  unsigned char h[24] = {0};
  if (!in.read(reinterpret_cast<char*>(h), 24) || std::memcmp(h, kPngSignature.data(), 8) != 0 ||
      std::memcmp(h + 12, "IHDR", 4) != 0)
    return std::nullopt;
  return std::pair<int, int>{int(bigEndian32(h + 16)), int(bigEndian32(h + 20))};
}

bool pngIsWhole(const std::filesystem::path& path, int width, int height) {
  std::error_code ec;
  const auto size = std::filesystem::file_size(path, ec);
  std::ifstream in(path, std::ios::binary);
  if (ec || !in) return false;
  std::vector<unsigned char> bytes(size);
  if (!in.read(reinterpret_cast<char*>(bytes.data()), std::streamsize(size))) return false;
  if (bytes.size() < kPngSignature.size() ||
      std::memcmp(bytes.data(), kPngSignature.data(), 8) != 0)
    return false;
  const auto be32 = [&](std::size_t at) { return bigEndian32(bytes.data() + at); };
  std::size_t at = kPngSignature.size();
  bool first = true;
  while (at + 12 <= bytes.size()) {
    const std::size_t length = be32(at);
    if (length > bytes.size() - at - 12) return false;  // truncated inside the chunk
    const unsigned char* type = bytes.data() + at + 4;
    // The CRC covers the type and the data.
    const uLong crc = ::crc32(::crc32(0L, Z_NULL, 0), type, uInt(length + 4));
    if (crc != be32(at + 8 + length)) return false;
    if (first) {
      if (std::memcmp(type, "IHDR", 4) != 0 || length != 13) return false;
      if (be32(at + 8) != std::uint32_t(width) || be32(at + 12) != std::uint32_t(height))
        return false;
      first = false;
    }
    at += 12 + length;
    if (std::memcmp(type, "IEND", 4) == 0) return at == bytes.size();
  }
  return false;  // ended before IEND
}

}  // namespace atmo::io
