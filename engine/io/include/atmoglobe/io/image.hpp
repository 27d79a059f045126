#pragma once
/** @file 8-bit RGBA images, top row first, and their PNG encoding. */
#include <cstdint>
#include <filesystem>
#include <optional>
#include <utility>
#include <vector>

#include "atmoglobe/core/result.hpp"

namespace atmo::io {

/** @brief An sRGB-encoded 8-bit RGBA image, rows top to bottom. */
struct Image {
  int width = 0;
  int height = 0;
  std::vector<std::uint8_t> rgba;  ///< width·height·4 bytes

  Image() = default;
  Image(int w, int h) : width(w), height(h), rgba(std::size_t(w) * std::size_t(h) * 4u, 0) {}

  /** @brief Pointer to the 4 bytes of pixel (x, y), y counted from the top. */
  std::uint8_t* at(int x, int y) {
    return &rgba[(std::size_t(y) * std::size_t(width) + std::size_t(x)) * 4u];
  }
  const std::uint8_t* at(int x, int y) const {
    return &rgba[(std::size_t(y) * std::size_t(width) + std::size_t(x)) * 4u];
  }
};

/** @brief @p image shrunk by a whole @p factor (≥ 1, dividing both sides), each pixel the mean
 * of its factor × factor block in linear light (sRGB decoded, averaged, encoded). */
Image downsample(const Image& image, int factor);

/** @brief Encodes @p image as PNG and writes it atomically (see writeFileAtomic). */
Status writePng(const std::filesystem::path& path, const Image& image);
/** @brief A PNG's or JPEG's width and height from its header, decoding nothing; empty when
 * @p path is neither. */
std::optional<std::pair<int, int>> imageSize(const std::filesystem::path& path);
/** @brief Reads a PNG or JPEG file into RGBA8; the error names the file and the problem. */
Result<Image> readImage(const std::filesystem::path& path);
/**
 * @brief True when @p path is a whole PNG of @p width × @p height: the signature, an IHDR of
 * that size first, every chunk's CRC right, and IEND last with nothing after it. Reads the
 * bytes but decodes nothing (a resumed recording checks every frame already there: a 4K frame
 * is ~8 MB of pixels to inflate, its CRCs a fraction of that).
 */
bool pngIsWhole(const std::filesystem::path& path, int width, int height);
/** @brief A PNG's width and height from its header (the signature and IHDR), decoding
 * nothing; empty when @p path is not a PNG. */
std::optional<std::pair<int, int>> pngSize(const std::filesystem::path& path);

}  // namespace atmo::io
