// WRF output read natively through NetCDF-C (atmoglobe/data/wrf.hpp says what is served). The
// grid: the projection from the global attributes, each step's lattice fitted to its XLAT/XLONG
// and checked against every value; the levels: heights from geopotential, per column.
#include <fmt/format.h>
#include <netcdf.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <mutex>
#include <optional>

#include "atmoglobe/core/large_buffer.hpp"
#include "atmoglobe/data/netcdf_lock.hpp"
#include "atmoglobe/data/step_cache.hpp"
#include "atmoglobe/data/wrf.hpp"
#include "atmoglobe/geo/earth.hpp"
#include "cf_units.hpp"
#include "netcdf_common.hpp"
#include "wrf_reader.hpp"

namespace atmo::data {

namespace wrf {
double theta(double t) { return t + kThetaBase; }
double pressureHpa(double p, double pb) { return (p + pb) * 0.01; }
double temperatureK(double t, double p, double pb) {
  return theta(t) * std::pow((p + pb) / kP1000, kRd / kCp);
}
double relativeHumidity(double qv, double pPa, double tk) {
  constexpr double svp1 = 0.6112, svp2 = 17.67, svp3 = 29.65, svpt0 = 273.15, ep3 = 0.622;
  const double es = 10.0 * svp1 * std::exp(svp2 * (tk - svpt0) / (tk - svp3));
  const double qvs = ep3 * es / (0.01 * pPa - (1.0 - ep3) * es);
  return 100.0 * std::clamp(std::max(qv, 0.0) / qvs, 0.0, 1.0);
}
}  // namespace wrf

bool looksLikeWrf(int ncid) {
  nc_type type;
  std::size_t len = 0;
  int id = -1;
  return nc_inq_att(ncid, NC_GLOBAL, "MAP_PROJ", &type, &len) == NC_NOERR &&
         nc_inq_varid(ncid, "Times", &id) == NC_NOERR &&
         nc_inq_varid(ncid, "XLAT", &id) == NC_NOERR;
}

namespace {

constexpr float kNaN = std::numeric_limits<float>::quiet_NaN();

enum class Stagger { None, X, Y, Z };

struct RawVar {
  int id = -1;
  Stagger stagger = Stagger::None;
  std::vector<double> fills;
};

// A derived variable: its inputs (file variables at the mass points) and its value from them,
// given in the inputs' order.
struct Derived {
  std::vector<std::string> inputs;
  std::string units, longName;
  double (*formula)(const double* in);
};

// The derived variables (getvar's names; docs/DATA.md gives the formulas and their source).
const std::map<std::string, Derived>& derivedTable() {
  using namespace wrf;
  static const std::map<std::string, Derived> table = {
      {"theta", {{"T"}, "K", "potential temperature (T + 300 K)",
                 [](const double* x) { return theta(x[0]); }}},
      {"pressure", {{"P", "PB"}, "hPa", "full pressure (P + PB)",
                    [](const double* x) { return pressureHpa(x[0], x[1]); }}},
      {"tk", {{"T", "P", "PB"}, "K", "temperature",
              [](const double* x) { return temperatureK(x[0], x[1], x[2]); }}},
      {"tc", {{"T", "P", "PB"}, "degC", "temperature",
              [](const double* x) { return temperatureK(x[0], x[1], x[2]) - 273.15; }}},
      {"rh", {{"T", "P", "PB", "QVAPOR"}, "%", "relative humidity (over water)",
              [](const double* x) {
                return relativeHumidity(x[3], x[1] + x[2], temperatureK(x[0], x[1], x[2]));
              }}},
      {"z", {{"PH", "PHB"}, "m", "height of the mass levels above sea level ((PH + PHB) / 9.81)",
             [](const double* x) { return (x[0] + x[1]) / kGravity; }}},
      {"ua", {{"U"}, "m s-1", "x-wind on mass points (grid-relative)",
              [](const double* x) { return x[0]; }}},
      {"va", {{"V"}, "m s-1", "y-wind on mass points (grid-relative)",
              [](const double* x) { return x[0]; }}},
      {"wa", {{"W"}, "m s-1", "vertical wind on mass points",
              [](const double* x) { return x[0]; }}},
      {"wspd", {{"U", "V"}, "m s-1", "horizontal wind speed on mass points",
                [](const double* x) { return std::hypot(x[0], x[1]); }}},
  };
  return table;
}

// Bilinear value of level @p k of @p f (nx·ny·nz) at fractional (fi, fj): the valid corners
// weighted, missing where they hold less than half the weight (the renderers' rule for an
// interpolated validity) or outside the grid.
float bilinear(const Field& f, double fi, double fj, std::size_t k) {
  constexpr double eps = 1e-9;
  if (!(fi >= -eps && fj >= -eps && fi <= double(f.nx - 1) + eps && fj <= double(f.ny - 1) + eps))
    return kNaN;
  const std::size_t i0 = std::min(std::size_t(std::max(fi, 0.0)), f.nx - 2);
  const std::size_t j0 = std::min(std::size_t(std::max(fj, 0.0)), f.ny - 2);
  const double tx = std::clamp(fi - double(i0), 0.0, 1.0), ty = std::clamp(fj - double(j0), 0.0, 1.0);
  double sum = 0.0, weight = 0.0;
  for (int c = 0; c < 4; ++c) {
    const std::size_t i = i0 + std::size_t(c & 1), j = j0 + std::size_t(c >> 1);
    const double w = ((c & 1) ? tx : 1.0 - tx) * ((c >> 1) ? ty : 1.0 - ty);
    const float v = f.values[i + f.nx * (j + f.ny * k)];
    if (w <= 0.0 || std::isnan(v)) continue;
    sum += w * double(v);
    weight += w;
  }
  return weight >= 0.5 - 1e-12 ? float(sum / weight) : kNaN;
}

class WrfImpl final : public WrfDataset {
 public:
  WrfImpl(int ncid, const std::string& path, bool surface, bool resample)
      : ncid_(ncid), surface_(surface), resample_(resample) {
    source_ = path;
  }
  ~WrfImpl() override {
    // Read-only: a failing close has nothing left to lose, and a destructor cannot report it.
    const std::lock_guard lock(netcdfMutex());
    (void)nc_close(ncid_);
  }

  Status init(std::vector<std::string>& warnings) {
    if (auto s = readDimensions(); !s) return s;
    if (auto s = readProjection(); !s) return s;
    if (auto s = scanVariables(); !s) return s;
    readTimes(warnings);
    if (auto s = placeSteps(warnings); !s) return s;
    if (surface_) {  // the 2D fields: one level at the ground, placed as the volume's columns
      vertical_ = Axis{"surface", "m", {0.0}};
      vertical_.classify();
      verticalKind_ = VerticalKind::Height;
      return buildHorizontal();
    }
    if (auto s = buildVertical(); !s) return s;
    if (auto s = buildHorizontal(); !s) return s;
    if (auto s = readGround(); !s) return s;
    if (auto s = measureResampling(warnings); !s) return s;
    warnings_ = warnings;
    return Ok{};
  }

  Result<Field> readNative(const std::string& name, std::size_t step) const override {
    const std::lock_guard lock(netcdfMutex());
    if (auto v = variable(name); !v) return v.error();
    if (step >= time_.size())
      return makeError(
          fmt::format("{}: step {} out of range 0..{}", source_, step, time_.size() - 1));
    return surface_ ? surfaceField(name, step) : native(name, step);
  }

