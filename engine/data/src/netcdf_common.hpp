#pragma once
// Private to engine/data: what the CF NetCDF reader's parts share, the roles of a file's
// dimensions, their coordinate variables, and reading attributes and variables through NetCDF-C.
#include <netcdf.h>

#include <optional>
#include <string>
#include <vector>

#include "atmoglobe/core/result.hpp"

namespace atmo::data {

/** The role a dimension plays for the reader (from its coordinate variable). */
enum class Role { None, Lon, Lat, Vertical, Time };

/** A dimension and its coordinate variable, as the file has it. */
struct AxisInfo {
  Role role = Role::None;
  int dim = -1;
  std::string name;
  std::vector<double> values;  // file units
  std::string units;
  bool positiveDown = false;
  int group = -1, var = -1;  // the coordinate variable
  std::string standardName, formulaTerms;
  /** What reading the axis assumed, for the dataset's warnings (empty: nothing). */
  std::string note;
};

std::string lower(std::string s);
/** A text attribute (NC_CHAR, or NC_STRING strings joined by a space), trailing NULs and
 * blanks dropped; empty when absent. */
std::optional<std::string> textAttribute(int group, int var, const char* name);
/** A numeric attribute's values; empty when absent or text. */
std::vector<double> numberAttribute(int group, int var, const char* name);
/** A NetCDF-C call that must succeed: its status, as an error naming the file and the call. */
Status ncStatus(int status, const std::string& source, const char* call);
/** True when @p path is an HDF5 file (netCDF-4): its signature at byte 0. */
bool isHdf5File(const std::string& path);
/**
 * netCDF-4 files are HDF5 inside, and HDF5 can crash (SIGSEGV in its global heap) or loop for
 * ever on corrupt metadata that NetCDF-C hands it; ncdump does the same. So a netCDF-4 file's
 * metadata (groups, dimensions, variables, every attribute, the 1D coordinate values) is first
 * read in a forked child: a child that crashes, or has not finished within @p timeoutSeconds, is
 * an error here instead of the end of the process. The caller holds netcdfMutex(), so no other
 * thread is inside the library when the child is forked.
 */
Status probeNetcdf4(const std::string& path, double timeoutSeconds);
/** The probe's limit: $ATMOGLOBE_NETCDF4_PROBE_SECONDS when set (tests, slow disks), else 20 s. */
double probeTimeoutSeconds();
/** Finds variable @p name in @p group or, failing that, its ancestors. */
bool findVariable(int group, const std::string& name, int& foundGroup, int& foundVar);

}  // namespace atmo::data
