// Writes a dataset's steps as one CF-1.8 NetCDF-4 file (deflated), atomically.
#include <fmt/format.h>
#include <netcdf.h>
#include <cmath>
#include <cstdio>
#include <filesystem>

#include "atmoglobe/data/isabel.hpp"
#include "atmoglobe/data/netcdf_lock.hpp"
#include "netcdf_file.hpp"

namespace atmo::data::isabel {

namespace {

// Isabel's marker for missing data, also the written _FillValue.
constexpr float kFill = 1.0e35f;

// The Isabel steps into one NetCDF-4 file (AtomicNetcdfFile: all or nothing).
class Writer {
 public:
  Writer(const Dataset& d, std::filesystem::path file, const NetcdfLayout& layout)
      : d_(d), file_(std::move(file)), layout_(layout) {}

  // An upper bound of the file's size: every value as a float, deflate's worst case (a
  // thousandth more), the axes, and a megabyte for HDF5's metadata.
  Status create(const std::vector<std::string>& variables, std::size_t steps) {
    const double values = double(variables.size()) * double(steps) *
                          double(d_.longitude().size() * d_.latitude().size() * d_.vertical().size());
    const double bytes = 4.0 * values * 1.001 + 8.0 * double(d_.longitude().size() +
                                                             d_.latitude().size() +
                                                             d_.vertical().size() + steps) +
                         16.0 * double(d_.longitude().size() * d_.latitude().size()) +
                         1024.0 * 1024.0;
    if (auto s = file_.create(std::uintmax_t(bytes)); !s) return s;
    nc_ = file_.id();
    return Ok{};
  }

  // Dimensions, CF coordinate variables, global attributes and one variable per name.
  Status defineHeader(const std::vector<std::string>& variables, std::size_t steps) {
    const std::size_t sizes[4] = {steps, d_.vertical().size(), d_.latitude().size(),
                                  d_.longitude().size()};
    // About a rotated pole: CORDEX's layout (rlon/rlat in degrees, a rotated_latitude_longitude
    // grid mapping, 2D geographic lat/lon as auxiliary coordinates; defineRotation).
    const bool rotated = !d_.gridRotation().isIdentity();
    const char* names[4] = {"time", "altitude", rotated ? "rlat" : "lat", rotated ? "rlon" : "lon"};
    for (int i = 0; i < 4; ++i)
      if (auto s = check(nc_def_dim(nc_, names[i], sizes[i], &dims_[i]), "cannot define dimensions"); !s)
        return s;
    const char* units[4] = {layout_.timeUnits.c_str(), "m", rotated ? "degrees" : "degrees_north",
                            rotated ? "degrees" : "degrees_east"};
    const char* standard[4] = {"time", "altitude", rotated ? "grid_latitude" : "latitude",
                               rotated ? "grid_longitude" : "longitude"};
    const char* axes[4] = {"T", "Z", "Y", "X"};
    for (int i = 0; i < 4; ++i) {
      if (auto s = check(nc_def_var(nc_, names[i], NC_DOUBLE, 1, &dims_[i], &axisVars_[i]),
                         "cannot define axes");
          !s)
        return s;
      for (auto [att, value] : {std::pair{"units", units[i]}, {"standard_name", standard[i]},
                                {"axis", axes[i]}})
        if (auto s = text(axisVars_[i], att, value); !s) return s;
    }
    if (auto s = text(axisVars_[1], "positive", "up"); !s) return s;
    if (rotated)
      if (auto s = defineRotation(); !s) return s;
    for (auto [att, value] : {std::pair<const char*, std::string>{"Conventions", "CF-1.8"},
                              {"source", d_.source()},
                              {"title", layout_.title}})
      if (auto s = text(NC_GLOBAL, att, value); !s) return s;
    for (const auto& name : variables)
      if (auto s = defineVariable(name); !s) return s;
    return check(nc_enddef(nc_), "cannot write header");
  }