  geo::MapProjection::LonLat nodeLonLat(double i, double j, std::size_t step) const override {
    const auto& p = placements_.at(step);
    return projection_.inverse({x0_ + (double(p.di) + i) * dx_, y0_ + (double(p.dj) + j) * dy_});
  }

  Result<Field> readStep(const std::string& name, std::size_t step) const override {
    const std::lock_guard lock(netcdfMutex());
    if (surface_) {
      if (auto v = variable(name); !v) return v.error();
      if (step >= time_.size())
        return makeError(
            fmt::format("{}: step {} out of range 0..{}", source_, step, time_.size() - 1));
      auto f = surfaceField(name, step);
      if (!f) return f.error();
      return placeHorizontally(f.value(), step);
    }
    auto col = readColumns(name, step);
    if (!col) return col.error();
    Field placed = placeHorizontally(col.value(), step);
    if (columnsNative()) {
      auto h = placedHeights(step);
      if (!h) return h.error();
      placed.heights = std::move(h.value());
    }
    return placed;
  }

 private:
  struct Placement {
    long long di = 0, dj = 0;  // the step's corner in the union lattice, cells
  };

  Status nc(int status, const char* call) const { return ncStatus(status, source_, call); }

  Result<std::size_t> dimension(const char* name, bool required) {
    int id = -1;
    if (nc_inq_dimid(ncid_, name, &id) != NC_NOERR) {
      if (!required) return std::size_t(0);
      return makeError(fmt::format("{}: WRF file without dimension '{}'", source_, name));
    }
    std::size_t len = 0;
    if (auto s = nc(nc_inq_dimlen(ncid_, id, &len), "nc_inq_dimlen"); !s) return s.error();
    dims_[id] = name;
    return len;
  }

  Status readDimensions() {
    auto nx = dimension("west_east", true);
    if (!nx) return nx.error();
    auto ny = dimension("south_north", true);
    if (!ny) return ny.error();
    auto nz = dimension("bottom_top", true);
    if (!nz) return nz.error();
    auto nt = dimension("Time", true);
    if (!nt) return nt.error();
    nx_ = *nx;
    ny_ = *ny;
    nz_ = *nz;
    nt_ = *nt;
    if (nx_ < 2 || ny_ < 2 || nz_ < 2)
      return makeError(fmt::format("{}: WRF grid {}x{}x{}; expected at least 2 points per axis",
                                   source_, nx_, ny_, nz_));
    if (nt_ == 0)
      return makeError(fmt::format("{}: WRF file with no time steps (Time has length 0)", source_));
    // What the time axis alone holds must fit: a header may declare billions of steps that
    // no variable stores. readTimes' peak per step, from the types: the date's characters as
    // read (DateStrLen of them), and in texts and in the axis' labels a std::string each with
    // its heap block (the characters, the terminator, malloc's 16-byte header), those vectors
    // at up to twice their size as they grow; the seconds, relative seconds and axis values,
    // doubles, likewise.
    auto dateLength = dimension("DateStrLen", false);
    if (!dateLength) return dateLength.error();
    const double chars = double(std::min<std::size_t>(*dateLength, 255));
    const double perStep =
        chars + 2.0 * (2.0 * double(sizeof(std::string)) + chars + 1.0 + 16.0) +
        3.0 * 2.0 * double(sizeof(double));
    if (double(nt_) * perStep > double(StepCacheBase::defaultBudget()))
      return makeError(fmt::format(
          "{}: Time has {} steps, whose dates alone need {:.2f} GB, more than {}; expected a "
          "file with fewer steps",
          source_, nt_, double(nt_) * perStep / 1e9, StepCacheBase::describeBudget()));
    const struct {
      const char* name;
      std::size_t mass;
      const char* massName;
    } stag[] = {{"west_east_stag", nx_, "west_east"},
                {"south_north_stag", ny_, "south_north"},
                {"bottom_top_stag", nz_, "bottom_top"}};
    for (const auto& s : stag) {
      auto len = dimension(s.name, false);
      if (!len) return len.error();
      if (*len != 0 && *len != s.mass + 1)
        return makeError(fmt::format("{}: dimension '{}' has length {}; expected {} ({} + 1)",
                                     source_, s.name, *len, s.mass + 1, s.massName));
    }
    return Ok{};
  }

  Result<double> globalNumber(const char* name) const {
    const auto v = numberAttribute(ncid_, NC_GLOBAL, name);
    if (v.empty() || !std::isfinite(v[0]))
      return makeError(fmt::format("{}: WRF global attribute '{}' is missing or not a number "
                                   "(MAP_PROJ {} needs it)",
                                   source_, name, mapProj_));
    return v[0];
  }

  Status readProjection() {
    const auto proj = numberAttribute(ncid_, NC_GLOBAL, "MAP_PROJ");
    if (proj.empty() || proj[0] != std::floor(proj[0]))
      return makeError(fmt::format("{}: WRF global attribute MAP_PROJ is not an integer", source_));
    mapProj_ = int(proj[0]);
    const auto dx = globalNumber("DX"), dy = globalNumber("DY");
    if (!dx) return dx.error();
    if (!dy) return dy.error();
    if (!(*dx > 0.0 && *dy > 0.0 && *dx < 1e8 && *dy < 1e8))
      return makeError(fmt::format("{}: WRF grid spacing DX {} m, DY {} m; expected positive "
                                   "spacings below 100 000 km",
                                   source_, *dx, *dy));
    dx_ = *dx;
    dy_ = *dy;
    auto standLon = globalNumber("STAND_LON");
    if (!standLon) return standLon.error();
    const double lon0 = geo::radians(*standLon);
    Result<geo::MapProjection> p = makeError("");
    switch (mapProj_) {
      case 1: {
        auto t1 = globalNumber("TRUELAT1"), t2 = globalNumber("TRUELAT2");
        if (!t1) return t1.error();
        if (!t2) return t2.error();
        p = geo::MapProjection::lambert(geo::radians(*t1), geo::radians(*t2), lon0);
        break;
      }
      case 2: {
        auto t1 = globalNumber("TRUELAT1");
        if (!t1) return t1.error();
        p = geo::MapProjection::polarStereographic(geo::radians(*t1), lon0);
        break;
      }
      case 3: {
        auto t1 = globalNumber("TRUELAT1");
        if (!t1) return t1.error();
        p = geo::MapProjection::mercator(geo::radians(*t1), lon0);
        break;
      }
      case 6: {
        const auto poleLat = numberAttribute(ncid_, NC_GLOBAL, "POLE_LAT");
        const auto poleLon = numberAttribute(ncid_, NC_GLOBAL, "POLE_LON");
        const double pl = poleLat.empty() ? 90.0 : poleLat[0], pn = poleLon.empty() ? 0.0 : poleLon[0];
        if (!(std::abs(pl) <= 90.0 && std::abs(pn) <= 360.0))
          return makeError(fmt::format("{}: POLE_LAT {}, POLE_LON {}; expected a latitude and "
                                       "a longitude in degrees",
                                       source_, pl, pn));
        // A rotated grid: its projection is made once XLAT/XLONG are read (fitRotatedPole).
        if (pl != 90.0 || pn != 0.0) rotatedPole_ = {pl, pn};
        p = geo::MapProjection::latLon(lon0);
        break;
      }
      default:
        return makeError(fmt::format(
            "{}: MAP_PROJ {} is not a map projection this reader knows; expected 1 (Lambert "
            "conformal), 2 (polar stereographic), 3 (Mercator) or 6 (lat-lon)",
            source_, mapProj_));
    }
    if (!p) return makeError(fmt::format("{}: MAP_PROJ {}: {}", source_, mapProj_, p.error().message));
    projection_ = p.value();
    return Ok{};
  }

