#include "netcdf_hybrid.hpp"

#include "atmoglobe/core/parse.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <regex>

#include "cf_units.hpp"

namespace atmo::data {

namespace {

// A formula term's variable (1D or scalar), unpacked by its scale_factor and add_offset.
Result<std::vector<double>> readFormulaTerm(const std::string& source, const AxisInfo& vert,
                                            const std::string& name) {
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
  for (double& x : out)
    x = x * (scale.empty() ? 1.0 : scale[0]) + (offset.empty() ? 0.0 : offset[0]);
  return out;
}

}  // namespace

Result<HybridLevels> HybridLevels::open(const std::string& source, const AxisInfo& vert,
                                        const std::map<int, AxisInfo>& all) {
  std::map<std::string, std::string> terms;
  static const std::regex term(R"((\w+)\s*:\s*(\w+))");
  for (std::sregex_iterator it(vert.formulaTerms.begin(), vert.formulaTerms.end(), term), end;
       it != end; ++it)
    terms[lower((*it)[1].str())] = (*it)[2].str();
  const bool apForm = terms.count("ap") > 0;
  if (!terms.count("b") || !terms.count("ps") ||
      (!apForm && (!terms.count("a") || !terms.count("p0"))))
    return makeError(fmt::format(
        "{}: hybrid axis '{}' has formula_terms '{}'; expected \"a: A b: B p0: P0 ps: PS\" or "
        "\"ap: AP b: B ps: PS\"",
        source, vert.name, vert.formulaTerms));
  const std::size_t nz = vert.values.size();
  auto read1d = [&](const std::string& name) { return readFormulaTerm(source, vert, name); };

  HybridLevels h;
  h.source_ = source;
  auto a = read1d(apForm ? terms["ap"] : terms["a"]);
  if (!a) return a.error();
  auto b = read1d(terms["b"]);
  if (!b) return b.error();
  if (a->size() != nz || b->size() != nz)
    return makeError(
        fmt::format("{}: hybrid coefficients of '{}' have {} and {} values; the axis "
                    "has {} levels",
                    source, vert.name, a->size(), b->size(), nz));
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
  if (auto st = h.findSurfacePressure(terms["ps"], vert, all); !st) return st.error();
  // The fixed axis: the levels' altitudes at the mean surface pressure of the first step.
  auto ps = h.surfacePressure(0);
  if (!ps) return ps.error();
  double mean = 0.0;
  for (double p : ps.value()) mean += p;
  mean /= double(ps->size());
  h.reference_ = mean;
  return h;
}

// The surface pressure variable @p name: on (time,) latitude, longitude, its packing.
Status HybridLevels::findSurfacePressure(const std::string& name, const AxisInfo& vert,
                                         const std::map<int, AxisInfo>& all) {
  const auto nc = [&](int status, const char* call) { return ncStatus(status, source_, call); };
  if (!findVariable(vert.group, name, psGroup_, psVar_))
    return makeError(fmt::format("{}: surface pressure '{}' of '{}' is missing", source_,
                                 name, vert.name));
  int nd = 0;
  if (auto s = nc(nc_inq_varndims(psGroup_, psVar_, &nd), "nc_inq_varndims"); !s)
    return s;
  std::vector<int> dims(std::size_t(std::max(nd, 0)));
  if (nd > 0)
    if (auto s = nc(nc_inq_vardimid(psGroup_, psVar_, dims.data()), "nc_inq_vardimid"); !s)
      return s;
  for (int d : dims) {
    psRoles_.push_back(all.count(d) ? all.at(d).role : Role::None);
    std::size_t len = 0;
    if (auto s = nc(nc_inq_dimlen(psGroup_, d, &len), "nc_inq_dimlen"); !s) return s;
    psLengths_.push_back(len);
  }
  const auto count = [&](Role r) { return std::count(psRoles_.begin(), psRoles_.end(), r); };
  if (count(Role::Lon) != 1 || count(Role::Lat) != 1 ||
      count(Role::None) + count(Role::Vertical) > 0)
    return makeError(
        fmt::format("{}: surface pressure '{}' must lie on (time,) latitude, "
                    "longitude",
                    source_, name));
  if (auto sc = numberAttribute(psGroup_, psVar_, "scale_factor"); !sc.empty())
    psScale_ = sc[0];
  if (auto of = numberAttribute(psGroup_, psVar_, "add_offset"); !of.empty())
    psOffset_ = of[0];
  return Ok{};
}

std::vector<double> HybridLevels::fixedAltitudes() const {
  std::vector<double> alt;
  for (std::size_t k = 0; k < a_.size(); ++k)
    alt.push_back(pressureToAltitude(a_[k] + b_[k] * reference_));
  return alt;
}

Result<std::vector<double>> HybridLevels::surfacePressure(std::size_t step) const {
  const HybridLevels& h = *this;
  std::vector<std::size_t> start(h.psRoles_.size(), 0), count(h.psRoles_.size(), 1);
  std::size_t total = 1;
  int lenLon = 0, lenLat = 0;
  for (std::size_t i = 0; i < h.psRoles_.size(); ++i) {
    const std::size_t len = h.psLengths_[i];
    if (h.psRoles_[i] == Role::Time) {
      start[i] = std::min(step, len - 1);
    } else {
      count[i] = len;
      total *= len;
      (h.psRoles_[i] == Role::Lon ? lenLon : lenLat) = int(len);
    }
  }
  std::vector<double> raw(total);
  if (nc_get_vara_double(h.psGroup_, h.psVar_, start.data(), count.data(), raw.data()) != NC_NOERR)
    return makeError(fmt::format("{}: reading surface pressure at step {} failed", source_, step));
  // Into lon-fastest order whatever the file's dimension order.
  const bool lonFirst = std::find(h.psRoles_.begin(), h.psRoles_.end(), Role::Lon) <
                        std::find(h.psRoles_.begin(), h.psRoles_.end(), Role::Lat);
  std::vector<double> out(raw.size());
  for (int j = 0; j < lenLat; ++j)
    for (int i = 0; i < lenLon; ++i)
      out[std::size_t(i + lenLon * j)] =
          raw[std::size_t(lonFirst ? j + lenLat * i : i + lenLon * j)] * h.psScale_ + h.psOffset_;
  for (double p : out)
    if (!(p > 0.0) || !std::isfinite(p))
      return makeError(
          fmt::format("{}: surface pressure {} Pa at step {} is not positive", source_, p, step));
  return out;
}

Result<std::vector<float>> HybridLevels::heights(const std::vector<double>& ps, std::size_t nx,
                                                 std::size_t ny, std::size_t nz, bool flipZ,
                                                 std::size_t step) const {
  std::vector<float> z(nx * ny * nz);
  for (std::size_t j = 0; j < ny; ++j)
    for (std::size_t i = 0; i < nx; ++i)
      for (std::size_t k = 0; k < nz; ++k) {
        const std::size_t kn = flipZ ? nz - 1 - k : k;
        const double p = a_[kn] + b_[kn] * ps[i + nx * j];
        const double h = pressureToAltitude(p);
        const std::size_t at = i + nx * (j + ny * k);
        if (!(p > 0.0) || !std::isfinite(h) || (k > 0 && !(float(h) > z[at - nx * ny])))
          return makeError(fmt::format(
              "{}: hybrid levels give no rising column at lon index {}, lat index {}, step {}: "
              "level {} is at {:.6g} Pa (expected positive pressures, falling upward)",
              source_, i, j, step, kn, p));
        z[at] = float(h);
      }
  return z;
}

Status HybridLevels::resample(Field& f, const std::vector<double>& ps,
                              const std::vector<double>& fixed, bool flipZ, bool back,
                              std::size_t step) const {
  const std::size_t nx = f.nx, ny = f.ny, nz = f.nz;
  std::vector<double> native(nz), values(nz), out;
  for (std::size_t j = 0; j < ny; ++j) {
    for (std::size_t i = 0; i < nx; ++i) {
      for (std::size_t k = 0; k < nz; ++k) {
        const std::size_t kn = flipZ ? nz - 1 - k : k;
        const double p = a_[kn] + b_[kn] * ps[i + nx * j];
        native[k] = pressureToAltitude(p);
        // Interpolation needs the column's heights to rise, level by level.
        if (!(p > 0.0) || !std::isfinite(native[k]) || (k > 0 && !(native[k] > native[k - 1])))
          return makeError(fmt::format(
              "{}: hybrid levels give no rising column at lon index {}, lat index {}, step {}: "
              "level {} is at {:.6g} Pa (expected positive pressures, falling upward)",
              source_, i, j, step, kn, p));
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
