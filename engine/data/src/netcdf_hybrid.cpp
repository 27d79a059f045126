#include "netcdf_hybrid.hpp"

#include "atmoglobe/core/parse.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <regex>

#include "cf_units.hpp"

namespace atmo::data {

namespace {

// A formula term's variable (1D or scalar), unpacked by its scale_factor and add_offset; a
// @p length's units (m, km, …; metres where it has none) taken to metres.
Result<std::vector<double>> readFormulaTerm(const std::string& source, const AxisInfo& vert,
                                            const std::string& name, bool length = false) {
  const auto nc = [&](int status, const char* call) { return ncStatus(status, source, call); };
  int g = -1, v = -1;
  if (!findVariable(vert.group, name, g, v))
    return makeError(fmt::format("{}: formula term variable '{}' of '{}' is missing", source,
                                 name, vert.name));
  int nd = 0;
  if (auto s = nc(nc_inq_varndims(g, v, &nd), "nc_inq_varndims"); !s) return s.error();
  std::size_t len = 1;
  if (nd == 1) {
    int dim = -1;
    if (auto s = nc(nc_inq_vardimid(g, v, &dim), "nc_inq_vardimid"); !s) return s.error();
    if (auto s = nc(nc_inq_dimlen(g, dim, &len), "nc_inq_dimlen"); !s) return s.error();
  }
  std::vector<double> out(len);
  if (nd > 1 || nc_get_var_double(g, v, out.data()) != NC_NOERR)
    return makeError(
        fmt::format("{}: formula term '{}' is not a 1D or scalar number", source, name));
  const auto scale = numberAttribute(g, v, "scale_factor");
  const auto offset = numberAttribute(g, v, "add_offset");
  const std::string units = lower(textAttribute(g, v, "units").value_or("m"));
  const double toMetres = length ? lengthUnitMetres(units) : 1.0;
  if (!(toMetres > 0.0))
    return makeError(fmt::format("{}: formula term '{}' of '{}' has units '{}'; expected a "
                                 "height (m or km)",
                                 source, name, vert.name, units));
  for (double& x : out)
    x = (x * (scale.empty() ? 1.0 : scale[0]) + (offset.empty() ? 0.0 : offset[0])) * toMetres;
  return out;
}

// The formula_terms "name: variable …" as a map of lower-case names to variables.
std::map<std::string, std::string> formulaTerms(const std::string& text) {
  std::map<std::string, std::string> terms;
  static const std::regex term(R"((\w+)\s*:\s*(\w+))");
  for (std::sregex_iterator it(text.begin(), text.end(), term), end; it != end; ++it)
    terms[lower((*it)[1].str())] = (*it)[2].str();
  return terms;
}

}  // namespace

bool HybridLevels::isHybrid(const std::string& standardName) {
  return standardName == "atmosphere_hybrid_sigma_pressure_coordinate" ||
         standardName == "atmosphere_hybrid_height_coordinate" ||
         standardName == "atmosphere_sleve_coordinate";
}

const char* HybridLevels::name() const {
  switch (form_) {
    case Form::Height:
      return "hybrid height";
    case Form::Sleve:
      return "SLEVE";
    case Form::SigmaPressure:
      break;
  }
  return "hybrid sigma-pressure";
}

Status HybridLevels::readSigmaPressure(HybridLevels& h, std::map<std::string, std::string>& terms,
                                       const AxisInfo& vert, const std::map<int, AxisInfo>& all) {
  const std::string& source = h.source_;
  const bool apForm = terms.count("ap") > 0;
  if (!terms.count("b") || !terms.count("ps") ||
      (!apForm && (!terms.count("a") || !terms.count("p0"))))
    return makeError(fmt::format(
        "{}: hybrid axis '{}' has formula_terms '{}'; expected \"a: A b: B p0: P0 ps: PS\" or "
        "\"ap: AP b: B ps: PS\"",
        source, vert.name, vert.formulaTerms));
  auto read1d = [&](const std::string& name) { return readFormulaTerm(source, vert, name); };
  auto a = read1d(apForm ? terms["ap"] : terms["a"]);
  if (!a) return a.error();
  auto b = read1d(terms["b"]);
  if (!b) return b.error();
  double p0 = 1.0;
  int p0Group = -1, p0Var = -1;
  if (!apForm && !findVariable(vert.group, terms["p0"], p0Group, p0Var) &&
      parseNumber(terms["p0"])) {
    p0 = *parseNumber(terms["p0"]);  // a number in place of the variable (CAM's default P0)
  } else if (!apForm) {
    auto p = read1d(terms["p0"]);
    if (!p) return p.error();
    p0 = p->at(0);
  }
  for (double& x : a.value()) x *= p0;
  h.a_ = a.value();
  h.b_ = b.value();
  h.surfaces_.resize(1);
  return h.findSurface(terms["ps"], vert, all, h.surfaces_[0]);
}

Status HybridLevels::readSleve(HybridLevels& h, std::map<std::string, std::string>& terms,
                               const AxisInfo& vert, const std::map<int, AxisInfo>& all) {
  for (const char* t : {"a", "b1", "b2", "ztop", "zsurf1", "zsurf2"})
    if (!terms.count(t))
      return makeError(fmt::format(
          "{}: SLEVE axis '{}' has formula_terms '{}'; expected \"a: A b1: B1 b2: B2 ztop: ZTOP "
          "zsurf1: ZSURF1 zsurf2: ZSURF2\"",
          h.source_, vert.name, vert.formulaTerms));
  auto a = readFormulaTerm(h.source_, vert, terms["a"]);
  if (!a) return a.error();
  auto b1 = readFormulaTerm(h.source_, vert, terms["b1"]);
  if (!b1) return b1.error();
  auto b2 = readFormulaTerm(h.source_, vert, terms["b2"]);
  if (!b2) return b2.error();
  auto top = readFormulaTerm(h.source_, vert, terms["ztop"], true);
  if (!top) return top.error();
  if (top->size() != 1 || !(top->front() > 0.0))
    return makeError(fmt::format("{}: SLEVE term ztop '{}' is {}; expected one positive height",
                                 h.source_, terms["ztop"], top->empty() ? 0.0 : top->front()));
  for (double& x : a.value()) x *= top->front();
  h.a_ = a.value();
  h.b_ = b1.value();
  h.b2_ = b2.value();
  h.surfaces_.resize(2);
  if (auto s = h.findSurface(terms["zsurf1"], vert, all, h.surfaces_[0]); !s) return s;
  return h.findSurface(terms["zsurf2"], vert, all, h.surfaces_[1]);
}

Result<HybridLevels> HybridLevels::open(const std::string& source, const AxisInfo& vert,
                                        const std::map<int, AxisInfo>& all) {
  std::map<std::string, std::string> terms = formulaTerms(vert.formulaTerms);
  HybridLevels h;
  h.source_ = source;
  if (vert.standardName == "atmosphere_hybrid_height_coordinate") {
    h.form_ = Form::Height;
    if (!terms.count("a") || !terms.count("b") || !terms.count("orog"))
      return makeError(fmt::format("{}: hybrid height axis '{}' has formula_terms '{}'; "
                                   "expected \"a: A b: B orog: OROG\"",
                                   source, vert.name, vert.formulaTerms));
    auto a = readFormulaTerm(source, vert, terms["a"], true);
    if (!a) return a.error();
    auto b = readFormulaTerm(source, vert, terms["b"]);
    if (!b) return b.error();
    h.a_ = a.value();
    h.b_ = b.value();
    h.surfaces_.resize(1);
    if (auto s = h.findSurface(terms["orog"], vert, all, h.surfaces_[0]); !s) return s.error();
  } else if (vert.standardName == "atmosphere_sleve_coordinate") {
    h.form_ = Form::Sleve;
    if (auto s = readSleve(h, terms, vert, all); !s) return s.error();
  } else if (auto s = readSigmaPressure(h, terms, vert, all); !s) {
    return s.error();
  }
  const std::size_t nz = vert.values.size();
  if (h.a_.size() != nz || h.b_.size() != nz || (h.form_ == Form::Sleve && h.b2_.size() != nz))
    return makeError(fmt::format("{}: {} coefficients of '{}' have {} and {} values; the axis "
                                 "has {} levels",
                                 source, h.name(), vert.name, h.a_.size(), h.b_.size(), nz));
  // The fixed axis: the levels' heights over the first step's mean surface fields.
  auto s = h.surfaces(0);
  if (!s) return s.error();
  for (const auto& field : s.value()) {
    double mean = 0.0;
    for (double x : field) mean += x;
    h.mean_.push_back(mean / double(field.size()));
  }
  return h;
}

// The surface field @p name: on (time,) latitude, longitude, its packing and units.
Status HybridLevels::findSurface(const std::string& name, const AxisInfo& vert,
                                 const std::map<int, AxisInfo>& all, Surface& out) const {
  const auto nc = [&](int status, const char* call) { return ncStatus(status, source_, call); };
  const char* what = form_ == Form::SigmaPressure ? "surface pressure" : "surface height";
  out.name = name;
  if (!findVariable(vert.group, name, out.group, out.var))
    return makeError(fmt::format("{}: {} '{}' of '{}' is missing", source_, what, name, vert.name));
  int nd = 0;
  if (auto s = nc(nc_inq_varndims(out.group, out.var, &nd), "nc_inq_varndims"); !s) return s;
  std::vector<int> dims(std::size_t(std::max(nd, 0)));
  if (nd > 0)
    if (auto s = nc(nc_inq_vardimid(out.group, out.var, dims.data()), "nc_inq_vardimid"); !s)
      return s;
  for (int d : dims) {
    out.roles.push_back(all.count(d) ? all.at(d).role : Role::None);
    std::size_t len = 0;
    if (auto s = nc(nc_inq_dimlen(out.group, d, &len), "nc_inq_dimlen"); !s) return s;
    out.lengths.push_back(len);
  }
  const auto count = [&](Role r) { return std::count(out.roles.begin(), out.roles.end(), r); };
  if (count(Role::Lon) != 1 || count(Role::Lat) != 1 ||
      count(Role::None) + count(Role::Vertical) > 0)
    return makeError(fmt::format("{}: {} '{}' must lie on (time,) latitude, longitude", source_,
                                 what, name));
  if (auto sc = numberAttribute(out.group, out.var, "scale_factor"); !sc.empty()) out.scale = sc[0];
  if (auto of = numberAttribute(out.group, out.var, "add_offset"); !of.empty()) out.offset = of[0];
  const std::string units = lower(textAttribute(out.group, out.var, "units").value_or(""));
  double toSi = 1.0;
  if (form_ == Form::SigmaPressure)
    toSi = units == "hpa" || units == "mbar" || units == "millibar" ? 100.0 : units == "kpa" ? 1000.0 : 1.0;
  else if (!units.empty() && !((toSi = lengthUnitMetres(units)) > 0.0))
    return makeError(fmt::format("{}: surface height '{}' has units '{}'; expected m or km",
                                 source_, name, units));
  out.scale *= toSi;
  out.offset *= toSi;
  return Ok{};
}

std::vector<double> HybridLevels::fixedAltitudes() const {
  Surfaces mean;
  for (double m : mean_) mean.push_back({m});
  std::vector<double> alt;
  double p = 0.0;
  for (std::size_t k = 0; k < a_.size(); ++k) alt.push_back(height(k, mean, 0, p));
  return alt;
}

std::string HybridLevels::reference() const {
  switch (form_) {
    case Form::Height:
      return fmt::format("the mean orography {:.1f} m", mean_[0]);
    case Form::Sleve:
      return fmt::format("the mean surfaces {:.1f} m and {:.1f} m", mean_[0], mean_[1]);
    case Form::SigmaPressure:
      break;
  }
  return fmt::format("the mean surface pressure {:.1f} hPa, US standard atmosphere", mean_[0] / 100.0);
}

Result<std::vector<double>> HybridLevels::read(const Surface& s, std::size_t step) const {
  std::vector<std::size_t> start(s.roles.size(), 0), count(s.roles.size(), 1);
  std::size_t total = 1;
  int lenLon = 0, lenLat = 0;
  for (std::size_t i = 0; i < s.roles.size(); ++i) {
    const std::size_t len = s.lengths[i];
    if (s.roles[i] == Role::Time) {
      start[i] = std::min(step, len - 1);
    } else {
      count[i] = len;
      total *= len;
      (s.roles[i] == Role::Lon ? lenLon : lenLat) = int(len);
    }
  }
  std::vector<double> raw(total);
  if (nc_get_vara_double(s.group, s.var, start.data(), count.data(), raw.data()) != NC_NOERR)
    return makeError(fmt::format("{}: reading '{}' at step {} failed", source_, s.name, step));
  // Into lon-fastest order whatever the file's dimension order.
  const bool lonFirst = std::find(s.roles.begin(), s.roles.end(), Role::Lon) <
                        std::find(s.roles.begin(), s.roles.end(), Role::Lat);
  std::vector<double> out(raw.size());
  for (int j = 0; j < lenLat; ++j)
    for (int i = 0; i < lenLon; ++i)
      out[std::size_t(i + lenLon * j)] =
          raw[std::size_t(lonFirst ? j + lenLat * i : i + lenLon * j)] * s.scale + s.offset;
  for (double v : out)
    if (!std::isfinite(v) || (form_ == Form::SigmaPressure && !(v > 0.0)))
      return makeError(fmt::format("{}: {} {} {} at step {} is not {}", source_,
                                   form_ == Form::SigmaPressure ? "surface pressure" : "surface height",
                                   v, form_ == Form::SigmaPressure ? "Pa" : "m", step,
                                   form_ == Form::SigmaPressure ? "positive" : "finite"));
  return out;
}

Result<HybridLevels::Surfaces> HybridLevels::surfaces(std::size_t step) const {
  Surfaces out;
  for (const Surface& s : surfaces_) {
    auto field = read(s, step);
    if (!field) return field.error();
    out.push_back(std::move(field.value()));
  }
  return out;
}

double HybridLevels::height(std::size_t k, const Surfaces& s, std::size_t c, double& pressure) const {
  pressure = std::numeric_limits<double>::quiet_NaN();
  switch (form_) {
    case Form::Height:
      return a_[k] + b_[k] * s[0][c];
    case Form::Sleve:
      return a_[k] + b_[k] * s[0][c] + b2_[k] * s[1][c];
    case Form::SigmaPressure:
      break;
  }
  pressure = a_[k] + b_[k] * s[0][c];
  return pressure > 0.0 ? pressureToAltitude(pressure) : std::numeric_limits<double>::quiet_NaN();
}

Error HybridLevels::fold(std::size_t i, std::size_t j, std::size_t step, std::size_t kn, double h,
                         double below, double pressure) const {
  if (form_ == Form::SigmaPressure)
    return makeError(fmt::format(
        "{}: hybrid levels give no rising column at lon index {}, lat index {}, step {}: "
        "level {} is at {:.6g} Pa (expected positive pressures, falling upward)",
        source_, i, j, step, kn, pressure));
  return makeError(fmt::format(
      "{}: {} levels give no rising column at lon index {}, lat index {}, step {}: level {} is "
      "at {:.6g} m{} (expected finite heights, rising upward)",
      source_, name(), i, j, step, kn, h,
      std::isnan(below) ? std::string() : fmt::format(", not above the level below it ({:.6g} m)", below)));
}

Result<std::vector<float>> HybridLevels::heights(const Surfaces& s, std::size_t nx, std::size_t ny,
                                                 std::size_t nz, bool flipZ,
                                                 std::size_t step) const {
  std::vector<float> z(nx * ny * nz);
  double p = 0.0;
  for (std::size_t j = 0; j < ny; ++j)
    for (std::size_t i = 0; i < nx; ++i)
      for (std::size_t k = 0; k < nz; ++k) {
        const std::size_t kn = flipZ ? nz - 1 - k : k;
        const double h = height(kn, s, i + nx * j, p);
        const std::size_t at = i + nx * (j + ny * k);
        const double below = k > 0 ? double(z[at - nx * ny]) : std::numeric_limits<double>::quiet_NaN();
        if (!std::isfinite(h) || (k > 0 && !(float(h) > z[at - nx * ny])))
          return fold(i, j, step, kn, h, below, p);
        z[at] = float(h);
      }
  return z;
}

Status HybridLevels::resample(Field& f, const Surfaces& s, const std::vector<double>& fixed,
                              bool flipZ, bool back, std::size_t step) const {
  const std::size_t nx = f.nx, ny = f.ny, nz = f.nz;
  std::vector<double> native(nz), values(nz), out;
  double p = 0.0;
  for (std::size_t j = 0; j < ny; ++j) {
    for (std::size_t i = 0; i < nx; ++i) {
      for (std::size_t k = 0; k < nz; ++k) {
        const std::size_t kn = flipZ ? nz - 1 - k : k;
        native[k] = height(kn, s, i + nx * j, p);
        // Interpolation needs the column's heights to rise, level by level.
        if (!std::isfinite(native[k]) || (k > 0 && !(native[k] > native[k - 1])))
          return fold(i, j, step, kn, native[k],
                      k > 0 ? native[k - 1] : std::numeric_limits<double>::quiet_NaN(), p);
        values[k] = double(f.values[i + nx * (j + ny * k)]);
      }
      if (back)
        interpolateColumn(fixed, values, native, out);
      else
        interpolateColumn(native, values, fixed, out);
      for (std::size_t k = 0; k < nz; ++k) f.values[i + nx * (j + ny * k)] = float(out[k]);
    }
  }
  return Ok{};
}

}  // namespace atmo::data