  // The 4D fields on (Time, levels, rows, columns), each with its stagger; the derived ones
  // whose inputs are there. 3D fields (Time, rows, columns) are surface fields: listed as such.
  Status scanVariables() {
    int nvars = 0;
    if (auto s = nc(nc_inq_nvars(ncid_, &nvars), "nc_inq_nvars"); !s) return s;
    for (int v = 0; v < nvars; ++v) {
      char name[NC_MAX_NAME + 1] = {0};
      int nd = 0;
      if (auto s = nc(nc_inq_varname(ncid_, v, name), "nc_inq_varname"); !s) return s;
      if (auto s = nc(nc_inq_varndims(ncid_, v, &nd), "nc_inq_varndims"); !s) return s;
      if (nd != 3 && nd != 4) continue;
      int ids[4] = {-1, -1, -1, -1};
      if (auto s = nc(nc_inq_vardimid(ncid_, v, ids), "nc_inq_vardimid"); !s) return s;
      std::string d[4];
      for (int i = 0; i < nd; ++i) d[i] = dims_.count(ids[i]) ? dims_.at(ids[i]) : "";
      if (d[0] != "Time") continue;
      if (nd == 3) {
        if (surface_ && d[1] == "south_north" && d[2] == "west_east")
          addSurfaceField(v, name);
        else if (d[1].rfind("south_north", 0) == 0 && d[2].rfind("west_east", 0) == 0)
          unsupported_[name] =
              surface_ ? "is staggered; expected a 2D field on the mass points (south_north, "
                         "west_east)"
                       : "is a 2D surface field (Time, south_north, west_east); expected a 3D "
                         "field on bottom_top (--field draws it)";
        continue;
      }
      if (surface_) {
        unsupported_[name] = "has a vertical dimension; expected a 2D field on the mass points";
        continue;
      }
      addVolumeField(v, name, d);
    }
    if (surface_) {
      if (variables_.empty())
        return makeError(fmt::format("{}: no 2D field on the mass points (Time, south_north, "
                                     "west_east)", source_));
      return Ok{};
    }
    if (!raw_.count("PH") || !raw_.count("PHB") || raw_.at("PH").stagger != Stagger::Z ||
        raw_.at("PHB").stagger != Stagger::Z)
      return makeError(fmt::format(
          "{}: WRF file without PH and PHB on bottom_top_stag; expected the geopotential "
          "(perturbation and base), which gives the heights of its levels",
          source_));
    for (const auto& [name, d] : derivedTable()) {
      if (raw_.count(name)) continue;
      bool ok = true;
      for (const auto& in : d.inputs) ok = ok && raw_.count(in) > 0;
      if (!ok) continue;
      derived_[name] = &d;
      variables_.push_back({name, d.longName, d.units,
                            {"Time", "bottom_top", "south_north", "west_east"},
                            std::numeric_limits<double>::quiet_NaN(),
                            std::numeric_limits<double>::quiet_NaN(),
                            "derived: missing where an input is",
                            ""});
    }
    return Ok{};
  }

  void readTimes(std::vector<std::string>& warnings) {
    time_.name = "Time";
    time_.units = "s";
    int id = -1, nd = 0, ids[2] = {-1, -1};
    std::size_t len = 0;
    std::vector<double> seconds;
    std::vector<std::string> texts;
    if (nc_inq_varid(ncid_, "Times", &id) == NC_NOERR &&
        nc_inq_varndims(ncid_, id, &nd) == NC_NOERR && nd == 2 &&
        nc_inq_vardimid(ncid_, id, ids) == NC_NOERR &&
        nc_inq_dimlen(ncid_, ids[1], &len) == NC_NOERR && len > 0 && len < 256) {
      std::vector<char> chars(nt_ * len);
      const std::size_t start[2] = {0, 0}, count[2] = {nt_, len};
      texts.reserve(nt_);  // exactly: readDimensions' bound on the time axis counts no growth here
      seconds.reserve(nt_);
      if (nc_get_vara_text(ncid_, id, start, count, chars.data()) == NC_NOERR) {
        for (std::size_t t = 0; t < nt_; ++t) {
          std::string s(chars.data() + t * len, len);
          s = s.substr(0, s.find('\0'));
          texts.push_back(s);
          if (const auto v = secondsSinceEpoch(s)) seconds.push_back(*v);
        }
      }
    }
    bool ok = seconds.size() == nt_;
    for (std::size_t t = 1; ok && t < nt_; ++t) ok = seconds[t] > seconds[t - 1];
    if (ok) {
      std::string origin = texts[0];
      std::replace(origin.begin(), origin.end(), '_', ' ');
      const TimeAxis axis = cfTimeAxis("Time", "seconds since " + origin, [&] {
        std::vector<double> rel;
        for (double s : seconds) rel.push_back(s - seconds[0]);
        return rel;
      }());
      time_ = axis.axis;
      timeLabels_ = axis.labels;
      return;
    }
    warnings.push_back(fmt::format("{}: Times are not increasing WRF dates (YYYY-MM-DD_HH:MM:SS); "
                                   "its steps are numbered instead",
                                   source_));
    for (std::size_t t = 0; t < nt_; ++t) {
      time_.values.push_back(double(t));
      timeLabels_.push_back(t < texts.size() && !texts[t].empty() ? texts[t]
                                                                  : fmt::format("step {}", t));
    }
    time_.classify();
  }

  // One step of a variable on (Time, rows, columns) (@p nz = 0) or (Time, levels, rows,
  // columns), as stored (C order).
  Result<std::vector<float>> readRaw(int id, std::size_t step, std::size_t nz, std::size_t ny,
                                     std::size_t nx, const char* what) const {
    const std::size_t start[4] = {step, 0, 0, 0};
    const std::size_t count4[4] = {1, nz, ny, nx}, count3[4] = {1, ny, nx, 0};
    std::vector<float> out(std::max<std::size_t>(nz, 1) * ny * nx);
    const int s = nc_get_vara_float(ncid_, id, start, nz == 0 ? count3 : count4, out.data());
    if (s != NC_NOERR)
      return makeError(fmt::format("{}: reading '{}' step {} failed: {}", source_, what, step,
                                   nc_strerror(s)));
    countRead(out.size() * sizeof(float));
    return out;
  }

