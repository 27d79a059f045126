#include "atmoglobe/data/trajectory_file.hpp"

#include <fmt/format.h>
#include <netcdf.h>

#include <cmath>
#include <limits>
#include <numeric>

#include "atmoglobe/data/netcdf_lock.hpp"
#include "atmoglobe/io/atomic_file.hpp"
#include "netcdf_file.hpp"

namespace atmo::data {

Status checkTable(const TrajectoryTable& t) {
  const std::size_t n = t.timeSeconds.size();
  const std::size_t rows = std::accumulate(t.rowSize.begin(), t.rowSize.end(), std::size_t(0));
  bool ok = !t.rowSize.empty() && rows == n && t.ends.size() == t.rowSize.size() &&
            t.longitudeDeg.size() == n && t.latitudeDeg.size() == n && t.altitudeMeters.size() == n;
  for (const auto& c : t.columns) ok = ok && c.values.size() == n && !c.name.empty();
  if (ok) return Ok{};
  return makeError(fmt::format("a trajectory table of {} lines, {} rows and {} points", t.rowSize.size(),
                               rows, n));
}

namespace {

// A value as CSV: shortest round trip, empty where missing.
std::string cell(double v) { return std::isfinite(v) ? fmt::format("{}", v) : std::string(); }

}  // namespace

Status writeTrajectoryCsv(const TrajectoryTable& t, const std::filesystem::path& file) {
  if (auto s = checkTable(t); !s) return makeError(file.string() + ": " + s.error().message);
  std::string out = "line,t_s,lon,lat,alt_m";
  for (const auto& c : t.columns) out += "," + c.name;
  out += ",end\n";
  std::size_t i = 0;
  for (std::size_t line = 0; line < t.rowSize.size(); ++line)
    for (std::size_t k = 0; k < t.rowSize[line]; ++k, ++i) {
      out += fmt::format("{},{},{:.8f},{:.8f},{:.3f}", line, cell(t.timeSeconds[i]), t.longitudeDeg[i],
                         t.latitudeDeg[i], t.altitudeMeters[i]);
      for (const auto& c : t.columns) out += "," + cell(c.values[i]);
      out += "," + (k + 1 == t.rowSize[line] ? t.ends[line] : std::string()) + "\n";
    }
  return io::writeFileAtomic(file, out);
}

namespace {

struct Coordinate {
  const char* name;
  const std::vector<double>* values;
  const char* units;
  const char* standard;
  const char* longName;
};

// The per-point variables: the coordinates, then the columns, each over @p obs.
Status writePointVariables(AtomicNetcdfFile& f, const TrajectoryTable& t, int obs,
                           std::vector<int>& ids) {
  const int nc = f.id();
  const Coordinate coords[] = {
      {"time", &t.timeSeconds, "s", "", "time since the seed's release"},
      {"lon", &t.longitudeDeg, "degrees_east", "longitude", "longitude"},
      {"lat", &t.latitudeDeg, "degrees_north", "latitude", "latitude"},
      {"alt", &t.altitudeMeters, "m", "altitude", "height above sea level"}};
  for (const Coordinate& c : coords) {
    int id = -1;
    if (auto s = f.check(nc_def_var(nc, c.name, NC_DOUBLE, 1, &obs, &id), "cannot define coordinates"); !s)
      return s;
    for (auto [att, value] : {std::pair{"units", c.units}, {"standard_name", c.standard}, {"long_name", c.longName}})
      if (*value != '\0')
        if (auto s = f.text(id, att, value); !s) return s;
    ids.push_back(id);
  }
  if (auto s = f.text(ids[3], "positive", "up"); !s) return s;
  if (auto s = f.text(ids[3], "axis", "Z"); !s) return s;
  for (const auto& c : t.columns) {
    int id = -1;
    const std::string what = "cannot define variable " + c.name;
    if (auto s = f.check(nc_def_var(nc, c.name.c_str(), NC_DOUBLE, 1, &obs, &id), what); !s) return s;
    const double fill = std::numeric_limits<double>::quiet_NaN();
    if (auto s = f.check(nc_def_var_fill(nc, id, 0, &fill), what); !s) return s;
    if (!c.units.empty())
      if (auto s = f.text(id, "units", c.units); !s) return s;
    if (auto s = f.text(id, "coordinates", "time lat lon alt"); !s) return s;
    ids.push_back(id);
  }
  return Ok{};
}

Status writeLineVariables(AtomicNetcdfFile& f, int lines, int& idId, int& rowId, int& endId) {
  const int nc = f.id();
  if (auto s = f.check(nc_def_var(nc, "trajectory", NC_INT, 1, &lines, &idId), "cannot define trajectory"); !s)
    return s;
  if (auto s = f.text(idId, "cf_role", "trajectory_id"); !s) return s;
  if (auto s = f.text(idId, "long_name", "line number (the seed's, from 0)"); !s) return s;
  if (auto s = f.check(nc_def_var(nc, "rowSize", NC_INT, 1, &lines, &rowId), "cannot define rowSize"); !s)
    return s;
  if (auto s = f.text(rowId, "long_name", "number of points of this trajectory"); !s) return s;
  if (auto s = f.text(rowId, "sample_dimension", "obs"); !s) return s;
  if (auto s = f.check(nc_def_var(nc, "end", NC_STRING, 1, &lines, &endId), "cannot define end"); !s)
    return s;
  return f.text(endId, "long_name", "why the line stopped");
}

}  // namespace

Status writeTrajectoryNetcdf(const TrajectoryTable& t, const std::filesystem::path& file) {
  if (auto s = checkTable(t); !s) return makeError(file.string() + ": " + s.error().message);
  const std::size_t n = t.timeSeconds.size(), nl = t.rowSize.size();
  const std::lock_guard lock(netcdfMutex());
  AtomicNetcdfFile f(file);
  if (auto s = f.create(std::uintmax_t(8 * n * (4 + t.columns.size()) + 80 * nl) + 1024 * 1024); !s)
    return s;
  const int nc = f.id();
  int lines = -1, obs = -1;
  if (auto s = f.check(nc_def_dim(nc, "trajectory", nl, &lines), "cannot define dimensions"); !s) return s;
  if (auto s = f.check(nc_def_dim(nc, "obs", n, &obs), "cannot define dimensions"); !s) return s;
  int idId = -1, rowId = -1, endId = -1;
  if (auto s = writeLineVariables(f, lines, idId, rowId, endId); !s) return s;
  std::vector<int> ids;
  if (auto s = writePointVariables(f, t, obs, ids); !s) return s;
  for (auto [att, value] : {std::pair<const char*, std::string>{"Conventions", "CF-1.8"},
                            {"featureType", "trajectory"},
                            {"title", fmt::format("{} of the wind of {}", t.kind, t.source)},
                            {"source", t.source},
                            {"release_time", t.releaseTime},
                            {"history", "atmoglobe trace: " + t.method}})
    if (auto s = f.text(NC_GLOBAL, att, value); !s) return s;
  if (auto s = f.check(nc_enddef(nc), "cannot write header"); !s) return s;
  std::vector<int> numbers(nl), sizes(nl);
  std::vector<const char*> ends(nl);
  for (std::size_t i = 0; i < nl; ++i) {
    numbers[i] = int(i);
    sizes[i] = int(t.rowSize[i]);
    ends[i] = t.ends[i].c_str();
  }
  if (auto s = f.check(nc_put_var_int(nc, idId, numbers.data()), "cannot write trajectory"); !s) return s;
  if (auto s = f.check(nc_put_var_int(nc, rowId, sizes.data()), "cannot write rowSize"); !s) return s;
  if (auto s = f.check(nc_put_var_string(nc, endId, ends.data()), "cannot write end"); !s) return s;
  const std::vector<double>* values[] = {&t.timeSeconds, &t.longitudeDeg, &t.latitudeDeg, &t.altitudeMeters};
  for (std::size_t i = 0; i < ids.size(); ++i) {
    const std::vector<double>& v = i < 4 ? *values[i] : t.columns[i - 4].values;
    if (auto s = f.check(nc_put_var_double(nc, ids[i], v.data()), "cannot write the points"); !s) return s;
  }
  return f.commit();
}

}  // namespace atmo::data
