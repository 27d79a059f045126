#include "netcdf_common.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cctype>

namespace atmo::data {

std::string lower(std::string s) {
  std::transform(s.begin(), s.end(), s.begin(),
                 [](unsigned char c) { return char(std::tolower(c)); });
  return s;
}

std::optional<std::string> textAttribute(int group, int var, const char* name) {
  nc_type type;
  std::size_t len = 0;
  if (nc_inq_att(group, var, name, &type, &len) != NC_NOERR || type != NC_CHAR) return std::nullopt;
  std::string s(len, '\0');
  if (nc_get_att_text(group, var, name, s.data()) != NC_NOERR) return std::nullopt;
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

Status ncStatus(int status, const std::string& source, const char* call) {
  if (status == NC_NOERR) return Ok{};
  return makeError(fmt::format("{}: corrupt or unreadable NetCDF metadata ({}: {})", source, call,
                               nc_strerror(status)));
}

}  // namespace atmo::data