  // A file's 4D variable at the mass points of one step: staggered ones averaged between the
  // two faces around each mass point (wrf-python's destagger).
  Result<Field> rawMass(const std::string& name, std::size_t step) const {
    const RawVar& r = raw_.at(name);
    const std::size_t sx = r.stagger == Stagger::X, sy = r.stagger == Stagger::Y,
                      sz = r.stagger == Stagger::Z;
    auto v = readRaw(r.id, step, nz_ + sz, ny_ + sy, nx_ + sx, name.c_str());
    if (!v) return v.error();
    std::vector<float>& a = v.value();
    for (float& x : a) {
      if (!std::isfinite(x)) x = kNaN;
      for (double f : r.fills)
        if (double(x) == f) x = kNaN;
    }
    Field f{nx_, ny_, nz_, zeroedFloats(nx_ * ny_ * nz_)};
    const std::size_t rnx = nx_ + sx, rny = ny_ + sy;
    const std::size_t step1 = sx ? 1 : sy ? rnx : sz ? rnx * rny : 0;
    for (std::size_t k = 0; k < nz_; ++k)
      for (std::size_t j = 0; j < ny_; ++j)
        for (std::size_t i = 0; i < nx_; ++i) {
          const std::size_t at = i + rnx * (j + rny * k);
          f.values[i + nx_ * (j + ny_ * k)] =
              step1 == 0 ? a[at] : 0.5f * (a[at] + a[at + step1]);
        }
    return f;
  }

  // A 4D field (Time, bottom_top, south_north, west_east; @p d its dimensions' names), one
  // axis staggered at most; the reason it is not one otherwise.
  void addVolumeField(int v, const char* name, const std::string (&d)[4]) {
    const bool zs = d[1] == "bottom_top_stag", ys = d[2] == "south_north_stag",
               xs = d[3] == "west_east_stag";
    if ((d[1] != "bottom_top" && !zs) || (d[2] != "south_north" && !ys) ||
        (d[3] != "west_east" && !xs)) {
      unsupported_[name] = fmt::format("has dimensions (Time, {}, {}, {}); expected "
                                       "bottom_top, south_north and west_east (or one staggered)",
                                       d[1], d[2], d[3]);
      return;
    }
    if (int(zs) + int(ys) + int(xs) > 1) {
      unsupported_[name] = "is staggered on more than one axis";
      return;
    }
    RawVar r;
    r.id = v;
    r.stagger = zs ? Stagger::Z : ys ? Stagger::Y : xs ? Stagger::X : Stagger::None;
    r.fills = numberAttribute(ncid_, v, "_FillValue");
    raw_[name] = r;
    variables_.push_back({name, textAttribute(ncid_, v, "description").value_or(""),
                          textAttribute(ncid_, v, "units").value_or(""),
                          {"Time", "bottom_top", "south_north", "west_east"},
                          std::numeric_limits<double>::quiet_NaN(),
                          std::numeric_limits<double>::quiet_NaN(),
                          r.fills.empty() ? "non-finite values" : "_FillValue and non-finite values",
                          ""});
  }

  // A 2D field (Time, south_north, west_east) of one step: one level.
  Result<Field> surfaceField(const std::string& name, std::size_t step) const {
    const RawVar& r = raw_.at(name);
    auto v = readRaw(r.id, step, 0, ny_, nx_, name.c_str());
    if (!v) return v.error();
    for (float& x : v.value()) {
      if (!std::isfinite(x)) x = kNaN;
      for (double f : r.fills)
        if (double(x) == f) x = kNaN;
    }
    return Field{nx_, ny_, 1, std::move(v.value())};
  }

  // The 2D fields on the mass points (the surface dataset's variables); XLAT and XLONG are
  // the grid's coordinates, not fields.
  void addSurfaceField(int v, const char* name) {
    if (std::string(name) == "XLAT" || std::string(name) == "XLONG") return;
    RawVar r;
    r.id = v;
    r.fills = numberAttribute(ncid_, v, "_FillValue");
    raw_[name] = r;
    variables_.push_back({name, textAttribute(ncid_, v, "description").value_or(""),
                          textAttribute(ncid_, v, "units").value_or(""),
                          {"Time", "south_north", "west_east"},
                          std::numeric_limits<double>::quiet_NaN(),
                          std::numeric_limits<double>::quiet_NaN(),
                          r.fills.empty() ? "non-finite values" : "_FillValue and non-finite values",
                          ""});
  }

  // Readers below hold netcdfMutex(): init runs under the caller's lock, the rest take it.
  Result<Field> native(const std::string& name, std::size_t step) const {
    if (raw_.count(name)) return rawMass(name, step);
    const Derived& d = *derived_.at(name);
    std::vector<Field> in;
    for (const auto& n : d.inputs) {
      auto f = rawMass(n, step);
      if (!f) return f.error();
      in.push_back(std::move(f.value()));
    }
    Field out{nx_, ny_, nz_, zeroedFloats(nx_ * ny_ * nz_)};
    double x[4];  // the inputs at one point (at most four: rh's)
    for (std::size_t p = 0; p < out.values.size(); ++p) {
      for (std::size_t i = 0; i < in.size(); ++i) x[i] = double(in[i].values[p]);
      out.values[p] = float(d.formula(x));  // NaN in, NaN out
    }
    return out;
  }

  // Heights of the mass levels (m above sea level) of one step, the last one kept.
  // (Locked: the viewer's stream and its detail may read steps at once, ViewerSession::refine.)
  Result<std::shared_ptr<const Field>> heights(std::size_t step) const {
    const std::lock_guard lock(heightsMutex_);
    if (heightsStep_ == step && heights_) return heights_;
    auto z = native("z", step);
    if (!z) return z.error();
    for (std::size_t c = 0; c < nx_ * ny_; ++c)
      for (std::size_t k = 0; k < nz_; ++k) {
        const float here = z->values[c + nx_ * ny_ * k];
        // Found by fuzzing (tests/fuzz): a height of +infinity (huge finite PH on two staggered
        // levels overflows rawMass's float average) passes the order check and left the fixed
        // levels' spacing NaN.
        if (!std::isfinite(here))
          return makeError(fmt::format(
              "{}: step {}: the height from PH + PHB at column ({}, {}) level {} is {}; expected "
              "a finite geopotential",
              source_, step, c % nx_, c / nx_, k, here));
        if (k == 0) continue;
        const float below = z->values[c + nx_ * ny_ * (k - 1)];
        if (!(here > below))
          return makeError(fmt::format(
              "{}: step {}: the heights from PH + PHB do not increase upward at column ({}, {}) "
              "level {} ({:.1f} m above {:.1f} m); expected a geopotential that grows with height",
              source_, step, c % nx_, c / nx_, k, here, below));
      }
    heights_ = std::make_shared<const Field>(std::move(z.value()));
    heightsStep_ = step;
    return heights_;
  }

  // A rotated lat-lon grid's projection. POLE_LAT is the angle between the North Pole and the
  // grid's pole, and POLE_LON where the grid's longitudes start (WRF: the North Pole's place in
  // the grid's coordinates). Where the grid's pole lies round the Earth's axis is taken from
  // step 0's nodes (geo::fitGridPole on POLE_LAT's parallel); STAND_LON is not needed. The
  // lattice is then checked against every node (placeSteps), as for every projection, so
  // attributes that do not fit XLAT/XLONG are refused there.
  Status fitRotatedPole(const std::vector<float>& lon, const std::vector<float>& lat) {
    const double poleLon = geo::radians(rotatedPole_->second);
    auto pole = geo::fitGridPole(lon, lat, nx_, ny_, geo::radians(rotatedPole_->first));
    if (!pole) return makeError(fmt::format("{}: MAP_PROJ 6: {}", source_, pole.error().message));
    const std::size_t mid = nx_ / 2 + nx_ * (ny_ / 2);
    const geo::MapProjection::LonLat centre{geo::radians(double(lon[mid])), geo::radians(double(lat[mid]))};
    auto p = geo::MapProjection::rotatedLatLon(*pole, poleLon, centre);
    if (!p) return makeError(fmt::format("{}: MAP_PROJ 6: {}", source_, p.error().message));
    projection_ = p.value();
    gridRotation_ = projection_.rotation();
    return Ok{};
  }

