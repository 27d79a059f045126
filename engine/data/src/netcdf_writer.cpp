// Writes a dataset's steps as one CF-1.8 NetCDF-4 file (deflated), atomically.
#include <fmt/format.h>
#include <netcdf.h>
#include <unistd.h>
#include <cmath>
#include <cstdio>
#include <filesystem>

#include "atmoglobe/data/isabel.hpp"

namespace atmo::data::isabel {

namespace {

// Isabel's marker for missing data, also the written _FillValue.
constexpr float kFill = 1.0e35f;

}  // namespace

Status writeNetcdf(const Dataset& d, const std::filesystem::path& file,
                   const std::vector<std::string>& variables, std::size_t firstStep,
                   std::size_t lastStep, const Progress& progress) {
  namespace fs = std::filesystem;
  if (lastStep >= d.time().size() || firstStep > lastStep)
    return makeError(fmt::format("steps {}-{}: outside the dataset's 1-{}", firstStep + 1,
                                 lastStep + 1, d.time().size()));
  for (const auto& v : variables)
    if (auto r = d.variable(v); !r) return r.error();
  const fs::path folder = file.has_parent_path() ? file.parent_path() : fs::path(".");
  const fs::path tmp = folder / fmt::format(".{}.tmp.{}", file.filename().string(), ::getpid());
  int nc = -1;
  auto fail = [&](int status, const std::string& what) -> Status {
    if (nc >= 0) nc_close(nc);
    std::error_code ec;
    fs::remove(tmp, ec);
    return makeError(fmt::format("{}: {}: {}", file.string(), what, nc_strerror(status)));
  };
  int s = nc_create(tmp.c_str(), NC_CLOBBER | NC_NETCDF4, &nc);
  if (s != NC_NOERR) return fail(s, "cannot create");
  const std::size_t nx = d.longitude().size(), ny = d.latitude().size(), nz = d.vertical().size();
  const std::size_t nt = lastStep - firstStep + 1;
  int dt, dz, dy, dx;
  nc_def_dim(nc, "time", nt, &dt);
  nc_def_dim(nc, "altitude", nz, &dz);
  nc_def_dim(nc, "lat", ny, &dy);
  nc_def_dim(nc, "lon", nx, &dx);
  auto text = [&](int var, const char* name, const std::string& value) {
    nc_put_att_text(nc, var, name, value.size(), value.c_str());
  };
  // A CF coordinate variable: its units, standard name and axis.
  auto axis = [&](const char* name, int dim, const char* units, const char* axisName) {
    int var = -1;
    nc_def_var(nc, name, NC_DOUBLE, 1, &dim, &var);
    text(var, "units", units);
    text(var, "standard_name",
         std::string(name) == "lat"   ? "latitude"
         : std::string(name) == "lon" ? "longitude"
                                      : name);
    text(var, "axis", axisName);
    return var;
  };
  const int vt = axis("time", dt, "hours since 2003-09-17 00:00:00", "T");
  const int vz = axis("altitude", dz, "m", "Z");
  text(vz, "positive", "up");
  const int vy = axis("lat", dy, "degrees_north", "Y");
  const int vx = axis("lon", dx, "degrees_east", "X");
  text(NC_GLOBAL, "Conventions", "CF-1.8");
  text(NC_GLOBAL, "source", d.source());
  text(NC_GLOBAL, "title", "atmoglobe synthetic hurricane on the Hurricane Isabel grid");
  std::vector<int> ids;
  const int dims[4] = {dt, dz, dy, dx};
  for (const auto& name : variables) {
    const Variable& info = *d.variable(name).value();
    int v;
    s = nc_def_var(nc, name.c_str(), NC_FLOAT, 4, dims, &v);
    if (s != NC_NOERR) return fail(s, "cannot define variable " + name);
    const std::size_t chunks[4] = {1, std::min<std::size_t>(nz, 10), ny, nx};
    nc_def_var_chunking(nc, v, NC_CHUNKED, chunks);
    nc_def_var_deflate(nc, v, 1, 1, 1);
    nc_def_var_fill(nc, v, 0, &kFill);
    nc_put_att_float(nc, v, "missing_value", NC_FLOAT, 1, &kFill);
    text(v, "units", info.units);
    text(v, "long_name", info.longName);
    ids.push_back(v);
  }
  s = nc_enddef(nc);
  if (s != NC_NOERR) return fail(s, "cannot write header");
  std::vector<double> values;
  for (std::size_t t = 0; t < nt; ++t) values.push_back(d.time().values[firstStep + t] / 3600.0);
  nc_put_var_double(nc, vt, values.data());
  nc_put_var_double(nc, vz, d.vertical().values.data());
  values.clear();
  for (double v : d.latitude().values) values.push_back(geo::degrees(v));
  nc_put_var_double(nc, vy, values.data());
  values.clear();
  for (double v : d.longitude().values) values.push_back(geo::degrees(v));
  nc_put_var_double(nc, vx, values.data());

  const std::size_t total = variables.size() * nt;
  std::size_t done = 0;
  for (std::size_t i = 0; i < variables.size(); ++i) {
    for (std::size_t t = 0; t < nt; ++t) {
      auto field = d.readStep(variables[i], firstStep + t);
      if (!field) {
        nc_close(nc);
        std::error_code ec;
        fs::remove(tmp, ec);
        return field.error();
      }
      for (float& x : field->values)
        if (std::isnan(x)) x = kFill;
      const std::size_t start[4] = {t, 0, 0, 0}, count[4] = {1, nz, ny, nx};
      s = nc_put_vara_float(nc, ids[i], start, count, field->values.data());
      if (s != NC_NOERR) return fail(s, "cannot write " + variables[i]);
      if (progress) progress(++done, total);
    }
  }
  s = nc_close(nc);
  nc = -1;
  if (s != NC_NOERR) return fail(s, "cannot finish");
  std::error_code ec;
  fs::rename(tmp, file, ec);
  if (ec) {
    fs::remove(tmp, ec);
    return makeError(fmt::format("{}: cannot rename into place: {}", file.string(), ec.message()));
  }
  return Ok{};
}

}  // namespace atmo::data::isabel
