#pragma once
/** @file
 * The sRGB transfer curve (IEC 61966-2-1), in double precision: the one definition the reference
 * renderer, the transfer functions and the GPU's encoding table share.
 */
#include <algorithm>
#include <cmath>
#include <cstdint>

namespace atmo::io {

/** @brief Linear 0…1 (clamped) to sRGB-encoded 0…1. */
inline double srgbEncode(double linear) {
  const double c = std::clamp(linear, 0.0, 1.0);
  return c <= 0.0031308 ? 12.92 * c : 1.055 * std::pow(c, 1.0 / 2.4) - 0.055;
}

/** @brief sRGB-encoded 0…1 to linear. */
inline double srgbDecode(double encoded) {
  return encoded <= 0.04045 ? encoded / 12.92 : std::pow((encoded + 0.055) / 1.055, 2.4);
}

/** @brief The 8-bit code of a linear value: the encoded value rounded to nearest. */
inline std::uint8_t srgbByte(double linear) {
  return std::uint8_t(std::lround(srgbEncode(linear) * 255.0));
}

}  // namespace atmo::io
