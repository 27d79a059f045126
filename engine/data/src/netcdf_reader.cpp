// CF NetCDF through NetCDF-C: rectilinear lon/lat grids, any axis order, ascending or descending
// axes (stored ascending), vertical as height, depth or pressure, packing and every kind of
// fill value, netCDF-4 groups. Everything the file gets wrong that is safe to assume is a
// warning; the rest is a one-line error naming the file, the variable and what was expected.
#include <fmt/format.h>
#include <netcdf.h>

#include <glm/geometric.hpp>
#include <algorithm>
#include <cmath>
#include <cstring>
#include <ctime>
#include <filesystem>
#include <map>
#include <set>
#include <optional>
#include <regex>
#include <sstream>

#include "atmoglobe/core/large_buffer.hpp"
#include "atmoglobe/data/dataset.hpp"
#include "atmoglobe/data/netcdf_lock.hpp"
#include "atmoglobe/data/step_cache.hpp"
#include "cf_grid_mapping.hpp"
#include "cf_units.hpp"
#include "classic_header.hpp"
#include "netcdf_common.hpp"
#include "netcdf_hybrid.hpp"
#include "netcdf_reader.hpp"
#include "wrf_reader.hpp"

#include "atmoglobe/core/parse.hpp"

namespace atmo::data {

namespace {

class NetcdfDataset final : public Dataset {
 public:
  ~NetcdfDataset() override {
    // Read-only: a failing close has nothing left to lose, and a destructor cannot report it.
    const std::lock_guard lock(netcdfMutex());
    if (ncid_ >= 0) (void)nc_close(ncid_);
  }

  static Result<std::unique_ptr<Dataset>> open(const std::string& path,
                                               std::vector<std::string>& warnings, bool surface,
                                               bool resample = false) {
    const std::lock_guard lock(netcdfMutex());
    // Classic headers are checked first: NetCDF-C crashes on some corrupt ones. netCDF-4
    // metadata is read in a child first: HDF5 crashes or loops on some corrupt ones.
    if (isHdf5File(path))
      if (auto s = probeNetcdf4(path, probeTimeoutSeconds()); !s) return s.error();
    if (isClassicNetcdf(path)) {
      const auto need = classicRequiredSize(path);
      if (!need)
        return makeError(fmt::format("{}: corrupt or truncated classic NetCDF header", path));
      std::error_code ec;
      const std::uintmax_t have = std::filesystem::file_size(path, ec);
      if (!ec && have < *need)
        return makeError(fmt::format("{}: truncated: the header needs {} bytes, the file has {}",
                                     path, *need, have));
    }
    int ncid = -1;
    const int status = nc_open(path.c_str(), NC_NOWRITE, &ncid);
    if (status != NC_NOERR) {
      if (status == NC_ENOTNC)
        return makeError(
            fmt::format("{}: not a NetCDF file (or truncated): {}", path, nc_strerror(status)));
      return makeError(fmt::format("{}: cannot open as NetCDF: {}", path, nc_strerror(status)));
    }
    if (looksLikeWrf(ncid)) return openWrf(ncid, path, warnings, surface, resample);
    std::unique_ptr<NetcdfDataset> d(new NetcdfDataset());
    d->ncid_ = ncid;
    d->source_ = path;
    d->surface_ = surface;
    d->resample_ = resample;
    if (auto s = d->scan(warnings); !s) return s.error();
    d->warnings_ = warnings;
    return std::unique_ptr<Dataset>(std::move(d));
  }

  Result<Field> readStep(const std::string& name, std::size_t step) const override {
    return readRange(name, step, 0, vertical_.size());
  }

  // One hyperslab of the levels asked for; a hybrid file's levels are made from the whole
  // column of model levels, so it reads the step (Dataset::readLevels).
  Result<Field> readLevels(const std::string& name, std::size_t step, std::size_t first,
                           std::size_t count) const override {
    if (hybrid_ || count == 0 || first + count > vertical_.size())
      return Dataset::readLevels(name, step, first, count);
    return readRange(name, step, first, count);
  }

  std::size_t levelsPerChunk(const std::string& name) const override {
    const auto it = vars_.find(name);
    // (A flipped vertical axis puts the file's chunk edges elsewhere: no preference then.)
    return it == vars_.end() || flip_[2] || hybrid_ ? 0 : it->second.chunkLevels;
  }

  // One hyperslab of the window's columns (two where it runs over the seam); a hybrid file's
  // levels need the whole step's surface pressure, so it reads by slabs (Dataset::readWindow).
  Result<Field> readWindow(const std::string& name, std::size_t step, const ColumnWindow& w,
                           std::size_t first, std::size_t count) const override {
    if (hybrid_ || count == 0 || first + count > vertical_.size())
      return Dataset::readWindow(name, step, w, first, count);
    if (auto s = checkWindow(w); !s) return s.error();
    const std::size_t nx = lon_.size();
    if (w.x0 + w.nx <= nx) return readRange(name, step, first, count, &w);
    const ColumnWindow east{w.x0, nx - w.x0, w.y0, w.ny}, west{0, w.nx - (nx - w.x0), w.y0, w.ny};
    auto a = readRange(name, step, first, count, &east);
    if (!a) return a.error();
    auto b = readRange(name, step, first, count, &west);
    if (!b) return b.error();
    Field f{w.nx, w.ny, count, std::vector<float>(w.columns() * count)};
    for (std::size_t r = 0; r < w.ny * count; ++r) {
      std::copy_n(a->values.data() + r * east.nx, east.nx, f.values.data() + r * w.nx);
      std::copy_n(b->values.data() + r * west.nx, west.nx, f.values.data() + r * w.nx + east.nx);
    }
    return f;
  }

 private:
  // Levels first … first + levels − 1 of a step (all of them for readStep).
  // With @p window, its columns only (within the grid, not over the seam).
  Result<Field> readRange(const std::string& name, std::size_t step, std::size_t first,
                          std::size_t levels, const ColumnWindow* window = nullptr) const {
    const std::lock_guard lock(netcdfMutex());
    auto v = variable(name);
    if (!v) return v.error();
    const VarInfo& info = vars_.at(name);
    if (step >= std::max<std::size_t>(time_.size(), 1))
      return makeError(fmt::format("{}: step {} out of range 0..{}", source_, step,
                                   std::max<std::size_t>(time_.size(), 1) - 1));
    const std::size_t nx = window ? window->nx : lon_.size();
    const std::size_t ny = window ? window->ny : lat_.size(), nz = levels;
    // The columns read: the window's, or the file's whole rows (a repeated wrap column too).
    const std::size_t fileNx = window ? nx : nx + (repeatedLon_ ? 1 : 0);
    const Hyperslab slab = hyperslabOf(info, step, fileNx, first, levels, window);
    const std::vector<std::size_t>& start = slab.start;
    const std::vector<std::size_t>& count = slab.count;
    const std::size_t total = slab.total;
    const std::size_t* stride = slab.stride;
    // Refused before anything is allocated: the values in double while they are unpacked and
    // in float after, within the step cache's budget (a quarter of this machine's memory).
    const double bytes = double(total) * double(sizeof(double) + sizeof(float));
    const double budget = double(StepCacheBase::defaultBudget());
    if (bytes > budget)
      return makeError(fmt::format(
          "{}: one step of '{}' is {}x{}x{} points, {:.2f} GB to read, more than a quarter of "
          "this machine's memory ({:.2f} GB); expected a file whose step fits (a subset, e.g. "
          "by ncks)",
          source_, name, nx, ny, nz, bytes / 1e9, budget / 1e9));
    const auto unpack = [&](double x) {
      return info.isMissing(x) ? std::numeric_limits<float>::quiet_NaN()
                               : float(x * info.scale + info.offset);
    };
    // Values a float holds exactly (floats, 8- and 16-bit integers) are read as float; where the
    // file's order is already x fastest with every axis ascending (CF's time, level, lat, lon),
    // straight into the field and unpacked in place: a double copy of a full Isabel step was
    // 200 MB of page faults, most of the read (docs/DEVELOPING.md, "Memory").
    const bool asFloat = info.type == NC_FLOAT || info.type == NC_SHORT ||
                         info.type == NC_USHORT || info.type == NC_BYTE || info.type == NC_UBYTE;
    const bool inOrder = stride[0] == 1 && stride[1] == fileNx && stride[2] == fileNx * ny &&
                         !flip_[0] && !flip_[1] && !flip_[2] && fileNx == nx;
    const auto readFailed = [&](int status) {
      return makeError(fmt::format("{}: reading '{}' step {} failed: {}", source_, name, step,
                                   nc_strerror(status)));
    };
    Field f{nx, ny, nz, reusableFloats(nx * ny * nz)};  // every value written
    if (asFloat && inOrder) {
      if (const int status = nc_get_vara_float(info.group, info.id, start.data(), count.data(),
                                               f.values.data());
          status != NC_NOERR)
        return readFailed(status);
      if (!info.unpackFloatsInPlace(f.values.data(), f.values.size()))
        for (float& x : f.values) x = unpack(double(x));
    } else {
      // Copied into x-fastest order with the flips that make every axis ascending.
      const auto reorder = [&](const auto* raw) { reorderInto(f, raw, slab, fileNx, unpack); };
      if (asFloat) {
        const std::unique_ptr<float[]> raw = uninitialisedFloats(total);
        if (const int status =
                nc_get_vara_float(info.group, info.id, start.data(), count.data(), raw.get());
            status != NC_NOERR)
          return readFailed(status);
        reorder(raw.get());
      } else {
        std::vector<double> raw(total);
        if (const int status =
                nc_get_vara_double(info.group, info.id, start.data(), count.data(), raw.data());
            status != NC_NOERR)
          return readFailed(status);
        reorder(raw.data());
      }
    }
    countRead(std::uint64_t(total) * std::uint64_t(nctypelen(info.type)));
    if (hybrid_ && !hybridOff_)
      if (auto s = applyHybrid(f, step); !s) return s.error();
    return f;
  }

