#include "cli/outputs.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cctype>
#include <filesystem>

#include "atmoglobe/io/atomic_file.hpp"

namespace atmo::app {

namespace fs = std::filesystem;

std::string extensionOf(const std::string& path) {
  std::string e = fs::path(path).extension().string();
  std::transform(e.begin(), e.end(), e.begin(), [](unsigned char c) { return char(std::tolower(c)); });
  return e;
}

namespace {

bool hasExtension(const std::string& path, const std::string& extension) {
  return extensionOf(path) == extension;
}

// The same file: both exist and are one inode, or (not yet written) one resolved path.
bool sameFile(const std::string& a, const std::string& b) {
  std::error_code ec;
  if (fs::exists(a, ec) && fs::exists(b, ec)) return fs::equivalent(a, b, ec) && !ec;
  const fs::path ca = fs::weakly_canonical(a, ec);
  if (ec) return false;
  const fs::path cb = fs::weakly_canonical(b, ec);
  return !ec && ca == cb;
}

}  // namespace

Status checkOutputs(const std::vector<OutputFile>& outputs, const std::vector<std::string>& inputs) {
  for (std::size_t i = 0; i < outputs.size(); ++i) {
    const OutputFile& o = outputs[i];
    if (o.path.empty()) continue;
    if (!hasExtension(o.path, o.extension))
      return makeUsageError(fmt::format("{} {}: expected a file name ending in {} (atmoglobe "
                                        "writes that format)",
                                        o.option, o.path, o.extension));
    if (auto s = io::checkFileTarget(o.path); !s)
      return makeUsageError(fmt::format("{} {}", o.option, s.error().message));
    for (const std::string& in : inputs)
      if (!in.empty() && sameFile(o.path, in))
        return makeUsageError(fmt::format("{} {}: is an input of this command ({}); refusing to "
                                          "overwrite it",
                                          o.option, o.path, in));
    for (std::size_t j = 0; j < i; ++j)
      if (!outputs[j].path.empty() && sameFile(o.path, outputs[j].path))
        return makeUsageError(fmt::format("{} {}: is also the file of {}; expected two files",
                                          o.option, o.path, outputs[j].option));
  }
  return Ok{};
}

void WrittenFiles::remove() {
  for (const std::string& p : paths_) {
    std::error_code ec;
    fs::remove(p, ec);
  }
  paths_.clear();
}

}  // namespace atmo::app
