#include "netcdf_file.hpp"

#include <fmt/format.h>
#include <netcdf.h>
#include <unistd.h>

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

Status AtomicNetcdfFile::create() {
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