  // Where one step of a variable lies in the file: start and count per dimension, the points
  // read, and each role's stride (lon, lat, vertical) in the block read, which is in C order.
  struct Hyperslab {
    std::vector<std::size_t> start, count;
    std::size_t total = 1;
    std::size_t stride[3] = {0, 0, 0};
  };
  struct VarInfo;

  // The block read (@p raw, in the file's order) into @p f, x fastest, with the flips that make
  // every axis ascending, each value unpacked.
  template <typename T, typename Unpack>
  void reorderInto(Field& f, const T* raw, const Hyperslab& slab, std::size_t fileNx,
                   const Unpack& unpack) const {
    const std::size_t nx = f.nx, ny = f.ny, nz = f.nz;
    const std::size_t* stride = slab.stride;
    for (std::size_t k = 0; k < nz; ++k) {
      const std::size_t fk = flip_[2] ? nz - 1 - k : k;
      for (std::size_t j = 0; j < ny; ++j) {
        const std::size_t fj = flip_[1] ? ny - 1 - j : j;
        for (std::size_t i = 0; i < nx; ++i) {
          // A flipped axis with a repeated wrap column drops the file's first column.
          const std::size_t fi = flip_[0] ? fileNx - 1 - i : i;
          f.values[i + nx * (j + ny * k)] =
              unpack(double(raw[fi * stride[0] + fj * stride[1] + fk * stride[2]]));
        }
      }
    }
  }

  // Levels first … first + levels − 1 (ascending; a flipped vertical axis reads the file's
  // mirror range).
  // With @p window, its columns: a flipped axis reads the file's mirror range.
  Hyperslab hyperslabOf(const VarInfo& info, std::size_t step, std::size_t fileNx,
                        std::size_t first, std::size_t levels,
                        const ColumnWindow* window = nullptr) const {
    const std::size_t rows = window ? window->ny : lat_.size();
    const std::size_t wholeNx = lon_.size() + (repeatedLon_ ? 1 : 0);
    Hyperslab h;
    h.start.assign(info.dims.size(), 0);
    h.count.assign(info.dims.size(), 1);
    for (std::size_t i = 0; i < info.dims.size(); ++i) {
      const Role r = info.roles[i];
      if (r == Role::Time) {
        h.start[i] = step;
      } else {
        h.count[i] = r == Role::Lon ? fileNx : r == Role::Lat ? rows : levels;
        if (r == Role::Vertical)
          h.start[i] = flip_[2] ? vertical_.size() - first - levels : first;
        if (r == Role::Lon && window)
          h.start[i] = flip_[0] ? wholeNx - window->x0 - window->nx : window->x0;
        if (r == Role::Lat && window)
          h.start[i] = flip_[1] ? lat_.size() - window->y0 - window->ny : window->y0;
        h.total *= h.count[i];
      }
    }
    std::size_t s = 1;
    for (std::size_t i = info.dims.size(); i-- > 0;) {
      const Role r = info.roles[i];
      if (r == Role::Time) continue;
      h.stride[r == Role::Lon ? 0 : r == Role::Lat ? 1 : 2] = s;
      s *= h.count[i];
    }
    return h;
  }

  struct VarInfo {
    int group = 0, id = 0;
    std::vector<int> dims;
    std::vector<Role> roles;
    std::vector<double> fills;
    double validMin = -std::numeric_limits<double>::infinity();
    double validMax = std::numeric_limits<double>::infinity();
    double scale = 1.0, offset = 0.0;
    nc_type type = NC_DOUBLE;  // as stored
    std::size_t chunkLevels = 0;  // levels a chunk holds (0: not chunked)
    std::string standardName, units;
    // A fill beyond kLargeFill (1e35 and the like, stored as float) matches within
    // kLargeFillTolerance of its size; a smaller one exactly.
    static constexpr double kLargeFill = 1e30, kLargeFillTolerance = 1e-6;
    bool isMissing(double raw) const {
      if (!std::isfinite(raw)) return true;
      for (double f : fills)
        if (raw == f ||
            (std::abs(f) > kLargeFill && std::abs(raw - f) <= kLargeFillTolerance * std::abs(f)))
          return true;
      return raw < validMin || raw > validMax;
    }
    // unpack(x) of every value in place, for values read as float with neither scale nor offset
    // (most float variables): isMissing as float intervals, without branches, so that the loop
    // is vectorised (a full Isabel step is 25 M values; the scalar loop was 14 % of the stream
    // worker's perf samples, docs/DEVELOPING.md "Session 14"). False, with nothing changed,
    // where it does not apply.
    bool unpackFloatsInPlace(float* v, std::size_t n) const {
      constexpr std::size_t kMostFills = 4;
      if (scale != 1.0 || offset != 0.0 || fills.size() > kMostFills) return false;
      constexpr float inf = std::numeric_limits<float>::infinity();
      // The floats x with a <= double(x) (atLeast) or double(x) <= b (atMost).
      const auto atLeast = [](double a) {
        float f = float(a);
        return double(f) < a ? std::nextafter(f, inf) : f;
      };
      const auto atMost = [](double b) {
        float f = float(b);
        return double(f) > b ? std::nextafter(f, -inf) : f;
      };
      const float lo = atLeast(validMin), hi = atMost(validMax);
      float fillLo[kMostFills], fillHi[kMostFills];
      for (std::size_t k = 0; k < kMostFills; ++k) {
        fillLo[k] = inf, fillHi[k] = -inf;  // empty
        if (k >= fills.size()) continue;
        const double f = fills[k];
        if (std::abs(f) > kLargeFill) {
          fillLo[k] = atLeast(f - kLargeFillTolerance * std::abs(f));
          fillHi[k] = atMost(f + kLargeFillTolerance * std::abs(f));
        } else if (double(float(f)) == f) {
          fillLo[k] = fillHi[k] = float(f);
        }
      }
      const float nan = std::numeric_limits<float>::quiet_NaN();
      for (std::size_t i = 0; i < n; ++i) {
        const float x = v[i];
        // Not finite (x − x is NaN for ±inf and NaN), or outside the valid range.
        bool missing = !(x - x == 0.0f) || x < lo || x > hi;
        for (std::size_t k = 0; k < kMostFills; ++k) missing |= x >= fillLo[k] && x <= fillHi[k];
        v[i] = missing ? nan : x;
      }
      return true;
    }
  };

  NetcdfDataset() = default;

  // A NetCDF-C call that must succeed: its status, as an error naming the file and the call.
  Status nc(int status, const char* call) const { return ncStatus(status, source_, call); }

  // Finds the group holding the data: the first (depth first) with a variable of at least
  // @p minDims dimensions; -1 when there is none.
  Result<int> dataGroup(int group, int minDims) const {
    int nvars = 0;
    if (auto s = nc(nc_inq_nvars(group, &nvars), "nc_inq_nvars"); !s) return s.error();
    for (int v = 0; v < nvars; ++v) {
      int ndims = 0;
      if (auto s = nc(nc_inq_varndims(group, v, &ndims), "nc_inq_varndims"); !s) return s.error();
      if (ndims >= minDims) return group;
    }
    int ngroups = 0;
    if (auto s = nc(nc_inq_grps(group, &ngroups, nullptr), "nc_inq_grps"); !s) return s.error();
    std::vector<int> groups(std::size_t(std::max(ngroups, 0)));
    if (ngroups > 0)
      if (auto s = nc(nc_inq_grps(group, nullptr, groups.data()), "nc_inq_grps"); !s)
        return s.error();
    for (int g : groups) {
      auto found = dataGroup(g, minDims);
      if (!found || found.value() >= 0) return found;
    }
    return -1;
  }