  // The lattice lies on lon/lat axes (the cylinders' own, a rotated grid's in its own axes):
  // served as it is, no resampling.
  bool onAxes() const {
    return projection_.separable() ||
           projection_.kind() == geo::MapProjection::Kind::RotatedLatLon || onLattice();
  }
  // A cone's lattice kept as it is: the axes are its x and y on the plane (Dataset::lattice()).
  // The 2D fields over the ground are always resampled (their layer samples lon/lat axes).
  bool onLattice() const {
    return geo::Lattice::isCone(projection_) && !resample_ && !surface_;
  }

  // Each step's lattice fitted to its XLAT/XLONG (the mean of x − i·dx, y − j·dy), its offset
  // from step 0 in whole cells (a moving nest moves by whole cells), and every node checked.
  Status placeSteps(std::vector<std::string>& warnings) {
    int latId = -1, lonId = -1;
    if (nc_inq_varid(ncid_, "XLAT", &latId) != NC_NOERR ||
        nc_inq_varid(ncid_, "XLONG", &lonId) != NC_NOERR)
      return makeError(fmt::format("{}: WRF file without XLAT and XLONG", source_));
    auto perStepOrNot = latLonPerStep(latId, lonId);
    if (!perStepOrNot) return perStepOrNot.error();
    const bool perStep = perStepOrNot.value();
    const auto readXY = [&](int id, std::size_t t, const char* what) {
      return readLatLon(id, t, perStep, what);
    };
    if (rotatedPole_) {
      auto lat = readXY(latId, 0, "XLAT");
      if (!lat) return lat.error();
      auto lon = readXY(lonId, 0, "XLONG");
      if (!lon) return lon.error();
      if (auto s = fitRotatedPole(*lon, *lat); !s) return s;
    }
    LatticeError worst;
    std::vector<std::pair<double, double>> origins;
    for (std::size_t t = 0; t < nt_; ++t) {
      auto lat = readXY(latId, t, "XLAT");
      if (!lat) return lat.error();
      auto lon = readXY(lonId, t, "XLONG");
      if (!lon) return lon.error();
      std::vector<geo::MapProjection::Point> pts(nx_ * ny_);
      double sx = 0.0, sy = 0.0;
      for (std::size_t j = 0; j < ny_; ++j)
        for (std::size_t i = 0; i < nx_; ++i) {
          const std::size_t p = i + nx_ * j;
          const double la = (*lat)[p], lo = (*lon)[p];
          if (!(std::abs(la) <= 90.0 && std::abs(lo) <= 360.0))
            return makeError(fmt::format("{}: XLAT/XLONG at ({}, {}) step {} is ({}, {}); "
                                         "expected a latitude and longitude in degrees",
                                         source_, i, j, t, la, lo));
          pts[p] = projection_.forward({geo::radians(lo), geo::radians(la)});
          sx += pts[p].x - double(i) * dx_;
          sy += pts[p].y - double(j) * dy_;
        }
      double x0 = sx / double(nx_ * ny_), y0 = sy / double(nx_ * ny_);
      const auto check = [&](double ox, double oy) {
        return checkLattice(pts, *lat, ox, oy, t, worst);
      };
      if (auto s = check(x0, y0); !s) return s;  // the step's own fit: the attributes
      Placement pl;
      if (t > 0) {
        const double fi = (x0 - origins[0].first) / dx_, fj = (y0 - origins[0].second) / dy_;
        pl.di = std::llround(fi);
        pl.dj = std::llround(fj);
        if (std::abs(fi - double(pl.di)) > 0.05 || std::abs(fj - double(pl.dj)) > 0.05)
          return makeError(fmt::format(
              "{}: step {}'s grid lies {:.3f}, {:.3f} cells from step 0's; expected a whole "
              "number of cells (a nest moves by whole cells)",
              source_, t, fi, fj));
        x0 = origins[0].first + double(pl.di) * dx_;
        y0 = origins[0].second + double(pl.dj) * dy_;
        if (auto s = check(x0, y0); !s) return s;  // on step 0's lattice: what is served
      }
      origins.push_back({x0, y0});
      placements_.push_back(pl);
    }
    servePlacementsOnUnion(origins, worst, warnings);
    return Ok{};
  }

  // The worst node of the lattices checked so far: how far from its XLAT/XLONG, where.
  struct LatticeError {
    double cells = 0.0, meters = 0.0;
    std::size_t step = 0, i = 0, j = 0;
  };

  // Step @p t's nodes (@p pts, projected from its XLAT/XLONG) against the lattice from
  // (@p ox, @p oy), the worst kept in @p worst; an error beyond a quarter of a cell.
  Status checkLattice(const std::vector<geo::MapProjection::Point>& pts, const std::vector<float>& lat,
                      double ox, double oy, std::size_t t, LatticeError& worst) const {
    for (std::size_t j = 0; j < ny_; ++j)
      for (std::size_t i = 0; i < nx_; ++i) {
        const auto& q = pts[i + nx_ * j];
        const double d = std::hypot(q.x - (ox + double(i) * dx_), q.y - (oy + double(j) * dy_));
        const double cells = d / std::min(dx_, dy_);
        if (cells <= worst.cells) continue;
        worst = {cells, d / projection_.scaleFactor(geo::radians(lat[i + nx_ * j])), t, i, j};
      }
    if (worst.cells <= 0.25) return Ok{};
    return makeError(fmt::format(
        "{}: XLAT/XLONG lie up to {:.2f} cells ({:.0f} m) from the grid the global "
        "attributes give (MAP_PROJ {}, {}; DX {} m, DY {} m), at ({}, {}) step {}; expected "
        "within 0.25 cell: the projection attributes are inconsistent",
        source_, worst.cells, worst.meters, mapProj_, projection_.describe(), dx_, dy_, worst.i,
        worst.j, worst.step));
  }

  // Whether XLAT and XLONG are on (Time, south_north, west_east), or without Time where a file
  // keeps one placement (subsets written by other tools do); an error if on neither.
  Result<bool> latLonPerStep(int latId, int lonId) {
    bool perStep = true;
    for (int id : {latId, lonId}) {
      int nd = 0, ids[3] = {-1, -1, -1};
      const bool ok = nc_inq_varndims(ncid_, id, &nd) == NC_NOERR && (nd == 2 || nd == 3) &&
                      nc_inq_vardimid(ncid_, id, ids) == NC_NOERR;
      const int first = nd == 3 ? 1 : 0;
      if (!ok || (nd == 3 && dims_[ids[0]] != "Time") || dims_[ids[first]] != "south_north" ||
          dims_[ids[first + 1]] != "west_east")
        return makeError(fmt::format("{}: {} is not on (Time, south_north, west_east) or "
                                     "(south_north, west_east)",
                                     source_, id == latId ? "XLAT" : "XLONG"));
      perStep = perStep && nd == 3;
    }
    return perStep;
  }

