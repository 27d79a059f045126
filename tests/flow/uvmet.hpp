#pragma once
// wrf-python's uvmet turn of a Lambert grid's wind to east and north (wrf/projection.py:
// α = (lon − STAND_LON)·cone·sign(TRUELAT1), u_e = v sin α + u cos α, v_n = v cos α − u sin α),
// from the file's own attributes and not through the engine's projection: what the flow tests
// check the engine's turn against (tests/data/wrf/lambert_d01_cropped.nc).
#include <netcdf.h>

#include <catch2/catch.hpp>
#include <cmath>
#include <glm/vec2.hpp>
#include <memory>
#include <string>

#include "atmoglobe/data/dataset.hpp"

namespace atmo::test {

inline const std::string kLambertFile = std::string(ATMO_WRF_DIR) + "/lambert_d01_cropped.nc";

inline std::shared_ptr<const data::Dataset> lambertDataset() {
  auto opened = data::openDataset(kLambertFile);
  REQUIRE(opened);
  return std::shared_ptr<const data::Dataset>(std::move(opened.value()));
}

struct Uvmet {
  double cone = 0.0, standLonDeg = 0.0, sign = 1.0;
  /** The grid's (u, v) at longitude @p lonDeg as (east, north). */
  glm::dvec2 earth(double u, double v, double lonDeg) const {
    const double a = (lonDeg - standLonDeg) * cone * sign * M_PI / 180.0;
    return {v * std::sin(a) + u * std::cos(a), v * std::cos(a) - u * std::sin(a)};
  }
};

inline Uvmet uvmetOf(const std::string& file) {
  float t1 = 0, t2 = 0, stand = 0;
  int nc = -1;
  REQUIRE(nc_open(file.c_str(), NC_NOWRITE, &nc) == NC_NOERR);
  REQUIRE(nc_get_att_float(nc, NC_GLOBAL, "TRUELAT1", &t1) == NC_NOERR);
  REQUIRE(nc_get_att_float(nc, NC_GLOBAL, "TRUELAT2", &t2) == NC_NOERR);
  REQUIRE(nc_get_att_float(nc, NC_GLOBAL, "STAND_LON", &stand) == NC_NOERR);
  nc_close(nc);
  const double r = M_PI / 180.0, a = std::abs(double(t1)) * r, b = std::abs(double(t2)) * r;
  Uvmet u;
  u.cone = (std::log(std::cos(a)) - std::log(std::cos(b))) /
           (std::log(std::tan(M_PI / 4 - a / 2)) - std::log(std::tan(M_PI / 4 - b / 2)));
  u.standLonDeg = double(stand);
  u.sign = t1 < 0.0f ? -1.0 : 1.0;
  return u;
}

}  // namespace atmo::test