  Role classify(int group, int var, const std::string& name, AxisInfo& a) const {
    const std::string axis = lower(textAttribute(group, var, "axis").value_or(""));
    const std::string standard = lower(textAttribute(group, var, "standard_name").value_or(""));
    const std::string units = lower(textAttribute(group, var, "units").value_or(""));
    const std::string positive = lower(textAttribute(group, var, "positive").value_or(""));
    const std::string n = lower(name);
    a.units = units;
    a.positiveDown = positive == "down";
    if (axis == "x" || standard == "longitude" || standard == "grid_longitude" ||
        standard == "projection_x_coordinate" || units.rfind("degrees_east", 0) == 0 ||
        units == "degree_east" || units == "degreese" || n == "lon" || n == "longitude")
      return Role::Lon;
    if (axis == "y" || standard == "latitude" || standard == "grid_latitude" ||
        standard == "projection_y_coordinate" || units.rfind("degrees_north", 0) == 0 ||
        units == "degree_north" || units == "degreesn" || n == "lat" || n == "latitude")
      return Role::Lat;
    if (axis == "t" || standard == "time" || units.find(" since ") != std::string::npos ||
        n == "time")
      return Role::Time;
    if (axis == "z" || !positive.empty() || standard == "air_pressure" || standard == "height" ||
        standard == "altitude" || standard == "depth" ||
        standard.find("hybrid") != std::string::npos || n == "lev" || n == "level" || n == "z" ||
        n == "depth" || n == "height" || n == "plev")
      return Role::Vertical;
    return Role::None;
  }

  // The coordinate variables of @p group's dimensions (and its parents'): 1D variables named
  // like their dimension, searched up the groups, classified and unpacked.
  // The ids of @p group's dimensions, and its parents' with @p parents.
  Result<std::vector<int>> dimensionIds(int group, bool parents) const {
    int n = 0;
    if (auto s = nc(nc_inq_dimids(group, &n, nullptr, parents), "nc_inq_dimids"); !s)
      return s.error();
    std::vector<int> ids(std::size_t(std::max(n, 0)));
    if (auto s = nc(nc_inq_dimids(group, &n, ids.data(), parents), "nc_inq_dimids"); !s)
      return s.error();
    return ids;
  }

  Result<std::map<int, AxisInfo>> readAxes(int group) const {
    auto dimIds = dimensionIds(group, true);
    if (!dimIds) return dimIds.error();
    // NetCDF-C reads a classic header whose dimensions share a name; which one a variable of
    // that name describes cannot be told. (A netCDF-4 group may reuse a parent's name: only a
    // group's own dimensions must differ.)
    {
      auto ownIds = dimensionIds(group, false);
      if (!ownIds) return ownIds.error();
      std::set<std::string> names;
      for (int dim : ownIds.value()) {
        char name[NC_MAX_NAME + 1] = {0};
        if (auto s = nc(nc_inq_dimname(group, dim, name), "nc_inq_dimname"); !s) return s.error();
        if (!names.insert(name).second)
          return makeError(fmt::format(
              "{}: corrupt NetCDF header: two dimensions are named '{}' (names must be unique)",
              source_, name));
      }
    }
    std::map<int, AxisInfo> axes;
    for (int dim : dimIds.value()) {
      char dimName[NC_MAX_NAME + 1] = {0};
      std::size_t len = 0;
      if (auto s = nc(nc_inq_dim(group, dim, dimName, &len), "nc_inq_dim"); !s) return s.error();
      AxisInfo a;
      a.dim = dim;
      a.name = dimName;
      int g = -1, var = -1;
      if (findVariable(group, dimName, g, var)) {
        int vdims = 0;
        if (auto s = nc(nc_inq_varndims(g, var, &vdims), "nc_inq_varndims"); !s) return s.error();
        // A coordinate variable is the 1D variable over its own dimension. Another variable of
        // the dimension's name (a header may hold two dimensions of one name) is not one: its
        // values are not this dimension's, nor of its length (read into a buffer of this
        // length, they would overrun it; found by tests/fuzz/fuzz_netcdf.cpp).
        int vdim = -1;
        if (vdims == 1)
          if (auto s = nc(nc_inq_vardimid(g, var, &vdim), "nc_inq_vardimid"); !s) return s.error();
        if (vdims == 1 && vdim == dim) {
          a.values.resize(len);
          if (auto s = nc(nc_get_var_double(g, var, a.values.data()), "reading an axis"); !s)
            return makeError(fmt::format("{} ('{}')", s.error().message, dimName));
          a.role = classify(g, var, dimName, a);
          a.group = g;
          a.var = var;
          a.standardName = lower(textAttribute(g, var, "standard_name").value_or(""));
          a.formulaTerms = textAttribute(g, var, "formula_terms").value_or("");
          if (a.formulaTerms.empty() && lower(a.units) == "hybrid_sigma_pressure")
            legacyHybrid(g, var, a);
          const auto scale = numberAttribute(g, var, "scale_factor");
          const auto offset = numberAttribute(g, var, "add_offset");
          for (double& v : a.values)
            v = v * (scale.empty() ? 1.0 : scale[0]) + (offset.empty() ? 0.0 : offset[0]);
        }
      }
      axes[dim] = a;
    }
    if (auto s = adoptFormulaCoordinates(group, axes); !s) return s.error();
    return axes;
  }

  // NCAR CAM's legacy hybrid convention: units "hybrid_sigma_pressure" and attributes A_var,
  // B_var, P0_var and PS_var naming the coefficients, the reference pressure and the surface
  // pressure, read as the CF form "a: A b: B p0: P0 ps: PS". P0 absent from the file means
  // CAM's 100 000 Pa, said in a warning. Without A_var, B_var and PS_var the axis stays as it
  // is (and is refused with its units named).
  void legacyHybrid(int g, int var, AxisInfo& a) const {
    const auto aVar = textAttribute(g, var, "A_var"), bVar = textAttribute(g, var, "B_var"),
               psVar = textAttribute(g, var, "PS_var"), p0Var = textAttribute(g, var, "P0_var");
    if (!aVar || !bVar || !psVar) return;
    int pg = -1, pv = -1;
    std::string p0 = p0Var.value_or("");
    if (p0.empty() || !findVariable(g, p0, pg, pv)) {
      a.note = fmt::format("{}: hybrid axis '{}' (CAM's legacy convention) has no reference "
                           "pressure{}; assuming CAM's P0 = 100000 Pa",
                           source_, a.name, p0.empty() ? "" : " variable '" + p0 + "'");
      p0 = "100000";
    }
    a.standardName = "atmosphere_hybrid_sigma_pressure_coordinate";
    a.formulaTerms = fmt::format("a: {} b: {} p0: {} ps: {}", *aVar, *bVar, p0, *psVar);
  }

  // A dimension whose hybrid formula lies on an auxiliary coordinate takes the formula from it
  // (the UM's layout as Iris writes it: model_level_number the dimension's coordinate, and
  // level_height beside it with the atmosphere_hybrid_height_coordinate standard name and the
  // formula_terms); so does a dimension with no coordinate variable, which takes its values.
  Status adoptFormulaCoordinates(int group, std::map<int, AxisInfo>& axes) const {
    int nvars = 0;
    if (auto s = nc(nc_inq_nvars(group, &nvars), "nc_inq_nvars"); !s) return s;
    for (int v = 0; v < nvars; ++v) {
      int nd = 0, dim = -1;
      if (nc_inq_varndims(group, v, &nd) != NC_NOERR || nd != 1 ||
          nc_inq_vardimid(group, v, &dim) != NC_NOERR)
        continue;
      const auto it = axes.find(dim);
      const auto terms = textAttribute(group, v, "formula_terms");
      const std::string standard = lower(textAttribute(group, v, "standard_name").value_or(""));
      if (it == axes.end() || !it->second.formulaTerms.empty() || !terms ||
          !HybridLevels::isHybrid(standard))
        continue;
      AxisInfo& a = it->second;
      if (a.values.empty()) {
        std::size_t len = 0;
        if (auto s = nc(nc_inq_dimlen(group, dim, &len), "nc_inq_dimlen"); !s) return s;
        a.values.resize(len);
        if (auto s = nc(nc_get_var_double(group, v, a.values.data()), "reading an axis"); !s)
          return s;
      }
      a.role = Role::Vertical;
      a.standardName = standard;
      a.formulaTerms = *terms;
      a.group = group;
    }
    return Ok{};
  }