  // Step @p t of XLAT or XLONG (the one placement where the file has no Time on them).
  Result<std::vector<float>> readLatLon(int id, std::size_t t, bool perStep, const char* what) {
    if (perStep) return readRaw(id, t, 0, ny_, nx_, what);
    std::vector<float> out(nx_ * ny_);
    const std::size_t start[2] = {0, 0}, count[2] = {ny_, nx_};
    if (const int s = nc_get_vara_float(ncid_, id, start, count, out.data()); s != NC_NOERR)
      return makeError(fmt::format("{}: reading '{}' failed: {}", source_, what, nc_strerror(s)));
    return out;
  }

  // The steps' placements served on their union: offsets from its corner, its size, and the
  // grid as info reports it (a moving nest warned about).
  void servePlacementsOnUnion(const std::vector<std::pair<double, double>>& origins,
                              const LatticeError& worst, std::vector<std::string>& warnings) {
    long long imin = 0, jmin = 0, imax = 0, jmax = 0;
    for (const auto& p : placements_) {
      imin = std::min(imin, p.di);
      jmin = std::min(jmin, p.dj);
      imax = std::max(imax, p.di);
      jmax = std::max(jmax, p.dj);
    }
    for (auto& p : placements_) {
      p.di -= imin;
      p.dj -= jmin;
    }
    x0_ = origins[0].first + double(imin) * dx_;
    y0_ = origins[0].second + double(jmin) * dy_;
    unionNx_ = nx_ + std::size_t(imax - imin);
    unionNy_ = ny_ + std::size_t(jmax - jmin);
    std::map<std::pair<long long, long long>, int> distinct;
    for (const auto& p : placements_) distinct[{p.di, p.dj}] = 1;
    MapGrid g;
    g.projection = fmt::format("{} (MAP_PROJ {}): {}", projection_.name(), mapProj_,
                               projection_.describe());
    g.dxMeters = dx_;
    g.dyMeters = dy_;
    g.nx = nx_;
    g.ny = ny_;
    g.worstMeters = worst.meters;
    g.worstCells = worst.cells;
    g.placements = distinct.size();
    g.exact = onAxes();
    mapGrid_ = g;
    if (g.placements > 1)
      warnings.push_back(fmt::format(
          "{}: a moving nest: {} placements over {} steps, served on their union ({}x{} "
          "points), each step missing outside its own domain",
          source_, g.placements, nt_, unionNx_, unionNy_));
  }

  // The fixed altitudes the columns are resampled onto (ascending): from the lowest mass level
  // to the highest of step 0, spaced half the thinnest layer any column has at that height (so
  // no column is coarsened), but no finer than a quarter of the mean layer.
  Status buildVertical() {
    auto h = heights(0);
    if (!h) return h.error();
    const Field& z = *h.value();
    const std::size_t plane = nx_ * ny_;
    if (columnsNative()) return keepColumns(z);
    double lo = std::numeric_limits<double>::infinity(), hi = -lo;
    for (std::size_t c = 0; c < plane; ++c) {
      lo = std::min(lo, double(z.values[c]));
      hi = std::max(hi, double(z.values[c + plane * (nz_ - 1)]));
    }
    constexpr std::size_t bins = 1024;
    const double span = hi - lo, bin = span / double(bins);
    std::vector<double> thinnest(bins, std::numeric_limits<double>::infinity());
    for (std::size_t c = 0; c < plane; ++c)
      for (std::size_t k = 0; k + 1 < nz_; ++k) {
        const double a = z.values[c + plane * k], b = z.values[c + plane * (k + 1)];
        const std::size_t b0 = std::min(bins - 1, std::size_t((a - lo) / bin));
        const std::size_t b1 = std::min(bins - 1, std::size_t((b - lo) / bin));
        for (std::size_t q = b0; q <= b1; ++q) thinnest[q] = std::min(thinnest[q], b - a);
      }
    const double floorStep = span / double(4 * (nz_ - 1));
    std::vector<double> levels{lo};
    while (levels.back() < hi) {
      const double a = levels.back();
      const double t = thinnest[std::min(bins - 1, std::size_t((a - lo) / bin))];
      // Half the thinnest layer: a second linear interpolation then adds a quarter of the
      // first's error (the round trip measures it).
      const double next = a + std::max(std::isfinite(t) ? 0.5 * t : floorStep, floorStep);
      levels.push_back(next >= hi - 0.25 * floorStep ? hi : next);
    }
    vertical_.name = "bottom_top";
    vertical_.units = "m";
    vertical_.values = levels;
    vertical_.classify();
    verticalKind_ = VerticalKind::TerrainFollowing;
    return Ok{};
  }

  // Terrain-following levels kept in their columns (Dataset::columnLevels()): the axis holds
  // each level's mean height over step 0's columns (labels); the bounds are step 0's lowest
  // first level and highest last level, widened for the later steps (kColumnLevelMargin).
  Status keepColumns(const Field& z) {
    const std::size_t plane = nx_ * ny_;
    std::vector<double> mean(nz_, 0.0);
    for (std::size_t k = 0; k < nz_; ++k) {
      for (std::size_t c = 0; c < plane; ++c) mean[k] += double(z.values[c + plane * k]);
      mean[k] /= double(plane);
    }
    vertical_ = Axis{"bottom_top", "m", mean};
    vertical_.classify();
    verticalKind_ = VerticalKind::TerrainFollowing;
    keepColumnLevels(z.values, nx_, ny_, nz_);
    return Ok{};
  }

  // Each column's levels in place (!resample_), or resampled onto fixed heights.
  bool columnsNative() const { return !resample_ && !surface_; }

  // A cone's lattice kept on its plane: the axes are its nodes' x and y, metres, and the
  // sampler takes each point there through the projection (geo/lattice.hpp).
  Status placeOnLattice() {
    lon_.name = "projection_x_coordinate";
    lat_.name = "projection_y_coordinate";
    lon_.units = lat_.units = "m";
    for (std::size_t i = 0; i < unionNx_; ++i) lon_.values.push_back(x0_ + double(i) * dx_);
    for (std::size_t j = 0; j < unionNy_; ++j) lat_.values.push_back(y0_ + double(j) * dy_);
    lon_.classify();
    lat_.classify();
    latticeProjection_ = projection_;
    extent_ = lattice()->geographicBounds();
    return Ok{};
  }

