#include "atmoglobe/data/section_file.hpp"

#include <fmt/format.h>
#include <netcdf.h>
#include <cmath>
#include <limits>

#include "atmoglobe/data/netcdf_lock.hpp"
#include "netcdf_file.hpp"

namespace atmo::data {

Status writeSectionNetcdf(const SectionTable& t, const std::filesystem::path& file) {
  const std::size_t ns = t.distanceKm.size(), nz = t.altitudeMeters.size();
  if (ns == 0 || nz == 0 || t.longitudeDeg.size() != ns || t.latitudeDeg.size() != ns ||
      t.values.size() != ns * nz)
    return makeError(fmt::format("{}: a section of {} samples and {} levels with {} values",
                                 file.string(), ns, nz, t.values.size()));
  const std::lock_guard lock(netcdfMutex());
  AtomicNetcdfFile f(file);
  // An upper bound: every value and coordinate as a double, and a megabyte for the metadata.
  if (auto s = f.create(std::uintmax_t(8 * (ns * nz + 3 * ns + nz)) + 1024 * 1024); !s) return s;
  const int nc = f.id();
  int dims[2] = {-1, -1};  // altitude, distance
  if (auto s = f.check(nc_def_dim(nc, "altitude", nz, &dims[0]), "cannot define dimensions"); !s)
    return s;
  if (auto s = f.check(nc_def_dim(nc, "distance", ns, &dims[1]), "cannot define dimensions"); !s)
    return s;
  struct Axis {
    const char* name;
    int dim;
    const std::vector<double>* values;
    const char* units;
    const char* standard;
    const char* longName;
    int id = -1;
  };
  Axis axes[] = {
      {"altitude", dims[0], &t.altitudeMeters, "m", "altitude", "height above sea level"},
      {"distance", dims[1], &t.distanceKm, "km", "", "distance along the path at sea level"},
      {"lon", dims[1], &t.longitudeDeg, "degrees_east", "longitude", "longitude"},
      {"lat", dims[1], &t.latitudeDeg, "degrees_north", "latitude", "latitude"},
  };
  for (Axis& a : axes) {
    if (auto s = f.check(nc_def_var(nc, a.name, NC_DOUBLE, 1, &a.dim, &a.id), "cannot define axes"); !s)
      return s;
    for (auto [att, value] : {std::pair{"units", a.units}, {"standard_name", a.standard},
                              {"long_name", a.longName}})
      if (*value != '\0')
        if (auto s = f.text(a.id, att, value); !s) return s;
  }
  if (auto s = f.text(axes[0].id, "positive", "up"); !s) return s;
  int v = -1;
  const std::string what = "cannot define variable " + t.variable;
  if (auto s = f.check(nc_def_var(nc, t.variable.c_str(), NC_FLOAT, 2, dims, &v), what); !s) return s;
  const float fill = std::numeric_limits<float>::quiet_NaN();
  if (auto s = f.check(nc_def_var_fill(nc, v, 0, &fill), what); !s) return s;
  if (auto s = f.text(v, "units", t.units); !s) return s;
  if (!t.longName.empty())
    if (auto s = f.text(v, "long_name", t.longName); !s) return s;
  if (auto s = f.text(v, "coordinates", "lon lat"); !s) return s;
  for (auto [att, value] :
       {std::pair<const char*, std::string>{"Conventions", "CF-1.8"},
        {"title", fmt::format("{} along a vertical section", t.variable)},
        {"source", t.source},
        {"time", t.timeLabel},
        {"section_path", t.path},
        {"comment", "sampled by atmoglobe section as atmoglobe probe samples: trilinear in the "
                    "grid's index space, missing where the interpolated validity is below 1/2"}})
    if (auto s = f.text(NC_GLOBAL, att, value); !s) return s;
  if (auto s = f.check(nc_enddef(nc), "cannot write header"); !s) return s;
  for (const Axis& a : axes)
    if (auto s = f.check(nc_put_var_double(nc, a.id, a.values->data()), "cannot write axes"); !s)
      return s;
  if (auto s = f.check(nc_put_var_float(nc, v, t.values.data()), "cannot write " + t.variable); !s)
    return s;
  return f.commit();
}

}  // namespace atmo::data