  // Why variable @p v (with these dimension roles) cannot be drawn; empty when it can.
  // @p flatVertical: every vertical dimension it has holds one level (CORDEX's 2 m tas on
  // height = 1), which a 2D field may have.
  std::string unsupportedBecause(int group, int v, int vdims, const std::vector<Role>& roles,
                                 bool flatVertical) const {
    int counts[5] = {0, 0, 0, 0, 0};
    for (Role r : roles) counts[int(r)]++;
    const auto coordinates = textAttribute(group, v, "coordinates");
    if (counts[int(Role::Lon)] != 1 || counts[int(Role::Lat)] != 1)
      return !coordinates ? "has no longitude and latitude dimensions with coordinate "
                            "variables (expected CF axes X and Y)"
             : textAttribute(group, v, "grid_mapping")
                 ? "uses 2D coordinates '" + *coordinates +
                       "' on dimensions without 1D coordinate variables; expected its grid "
                       "mapping's projection_x/y_coordinate (or grid_longitude/latitude) axes"
                 : "uses 2D coordinates '" + *coordinates +
                       "' and names no grid_mapping: a curvilinear grid without a projection "
                       "is not read (expected a grid_mapping and its projection_x/y_coordinate "
                       "axes)";
    const bool oneLevel = flatVertical && counts[int(Role::Vertical)] == 1;
    if (surface_ && counts[int(Role::Vertical)] != 0 && !oneLevel)
      return "has a vertical dimension of more than one level; expected a 2D surface field on "
             "longitude and latitude";
    if (!surface_ && counts[int(Role::Vertical)] != 1)
      return fmt::format(
          "has {} dimensions without a vertical axis; expected 3 spatial "
          "dimensions (vertical, latitude, longitude)",
          vdims);
    if (counts[int(Role::None)] > 0 || counts[int(Role::Time)] > 1)
      return "has a dimension that is none of longitude, latitude, vertical or time";
    return {};
  }

  // Variable @p v of @p group: a field to draw (into variables_ and vars_), an unsupported one
  // (into unsupported_, with the reason), or neither (a coordinate, a scalar or a series).
  // @p grid: the first field's lon/lat/vertical dimensions, which every field must share.
  Status describeVariable(int group, int v, std::map<int, AxisInfo>& axes,
                          const std::vector<std::string>& auxiliary,
                          std::optional<std::vector<int>>& grid) {
    char name[NC_MAX_NAME + 1] = {0};
    int vdims = 0;
    if (auto s = nc(nc_inq_varname(group, v, name), "nc_inq_varname"); !s) return s;
    if (auto s = nc(nc_inq_varndims(group, v, &vdims), "nc_inq_varndims"); !s) return s;
    std::vector<int> dims(std::size_t(std::max(vdims, 0)));
    if (vdims > 0)
      if (auto s = nc(nc_inq_vardimid(group, v, dims.data()), "nc_inq_vardimid"); !s) return s;
    if (axes.count(dims.empty() ? -1 : dims[0]) && vdims == 1 && axes[dims[0]].name == name)
      return Ok{};  // a coordinate variable
    if (vdims < 2) return Ok{};  // scalars and 1D series are not fields
    if (std::find(auxiliary.begin(), auxiliary.end(), name) != auxiliary.end()) return Ok{};
    std::vector<Role> roles;
    for (int dim : dims) roles.push_back(axes.count(dim) ? axes[dim].role : Role::None);
    bool flatVertical = true;
    for (std::size_t i = 0; i < dims.size(); ++i)
      if (roles[i] == Role::Vertical) {
        std::size_t len = 0;
        if (auto s = nc(nc_inq_dimlen(group, dims[i], &len), "nc_inq_dimlen"); !s) return s;
        flatVertical = flatVertical && len == 1;
      }
    if (std::string problem = unsupportedBecause(group, v, vdims, roles, flatVertical);
        !problem.empty()) {
      unsupported_[name] = problem;
      return Ok{};
    }
    std::vector<int> spatial(3, -1);
    for (std::size_t i = 0; i < dims.size(); ++i) {
      if (roles[i] == Role::Lon) spatial[0] = dims[i];
      if (roles[i] == Role::Lat) spatial[1] = dims[i];
      if (roles[i] == Role::Vertical) spatial[2] = dims[i];
    }
    if (!grid) grid = spatial;
    if (*grid != spatial) {
      unsupported_[name] = "lies on another grid than the first variable (one grid per dataset)";
      return Ok{};
    }
    VarInfo info;
    info.group = group;
    info.id = v;
    info.dims = dims;
    info.roles = roles;
    if (auto s = fillRules(group, v, info); !s) return s;
    // A chunked variable's levels a chunk (netCDF-4): reads of whole chunks decompress each once.
    int storage = NC_CONTIGUOUS;
    std::vector<std::size_t> chunks(dims.size(), 0);
    if (nc_inq_var_chunking(group, v, &storage, chunks.data()) == NC_NOERR && storage == NC_CHUNKED)
      for (std::size_t i = 0; i < dims.size(); ++i)
        if (roles[i] == Role::Vertical) info.chunkLevels = chunks[i];
    Variable var;
    var.name = name;
    var.longName = textAttribute(group, v, "long_name").value_or("");
    var.units = textAttribute(group, v, "units").value_or("");
    var.standardName = textAttribute(group, v, "standard_name").value_or("");
    for (int dim : dims) var.dims.push_back(axes[dim].name);
    var.missingRule =
        "NaN where the value equals _FillValue or missing_value, lies outside "
        "valid_min/valid_max/valid_range (before unpacking), or is not finite";
    variables_.push_back(var);
    vars_[name] = info;
    return Ok{};
  }

  // A variable's missing-value rules and packing (CF: _FillValue or the type's default fill,
  // missing_value, valid_min/valid_max/valid_range, scale_factor/add_offset).
  Status fillRules(int group, int v, VarInfo& info) const {
    for (const char* att : {"_FillValue", "missing_value"})
      for (double f : numberAttribute(group, v, att)) info.fills.push_back(f);
    nc_type type;
    if (auto s = nc(nc_inq_vartype(group, v, &type), "nc_inq_vartype"); !s) return s;
    info.type = type;
    if (numberAttribute(group, v, "_FillValue").empty()) {
      // NetCDF's default fill for the type applies when no _FillValue is given.
      if (type == NC_FLOAT) info.fills.push_back(double(NC_FILL_FLOAT));
      if (type == NC_DOUBLE) info.fills.push_back(NC_FILL_DOUBLE);
      if (type == NC_SHORT) info.fills.push_back(NC_FILL_SHORT);
      if (type == NC_INT) info.fills.push_back(NC_FILL_INT);
      if (type == NC_BYTE) info.fills.push_back(NC_FILL_BYTE);
    }
    const auto range = numberAttribute(group, v, "valid_range");
    if (range.size() == 2) {
      info.validMin = range[0];
      info.validMax = range[1];
    }
    if (auto mn = numberAttribute(group, v, "valid_min"); !mn.empty()) info.validMin = mn[0];
    if (auto mx = numberAttribute(group, v, "valid_max"); !mx.empty()) info.validMax = mx[0];
    if (auto sc = numberAttribute(group, v, "scale_factor"); !sc.empty()) info.scale = sc[0];
    if (auto of = numberAttribute(group, v, "add_offset"); !of.empty()) info.offset = of[0];
    info.standardName = lower(textAttribute(group, v, "standard_name").value_or(""));
    info.units = lower(textAttribute(group, v, "units").value_or(""));
    return Ok{};
  }

