#pragma once
// The files one command writes, checked together before any work starts, and removed again when
// the command fails after writing some: a failed command leaves nothing, and no command can
// destroy a device, an input or another of its own outputs.
#include <string>
#include <vector>

#include "atmoglobe/core/result.hpp"

namespace atmo::app {

/** One output: the option that names it, its path, and the extension its format needs. */
struct OutputFile {
  std::string option;
  std::string path;
  std::string extension;  ///< ".png", ".json"
};

/** The extension of @p path, lower case, with its dot (".png"; empty where it has none). */
std::string extensionOf(const std::string& path);

/**
 * Checks every output: a file name with @p extension (any case), in a folder that exists, absent
 * or a regular file, not the same file as any of @p inputs (by device and inode) and not the
 * same as another output. Empty paths are outputs not asked for. Errors are usage errors (exit 2)
 * naming the option.
 */
Status checkOutputs(const std::vector<OutputFile>& outputs, const std::vector<std::string>& inputs);

/** Files a command has written so far; remove() takes them away again after a failure. */
class WrittenFiles {
 public:
  void add(const std::string& path) { paths_.push_back(path); }
  /** Removes every file added (a failed command leaves nothing behind). */
  void remove();

 private:
  std::vector<std::string> paths_;
};

}  // namespace atmo::app
