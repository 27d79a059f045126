#pragma once
/** @file Files written so that a reader never sees half of one: temp file beside it, then rename.
 */
#include <filesystem>
#include <span>
#include <string_view>

#include "atmoglobe/core/result.hpp"

namespace atmo::io {

/**
 * @brief Whether @p path can be written as a file: a name is given, its folder exists, and it
 * is absent or a regular file. A device, FIFO, socket or folder is refused: the rename of an
 * atomic write would replace it (as root, /dev/full itself).
 */
Status checkFileTarget(const std::filesystem::path& path);

/**
 * @brief Writes bytes to @p path atomically (after checkFileTarget): a temporary file in the same folder is written,
 * flushed and renamed over the target, so a failure leaves any previous file untouched and no
 * partial file behind. The folder must exist.
 */
Status writeFileAtomic(const std::filesystem::path& path, std::span<const unsigned char> bytes);
/** @brief Text overload of writeFileAtomic. */
Status writeFileAtomic(const std::filesystem::path& path, std::string_view text);

}  // namespace atmo::io