  Status writeAxes(std::size_t firstStep, std::size_t steps) {
    std::vector<double> hours;
    for (std::size_t t = 0; t < steps; ++t) hours.push_back(d_.time().values[firstStep + t] / 3600.0);
    std::vector<double> lat, lon;
    for (double v : d_.latitude().values) lat.push_back(geo::degrees(v));
    for (double v : d_.longitude().values) lon.push_back(geo::degrees(v));
    const std::vector<double>* values[4] = {&hours, &d_.vertical().values, &lat, &lon};
    for (int i = 0; i < 4; ++i)
      if (auto s = check(nc_put_var_double(nc_, axisVars_[i], values[i]->data()), "cannot write axes");
          !s)
        return s;
    if (d_.gridRotation().isIdentity()) return Ok{};
    // Each node's geographic place (the CF auxiliary coordinates a reader without the mapping
    // uses).
    std::vector<double> lat2, lon2;
    for (double y : d_.latitude().values)
      for (double x : d_.longitude().values) {
        const geo::Cartographic g = d_.gridRotation().earthOf(geo::Cartographic{x, y, 0.0});
        lat2.push_back(geo::degrees(g.latitudeRadians));
        lon2.push_back(geo::degrees(g.longitudeRadians));
      }
    if (auto s = check(nc_put_var_double(nc_, geoVars_[0], lat2.data()), "cannot write lat"); !s)
      return s;
    return check(nc_put_var_double(nc_, geoVars_[1], lon2.data()), "cannot write lon");
  }

  // Every step of every variable, a chunk's levels at a time, missing values as Isabel's fill.
  Status writeSteps(const std::vector<std::string>& variables, std::size_t firstStep,
                    std::size_t steps, const Progress& progress) {
    const std::size_t nx = d_.longitude().size(), ny = d_.latitude().size(), nz = d_.vertical().size();
    const std::size_t slab = chunkOf(layout_.chunkLevels, nz);
    const std::size_t slabs = (nz + slab - 1) / slab;
    const std::size_t total = variables.size() * steps * slabs;
    std::size_t done = 0;
    for (std::size_t i = 0; i < variables.size(); ++i)
      for (std::size_t t = 0; t < steps; ++t)
        for (std::size_t first = 0; first < nz; first += slab) {
          const std::size_t count = std::min(slab, nz - first);
          auto field = d_.readLevels(variables[i], firstStep + t, first, count);
          if (!field) return field.error();
          for (float& x : field->values)
            if (std::isnan(x)) x = kFill;
          const std::size_t start[4] = {t, first, 0, 0}, counts[4] = {1, count, ny, nx};
          if (auto s = check(nc_put_vara_float(nc_, variableIds_[i], start, counts,
                                               field->values.data()),
                             "cannot write " + variables[i]);
              !s)
            return s;
          if (progress) progress(++done, total);
        }
    return Ok{};
  }

  Status commit() { return file_.commit(); }

 private:
  Status check(int status, const std::string& what) const { return file_.check(status, what); }
  Status text(int var, const char* name, const std::string& value) {
    return file_.text(var, name, value);
  }

  // The grid mapping (its pole from the dataset's turn) and the 2D geographic lat/lon.
  Status defineRotation() {
    const geo::GridRotation& r = d_.gridRotation();
    const double attrs[3] = {geo::degrees(r.poleLatitude()), geo::degrees(r.poleLongitude()),
                             geo::degrees(r.northPoleGridLongitude())};
    const char* names[3] = {"grid_north_pole_latitude", "grid_north_pole_longitude",
                            "north_pole_grid_longitude"};
    if (auto s = check(nc_def_var(nc_, "rotated_pole", NC_CHAR, 0, nullptr, &mappingVar_),
                       "cannot define the grid mapping");
        !s)
      return s;
    if (auto s = text(mappingVar_, "grid_mapping_name", "rotated_latitude_longitude"); !s) return s;
    for (int i = 0; i < 3; ++i)
      if (auto s = check(nc_put_att_double(nc_, mappingVar_, names[i], NC_DOUBLE, 1, &attrs[i]),
                         "cannot define the grid mapping");
          !s)
        return s;
    const int plane[2] = {dims_[2], dims_[3]};
    const char* geoNames[2] = {"lat", "lon"};
    const char* geoUnits[2] = {"degrees_north", "degrees_east"};
    const char* geoStandard[2] = {"latitude", "longitude"};
    for (int i = 0; i < 2; ++i) {
      if (auto s = check(nc_def_var(nc_, geoNames[i], NC_DOUBLE, 2, plane, &geoVars_[i]),
                         "cannot define 2D lat/lon");
          !s)
        return s;
      if (auto s = text(geoVars_[i], "units", geoUnits[i]); !s) return s;
      if (auto s = text(geoVars_[i], "standard_name", geoStandard[i]); !s) return s;
    }
    return Ok{};
  }

