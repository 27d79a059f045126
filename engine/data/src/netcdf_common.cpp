#include "netcdf_common.hpp"

#include "atmoglobe/core/parse.hpp"
#include "atmoglobe/data/netcdf_lock.hpp"

#include <fmt/format.h>
#include <hdf5.h>

#include <signal.h>
#include <sys/wait.h>
#include <fcntl.h>
#include <poll.h>
#include <unistd.h>

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <climits>
#include <chrono>
#include <cstdlib>
#include <fstream>

namespace atmo::data {

std::string lower(std::string s) {
  std::transform(s.begin(), s.end(), s.begin(),
                 [](unsigned char c) { return char(std::tolower(c)); });
  return s;
}

std::optional<std::string> textAttribute(int group, int var, const char* name) {
  nc_type type;
  std::size_t len = 0;
  if (nc_inq_att(group, var, name, &type, &len) != NC_NOERR) return std::nullopt;
  std::string s;
  if (type == NC_CHAR) {
    s.assign(len, '\0');
    if (nc_get_att_text(group, var, name, s.data()) != NC_NOERR) return std::nullopt;
  } else if (type == NC_STRING && len > 0 && len < (1u << 16)) {
    // netCDF-4's variable-length strings (what netCDF4-python and xarray write, `string
    // units = "hPa"`): one string, or several joined by a space.
    std::vector<char*> strings(len, nullptr);
    if (nc_get_att_string(group, var, name, strings.data()) != NC_NOERR) return std::nullopt;
    for (std::size_t i = 0; i < len; ++i) {
      if (i) s += ' ';
      if (strings[i]) s += strings[i];
    }
    nc_free_string(len, strings.data());
  } else {
    return std::nullopt;
  }
  while (!s.empty() && (s.back() == '\0' || s.back() == ' ')) s.pop_back();
  return s;
}

std::vector<double> numberAttribute(int group, int var, const char* name) {
  nc_type type;
  std::size_t len = 0;
  if (nc_inq_att(group, var, name, &type, &len) != NC_NOERR || type == NC_CHAR ||
      type == NC_STRING || len == 0)
    return {};
  std::vector<double> v(len);
  if (nc_get_att_double(group, var, name, v.data()) != NC_NOERR) return {};
  return v;
}

bool findVariable(int group, const std::string& name, int& foundGroup, int& foundVar) {
  for (int g = group;;) {
    if (nc_inq_varid(g, name.c_str(), &foundVar) == NC_NOERR) {
      foundGroup = g;
      return true;
    }
    int parent = -1;
    if (nc_inq_grp_parent(g, &parent) != NC_NOERR) return false;
    g = parent;
  }
}

void prepareNetcdfProcess() { (void)H5dont_atexit(); }

void quietNetcdfThread() {
  const std::lock_guard lock(netcdfMutex());
  (void)H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
}

std::recursive_mutex& netcdfMutex() {
  static std::recursive_mutex mutex;
  return mutex;
}

bool isHdf5File(const std::string& path) {
  static const char signature[8] = {'\x89', 'H', 'D', 'F', '\r', '\n', '\x1a', '\n'};
  char head[8] = {};
  std::ifstream in(path, std::ios::binary);
  return in.read(head, 8) && std::equal(head, head + 8, signature);
}

namespace {

// Everything the reader's scan reads, read and thrown away (in the probe's child).
void readAllMetadata(int group) {
  int nvars = 0, ngroups = 0, ndims = 0;
  nc_inq_dimids(group, &ndims, nullptr, 1);
  std::vector<int> dims(std::size_t(std::max(ndims, 0)));
  if (ndims > 0) nc_inq_dimids(group, &ndims, dims.data(), 1);
  for (int d : dims) {
    char name[NC_MAX_NAME + 1] = {0};
    std::size_t len = 0;
    nc_inq_dim(group, d, name, &len);
  }
  nc_inq_nvars(group, &nvars);
  for (int v = -1; v < nvars; ++v) {  // -1: the group's own (global) attributes
    char name[NC_MAX_NAME + 1] = {0};
    nc_type type = NC_NAT;
    int vdims = 0, natts = 0;
    int vdim[NC_MAX_VAR_DIMS] = {0};
    if (v >= 0 && nc_inq_var(group, v, name, &type, &vdims, vdim, &natts) != NC_NOERR) continue;
    if (v < 0 && nc_inq_natts(group, &natts) != NC_NOERR) continue;
    for (int a = 0; a < natts; ++a) {
      char att[NC_MAX_NAME + 1] = {0};
      nc_type at = NC_NAT;
      std::size_t len = 0;
      if (nc_inq_attname(group, v, a, att) != NC_NOERR || nc_inq_att(group, v, att, &at, &len) != NC_NOERR || len > (1u << 24))
        continue;
      if (at == NC_STRING) {
        std::vector<char*> s(len, nullptr);
        if (nc_get_att_string(group, v, att, s.data()) == NC_NOERR) nc_free_string(len, s.data());
      } else if (at == NC_CHAR) {
        std::vector<char> s(len + 1);
        nc_get_att_text(group, v, att, s.data());
      } else {
        std::vector<double> x(len + 1);
        nc_get_att_double(group, v, att, x.data());
      }
    }
    std::size_t len = 0;
    if (v >= 0 && vdims == 1 && nc_inq_dimlen(group, vdim[0], &len) == NC_NOERR && len < (1u << 24)) {
      std::vector<double> values(len + 1);
      nc_get_var_double(group, v, values.data());
    }
  }
  nc_inq_grps(group, &ngroups, nullptr);
  std::vector<int> groups(std::size_t(std::max(ngroups, 0)));
  if (ngroups > 0) nc_inq_grps(group, nullptr, groups.data());
  for (int g : groups) readAllMetadata(g);
}

}  // namespace

double probeTimeoutSeconds() {
  const char* text = std::getenv("ATMOGLOBE_NETCDF4_PROBE_SECONDS");
  const auto seconds = text != nullptr ? parseNumber(text) : std::nullopt;
  return seconds && *seconds > 0.0 ? *seconds : 20.0;
}

Status probeNetcdf4(const std::string& path, double timeoutSeconds) {
  // The child holds the write end of this pipe until it ends, however it ends; the parent
  // waits for the read end to close, so it learns of the end at once rather than by polling.
  int alive[2] = {-1, -1};
  if (::pipe2(alive, O_CLOEXEC) != 0) return Ok{};  // no descriptors to spare: open it in the process
  const pid_t pid = ::fork();
  if (pid < 0) {  // no child to spare: open it in the process, as before
    ::close(alive[0]);
    ::close(alive[1]);
    return Ok{};
  }
  if (pid == 0) {
    ::close(alive[0]);
    // A crash in here must end this child plainly, whatever handlers the parent installed (a
    // sanitizer's, a fuzzer's): the parent reads it from the exit status.
    for (int sig : {SIGSEGV, SIGBUS, SIGFPE, SIGILL, SIGABRT}) ::signal(sig, SIG_DFL);
    // Whatever it would print (HDF5's error stack, a sanitizer's report of the library's own
    // fault) is not the user's to read: the parent says it in one line.
    if (const int null = ::open("/dev/null", O_WRONLY); null >= 0) {
      ::dup2(null, STDERR_FILENO);
      ::dup2(null, STDOUT_FILENO);
      ::close(null);
    }
    int id = -1;
    if (nc_open(path.c_str(), NC_NOWRITE, &id) == NC_NOERR) {
      readAllMetadata(id);
      nc_close(id);
    }
    ::_exit(0);  // no atexit handlers, no flush of the parent's buffers
  }
  ::close(alive[1]);
  const auto deadline = std::chrono::steady_clock::now() +
                        std::chrono::duration_cast<std::chrono::steady_clock::duration>(
                            std::chrono::duration<double>(timeoutSeconds));
  bool ended = false;
  for (;;) {
    const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(
                          deadline - std::chrono::steady_clock::now()).count();
    if (left <= 0) break;
    pollfd fd{alive[0], POLLIN, 0};
    const int ready = ::poll(&fd, 1, int(std::min<long long>(left, INT_MAX)));
    if (ready < 0 && errno == EINTR) continue;
    if (ready < 0) break;
    if (ready > 0) {  // the child never writes: readable means its end closed (it ended)
      ended = true;
      break;
    }
  }
  ::close(alive[0]);
  int status = 0;
  if (!ended) {
    ::kill(pid, SIGKILL);
    ::waitpid(pid, &status, 0);
    return makeError(fmt::format(
        "{}: corrupt netCDF-4 file: the HDF5 library did not finish reading its metadata in "
        "{:.0f} s (it loops on it)",
        path, timeoutSeconds));
  }
  while (::waitpid(pid, &status, 0) < 0 && errno == EINTR) {
  }
  if (WIFSIGNALED(status))
    return makeError(fmt::format(
        "{}: corrupt netCDF-4 file: the HDF5 library crashed reading its metadata (signal {})",
        path, WTERMSIG(status)));
  // The child exits 0 once it has read everything; anything else ended it early (a sanitizer
  // that found the library corrupting memory exits 1).
  if (WIFEXITED(status) && WEXITSTATUS(status) != 0)
    return makeError(fmt::format(
        "{}: corrupt netCDF-4 file: the HDF5 library failed reading its metadata (exit {})",
        path, WEXITSTATUS(status)));
  return Ok{};
}

Status ncStatus(int status, const std::string& source, const char* call) {
  if (status == NC_NOERR) return Ok{};
  return makeError(fmt::format("{}: corrupt or unreadable NetCDF metadata ({}: {})", source, call,
                               nc_strerror(status)));
}

}  // namespace atmo::data