  // The served longitude/latitude axes: the union lattice itself for the cylinders; for the
  // cones a lon/lat grid over the union's outline, as fine as its finest ground spacing, with
  // the lattice position of each of its nodes.
  Status buildHorizontal() {
    lon_ = Axis{};
    lat_ = Axis{};
    lon_.name = "west_east";
    lat_.name = "south_north";
    lon_.units = lat_.units = "rad";
    if (projection_.separable()) {
      for (std::size_t i = 0; i < unionNx_; ++i)
        lon_.values.push_back(projection_.inverse({x0_ + double(i) * dx_, y0_}).lon);
      for (std::size_t j = 0; j < unionNy_; ++j)
        lat_.values.push_back(projection_.inverse({x0_, y0_ + double(j) * dy_}).lat);
    } else if (onLattice()) {
      return placeOnLattice();
    } else if (onAxes()) {
      // A rotated lat-lon lattice is a lon/lat lattice in its grid's axes: served as it is, in
      // the grid's (λ', φ'), placed by the turn (gridRotation_), never resampled. λ' runs on
      // across the grid's own seam (its 180°) rather than wrapping.
      for (std::size_t i = 0; i < unionNx_; ++i) {
        double l = projection_.toGrid(projection_.inverse({x0_ + double(i) * dx_, y0_})).lon;
        if (i > 0) l = lon_.values.back() + geo::wrapAngle(l - lon_.values.back());
        lon_.values.push_back(l);
      }
      for (std::size_t j = 0; j < unionNy_; ++j)
        lat_.values.push_back(
            projection_.toGrid(projection_.inverse({x0_, y0_ + double(j) * dy_})).lat);
    } else {
      double w = 1e9, e = -1e9, s = 1e9, n = -1e9, finest = 1e30;
      const auto visit = [&](double i, double j) {
        const auto q = projection_.inverse({x0_ + i * dx_, y0_ + j * dy_});
        w = std::min(w, q.lon);
        e = std::max(e, q.lon);
        s = std::min(s, q.lat);
        n = std::max(n, q.lat);
        finest = std::min(finest, std::min(dx_, dy_) / projection_.scaleFactor(q.lat));
      };
      for (std::size_t i = 0; i < unionNx_; ++i) {
        visit(double(i), 0.0);
        visit(double(i), double(unionNy_ - 1));
      }
      for (std::size_t j = 0; j < unionNy_; ++j) {
        visit(0.0, double(j));
        visit(double(unionNx_ - 1), double(j));
      }
      // Twice as fine as the lattice: the round trip of two bilinear steps then loses a
      // quarter of one's error (measured below).
      const double r = projection_.radius();
      double dlat = 0.5 * finest / r, dlon = 0.5 * finest / (r * std::cos(0.5 * (s + n)));
      std::size_t cnx = std::size_t(std::ceil((e - w) / dlon)) + 1;
      std::size_t cny = std::size_t(std::ceil((n - s) / dlat)) + 1;
      // At most four times the lattice's points (a cone's grid seen from lon/lat is rotated,
      // so its outline's box holds more).
      const double limit = 4.0 * double(unionNx_ * unionNy_);
      if (double(cnx * cny) > limit) {
        const double f = std::sqrt(double(cnx * cny) / limit);
        cnx = std::max<std::size_t>(2, std::size_t(double(cnx) / f));
        cny = std::max<std::size_t>(2, std::size_t(double(cny) / f));
      }
      for (std::size_t i = 0; i < cnx; ++i)
        lon_.values.push_back(w + (e - w) * double(i) / double(cnx - 1));
      for (std::size_t j = 0; j < cny; ++j)
        lat_.values.push_back(s + (n - s) * double(j) / double(cny - 1));
      lattice_.resize(cnx * cny);
      for (std::size_t j = 0; j < cny; ++j)
        for (std::size_t i = 0; i < cnx; ++i) {
          const auto q = projection_.forward({lon_.values[i], lat_.values[j]});
          lattice_[i + cnx * j] = {(q.x - x0_) / dx_, (q.y - y0_) / dy_};
        }
    }
    lon_.classify();
    lat_.classify();
    auto extent = geo::GeoExtent::fromDegrees(geo::degrees(lon_.values.front()),
                                              geo::degrees(lat_.values.front()),
                                              geo::degrees(lon_.values.back()),
                                              geo::degrees(lat_.values.back()));
    if (!extent)
      return makeError(fmt::format("{}: the WRF grid gives no usable extent: {}", source_,
                                   extent.error().message));
    extent_ = extent.value();
    return Ok{};
  }

  // One step on the file's columns, each resampled onto the fixed altitudes.
  Result<Field> readColumns(const std::string& name, std::size_t step) const {
    if (auto v = variable(name); !v) return v.error();
    if (step >= time_.size())
      return makeError(
          fmt::format("{}: step {} out of range 0..{}", source_, step, time_.size() - 1));
    const std::size_t nzf = vertical_.size();
    const double bytes = 4.0 * (double(lon_.size() * lat_.size() * nzf) +
                                6.0 * double(nx_ + 1) * double(ny_ + 1) * double(nz_ + 1));
    if (bytes > double(StepCacheBase::defaultBudget()))
      return makeError(fmt::format(
          "{}: one step of '{}' needs {:.2f} GB, more than {}; expected a file whose step fits "
          "(a subset, e.g. by ncks)",
          source_, name, bytes / 1e9, StepCacheBase::describeBudget()));
    auto f = native(name, step);
    if (!f) return f.error();
    auto h = heights(step);
    if (!h) return h.error();
    if (!columnsNative()) return resampleColumns(f.value(), *h.value(), false);
    if (auto s = checkColumnBounds(h.value()->values, nx_, ny_, nz_, step); !s) return s.error();
    return std::move(f.value());
  }

  // The step's heights placed like its values (placeHorizontally). A column of a moving
  // nest's union this step does not cover takes the nearest step's that does (the renderers
  // blend two steps' heights as they blend the values: a column one step lacks then keeps
  // the other's levels, not a mix with a fill); one no step covers, the nominal levels
  // (vertical()). Finite everywhere.
  Result<std::shared_ptr<const std::vector<float>>> placedHeights(std::size_t step) const {
    auto h = heights(step);
    if (!h) return h.error();
    Field placed = placeHorizontally(*h.value(), step);
    const std::size_t plane = placed.nx * placed.ny;
    const auto missing = [&] {
      for (std::size_t c = 0; c < plane; ++c)
        if (!std::isfinite(placed.values[c])) return true;
      return false;
    };
    for (std::size_t d = 1; d < nt_ && missing(); ++d)
      for (const std::size_t other : {step + d, step - d}) {
        if (other >= nt_) continue;  // (step − d wraps below 0 to a huge value)
        auto o = heights(other);
        if (!o) return o.error();
        const Field near = placeHorizontally(*o.value(), other);
        for (std::size_t q = 0; q < placed.values.size(); ++q)
          if (!std::isfinite(placed.values[q])) placed.values[q] = near.values[q];
      }
    for (std::size_t k = 0; k < placed.nz; ++k)
      for (std::size_t c = 0; c < plane; ++c)
        if (!std::isfinite(placed.values[c + plane * k]))
          placed.values[c + plane * k] = float(vertical_.values[k]);
    return std::shared_ptr<const std::vector<float>>(
        std::make_shared<const std::vector<float>>(std::move(placed.values)));
  }

  // Columns of @p f (nz_ levels at heights @p z) onto the fixed altitudes, or (@p back) a field
  // on the fixed altitudes back onto each column's own heights.
  Field resampleColumns(const Field& f, const Field& z, bool back) const {
    const std::size_t plane = nx_ * ny_, nzf = vertical_.size();
    const std::size_t nOut = back ? nz_ : nzf;
    Field out{nx_, ny_, nOut, zeroedFloats(plane * nOut)};
    std::vector<double> zc(nz_), vc(back ? nzf : nz_), r;
    for (std::size_t c = 0; c < plane; ++c) {
      for (std::size_t k = 0; k < nz_; ++k) zc[k] = z.values[c + plane * k];
      for (std::size_t k = 0; k < vc.size(); ++k) vc[k] = f.values[c + plane * k];
      // Within half an end layer beyond a column (its lowest mass level stands half a layer
      // above the ground) the end value holds, so nothing overshoots its inputs.
      if (back)
        interpolateColumn(vertical_.values, vc, zc, r, ColumnEnds::HoldValue);
      else
        interpolateColumn(zc, vc, vertical_.values, r, ColumnEnds::HoldValue);
      for (std::size_t k = 0; k < nOut; ++k) out.values[c + plane * k] = float(r[k]);
    }
    return out;
  }

