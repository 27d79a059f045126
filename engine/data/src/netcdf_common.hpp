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
};

std::string lower(std::string s);
/** A text attribute (NC_CHAR), trailing NULs and blanks dropped; empty when absent. */
std::optional<std::string> textAttribute(int group, int var, const char* name);
/** A numeric attribute's values; empty when absent or text. */
std::vector<double> numberAttribute(int group, int var, const char* name);
/** A NetCDF-C call that must succeed: its status, as an error naming the file and the call. */
Status ncStatus(int status, const std::string& source, const char* call);
/** Finds variable @p name in @p group or, failing that, its ancestors. */
bool findVariable(int group, const std::string& name, int& foundGroup, int& foundVar);

}  // namespace atmo::data