  Status scan(std::vector<std::string>& warnings) {
    auto found = dataGroup(ncid_, surface_ ? 2 : 3);
    if (!found) return found.error();
    const int group = found.value();
    if (group < 0)
      return makeError(fmt::format("{}: no variable with {} or more dimensions (expected a {})",
                                   source_, surface_ ? 2 : 3,
                                   surface_ ? "2D field on lon/lat" : "3D field on lon/lat/vertical"));
    auto axesRead = readAxes(group);
    if (!axesRead) return axesRead.error();
    std::map<int, AxisInfo>& axes = axesRead.value();
    int nvars = 0;
    if (auto s = nc(nc_inq_nvars(group, &nvars), "nc_inq_nvars"); !s) return s;
    // Variables named in a `coordinates` attribute are coordinates, and those named by
    // `bounds` or `climatology` (CF cell boundaries, such as lat_bnds) describe cells: none is
    // a field.
    std::vector<std::string> auxiliary;
    for (int v = 0; v < nvars; ++v) {
      for (const char* attribute : {"coordinates", "bounds", "climatology"})
        if (auto c = textAttribute(group, v, attribute)) {
          std::istringstream words(*c);
          for (std::string w; words >> w;) auxiliary.push_back(w);
        }
    }
    std::optional<std::vector<int>> grid;  // lon, lat, vertical dims of the first 3D variable
    for (int v = 0; v < nvars; ++v)
      if (auto s = describeVariable(group, v, axes, auxiliary, grid); !s) return s;
    if (!grid) {
      if (!unsupported_.empty()) {
        const auto& [name, why] = *unsupported_.begin();
        return makeError(fmt::format("{}: variable '{}' {}", source_, name, why));
      }
      return makeError(
          fmt::format("{}: no 3D variable on longitude, latitude and vertical axes", source_));
    }
    if (auto s = readGridMapping(axes.at((*grid)[0]), axes.at((*grid)[1]), warnings); !s)
      return s;
    AxisInfo surfaceLevel;  // a surface field: one level at 0 m
    surfaceLevel.name = "surface";
    surfaceLevel.units = "m";
    surfaceLevel.values = {0.0};
    if (auto s = buildAxes(axes.at((*grid)[0]), axes.at((*grid)[1]),
                           surface_ ? surfaceLevel : axes.at((*grid)[2]), axes, warnings);
        !s)
      return s;
    if (!surface_)
      if (auto s = checkCoordinates(axes.at((*grid)[0]), axes.at((*grid)[1])); !s) return s;
    if (plane_ && resample_ && !hybrid_)
      warnings.push_back(fmt::format("{}: --resample resamples WRF's grids and columns' levels; "
                                     "a CF grid on a projection's plane is always served on "
                                     "its own nodes",
                                     source_));
    if (hybrid_) return resample_ ? measureHybridError(warnings) : keepHybridColumns();
    if (verticalKind_ == VerticalKind::Pressure) return useGeopotential(warnings);
    return Ok{};
  }

  // The horizontal axes' coordinates (CF 5.6): geographic, or longitude and latitude about a
  // rotated pole (standard names grid_longitude and grid_latitude, or a rotated_latitude_
  // longitude grid mapping on the first field), kept as the grid's own (gridRotation_), or a
  // projection's plane (projection_x/y_coordinate, or lengths, on a lambert_conformal_conic,
  // polar_stereographic or mercator mapping: plane_). Plane axes on another mapping, or on
  // none, are refused by name, not read as degrees.
  Status readGridMapping(const AxisInfo& lon, const AxisInfo& lat, std::vector<std::string>& warnings) {
    const VarInfo& first = vars_.at(variables_.front().name);
    const std::string mappingName =
        textAttribute(first.group, first.id, "grid_mapping").value_or("");
    std::string kind, name;
    int mg = -1, mv = -1;
    if (!mappingName.empty()) {
      // CF 1.7's extended form "crs: x y" names the mapping first.
      name = mappingName.substr(0, mappingName.find_first_of(": "));
      if (findVariable(first.group, name, mg, mv))
        kind = lower(textAttribute(mg, mv, "grid_mapping_name").value_or(""));
    }
    const bool gridAxes =
        lon.standardName == "grid_longitude" || lat.standardName == "grid_latitude";
    const bool lengths = lengthUnitMetres(lon.units) > 0.0 && lengthUnitMetres(lat.units) > 0.0;
    const bool planeAxes = lon.standardName == "projection_x_coordinate" ||
                           lat.standardName == "projection_y_coordinate" ||
                           (isCfPlane(kind) && lengths);
    if (planeAxes && isCfPlane(kind) && !surface_) {
      auto plane = readCfPlane(source_, mg, mv, name, kind);
      if (!plane) return plane.error();
      if (plane->radiusAssumed)
        warnings.push_back(fmt::format("{}: grid mapping '{}' gives no earth shape; taken as a "
                                       "sphere of {:.0f} m (GRIB 2's)",
                                       source_, name, kAssumedEarthRadius));
      plane_ = std::move(plane.value());
      return Ok{};
    }
    if (planeAxes || (!kind.empty() && kind != "rotated_latitude_longitude" &&
                      kind != "latitude_longitude" && gridAxes))
      return makeError(fmt::format(
          "{}: axes '{}' and '{}' lie on a map projection's plane (grid mapping '{}'); this "
          "reader takes longitude/latitude axes, plain or about a rotated pole, or a "
          "lambert_conformal_conic, polar_stereographic or mercator plane{}",
          source_, lon.name, lat.name, kind.empty() ? mappingName : kind,
          surface_ ? " for 3D data (a surface layer on one is not read yet)" : " named by the "
                     "variable's grid_mapping"));
    if (kind != "rotated_latitude_longitude" && !gridAxes) return Ok{};
    return readRotatedPole(lon, lat, kind, mappingName, mg, mv);
  }

  // A rotated_latitude_longitude mapping's pole (gridRotation_).
  Status readRotatedPole(const AxisInfo& lon, const AxisInfo& lat, const std::string& kind,
                         const std::string& mappingName, int mg, int mv) {
    if (kind != "rotated_latitude_longitude")
      return makeError(fmt::format(
          "{}: axes '{}' and '{}' are grid_longitude and grid_latitude (about a rotated pole) "
          "but variable '{}' names no rotated_latitude_longitude grid mapping{}; expected one "
          "with grid_north_pole_latitude and grid_north_pole_longitude",
          source_, lon.name, lat.name, variables_.front().name,
          mappingName.empty() ? "" : " ('" + mappingName + "' is not one)"));
    const auto poleLat = numberAttribute(mg, mv, "grid_north_pole_latitude");
    const auto poleLon = numberAttribute(mg, mv, "grid_north_pole_longitude");
    const auto northLon = numberAttribute(mg, mv, "north_pole_grid_longitude");
    if (poleLat.size() != 1 || poleLon.size() != 1)
      return makeError(fmt::format(
          "{}: rotated_latitude_longitude grid mapping '{}' lacks grid_north_pole_latitude or "
          "grid_north_pole_longitude; expected one number each (degrees)",
          source_, mappingName));
    auto rotation = geo::GridRotation::fromCf(geo::radians(poleLon[0]), geo::radians(poleLat[0]),
                                              geo::radians(northLon.empty() ? 0.0 : northLon[0]));
    if (!rotation)
      return makeError(
          fmt::format("{}: grid mapping '{}': {}", source_, mappingName, rotation.error().message));
    gridRotation_ = rotation.value();
    return Ok{};
  }

  // Whether a strictly monotonic axis of at least two values ascends; an error otherwise.
  Result<bool> ascending(const AxisInfo& a) const {
    if (a.values.size() < 2)
      return makeError(fmt::format("{}: axis '{}' has {} value(s); expected at least 2", source_,
                                   a.name, a.values.size()));
    const bool up = a.values[1] > a.values[0];
    for (std::size_t i = 1; i < a.values.size(); ++i)
      if ((a.values[i] > a.values[i - 1]) != up || a.values[i] == a.values[i - 1])
        return makeError(fmt::format("{}: axis '{}' is not monotonic at index {} ({} after {})",
                                     source_, a.name, i, a.values[i], a.values[i - 1]));
    return up;
  }

  Status buildAxes(const AxisInfo& lon, const AxisInfo& lat, const AxisInfo& vert,
                   const std::map<int, AxisInfo>& all, std::vector<std::string>& warnings) {
    for (const AxisInfo* a : {&lon, &lat, &vert}) {
      for (double v : a->values)
        if (!std::isfinite(v))
          return makeError(fmt::format("{}: axis '{}' holds a non-finite value", source_, a->name));
    }
    if (auto s = plane_ ? planeAxes(lon, lat) : geographicAxes(lon, lat, warnings); !s) return s;
    auto vertUp = surface_ ? Result<bool>(true) : ascending(vert);
    if (!vertUp) return vertUp.error();

    // Vertical → altitude in metres, ascending.
    auto altitudes = verticalAltitudes(vert, all, warnings);
    if (!altitudes) return altitudes.error();
    std::vector<double> alt = std::move(altitudes.value());
    flip_[2] = alt.front() > alt.back();
    if (flip_[2]) std::reverse(alt.begin(), alt.end());
    vertical_.name = vert.name;
    vertical_.units = "m";
    vertical_.values = alt;
    vertical_.classify();
    vertical_.ascending = !flip_[2];  // altitude increasing with the file's index

    readTime(all, warnings);
    return Ok{};
  }

