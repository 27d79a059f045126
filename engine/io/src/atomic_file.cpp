#include "atmoglobe/io/atomic_file.hpp"

#include <fcntl.h>
#include <fmt/format.h>
#include <sys/stat.h>
#include <unistd.h>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <string>

namespace atmo::io {

Status checkFileTarget(const std::filesystem::path& path) {
  namespace fs = std::filesystem;
  if (path.empty() || !path.has_filename())
    return makeError(fmt::format("'{}': expected a file name", path.string()));
  const fs::path folder = path.has_parent_path() ? path.parent_path() : fs::path(".");
  std::error_code ec;
  if (!fs::is_directory(folder, ec))
    return makeError(fmt::format("{}: folder '{}' does not exist", path.string(), folder.string()));
  const fs::file_status status = fs::status(path, ec);
  if (fs::is_directory(status))
    return makeError(fmt::format("{}: is a folder, expected a file name", path.string()));
  if (fs::exists(status) && !fs::is_regular_file(status))
    return makeError(fmt::format(
        "{}: is not a regular file (a device, FIFO or socket); refusing to replace it",
        path.string()));
  return Ok{};
}

Status writeFileAtomic(const std::filesystem::path& path, std::span<const unsigned char> bytes) {
  namespace fs = std::filesystem;
  if (auto s = checkFileTarget(path); !s) return s;
  const fs::path folder = path.has_parent_path() ? path.parent_path() : fs::path(".");

  std::string tmp = (folder / fmt::format(".{}.tmp.XXXXXX", path.filename().string())).string();
  const int fd = ::mkstemp(tmp.data());
  if (fd < 0)
    return makeError(fmt::format("{}: cannot create a file in '{}': {}", path.string(),
                                 folder.string(), std::strerror(errno)));
  std::size_t done = 0;
  while (done < bytes.size()) {
    const ssize_t n = ::write(fd, bytes.data() + done, bytes.size() - done);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) {
      const int err = errno;
      ::close(fd);
      ::unlink(tmp.c_str());
      return makeError(fmt::format("{}: write failed: {}", path.string(), std::strerror(err)));
    }
    done += std::size_t(n);
  }
  // mkstemp creates 0600; a picture or report should be readable like any other output file.
  const mode_t mask = ::umask(0);
  ::umask(mask);
  ::fchmod(fd, 0666 & ~mask);
  if (::fsync(fd) != 0 || ::close(fd) != 0) {
    const int err = errno;
    ::unlink(tmp.c_str());
    return makeError(fmt::format("{}: flush failed: {}", path.string(), std::strerror(err)));
  }
  if (std::rename(tmp.c_str(), path.c_str()) != 0) {
    const int err = errno;
    ::unlink(tmp.c_str());
    return makeError(fmt::format("{}: rename failed: {}", path.string(), std::strerror(err)));
  }
  return Ok{};
}

Status writeFileAtomic(const std::filesystem::path& path, std::string_view text) {
  return writeFileAtomic(
      path, std::span(reinterpret_cast<const unsigned char*>(text.data()), text.size()));
}

}  // namespace atmo::io
