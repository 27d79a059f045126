#pragma once
/** @file Files written so that a reader never sees half of one: temp file beside it, then rename.
 */
#include <filesystem>
#include <span>
#include <string_view>

#include "atmoglobe/core/result.hpp"

namespace atmo::io {

/**
 * @brief Writes bytes to @p path atomically: a temporary file in the same folder is written,
 * flushed and renamed over the target, so a failure leaves any previous file untouched and no
 * partial file behind. The folder must exist.
 */
Status writeFileAtomic(const std::filesystem::path& path, std::span<const unsigned char> bytes);
/** @brief Text overload of writeFileAtomic. */
Status writeFileAtomic(const std::filesystem::path& path, std::string_view text);

}  // namespace atmo::io