  // Longitude and latitude axes in degrees (geographic, or about a rotated pole), served
  // ascending in radians, and the extent they cover.
  Status geographicAxes(const AxisInfo& lon, const AxisInfo& lat, std::vector<std::string>& warnings) {
    auto lonUp = ascending(lon);
    if (!lonUp) return lonUp.error();
    auto latUp = ascending(lat);
    if (!latUp) return latUp.error();

    // Longitude: ascending degrees; a repeated wrap column (last = first + 360) is dropped.
    std::vector<double> lonDeg = lon.values;
    flip_[0] = !lonUp.value();
    if (flip_[0]) std::reverse(lonDeg.begin(), lonDeg.end());
    const double step = (lonDeg.back() - lonDeg.front()) / double(lonDeg.size() - 1);
    bool wraps = false;
    if (std::abs(lonDeg.back() - lonDeg.front() - 360.0) < 1e-6 * 360.0) {
      warnings.push_back(
          fmt::format("{}: longitude '{}' repeats its first column at +360; the "
                      "repeated column is ignored",
                      source_, lon.name));
      lonDeg.pop_back();
      repeatedLon_ = true;
      wraps = true;
    } else if (std::abs(lonDeg.back() - lonDeg.front() + step - 360.0) < 0.01 * std::abs(step)) {
      wraps = true;
    }
    if (lonDeg.back() - lonDeg.front() > 360.0 + 1e-9)
      return makeError(
          fmt::format("{}: longitude '{}' spans more than 360 degrees", source_, lon.name));
    if (lat.values.front() < -90.0 - 1e-9 || lat.values.back() > 90.0 + 1e-9 ||
        *std::max_element(lat.values.begin(), lat.values.end()) > 90.0 + 1e-9 ||
        *std::min_element(lat.values.begin(), lat.values.end()) < -90.0 - 1e-9)
      return makeError(fmt::format("{}: latitude '{}' leaves -90..90 degrees", source_, lat.name));
    lon_.name = lon.name;
    lon_.units = "rad";
    for (double v : lonDeg) lon_.values.push_back(geo::radians(v));
    lon_.classify();
    lon_.ascending = lonUp.value();  // as the file has it; the data is served ascending
    lon_.wraps = wraps;

    std::vector<double> latDeg = lat.values;
    flip_[1] = !latUp.value();
    if (flip_[1]) std::reverse(latDeg.begin(), latDeg.end());
    lat_.name = lat.name;
    lat_.units = "rad";
    for (double v : latDeg) lat_.values.push_back(geo::radians(v));
    lat_.classify();
    lat_.ascending = latUp.value();

    // Extent: cell edges half a step beyond the outer points of a wrapping axis; the outer
    // points themselves otherwise (the data is defined between its samples).
    const double west = lonDeg.front();
    const double east = wraps ? west + 360.0 : lonDeg.back();
    auto extent = geo::GeoExtent::fromDegrees(west, latDeg.front(), east, latDeg.back());
    if (!extent)
      return makeError(
          fmt::format("{}: the axes give no usable extent: {}", source_, extent.error().message));
    extent_ = extent.value();
    return Ok{};
  }

  // The longest side a projection plane's lattice may have: the Earth's circumference.
  static constexpr double kLongestPlaneMetres = 4.0e7;

  // Axes on a projection's plane (plane_): lengths, evenly spaced (a lattice), taken to
  // MapProjection's plane in metres. The cones are served as that lattice (Dataset::lattice()),
  // Mercator as the lon/lat grid it is (its columns are meridians, its rows parallels).
  Status planeAxes(const AxisInfo& x, const AxisInfo& y) {
    std::vector<double> plane[2];
    for (int a = 0; a < 2; ++a) {
      const AxisInfo& axis = a == 0 ? x : y;
      const double toM = lengthUnitMetres(axis.units);
      if (!(toM > 0.0))
        return makeError(fmt::format("{}: projection axis '{}' has units '{}'; expected a "
                                     "length (m or km) on grid mapping '{}'",
                                     source_, axis.name, axis.units, plane_->mapping));
      auto up = ascending(axis);
      if (!up) return up.error();
      flip_[a] = !up.value();
      const double origin = a == 0 ? plane_->originX : plane_->originY;
      for (double v : axis.values) plane[a].push_back(v * toM + origin);
      if (flip_[a]) std::reverse(plane[a].begin(), plane[a].end());
      const std::vector<double>& v = plane[a];
      const double step = (v.back() - v.front()) / double(v.size() - 1);
      // (Found by fuzzing, tests/fuzz: axes of denormal metres made a lattice of no size,
      // whose outline has no extent.)
      if (!(step >= 1.0) || !(v.back() - v.front() <= kLongestPlaneMetres))
        return makeError(fmt::format(
            "{}: projection axis '{}' has cells of {:.6g} m over {:.6g} km; expected cells of "
            "at least 1 m over at most {:.0f} km",
            source_, axis.name, step, (v.back() - v.front()) / 1000.0, kLongestPlaneMetres / 1000.0));
      for (std::size_t i = 1; i + 1 < v.size(); ++i)
        if (const double off = (v[i] - (v.front() + double(i) * step)) / step; std::abs(off) > 1e-3)
          return makeError(fmt::format(
              "{}: projection axis '{}' is not evenly spaced: its value {} lies {:.3g} cells "
              "from the lattice of its ends; expected a lattice (x0 + i dx)",
              source_, axis.name, flip_[a] ? v.size() - 1 - i : i, off));
    }
    const geo::MapProjection& p = plane_->projection;
    lon_ = Axis{x.name, "m", plane[0]};
    lat_ = Axis{y.name, "m", plane[1]};
    if (geo::Lattice::isCone(p)) {
      latticeProjection_ = p;
      extent_ = lattice()->geographicBounds();
    } else {
      lon_.units = lat_.units = "rad";
      for (double& v : lon_.values) v = p.inverse({v, 0.0}).lon;
      for (double& v : lat_.values) v = p.inverse({0.0, v}).lat;
      if (!(std::abs(lat_.values.front()) <= geo::radians(89.5) &&
            std::abs(lat_.values.back()) <= geo::radians(89.5)))
        return makeError(fmt::format("{}: projection axis '{}' reaches {:.3f}° on a Mercator "
                                     "plane; expected within 89.5° of the equator",
                                     source_, y.name,
                                     geo::degrees(std::max(std::abs(lat_.values.front()),
                                                           std::abs(lat_.values.back())))));
      const double span = lon_.values.back() - lon_.values.front();
      const double step = span / double(lon_.size() - 1);
      if (span > geo::kTwoPi + 1e-9)
        return makeError(fmt::format("{}: projection axis '{}' spans more than 360 degrees of "
                                     "longitude", source_, x.name));
      lon_.wraps = std::abs(span + step - geo::kTwoPi) < 0.01 * step;
      const double west = geo::degrees(lon_.values.front());
      auto extent = geo::GeoExtent::fromDegrees(
          west, geo::degrees(lat_.values.front()),
          lon_.wraps ? west + 360.0 : geo::degrees(lon_.values.back()),
          geo::degrees(lat_.values.back()));
      if (!extent)
        return makeError(fmt::format("{}: the axes give no usable extent: {}", source_,
                                     extent.error().message));
      extent_ = extent.value();
    }
    lon_.classify();
    lat_.classify();
    lon_.ascending = !flip_[0];
    lat_.ascending = !flip_[1];
    return Ok{};
  }

  // The first variable's 2D latitude and longitude (its `coordinates`, CF 5.2) on the grid's
  // two horizontal dimensions, served order (lon fastest, a repeated wrap column dropped as
  // the axes drop it), degrees; empty where it has none.
  Result<std::pair<std::vector<double>, std::vector<double>>> coordinates2D(
      const AxisInfo& lon, const AxisInfo& lat, std::string& names) const {
    const VarInfo& first = vars_.at(variables_.front().name);
    std::istringstream words(textAttribute(first.group, first.id, "coordinates").value_or(""));
    std::vector<double> found[2];  // latitude, longitude
    std::string named[2];
    const std::size_t fileNx = lon.values.size(), ny = lat.values.size(), nx = lon_.size();
    for (std::string w; words >> w;) {
      int g = -1, v = -1, nd = 0, dims[2] = {-1, -1};
      if (!findVariable(first.group, w, g, v) || nc_inq_varndims(g, v, &nd) != NC_NOERR || nd != 2 ||
          nc_inq_vardimid(g, v, dims) != NC_NOERR)
        continue;
      const std::string standard = lower(textAttribute(g, v, "standard_name").value_or(""));
      const std::string units = lower(textAttribute(g, v, "units").value_or(""));
      const int which = standard == "latitude" || units.rfind("degrees_north", 0) == 0 ? 0
                        : standard == "longitude" || units.rfind("degrees_east", 0) == 0 ? 1
                                                                                        : -1;
      const bool latFirst = dims[0] == lat.dim && dims[1] == lon.dim;
      if (which < 0 || (!latFirst && !(dims[0] == lon.dim && dims[1] == lat.dim))) continue;
      std::vector<double> raw(fileNx * ny);
      if (auto s = nc(nc_get_var_double(g, v, raw.data()), "reading 2D coordinates"); !s)
        return makeError(fmt::format("{} ('{}')", s.error().message, w));
      const auto scale = numberAttribute(g, v, "scale_factor");
      const auto offset = numberAttribute(g, v, "add_offset");
      std::vector<double>& out = found[which];
      out.resize(nx * ny);
      for (std::size_t j = 0; j < ny; ++j)
        for (std::size_t i = 0; i < nx; ++i) {
          const std::size_t fi = flip_[0] ? fileNx - 1 - i : i, fj = flip_[1] ? ny - 1 - j : j;
          const double r = raw[latFirst ? fi + fileNx * fj : fj + ny * fi];
          out[i + nx * j] = r * (scale.empty() ? 1.0 : scale[0]) + (offset.empty() ? 0.0 : offset[0]);
        }
      named[which] = w;
    }
    if (found[0].empty() || found[1].empty()) return std::pair<std::vector<double>, std::vector<double>>{};
    names = "'" + named[0] + "'/'" + named[1] + "'";
    return std::pair{std::move(found[0]), std::move(found[1])};
  }

