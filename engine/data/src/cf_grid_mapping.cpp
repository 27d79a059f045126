#include "cf_grid_mapping.hpp"

#include <fmt/format.h>

#include <cmath>
#include <optional>

#include "atmoglobe/geo/earth.hpp"
#include "netcdf_common.hpp"

namespace atmo::data {

namespace {

// Reads one grid mapping's attributes; every error names the file and the mapping.
class MappingAttributes {
 public:
  MappingAttributes(const std::string& source, int group, int var, const std::string& name,
                    const std::string& kind)
      : source_(source), group_(group), var_(var), name_(name), kind_(kind) {}

  // The attribute's values where it is there (empty otherwise); an error where one is not
  // finite.
  Result<std::vector<double>> values(const char* attribute) const {
    const std::vector<double> v = numberAttribute(group_, var_, attribute);
    for (double x : v)
      if (!std::isfinite(x))
        return error(fmt::format("{} holds a non-finite value", attribute));
    return v;
  }
  // One number, or @p fallback where the attribute is absent (nothing: it is required).
  Result<double> number(const char* attribute, std::optional<double> fallback = {}) const {
    auto v = values(attribute);
    if (!v) return v.error();
    if (v->empty() && fallback) return *fallback;
    if (v->size() != 1)
      return error(fmt::format("{} {}; expected one number", attribute,
                               v->empty() ? "is missing" : "has several values"));
    return v->front();
  }
  Error error(const std::string& what) const {
    return makeError(fmt::format("{}: grid mapping '{}' ({}): {}", source_, name_, kind_, what));
  }
  // The sphere: earth_radius, or semi_major_axis where the minor axis equals it (or is not
  // given) and inverse_flattening is 0 (or not given).
  Result<std::optional<double>> sphere() const {
    auto r = values("earth_radius");
    auto a = values("semi_major_axis");
    auto b = values("semi_minor_axis");
    auto f = values("inverse_flattening");
    for (auto* v : {&r, &a, &b, &f})
      if (!*v) return v->error();
    if (!r->empty()) {
      if (!(r->front() > 1e6 && r->front() < 1e8))
        return error(fmt::format("earth_radius {} m; expected the earth's radius in metres", r->front()));
      return std::optional<double>(r->front());
    }
    if (a->empty()) return std::optional<double>();
    const bool ellipsoid = (!b->empty() && std::abs(b->front() - a->front()) > 1e-6 * a->front()) ||
                           (!f->empty() && f->front() != 0.0);
    if (ellipsoid)
      return error(fmt::format(
          "an ellipsoidal earth (semi_major_axis {} m{}); expected a sphere (earth_radius, or "
          "semi_major_axis alone): the projection formulas here are spherical",
          a->front(),
          !f->empty() ? fmt::format(", inverse_flattening {}", f->front())
                      : fmt::format(", semi_minor_axis {} m", b->front())));
    if (!(a->front() > 1e6 && a->front() < 1e8))
      return error(fmt::format("semi_major_axis {} m; expected the earth's radius in metres", a->front()));
    return std::optional<double>(a->front());
  }

