#pragma once
// CF files on a projection's plane, written here with the NetCDF-C API: projection_x/y axes, a
// grid mapping variable, 2D lat/lon and a 4D field. The nodes' lat/lon come from the
// projections' spherical formulas as Snyder gives them ("Map Projections: A Working Manual",
// USGS 1987: Lambert conformal conic 15-1..15-11, polar stereographic 21-5..21-15, Mercator
// 7-1..7-5), written here in Snyder's own form (natural origin, false easting and northing, ρ of
// tan(π/4 + φ/2)), not through geo::MapProjection (the code under test, which counts from the
// cone's apex in colatitudes): the reader must place the file's grid where these put it.
#include <netcdf.h>

#include <cmath>
#include <functional>
#include <map>
#include <numbers>
#include <string>
#include <utility>
#include <vector>

namespace atmo::test {

struct CfPlaneGrid {
  std::string kind;                                  ///< grid_mapping_name
  std::map<std::string, std::vector<double>> attributes;  ///< the mapping's numbers
  double radius = 6371229.0;                         ///< the sphere the formulas use
  std::vector<double> x, y;                          ///< axis values, in units
  std::string units = "m";                           ///< "m" or "km"
  std::vector<double> heights{0.0, 2000.0, 6000.0};  ///< the height axis, m
  std::size_t steps = 1;
  /** The field's value at node (i, j), level k, step t. */
  std::function<double(std::size_t, std::size_t, std::size_t, std::size_t)> value =
      [](std::size_t i, std::size_t j, std::size_t k, std::size_t t) {
        return 250.0 + 0.5 * double(i) + 3.0 * std::sin(0.4 * double(j)) + 2.0 * double(k) +
               double(t);
      };
  bool writeCoordinates = true;
  /** Applied to each node's (lon, lat) in degrees before they are written (bad-input cases). */
  std::function<void(double&, double&)> perturb;
};

namespace cfplane {

constexpr double kPi = std::numbers::pi;
inline double rad(double d) { return d * kPi / 180.0; }
inline double deg(double r) { return r * 180.0 / kPi; }
inline double number(const CfPlaneGrid& g, const std::string& name, double fallback = 0.0) {
  const auto it = g.attributes.find(name);
  return it == g.attributes.end() ? fallback : it->second.front();
}

/** Lambert conformal conic (Snyder 15-1..15-3, 14-15; inverse 15-8..15-11, 14-4). */
inline std::pair<double, double> lambertInverse(const CfPlaneGrid& g, double x, double y) {
  const auto& sp = g.attributes.at("standard_parallel");
  const double p1 = rad(sp.front()), p2 = rad(sp.back());
  const double lon0 = rad(number(g, "longitude_of_central_meridian"));
  const double lat0 = rad(number(g, "latitude_of_projection_origin"));
  const auto t = [](double phi) { return std::tan(kPi / 4.0 + phi / 2.0); };
  const double n = p1 == p2 ? std::sin(p1)
                            : std::log(std::cos(p1) / std::cos(p2)) / std::log(t(p2) / t(p1));
  const double f = std::cos(p1) * std::pow(t(p1), n) / n;
  const double rho0 = g.radius * f / std::pow(t(lat0), n);
  const double dx = x - number(g, "false_easting"), dy = rho0 - (y - number(g, "false_northing"));
  const double s = n < 0.0 ? -1.0 : 1.0;
  const double rho = s * std::hypot(dx, dy);
  const double theta = std::atan2(s * dx, s * dy);
  const double lat = 2.0 * std::atan(std::pow(g.radius * f / rho, 1.0 / n)) - kPi / 2.0;
  return {deg(theta / n + lon0), deg(lat)};
}

/** Polar stereographic on a sphere (Snyder 21-5..21-7 north, 21-12..21-14 south; inverse
 * 20-14, 20-16, 21-15), k0 from the standard parallel (21-7's k at φc = 1). */
inline std::pair<double, double> polarInverse(const CfPlaneGrid& g, double x, double y) {
  const double north = number(g, "latitude_of_projection_origin") > 0.0 ? 1.0 : -1.0;
  const double lon0 = rad(number(g, "straight_vertical_longitude_from_pole"));
  double k0 = number(g, "scale_factor_at_projection_origin", -1.0);
  if (k0 < 0.0) k0 = (1.0 + std::sin(north * rad(number(g, "standard_parallel")))) / 2.0;
  const double dx = x - number(g, "false_easting"), dy = y - number(g, "false_northing");
  const double rho = std::hypot(dx, dy);
  const double c = 2.0 * std::atan(rho / (2.0 * g.radius * k0));
  const double lat = north * (kPi / 2.0 - c);
  const double lon = north > 0.0 ? lon0 + std::atan2(dx, -dy) : lon0 + std::atan2(dx, dy);
  return {deg(lon), deg(lat)};
}

/** Mercator on a sphere (Snyder 7-1, 7-2 with k0; inverse 7-4, 7-5). */
inline std::pair<double, double> mercatorInverse(const CfPlaneGrid& g, double x, double y) {
  double k0 = number(g, "scale_factor_at_projection_origin", -1.0);
  if (k0 < 0.0) k0 = std::cos(rad(number(g, "standard_parallel")));
  const double lon0 = rad(number(g, "longitude_of_projection_origin"));
  const double dx = x - number(g, "false_easting"), dy = y - number(g, "false_northing");
  const double lat = kPi / 2.0 - 2.0 * std::atan(std::exp(-dy / (g.radius * k0)));
  return {deg(dx / (g.radius * k0) + lon0), deg(lat)};
}

/** The geographic (lon, lat) degrees of plane point (x, y) metres. */
inline std::pair<double, double> inverse(const CfPlaneGrid& g, double x, double y) {
  if (g.kind == "lambert_conformal_conic") return lambertInverse(g, x, y);
  if (g.kind == "polar_stereographic") return polarInverse(g, x, y);
  return mercatorInverse(g, x, y);
}

inline double unitsMetres(const CfPlaneGrid& g) { return g.units == "km" ? 1000.0 : 1.0; }

}  // namespace cfplane

/** Node (i, j)'s (lon, lat) in degrees as written into the file (perturbation included). */
inline std::pair<double, double> cfNodeLonLat(const CfPlaneGrid& g, std::size_t i, std::size_t j) {
  auto ll = cfplane::inverse(g, g.x[i] * cfplane::unitsMetres(g), g.y[j] * cfplane::unitsMetres(g));
  if (g.perturb) g.perturb(ll.first, ll.second);
  return ll;
}

/** Writes @p g to @p path (netCDF-4 classic model); false on any NetCDF error. */
inline bool writeCfPlane(const std::string& path, const CfPlaneGrid& g) {
  int nc = -1;
  if (nc_create(path.c_str(), NC_CLOBBER | NC_NETCDF4 | NC_CLASSIC_MODEL, &nc) != NC_NOERR) return false;
  const std::size_t nx = g.x.size(), ny = g.y.size(), nz = g.heights.size();
  int dt, dz, dy, dx;
  bool ok = nc_def_dim(nc, "time", g.steps, &dt) == NC_NOERR &&
            nc_def_dim(nc, "z", nz, &dz) == NC_NOERR && nc_def_dim(nc, "y", ny, &dy) == NC_NOERR &&
            nc_def_dim(nc, "x", nx, &dx) == NC_NOERR;
  int vt, vz, vy, vx, vmap, vlat, vlon, vta;
  const int d2[2] = {dy, dx}, d4[4] = {dt, dz, dy, dx};
  const auto text = [&](int var, const char* name, const std::string& value) {
    ok = ok && nc_put_att_text(nc, var, name, value.size(), value.c_str()) == NC_NOERR;
  };
  ok = ok && nc_def_var(nc, "time", NC_DOUBLE, 1, &dt, &vt) == NC_NOERR &&
       nc_def_var(nc, "z", NC_DOUBLE, 1, &dz, &vz) == NC_NOERR &&
       nc_def_var(nc, "y", NC_DOUBLE, 1, &dy, &vy) == NC_NOERR &&
       nc_def_var(nc, "x", NC_DOUBLE, 1, &dx, &vx) == NC_NOERR &&
       nc_def_var(nc, "crs", NC_INT, 0, nullptr, &vmap) == NC_NOERR &&
       nc_def_var(nc, "ta", NC_FLOAT, 4, d4, &vta) == NC_NOERR;
  text(vt, "units", "hours since 2005-08-28 00:00:00");
  text(vt, "standard_name", "time");
  text(vz, "units", "m");
  text(vz, "positive", "up");
  text(vx, "standard_name", "projection_x_coordinate");
  text(vx, "units", g.units);
  text(vy, "standard_name", "projection_y_coordinate");
  text(vy, "units", g.units);
  text(vmap, "grid_mapping_name", g.kind);
  for (const auto& [name, values] : g.attributes)
    ok = ok && nc_put_att_double(nc, vmap, name.c_str(), NC_DOUBLE, values.size(), values.data()) == NC_NOERR;
  text(vta, "units", "K");
  text(vta, "grid_mapping", "crs");
  if (g.writeCoordinates) {
    ok = ok && nc_def_var(nc, "lat", NC_DOUBLE, 2, d2, &vlat) == NC_NOERR &&
         nc_def_var(nc, "lon", NC_DOUBLE, 2, d2, &vlon) == NC_NOERR;
    text(vlat, "standard_name", "latitude");
    text(vlat, "units", "degrees_north");
    text(vlon, "standard_name", "longitude");
    text(vlon, "units", "degrees_east");
    text(vta, "coordinates", "lat lon");
  }
  ok = ok && nc_enddef(nc) == NC_NOERR;
  std::vector<double> times;
  for (std::size_t t = 0; t < g.steps; ++t) times.push_back(double(t));
  ok = ok && nc_put_var_double(nc, vt, times.data()) == NC_NOERR &&
       nc_put_var_double(nc, vz, g.heights.data()) == NC_NOERR &&
       nc_put_var_double(nc, vy, g.y.data()) == NC_NOERR &&
       nc_put_var_double(nc, vx, g.x.data()) == NC_NOERR;
  if (g.writeCoordinates) {
    std::vector<double> lat(nx * ny), lon(nx * ny);
    for (std::size_t j = 0; j < ny; ++j)
      for (std::size_t i = 0; i < nx; ++i) std::tie(lon[i + nx * j], lat[i + nx * j]) = cfNodeLonLat(g, i, j);
    ok = ok && nc_put_var_double(nc, vlat, lat.data()) == NC_NOERR &&
         nc_put_var_double(nc, vlon, lon.data()) == NC_NOERR;
  }
  std::vector<float> v(g.steps * nz * ny * nx);
  for (std::size_t t = 0; t < g.steps; ++t)
    for (std::size_t k = 0; k < nz; ++k)
      for (std::size_t j = 0; j < ny; ++j)
        for (std::size_t i = 0; i < nx; ++i)
          v[i + nx * (j + ny * (k + nz * t))] = float(g.value(i, j, k, t));
  ok = ok && nc_put_var_float(nc, vta, v.data()) == NC_NOERR;
  return nc_close(nc) == NC_NOERR && ok;
}

/** A Lambert conformal domain across 60° N (true at 50° and 70°, the origin 60° N 10° E, false
 * easting 1000 km and northing 500 km), 41 × 31 nodes 25 km apart, in km. */
inline CfPlaneGrid lambertAcross60N() {
  CfPlaneGrid g;
  g.kind = "lambert_conformal_conic";
  g.attributes = {{"standard_parallel", {50.0, 70.0}},
                  {"longitude_of_central_meridian", {10.0}},
                  {"latitude_of_projection_origin", {60.0}},
                  {"false_easting", {1000000.0}},
                  {"false_northing", {500000.0}},
                  {"earth_radius", {6371229.0}}};
  g.units = "km";
  for (int i = 0; i < 41; ++i) g.x.push_back(500.0 + 25.0 * i);
  for (int j = 0; j < 31; ++j) g.y.push_back(125.0 + 25.0 * j);
  return g;
}

/** Polar stereographic over the North Pole (NSIDC's: true at 70° N, straight down from the
 * pole at 45° W, no earth shape given), 31 × 31 nodes 100 km apart about the pole, in metres,
 * y written north to south (descending). */
inline CfPlaneGrid polarOverThePole() {
  CfPlaneGrid g;
  g.kind = "polar_stereographic";
  g.attributes = {{"straight_vertical_longitude_from_pole", {-45.0}},
                  {"latitude_of_projection_origin", {90.0}},
                  {"standard_parallel", {70.0}}};
  for (int i = 0; i < 31; ++i) g.x.push_back(-1500000.0 + 100000.0 * i);
  for (int j = 0; j < 31; ++j) g.y.push_back(1500000.0 - 100000.0 * j);
  return g;
}

/** Mercator across the antimeridian (origin 140° E, k0 0.9, semi_major_axis alone), 150° E to
 * 170° W, 5° S to 30° N, 33 × 29 nodes. */
inline CfPlaneGrid mercatorAcross180() {
  CfPlaneGrid g;
  g.kind = "mercator";
  g.attributes = {{"longitude_of_projection_origin", {140.0}},
                  {"scale_factor_at_projection_origin", {0.9}},
                  {"semi_major_axis", {6371000.0}}};
  g.radius = 6371000.0;
  const double k = 0.9 * g.radius;
  const auto y = [&](double latDeg) { return k * std::log(std::tan(cfplane::kPi / 4.0 + cfplane::rad(latDeg) / 2.0)); };
  for (int i = 0; i < 33; ++i) g.x.push_back(k * cfplane::rad(10.0 + 40.0 * i / 32.0));
  for (int j = 0; j < 29; ++j) g.y.push_back(y(-5.0) + (y(30.0) - y(-5.0)) * j / 28.0);
  return g;
}

}  // namespace atmo::test
