#include "netcdf_file.hpp"

#include <fmt/format.h>
#include <netcdf.h>
#include <sys/resource.h>
#include <sys/statvfs.h>
#include <unistd.h>

#include <cstdlib>

namespace atmo::data {

AtomicNetcdfFile::AtomicNetcdfFile(std::filesystem::path file) : file_(std::move(file)) {
  const auto folder = file_.has_parent_path() ? file_.parent_path() : std::filesystem::path(".");
  tmp_ = folder / fmt::format(".{}.tmp.{}", file_.filename().string(), ::getpid());
}

AtomicNetcdfFile::~AtomicNetcdfFile() {
  if (nc_ >= 0) (void)nc_close(nc_);  // an abandoned file: its status no longer matters
  std::error_code ec;
  if (!committed_) std::filesystem::remove(tmp_, ec);
}

Status AtomicNetcdfFile::create(std::uintmax_t bytes) {
  const char* skip = std::getenv("ATMOGLOBE_SKIP_SPACE_CHECK");
  if (skip == nullptr || std::string(skip) != "1") {
    const double mb = 1024.0 * 1024.0;
    struct statvfs fs {};
    const auto folder = tmp_.parent_path();
    if (::statvfs(folder.c_str(), &fs) == 0) {
      const std::uintmax_t free = std::uintmax_t(fs.f_bavail) * std::uintmax_t(fs.f_frsize);
      if (bytes > free)
        return makeError(fmt::format("{}: needs up to {:.1f} MB, the disk has {:.1f} MB free; "
                                     "expected room for the whole file before it is written",
                                     file_.string(), double(bytes) / mb, double(free) / mb));
    }
    struct rlimit limit {};
    if (::getrlimit(RLIMIT_FSIZE, &limit) == 0 && limit.rlim_cur != RLIM_INFINITY &&
        bytes > std::uintmax_t(limit.rlim_cur))
      return makeError(fmt::format("{}: needs up to {:.1f} MB, this process may write files of "
                                   "at most {:.1f} MB (ulimit -f)",
                                   file_.string(), double(bytes) / mb,
                                   double(limit.rlim_cur) / mb));
  }
  guard_ = std::make_unique<io::InterruptGuard>(tmp_.string());
  return check(nc_create(tmp_.c_str(), NC_CLOBBER | NC_NETCDF4, &nc_), "cannot create");
}

Status AtomicNetcdfFile::check(int status, const std::string& what) const {
  if (status == NC_NOERR) return Ok{};
  return makeError(fmt::format("{}: {}: {}", file_.string(), what, nc_strerror(status)));
}

Status AtomicNetcdfFile::text(int var, const char* name, const std::string& value) {
  return check(nc_put_att_text(nc_, var, name, value.size(), value.c_str()),
               std::string("cannot write attribute ") + name);
}

Status AtomicNetcdfFile::commit() {
  const int status = nc_close(nc_);
  nc_ = -1;
  if (auto s = check(status, "cannot finish"); !s) return s;
  std::error_code ec;
  std::filesystem::rename(tmp_, file_, ec);
  if (ec)
    return makeError(fmt::format("{}: cannot rename into place: {}", file_.string(), ec.message()));
  committed_ = true;
  return Ok{};
}

}  // namespace atmo::data
