#pragma once
// Private to engine/data: one NetCDF-4 file being written to a temporary path next to its
// target, every call checked, the temporary file removed on any failure and renamed over the
// target only when complete (so a failed write leaves nothing, and never half a file). Every
// call is made holding data::netcdfMutex() (the caller takes it).
#include <cstdint>
#include <filesystem>
#include <memory>
#include <string>

#include "atmoglobe/core/result.hpp"
#include "atmoglobe/io/interrupt.hpp"

namespace atmo::data {

class AtomicNetcdfFile {
 public:
  explicit AtomicNetcdfFile(std::filesystem::path file);
  AtomicNetcdfFile(const AtomicNetcdfFile&) = delete;
  AtomicNetcdfFile& operator=(const AtomicNetcdfFile&) = delete;
  ~AtomicNetcdfFile();

  /**
   * Creates the temporary file (NetCDF-4), first checking that @p bytes (an upper bound of the
   * finished file's size) fit: the disk's free space for this user and the process's file-size
   * limit (ulimit -f). A file that cannot fit is refused before anything is written.
   * $ATMOGLOBE_SKIP_SPACE_CHECK=1 skips the check (tests of a write that fails late).
   */
  Status create(std::uintmax_t bytes);
  /** The open file's NetCDF id. */
  int id() const { return nc_; }
  /** A NetCDF-C status as an error naming the target file and @p what failed. */
  Status check(int status, const std::string& what) const;
  /** A text attribute of variable @p var (NC_GLOBAL: the file's). */
  Status text(int var, const char* name, const std::string& value);
  /** Closes the file and renames it over the target. */
  Status commit();

 private:
  std::filesystem::path file_, tmp_;
  int nc_ = -1;
  bool committed_ = false;
  // Interrupted while writing (Ctrl-C): the temporary file goes (atmoglobe/io/interrupt.hpp).
  std::unique_ptr<io::InterruptGuard> guard_;
};

}  // namespace atmo::data