 private:
  const std::string& source_;
  int group_, var_;
  const std::string& name_;
  const std::string& kind_;
};

// A polar stereographic or Mercator true latitude: standard_parallel, or the one whose scale
// is scale_factor_at_projection_origin (@p fromScale: the latitude of a scale factor k0).
Result<double> trueLatitude(const MappingAttributes& m, double (*fromScale)(double), double lo,
                            double hi) {
  auto parallel = m.values("standard_parallel");
  if (!parallel) return parallel.error();
  auto k0 = m.values("scale_factor_at_projection_origin");
  if (!k0) return k0.error();
  if (parallel->size() == 1) return geo::radians(parallel->front());
  if (!parallel->empty()) return m.error("standard_parallel has several values; expected one");
  if (k0->size() != 1)
    return m.error("has neither standard_parallel nor scale_factor_at_projection_origin; "
                   "expected one of them");
  if (!(k0->front() > lo && k0->front() <= hi))
    return m.error(fmt::format("scale_factor_at_projection_origin {}; expected more than {} and "
                               "at most {}",
                               k0->front(), lo, hi));
  return fromScale(k0->front());
}

Result<geo::MapProjection> lambert(const MappingAttributes& m, double radius, double& lon0,
                                   double& lat0) {
  auto parallels = m.values("standard_parallel");
  if (!parallels) return parallels.error();
  if (parallels->empty() || parallels->size() > 2)
    return m.error(fmt::format("standard_parallel has {} values; expected one or two",
                               parallels->size()));
  auto lon = m.number("longitude_of_central_meridian");
  if (!lon) return lon.error();
  auto lat = m.number("latitude_of_projection_origin");
  if (!lat) return lat.error();
  lon0 = geo::radians(*lon);
  lat0 = geo::radians(*lat);
  const double t1 = geo::radians(parallels->front()), t2 = geo::radians(parallels->back());
  auto p = geo::MapProjection::lambert(t1, t2, lon0, radius);
  if (!p) return m.error(p.error().message);
  return p;
}

Result<geo::MapProjection> polar(const MappingAttributes& m, double radius, double& lon0,
                                 double& lat0) {
  // Some writers name the longitude as the other projections do.
  auto straight = m.values("straight_vertical_longitude_from_pole");
  if (!straight) return straight.error();
  auto lon = straight->empty() && !m.values("longitude_of_projection_origin")->empty()
                 ? m.number("longitude_of_projection_origin")
                 : m.number("straight_vertical_longitude_from_pole");
  if (!lon) return lon.error();
  auto lat = m.number("latitude_of_projection_origin");
  if (!lat) return lat.error();
  if (std::abs(std::abs(*lat) - 90.0) > 1e-9)
    return m.error(fmt::format("latitude_of_projection_origin {}°; expected 90 or -90 (a polar "
                               "stereographic projection is centred on a pole)",
                               *lat));
  const double hemi = *lat > 0.0 ? 1.0 : -1.0;
  // k0 = (1 + sin|φc|) / 2 on a sphere: a scale factor gives the true latitude's size, the
  // pole its sign; a standard parallel carries its own sign, which must be the pole's.
  auto truelat = trueLatitude(
      m, [](double k0) { return std::asin(2.0 * k0 - 1.0); }, 0.5, 1.0);
  if (!truelat) return truelat.error();
  double t = *truelat;
  if (m.values("standard_parallel")->empty()) t *= hemi;
  if (t * hemi <= 0.0)
    return m.error(fmt::format("standard_parallel {}° lies in the other hemisphere than the "
                               "projection's pole ({}°)",
                               geo::degrees(t), *lat));
  lon0 = geo::radians(*lon);
  lat0 = geo::radians(*lat);
  auto p = geo::MapProjection::polarStereographic(t, lon0, radius);
  if (!p) return m.error(p.error().message);
  return p;
}

Result<geo::MapProjection> mercator(const MappingAttributes& m, double radius, double& lon0,
                                    double& lat0) {
  auto lon = m.number("longitude_of_projection_origin");
  if (!lon) return lon.error();
  // k0 = cos φ1.
  auto truelat = trueLatitude(
      m, [](double k0) { return std::acos(k0); }, 0.0, 1.0);
  if (!truelat) return truelat.error();
  lon0 = geo::radians(*lon);
  lat0 = 0.0;
  auto p = geo::MapProjection::mercator(*truelat, lon0, radius);
  if (!p) return m.error(p.error().message);
  return p;
}

}  // namespace

bool isCfPlane(const std::string& kind) {
  return kind == "lambert_conformal_conic" || kind == "polar_stereographic" || kind == "mercator";
}

Result<CfPlane> readCfPlane(const std::string& source, int group, int var,
                            const std::string& name, const std::string& kind) {
  const MappingAttributes m(source, group, var, name, kind);
  auto sphere = m.sphere();
  if (!sphere) return sphere.error();
  CfPlane plane;
  plane.mapping = name;
  plane.kind = kind;
  plane.radiusAssumed = !sphere->has_value();
  const double radius = sphere->value_or(kAssumedEarthRadius);
  double lon0 = 0.0, lat0 = 0.0;
  Result<geo::MapProjection> p = kind == "lambert_conformal_conic" ? lambert(m, radius, lon0, lat0)
                                 : kind == "polar_stereographic"   ? polar(m, radius, lon0, lat0)
                                                                   : mercator(m, radius, lon0, lat0);
  if (!p) return p.error();
  plane.projection = p.value();
  auto fe = m.number("false_easting", 0.0);
  if (!fe) return fe.error();
  auto fn = m.number("false_northing", 0.0);
  if (!fn) return fn.error();
  const geo::MapProjection::Point origin = plane.projection.forward({lon0, lat0});
  if (!std::isfinite(origin.x) || !std::isfinite(origin.y))
    return m.error(fmt::format("latitude_of_projection_origin {}° has no place on the "
                               "projection's plane",
                               geo::degrees(lat0)));
  plane.originX = origin.x - *fe;
  plane.originY = origin.y - *fn;
  return plane;
}

}  // namespace atmo::data