  // A field on the file's columns (any number of levels) onto the served lon/lat axes.
  Field placeHorizontally(const Field& f, std::size_t step) const {
    const std::size_t NX = lon_.size(), NY = lat_.size(), nz = f.nz;
    Field out{NX, NY, nz, std::vector<float>(NX * NY * nz, kNaN)};
    const Placement& p = placements_.at(step);
    if (onAxes()) {
      for (std::size_t k = 0; k < nz; ++k)
        for (std::size_t j = 0; j < ny_; ++j)
          for (std::size_t i = 0; i < nx_; ++i)
            out.values[(std::size_t(p.di) + i) + NX * ((std::size_t(p.dj) + j) + NY * k)] =
                f.values[i + nx_ * (j + ny_ * k)];
      return out;
    }
    for (std::size_t k = 0; k < nz; ++k)
      for (std::size_t q = 0; q < NX * NY; ++q) {
        const auto& l = lattice_[q];
        out.values[q + NX * NY * k] = bilinear(f, l.first - double(p.di), l.second - double(p.dj), k);
      }
    return out;
  }

  // HGT of every step in the union (the first step that covers a point gives it); points no
  // step covers (a nest's corners, a cone's outside) are at sea level: no data stands there.
  Status readGround() {
    int id = -1;
    if (nc_inq_varid(ncid_, "HGT", &id) != NC_NOERR) return Ok{};
    const std::size_t NX = lon_.size(), NY = lat_.size();
    std::vector<float> ground(NX * NY, kNaN);
    for (std::size_t t = 0; t < nt_; ++t) {
      auto g = readRaw(id, t, 0, ny_, nx_, "HGT");
      if (!g) return g.error();
      const Field placed = placeHorizontally(Field{nx_, ny_, 1, std::move(g.value())}, t);
      for (std::size_t q = 0; q < NX * NY; ++q)
        if (std::isnan(ground[q])) ground[q] = placed.values[q];
    }
    for (float& v : ground)
      if (!std::isfinite(v)) v = 0.0f;
    groundMeters_ = std::move(ground);
    groundSource_ = "the WRF terrain height HGT";
    return Ok{};
  }

  // Round trips on step 0 of one variable (QVAPOR, else T, else the first): the columns to the
  // fixed altitudes and back to their own heights; for the cones, the lon/lat grid back to the
  // lattice's nodes. Both against the file's values at its own nodes.
  Status measureResampling(std::vector<std::string>& warnings) {
    if (columnsNative()) return Ok{};  // nothing resampled: the file's own nodes are served
    std::string name = raw_.count("QVAPOR") ? "QVAPOR" : raw_.count("T") ? "T" : variables_[0].name;
    auto f = native(name, 0);
    if (!f) return f.error();
    auto h = heights(0);
    if (!h) return h.error();
    const Field fixed = resampleColumns(f.value(), *h.value(), false);
    const Field back = resampleColumns(fixed, *h.value(), true);
    const auto compare = [&](const Field& a, const Field& b, Resampling& r) {
      double sum2 = 0.0, lo = 1e300, hi = -1e300;
      std::size_t n = 0;
      for (std::size_t p = 0; p < a.values.size(); ++p) {
        const double x = a.values[p], y = b.values[p];
        if (std::isnan(x)) continue;
        lo = std::min(lo, x);
        hi = std::max(hi, x);
        if (std::isnan(y)) continue;
        sum2 += (x - y) * (x - y);
        r.max = std::max(r.max, std::abs(x - y));
        ++n;
      }
      r.rms = n ? std::sqrt(sum2 / double(n)) : 0.0;
      r.range = hi > lo ? hi - lo : 0.0;
      r.variable = name;
    };
    Resampling v;
    v.method = fmt::format("terrain-following levels resampled per column onto {} fixed heights "
                           "({:.0f} .. {:.0f} m, half the thinnest layer apart)",
                           vertical_.size(), vertical_.values.front(), vertical_.values.back());
    compare(f.value(), back, v);
    resampling_ = v;
    warnings.push_back(fmt::format("{}: {}; round trip on '{}' step 0: RMS {:.3g}, max {:.3g} "
                                   "(range {:.3g})",
                                   source_, v.method, name, v.rms, v.max, v.range));
    if (onAxes()) return Ok{};
    // The lon/lat grid back to the lattice's nodes (step 0), level by level on the fixed axis.
    const Field served = placeHorizontally(fixed, 0);
    Field again{nx_, ny_, fixed.nz, std::vector<float>(fixed.values.size(), kNaN)};
    const double w = lon_.values.front(), s = lat_.values.front();
    const double dl = (lon_.values.back() - w) / double(lon_.size() - 1);
    const double dp = (lat_.values.back() - s) / double(lat_.size() - 1);
    for (std::size_t j = 0; j < ny_; ++j)
      for (std::size_t i = 0; i < nx_; ++i) {
        const auto q = nodeLonLat(double(i), double(j), 0);
        const double fi = (q.lon - w) / dl;  // both continuous about STAND_LON
        const double fj = (q.lat - s) / dp;
        for (std::size_t k = 0; k < fixed.nz; ++k)
          again.values[i + nx_ * (j + ny_ * k)] = bilinear(served, fi, fj, k);
      }
    Resampling hr;
    hr.method = fmt::format("{} grid resampled bilinearly onto {}x{} longitudes/latitudes",
                            projection_.name(), lon_.size(), lat_.size());
    compare(fixed, again, hr);
    horizontal_ = hr;
    warnings.push_back(fmt::format("{}: {}; round trip on '{}' step 0: RMS {:.3g}, max {:.3g} "
                                   "(range {:.3g})",
                                   source_, hr.method, name, hr.rms, hr.max, hr.range));
    return Ok{};
  }

  int ncid_ = -1;
  std::size_t nt_ = 0;
  // MAP_PROJ 6 about a rotated pole: POLE_LAT and POLE_LON, degrees (the North Pole's place in
  // the grid's own coordinates).
  std::optional<std::pair<double, double>> rotatedPole_;
  double dx_ = 0.0, dy_ = 0.0, x0_ = 0.0, y0_ = 0.0;
  std::size_t unionNx_ = 0, unionNy_ = 0;
  std::map<int, std::string> dims_;  // dimension id → name, of the dimensions read
  std::map<std::string, RawVar> raw_;
  std::map<std::string, const Derived*> derived_;
  std::vector<Placement> placements_;
  std::vector<std::pair<double, double>> lattice_;  // cones: each served node's (i, j)
  mutable std::mutex heightsMutex_;
  mutable std::shared_ptr<const Field> heights_;
  mutable std::size_t heightsStep_ = std::size_t(-1);
  bool surface_ = false;  // the file's 2D fields (one level), not its volume
  bool resample_ = false;  // --resample: a cone's lattice onto lon/lat (onLattice())
};

}  // namespace

Result<std::unique_ptr<Dataset>> openWrf(int ncid, const std::string& path,
                                         std::vector<std::string>& warnings, bool surface,
                                         bool resample) {
  std::unique_ptr<WrfImpl> d(new WrfImpl(ncid, path, surface, resample));
  if (auto s = d->init(warnings); !s) return s.error();
  return std::unique_ptr<Dataset>(std::move(d));
}

}  // namespace atmo::data