  // A deflated float variable chunked by level slabs, with Isabel's fill as _FillValue.
  Status defineVariable(const std::string& name) {
    const Variable& info = *d_.variable(name).value();
    int v = -1;
    const std::size_t chunks[4] = {1, chunkOf(layout_.chunkLevels, d_.vertical().size()),
                                   chunkOf(layout_.chunkRows, d_.latitude().size()),
                                   chunkOf(layout_.chunkColumns, d_.longitude().size())};
    const std::string what = "cannot define variable " + name;
    if (auto s = check(nc_def_var(nc_, name.c_str(), NC_FLOAT, 4, dims_, &v), what); !s) return s;
    for (int status : {nc_def_var_chunking(nc_, v, NC_CHUNKED, chunks),
                       nc_def_var_deflate(nc_, v, 1, 1, 1), nc_def_var_fill(nc_, v, 0, &kFill),
                       nc_put_att_float(nc_, v, "missing_value", NC_FLOAT, 1, &kFill)})
      if (auto s = check(status, what); !s) return s;
    if (auto s = text(v, "units", info.units); !s) return s;
    if (auto s = text(v, "long_name", info.longName); !s) return s;
    if (mappingVar_ >= 0) {
      if (auto s = text(v, "grid_mapping", "rotated_pole"); !s) return s;
      if (auto s = text(v, "coordinates", "lat lon"); !s) return s;
    }
    variableIds_.push_back(v);
    return Ok{};
  }

  // A chunk's extent along an axis of @p n points: @p asked, the whole axis for 0.
  static std::size_t chunkOf(std::size_t asked, std::size_t n) {
    return asked == 0 ? n : std::min(asked, n);
  }

  const Dataset& d_;
  AtomicNetcdfFile file_;
  NetcdfLayout layout_;
  int nc_ = -1;
  int dims_[4] = {-1, -1, -1, -1};      // time, altitude, lat, lon
  int axisVars_[4] = {-1, -1, -1, -1};  // their coordinate variables
  int mappingVar_ = -1;                 // a rotated grid's mapping, and its 2D lat and lon
  int geoVars_[2] = {-1, -1};
  std::vector<int> variableIds_;
};

}  // namespace

Status writeNetcdf(const Dataset& d, const std::filesystem::path& file,
                   const std::vector<std::string>& variables, std::size_t firstStep,
                   std::size_t lastStep, const Progress& progress, const NetcdfLayout& layout) {
  if (lastStep >= d.time().size() || firstStep > lastStep)
    return makeError(fmt::format("steps {}-{}: outside the dataset's 1-{}", firstStep + 1,
                                 lastStep + 1, d.time().size()));
  for (const auto& v : variables)
    if (auto r = d.variable(v); !r) return r.error();
  const std::size_t steps = lastStep - firstStep + 1;
  const std::lock_guard lock(netcdfMutex());
  Writer w(d, file, layout);
  if (auto s = w.create(variables, steps); !s) return s;
  if (auto s = w.defineHeader(variables, steps); !s) return s;
  if (auto s = w.writeAxes(firstStep, steps); !s) return s;
  if (auto s = w.writeSteps(variables, firstStep, steps, progress); !s) return s;
  return w.commit();
}

}  // namespace atmo::data::isabel