  // A grid on a plane or about a rotated pole, as info reports it (mapGrid_), against the
  // file's own 2D latitude/longitude where it has them: each node where the served grid puts
  // it (columnAt) against them, the worst kept; an error beyond a quarter of a cell (the
  // mapping's attributes contradict the coordinates: they fit no lattice of these axes).
  Status checkCoordinates(const AxisInfo& lon, const AxisInfo& lat) {
    if (!plane_ && gridRotation_.isIdentity()) return Ok{};
    const std::size_t nx = lon_.size(), ny = lat_.size();
    MapGrid g;
    g.nx = nx;
    g.ny = ny;
    const double radius = plane_ ? plane_->projection.radius() : geo::kEarthRadiusMeters;
    if (plane_) {
      const geo::MapProjection& p = plane_->projection;
      g.projection = fmt::format("{} (CF {} '{}'): {}", p.name(), plane_->kind, plane_->mapping,
                                 p.describe());
      g.dxMeters = std::abs(lon.values[1] - lon.values[0]) * lengthUnitMetres(lon.units);
      g.dyMeters = std::abs(lat.values[1] - lat.values[0]) * lengthUnitMetres(lat.units);
    } else {
      g.projection = "rotated lat-lon (CF rotated_latitude_longitude): " + gridRotation_.describe();
      g.dxMeters = radius * std::abs(lon_.values[1] - lon_.values[0]);
      g.dyMeters = radius * std::abs(lat_.values[1] - lat_.values[0]);
    }
    std::string names;
    auto coords = coordinates2D(lon, lat, names);
    if (!coords) return coords.error();
    g.checked = !coords->first.empty();
    g.coordinates = g.checked ? names : "";
    mapGrid_ = g;
    if (!g.checked) return Ok{};
    const auto unit = [](double lonRad, double latRad) {
      return glm::dvec3(std::cos(latRad) * std::cos(lonRad), std::cos(latRad) * std::sin(lonRad),
                        std::sin(latRad));
    };
    const auto angle = [](const glm::dvec3& a, const glm::dvec3& b) {
      return std::atan2(glm::length(glm::cross(a, b)), glm::dot(a, b));
    };
    std::vector<glm::dvec3> node(nx * ny);
    for (std::size_t j = 0; j < ny; ++j)
      for (std::size_t i = 0; i < nx; ++i) {
        const geo::Cartographic c = columnAt(i, j);
        node[i + nx * j] = unit(c.longitudeRadians, c.latitudeRadians);
      }
    double worst = 0.0, worstM = 0.0;
    std::size_t wi = 0, wj = 0;
    for (std::size_t j = 0; j < ny; ++j)
      for (std::size_t i = 0; i < nx; ++i) {
        const std::size_t n = i + nx * j;
        const double la = coords->first[n], lo = coords->second[n];
        if (!(std::abs(la) <= 90.0 && std::abs(lo) <= 720.0))
          return makeError(fmt::format("{}: 2D coordinates {} at ({}, {}) are ({}, {}); expected "
                                       "a latitude and longitude in degrees",
                                       source_, names, i, j, la, lo));
        double cell = std::numeric_limits<double>::infinity();
        if (i > 0) cell = std::min(cell, angle(node[n], node[n - 1]));
        if (i + 1 < nx) cell = std::min(cell, angle(node[n], node[n + 1]));
        if (j > 0) cell = std::min(cell, angle(node[n], node[n - nx]));
        if (j + 1 < ny) cell = std::min(cell, angle(node[n], node[n + nx]));
        const double d = angle(node[n], unit(geo::radians(lo), geo::radians(la)));
        if (d / cell <= worst) continue;
        worst = d / cell;
        worstM = d * radius;
        wi = i;
        wj = j;
      }
    mapGrid_->worstCells = worst;
    mapGrid_->worstMeters = worstM;
    if (worst <= 0.25) return Ok{};
    return makeError(fmt::format(
        "{}: the 2D coordinates {} lie up to {:.2f} cells ({:.0f} m) from where grid mapping "
        "'{}' puts the nodes of axes '{}' and '{}', at ({}, {}); expected within 0.25 cell: the "
        "mapping's attributes or the coordinates are wrong (they fit no lattice of these axes)",
        source_, names, worst, worstM,
        plane_ ? plane_->mapping : textAttribute(vars_.at(variables_.front().name).group,
                                                 vars_.at(variables_.front().name).id,
                                                 "grid_mapping").value_or(""),
        lon.name, lat.name, wi, wj));
  }

  // The vertical axis as altitudes in metres (file order): hybrid levels, pressure (US standard
  // atmosphere), or height/depth in m or km; anything else is refused with the axis and units.
  Result<std::vector<double>> verticalAltitudes(const AxisInfo& vert,
                                                const std::map<int, AxisInfo>& all,
                                                std::vector<std::string>& warnings) {
    const std::string u = vert.units;
    std::vector<double> alt;
    if (HybridLevels::isHybrid(vert.standardName)) {
      auto h = HybridLevels::open(source_, vert, all);
      if (!h) return h.error();
      if (!vert.note.empty()) warnings.push_back(vert.note);
      alt = h->fixedAltitudes();
      hybrid_ = std::move(h.value());
      verticalKind_ = hybrid_->form() == HybridLevels::Form::SigmaPressure
                          ? VerticalKind::Hybrid
                          : VerticalKind::TerrainFollowing;
    } else if (u == "pa" || u == "hpa" || u == "mbar" || u == "millibar" || u == "mb" || u == "kpa") {
      const double toPa = u == "pa" ? 1.0 : u == "kpa" ? 1000.0 : 100.0;
      verticalKind_ = VerticalKind::Pressure;
      for (double p : vert.values) {
        if (!(p > 0.0))
          return makeError(fmt::format("{}: pressure level {} {} on '{}' is not positive", source_,
                                       p, vert.units, vert.name));
        alt.push_back(pressureToAltitude(p * toPa));
      }
      warnings.push_back(
          fmt::format("{}: vertical '{}' is pressure; altitudes from the US "
                      "standard atmosphere 1976",
                      source_, vert.name));
    } else {
      // A length, or nothing: an axis whose units are not a length is never guessed as metres
      // (a sigma or model-level index drawn as metres is an atmosphere a metre thick).
      const double toM = lengthUnitMetres(u);
      if (!(toM > 0.0))
        return makeError(fmt::format(
            "{}: vertical '{}' has units '{}', which is not a height, a depth or a pressure; "
            "expected m, km, ft or gpm, Pa, hPa or mbar, or hybrid levels with formula_terms "
            "(standard_name atmosphere_hybrid_sigma_pressure_coordinate, "
            "atmosphere_hybrid_height_coordinate or atmosphere_sleve_coordinate; or CAM's "
            "units hybrid_sigma_pressure with A_var, B_var and PS_var)",
            source_, vert.name, vert.units));
      const bool depth = vert.positiveDown;
      verticalKind_ = depth ? VerticalKind::Depth : VerticalKind::Height;
      for (double v : vert.values) alt.push_back(depth ? 0.0 - v * toM : v * toM);
    }
    return alt;
  }

  // Time: the variables' time dimension, CF units to ISO labels where possible.
  void readTime(const std::map<int, AxisInfo>& all, std::vector<std::string>& warnings) {
    for (const auto& [dim, a] : all) {
      if (a.role != Role::Time) continue;
      TimeAxis t = cfTimeAxis(a.name, a.units, a.values);
      if (!t.cf)
        warnings.push_back(fmt::format(
            "{}: time '{}' has units '{}', not CF's \"UNIT since YYYY-MM-DD\"; its steps are "
            "labelled with their values and played one per step",
            source_, a.name, a.units));
      time_ = std::move(t.axis);
      timeLabels_ = std::move(t.labels);
      break;
    }
    if (time_.values.empty()) {
      time_.values = {0.0};
      timeLabels_ = {kNoTimeAxisLabel};
    }
  }

  // The hybrid formula's surface fields (surface pressure, orography) in the served
  // orientation (ascending axes, wrap column dropped).
  Result<HybridLevels::Surfaces> readSurfaces(std::size_t step) const {
    auto raw = hybrid_->surfaces(step);
    if (!raw) return raw.error();
    const std::size_t nx = lon_.size(), ny = lat_.size(), fileNx = nx + (repeatedLon_ ? 1 : 0);
    HybridLevels::Surfaces out(raw->size(), std::vector<double>(nx * ny));
    for (std::size_t s = 0; s < raw->size(); ++s)
      for (std::size_t j = 0; j < ny; ++j)
        for (std::size_t i = 0; i < nx; ++i)
          out[s][i + nx * j] =
              (*raw)[s][(flip_[0] ? fileNx - 1 - i : i) + fileNx * (flip_[1] ? ny - 1 - j : j)];
    return out;
  }

  // A step's node heights from its surface fields; @p checked: within the bounds step 0
  // gave (the hull the renderers clip to, Dataset::levelBounds()).
  Result<std::shared_ptr<const std::vector<float>>> columnHeights(const HybridLevels::Surfaces& ps,
                                                                  std::size_t step,
                                                                  bool checked = true) const {
    const std::size_t nx = lon_.size(), ny = lat_.size(), nz = vertical_.size();
    auto z = hybrid_->heights(ps, nx, ny, nz, flip_[2], step);
    if (!z) return z.error();
    if (checked)
      if (auto s = checkColumnBounds(z.value(), nx, ny, nz, step); !s) return s.error();
    return std::shared_ptr<const std::vector<float>>(
        std::make_shared<const std::vector<float>>(std::move(z.value())));
  }

  // Hybrid levels kept in their columns (unless --resample): the bounds from step 0's heights.
  Status keepHybridColumns() {
    auto ps = readSurfaces(0);
    if (!ps) return ps.error();
    auto z = columnHeights(ps.value(), 0, false);
    if (!z) return z.error();
    keepColumnLevels(*z.value(), lon_.size(), lat_.size(), vertical_.size());
    return Ok{};
  }

  // A hybrid step's columns: their heights beside the values (columnLevels()), or each
  // resampled onto the fixed axis (--resample).
  Status applyHybrid(Field& f, std::size_t step) const {
    auto ps = readSurfaces(step);
    if (!ps) return ps.error();
    if (!columnLevels_) return hybrid_->resample(f, ps.value(), vertical_.values, flip_[2], false, step);
    auto z = columnHeights(ps.value(), step);
    if (!z) return z.error();
    f.heights = std::move(z.value());
    return Ok{};
  }

  // What resampling costs: each column of the first variable at step 0 to the fixed axis and
  // back, against the original.
  Status measureHybridError(std::vector<std::string>& warnings) {
    if (variables_.empty()) return Ok{};
    const std::string name = variables_.front().name;
    auto resampled = readStep(name, 0);
    if (!resampled) return resampled.error();
    auto ps = readSurfaces(0);
    if (!ps) return ps.error();
    hybridOff_ = true;
    auto original = readStep(name, 0);
    hybridOff_ = false;
    if (!original) return original.error();
    Field back = resampled.value();
    if (auto s = hybrid_->resample(back, ps.value(), vertical_.values, flip_[2], true, 0); !s)
      return s.error();
    double sum = 0.0, worst = 0.0, lo = 1e300, hi = -1e300;
    std::size_t n = 0;
    for (std::size_t i = 0; i < back.values.size(); ++i) {
      const double a = double(original->values[i]), b = double(back.values[i]);
      if (std::isnan(a)) continue;
      lo = std::min(lo, a);
      hi = std::max(hi, a);
      if (std::isnan(b)) continue;
      sum += (a - b) * (a - b);
      worst = std::max(worst, std::abs(a - b));
      ++n;
    }
    VerticalResampling r;
    r.method = fmt::format("{} levels resampled per column onto {} fixed altitudes (their "
                           "heights for {}), linear in height",
                           hybrid_->name(), vertical_.size(), hybrid_->reference());
    r.variable = name;
    r.rms = n > 0 ? std::sqrt(sum / double(n)) : 0.0;
    r.max = worst;
    r.range = hi > lo ? hi - lo : 0.0;
    resampling_ = r;
    warnings.push_back(fmt::format("{}: {}; round trip on '{}' step 0: RMS {:.3g}, max {:.3g} {} "
                                   "({:.2g}% of its range)",
                                   source_, r.method, name, r.rms, r.max,
                                   variables_.front().units, r.range > 0 ? 100.0 * r.max / r.range : 0.0));
    return Ok{};
  }

  // Pressure levels with geopotential height in the file: each level at its mean height.
  Status useGeopotential(std::vector<std::string>& warnings) {
    for (const auto& [name, info] : vars_) {
      const std::string n = lower(name);
      const bool geopotential = info.standardName == "geopotential" ||
                                info.units == "m2 s-2" || info.units == "m2/s2" ||
                                info.units == "m**2 s**-2";
      const bool height = info.standardName == "geopotential_height" || n == "zg" || n == "hgt" ||
                          n == "gph" || n == "geopotential_height" || n == "z";
      if (!geopotential && !height) continue;
      auto field = readStep(name, 0);
      if (!field) return field.error();
      const Field& f = field.value();
      const double g0 = 9.80665;  // m/s², to turn geopotential into geopotential height
      std::vector<double> mean(f.nz, 0.0), spread(f.nz, 0.0);
      double sum2 = 0.0;
      std::size_t count = 0;
      for (std::size_t k = 0; k < f.nz; ++k) {
        std::size_t c = 0;
        for (std::size_t p = 0; p < f.nx * f.ny; ++p) {
          const double v = double(f.values[p + f.nx * f.ny * k]) / (geopotential ? g0 : 1.0);
          if (std::isnan(v)) continue;
          mean[k] += v;
          ++c;
        }
        if (c == 0) return Ok{};  // a level without values: keep the standard atmosphere
        mean[k] /= double(c);
        for (std::size_t p = 0; p < f.nx * f.ny; ++p) {
          const double v = double(f.values[p + f.nx * f.ny * k]) / (geopotential ? g0 : 1.0);
          if (std::isnan(v)) continue;
          spread[k] = std::max(spread[k], std::abs(v - mean[k]));
          sum2 += (v - mean[k]) * (v - mean[k]);
          ++count;
        }
      }
      for (std::size_t k = 1; k < f.nz; ++k)
        if (!(mean[k] > mean[k - 1])) {
          warnings.push_back(fmt::format("{}: geopotential '{}' does not increase with the levels; "
                                         "keeping the standard atmosphere", source_, name));
          return Ok{};
        }
      vertical_.values = mean;
      vertical_.classify();
      VerticalResampling r;
      r.method = fmt::format("pressure levels placed at the mean geopotential height of '{}' "
                             "(step 0) instead of the standard atmosphere", name);
      r.variable = name;
      r.rms = count > 0 ? std::sqrt(sum2 / double(count)) : 0.0;
      r.max = *std::max_element(spread.begin(), spread.end());
      r.range = mean.back() - mean.front();
      resampling_ = r;
      warnings.push_back(fmt::format("{}: {}; heights differ from the level mean by RMS {:.0f} m, "
                                     "max {:.0f} m", source_, r.method, r.rms, r.max));
      return Ok{};
    }
    return Ok{};
  }

  std::optional<HybridLevels> hybrid_;
  std::optional<CfPlane> plane_;  // axes on a projection's plane (readGridMapping)
  bool resample_ = false;  // --resample: hybrid levels onto the fixed axis (else in their columns)
  bool hybridOff_ = false;  // reads native levels (to measure the resampling error)

  int ncid_ = -1;
  std::map<std::string, VarInfo> vars_;
  bool flip_[3] = {false, false, false};
  bool repeatedLon_ = false;
  bool surface_ = false;  // 2D fields on lon/lat (terrain), served as one level at 0 m
};

}  // namespace

Result<std::unique_ptr<Dataset>> openNetcdf(const std::string& path,
                                            std::vector<std::string>& warnings,
                                            bool resample) {
  return NetcdfDataset::open(path, warnings, false, resample);
}

Result<std::unique_ptr<Dataset>> openNetcdfSurface(const std::string& path,
                                                   std::vector<std::string>& warnings) {
  return NetcdfDataset::open(path, warnings, true);
}

}  // namespace atmo::data
