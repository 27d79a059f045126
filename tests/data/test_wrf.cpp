// The WRF reader on the two real wrfout files in tests/data/wrf/ (README there: sources and
// licences). Expected values come from ncdump and from the formulas written out here, never
// from the reader itself.
#include <netcdf.h>
#include <unistd.h>

#include <catch2/catch.hpp>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <limits>

#include "atmoglobe/data/dataset.hpp"
#include "atmoglobe/data/track.hpp"
#include "atmoglobe/data/wrf.hpp"
#include "atmoglobe/geo/earth.hpp"
#include "ncdump.hpp"

namespace fs = std::filesystem;
using namespace atmo;
using namespace atmo::data;

namespace {

const fs::path kWrf = ATMO_WRF_DIR;
const fs::path kCdl = ATMO_NETCDF_CDL_DIR;
const std::string kKatrina = (kWrf / "katrina_mercator_d02.nc").string();
const std::string kLambert = (kWrf / "lambert_d01_cropped.nc").string();

std::unique_ptr<Dataset> openOk(const std::string& path, bool resample = false) {
  OpenOptions options;
  options.resample = resample;
  auto d = openDataset(path, options);
  INFO((d ? std::string() : d.error().message));
  REQUIRE(d.ok());
  return std::move(d.value());
}

const WrfDataset& wrfOf(const Dataset& d) {
  const auto* w = dynamic_cast<const WrfDataset*>(&d);
  REQUIRE(w != nullptr);
  return *w;
}

// Great-circle distance in metres on WRF's sphere between two points in degrees.
double distanceMeters(double lon1, double lat1, double lon2, double lat2) {
  const double p1 = geo::radians(lat1), p2 = geo::radians(lat2);
  const double dl = geo::radians(lon2 - lon1);
  const double a = std::pow(std::sin((p2 - p1) / 2), 2) +
                   std::cos(p1) * std::cos(p2) * std::pow(std::sin(dl / 2), 2);
  return 2 * geo::kWrfEarthRadiusMeters * std::asin(std::sqrt(a));
}

// The file's grid nodes placed by the projection land on its XLAT/XLONG: every node, every step.
// Returns the worst distance in metres.
double worstNodeDistance(const WrfDataset& w, const std::string& file) {
  const auto lat = test::ncdumpValues(file, "XLAT"), lon = test::ncdumpValues(file, "XLONG");
  const std::size_t nx = w.nativeNx(), ny = w.nativeNy(), nt = w.time().size();
  // XLAT/XLONG per step, or once (without Time) where the file keeps one placement.
  const bool perStep = lat.size() == nt * nx * ny;
  REQUIRE((perStep || lat.size() == nx * ny));
  double worst = 0.0;
  for (std::size_t t = 0; t < nt; ++t)
    for (std::size_t j = 0; j < ny; ++j)
      for (std::size_t i = 0; i < nx; ++i) {
        const auto q = w.nodeLonLat(double(i), double(j), t);
        const std::size_t p = i + nx * (j + ny * (perStep ? t : 0));
        worst = std::max(worst, distanceMeters(geo::degrees(q.lon), geo::degrees(q.lat), lon[p], lat[p]));
      }
  return worst;
}

// A 4D variable's value at (t, k, j, i) from ncdump's flat list of @p dims = {nt, nz, ny, nx}.
struct Dumped {
  std::vector<double> v;
  std::size_t nz, ny, nx;
  double at(std::size_t t, std::size_t k, std::size_t j, std::size_t i) const {
    return v.at(i + nx * (j + ny * (k + nz * t)));
  }
};
Dumped dumped(const std::string& file, const std::string& var, std::size_t nz, std::size_t ny,
              std::size_t nx) {
  return {test::ncdumpValues(file, var), nz, ny, nx};
}

}  // namespace

TEST_CASE("real WRF: Katrina, a moving Mercator nest, placed by its projection", "[data][wrf]") {
  auto d = openOk(kKatrina);
  const WrfDataset& w = wrfOf(*d);
  REQUIRE(w.mapProj() == 3);
  REQUIRE(w.projection().kind() == geo::MapProjection::Kind::Mercator);
  REQUIRE(w.nativeNx() == 48);
  REQUIRE(w.nativeNy() == 48);
  REQUIRE(w.nativeNz() == 14);
  REQUIRE(d->verticalKind() == VerticalKind::TerrainFollowing);
  // Times: 2005-08-28 12:00 to 21:00, three-hourly (ncdump -v Times).
  REQUIRE(d->time().size() == 4);
  REQUIRE(d->timeLabels().front() == "2005-08-28T12:00:00Z");
  REQUIRE(d->timeLabels().back() == "2005-08-28T21:00:00Z");
  REQUIRE(d->time().values[3] == Approx(9 * 3600.0));
  // The projection places every node of every step on the file's XLAT/XLONG. XLAT/XLONG are
  // float32 degrees (7 digits: up to ~1 m at these longitudes) computed by WRF in single
  // precision; 20 m is 0.002 of a 10 km cell, far below the quarter cell the reader refuses.
  const double worst = worstNodeDistance(w, kKatrina);
  INFO("worst node distance " << worst << " m");
  REQUIRE(worst < 20.0);
  REQUIRE(d->mapGrid()->worstMeters < 20.0);
  // The nest moves (the README: about a degree north over nine hours): several placements, all
  // on one lattice, served exactly on the union (no horizontal resampling).
  REQUIRE(d->mapGrid()->placements > 1);
  REQUIRE(d->mapGrid()->exact);
  REQUIRE_FALSE(d->horizontalResampling().has_value());
  REQUIRE(d->latitude().size() > 48);
  const auto lat = test::ncdumpValues(kKatrina, "XLAT");
  // The served latitudes hold step 3's rows (its first column): the union lattice is exact.
  const auto& served = d->latitude().values;
  const double last = lat[48 * 48 * 3];  // step 3, row 0
  const auto row = std::min_element(served.begin(), served.end(), [&](double a, double b) {
    return std::abs(geo::degrees(a) - last) < std::abs(geo::degrees(b) - last);
  });
  REQUIRE(geo::degrees(*row) == Approx(last).margin(1e-4));
}

TEST_CASE("real WRF: a Lambert conformal domain kept on its lattice, each column where "
          "XLAT/XLONG put it",
          "[data][wrf][lattice]") {
  auto d = openOk(kLambert);
  REQUIRE(wrfOf(*d).mapProj() == 1);
  const auto lattice = d->lattice();
  REQUIRE(lattice.has_value());
  REQUIRE(lattice->projection.kind() == geo::MapProjection::Kind::LambertConformal);
  // The file's own columns, 30 km apart on the plane: no resampling, nothing added.
  REQUIRE(d->longitude().size() == 10);
  REQUIRE(d->latitude().size() == 8);
  CHECK(d->longitude().values[1] - d->longitude().values[0] == Approx(30000.0));
  CHECK(d->mapGrid()->exact);
  CHECK_FALSE(d->horizontalResampling().has_value());
  const auto step = d->readStep("QVAPOR", 0);
  REQUIRE(step.ok());
  CHECK(step->nx * step->ny == 10u * 8u);
  // Each served column through the lattice's projection lies on the file's XLAT/XLONG, as the
  // reader's own nodes do (worstNodeDistance: 60 m, 0.002 of a cell).
  const auto lat = test::ncdumpValues(kLambert, "XLAT"), lon = test::ncdumpValues(kLambert, "XLONG");
  double worst = 0.0;
  for (std::size_t j = 0; j < 8; ++j)
    for (std::size_t i = 0; i < 10; ++i) {
      const geo::Cartographic c = d->columnAt(i, j);
      worst = std::max(worst, distanceMeters(geo::degrees(c.longitudeRadians),
                                             geo::degrees(c.latitudeRadians), lon[i + 10 * j],
                                             lat[i + 10 * j]));
    }
  INFO("worst column " << worst << " m");
  CHECK(worst < 60.0);
  // The geographic box holds every column.
  for (std::size_t q = 0; q < 80; ++q)
    CHECK(d->extent().contains(geo::radians(lon[q]), geo::radians(lat[q])));
}

TEST_CASE("real WRF: a Lambert conformal domain, resampled onto lon/lat with its error "
          "(--resample)", "[data][wrf]") {
  auto d = openOk(kLambert, true);
  const WrfDataset& w = wrfOf(*d);
  REQUIRE(w.mapProj() == 1);
  REQUIRE(w.projection().kind() == geo::MapProjection::Kind::LambertConformal);
  REQUIRE(w.nativeNx() == 10);
  REQUIRE(w.nativeNy() == 8);
  REQUIRE(w.nativeNz() == 27);
  const double worst = worstNodeDistance(w, kLambert);
  INFO("worst node distance " << worst << " m");
  REQUIRE(worst < 60.0);  // 0.002 of a 30 km cell, as for Katrina
  REQUIRE(d->mapGrid()->placements == 1);
  REQUIRE_FALSE(d->mapGrid()->exact);
  const auto& h = d->horizontalResampling();
  REQUIRE(h.has_value());
  INFO(h->method << " RMS " << h->rms << " max " << h->max << " range " << h->range);
  // A round trip of bilinear resampling at the grid's own spacing loses a fraction of the
  // field's local variation, never more than its range; the number itself is reported.
  REQUIRE(h->rms > 0.0);
  REQUIRE(h->max < h->range);
  // Terrain above 5 km (the README): the fixed heights reach down to the lowest valley's
  // first level and up to the highest top, so no column is cut.
  const auto z = wrfOf(*d).readNative("z", 0).value();
  double lo = 1e9, hi = -1e9;
  const std::size_t plane = 10 * 8;
  for (std::size_t c = 0; c < plane; ++c) {
    lo = std::min(lo, double(z.values[c]));
    hi = std::max(hi, double(z.values[c + plane * 26]));
  }
  REQUIRE(d->vertical().values.front() == Approx(lo).margin(0.01));
  REQUIRE(d->vertical().values.back() == Approx(hi).margin(0.01));
  REQUIRE(lo > 2500.0);  // the plateau: the lowest mass level is kilometres up
}

TEST_CASE("WRF derived variables match their formulas at grid points", "[data][wrf]") {
  auto d = openOk(kKatrina);
  const WrfDataset& w = wrfOf(*d);
  const std::size_t nz = 14, n = 48;
  const auto T = dumped(kKatrina, "T", nz, n, n), P = dumped(kKatrina, "P", nz, n, n),
             PB = dumped(kKatrina, "PB", nz, n, n), QV = dumped(kKatrina, "QVAPOR", nz, n, n);
  const auto U = dumped(kKatrina, "U", nz, n, n + 1), V = dumped(kKatrina, "V", nz, n + 1, n);
  const auto W = dumped(kKatrina, "W", nz + 1, n, n), PH = dumped(kKatrina, "PH", nz + 1, n, n),
             PHB = dumped(kKatrina, "PHB", nz + 1, n, n);
  struct At {
    std::size_t t, k, j, i;
  };
  // ncdump prints 7 significant digits: inputs carry ~5e-7 relative error, so the formulas'
  // values agree to 1e-5 relative (rh, whose exponential amplifies it, to 1e-4).
  for (const At a : {At{0, 0, 0, 0}, At{1, 3, 10, 20}, At{3, 13, 47, 47}, At{2, 7, 30, 5}}) {
    INFO("step " << a.t << " level " << a.k << " row " << a.j << " column " << a.i);
    const auto value = [&](const std::string& name) {
      auto f = w.readNative(name, a.t);
      REQUIRE(f.ok());
      return double(f->values[a.i + n * (a.j + n * a.k)]);
    };
    const double theta = T.at(a.t, a.k, a.j, a.i) + 300.0;
    const double p = P.at(a.t, a.k, a.j, a.i) + PB.at(a.t, a.k, a.j, a.i);
    const double tk = theta * std::pow(p / 100000.0, 2.0 / 7.0);  // RD/CP = 287/(3.5·287)
    const double es = 6.112 * std::exp(17.67 * (tk - 273.15) / (tk - 29.65));  // hPa
    const double qvs = 0.622 * es / (p / 100.0 - 0.378 * es);
    const double rh = 100.0 * std::clamp(std::max(QV.at(a.t, a.k, a.j, a.i), 0.0) / qvs, 0.0, 1.0);
    const double ua = 0.5 * (U.at(a.t, a.k, a.j, a.i) + U.at(a.t, a.k, a.j, a.i + 1));
    const double va = 0.5 * (V.at(a.t, a.k, a.j, a.i) + V.at(a.t, a.k, a.j + 1, a.i));
    const double wa = 0.5 * (W.at(a.t, a.k, a.j, a.i) + W.at(a.t, a.k + 1, a.j, a.i));
    const double z = 0.5 * (PH.at(a.t, a.k, a.j, a.i) + PHB.at(a.t, a.k, a.j, a.i) +
                            PH.at(a.t, a.k + 1, a.j, a.i) + PHB.at(a.t, a.k + 1, a.j, a.i)) / 9.81;
    REQUIRE(value("theta") == Approx(theta).epsilon(1e-5));
    REQUIRE(value("pressure") == Approx(p / 100.0).epsilon(1e-5));
    REQUIRE(value("tk") == Approx(tk).epsilon(1e-5));
    REQUIRE(value("tc") == Approx(tk - 273.15).margin(1e-5 * tk));
    REQUIRE(value("rh") == Approx(rh).epsilon(1e-4).margin(1e-3));
    REQUIRE(value("ua") == Approx(ua).margin(1e-5 * (1.0 + std::abs(ua))));
    REQUIRE(value("va") == Approx(va).margin(1e-5 * (1.0 + std::abs(va))));
    REQUIRE(value("wa") == Approx(wa).margin(1e-6 + 1e-5 * std::abs(wa)));
    REQUIRE(value("wspd") == Approx(std::hypot(ua, va)).margin(1e-5 * (1.0 + std::hypot(ua, va))));
    REQUIRE(value("z") == Approx(z).epsilon(1e-5));
    REQUIRE(value("QVAPOR") == Approx(QV.at(a.t, a.k, a.j, a.i)).epsilon(1e-6));
  }
}

TEST_CASE("WRF served steps: each step of a moving nest where it was, missing elsewhere", "[data][wrf]") {
  auto d = openOk(kKatrina);
  const WrfDataset& w = wrfOf(*d);
  const std::size_t NX = d->longitude().size(), NY = d->latitude().size();
  for (std::size_t t : {std::size_t(0), std::size_t(3)}) {
    auto f = d->readStep("T", t);
    REQUIRE(f.ok());
    REQUIRE(f->nx == NX);
    REQUIRE(f->ny == NY);
    REQUIRE(f->nz == d->vertical().size());
    // Where the step's corner node lies in the union: the served axes at its lon/lat.
    const auto corner = w.nodeLonLat(0, 0, t);
    const auto nearest = [](const std::vector<double>& axis, double x) {
      return std::size_t(std::min_element(axis.begin(), axis.end(), [&](double a, double b) {
                           return std::abs(a - x) < std::abs(b - x);
                         }) - axis.begin());
    };
    const std::size_t i0 = nearest(d->longitude().values, corner.lon);
    const std::size_t j0 = nearest(d->latitude().values, corner.lat);
    REQUIRE(d->latitude().values[j0] == Approx(corner.lat).margin(1e-9));
    // Inside the step's 48×48 columns the middle level holds values; outside none.
    const std::size_t k = f->nz / 2;
    std::size_t inside = 0, outside = 0;
    for (std::size_t j = 0; j < NY; ++j)
      for (std::size_t i = 0; i < NX; ++i) {
        const bool in = i >= i0 && i < i0 + 48 && j >= j0 && j < j0 + 48;
        const bool valid = !std::isnan(f->values[i + NX * (j + NY * k)]);
        inside += in && valid;
        outside += !in && valid;
      }
    REQUIRE(inside == 48 * 48);
    REQUIRE(outside == 0);
  }
  // The ground is the file's HGT (the kept half of the domain is sea and coast, below 1 m).
  REQUIRE(d->groundHeight().size() == NX * NY);
  const auto hgt = test::ncdumpValues(kKatrina, "HGT");
  REQUIRE(double(*std::max_element(d->groundHeight().begin(), d->groundHeight().end())) ==
          Approx(*std::max_element(hgt.begin(), hgt.end())).margin(1e-6));
}

namespace {

// A small WRF-shaped file on MAP_PROJ @p proj whose XLAT/XLONG come from the textbook formulas
// written out here (Snyder, "Map Projections – A Working Manual": polar stereographic eq. 21-33
// and 21-35 inverted, on WRF's sphere; plain lat-lon; and for @p rotated lat-lon, the grid's
// (λ', φ') turned by rotation matrices, Rz(λp)·Ry(90° − φp), so that the grid's pole lands on
// (λp, φp) = (170°W, 40°N) and the North Pole on the grid's (180°, 40°): WRF's recipe for a
// domain at 50°N 10°E), not from the reader's MapProjection. @p poleLat is the file's POLE_LAT
// (40 for the rotated grid; another value makes the attributes disagree with XLAT/XLONG).
// Two steps, the second @p move cells away (a moving nest); heights rise 1 km per level.
std::string writeWrfLike(const fs::path& out, int proj, std::pair<int, int> move,
                         bool rotated = false, float poleLat = 40.0f) {
  constexpr std::size_t nx = 7, ny = 6, nz = 3, nt = 2;
  constexpr double R = 6370000.0, dx = 20000.0, truelat = 60.0, standLon = -100.0;
  const double pi = std::acos(-1.0), rad = pi / 180.0;
  int id = -1;
  REQUIRE(nc_create(out.c_str(), NC_CLOBBER | NC_NETCDF4, &id) == NC_NOERR);
  int t, s19, we, sn, bt, bts;
  REQUIRE(nc_def_dim(id, "Time", NC_UNLIMITED, &t) == NC_NOERR);
  REQUIRE(nc_def_dim(id, "DateStrLen", 19, &s19) == NC_NOERR);
  REQUIRE(nc_def_dim(id, "west_east", nx, &we) == NC_NOERR);
  REQUIRE(nc_def_dim(id, "south_north", ny, &sn) == NC_NOERR);
  REQUIRE(nc_def_dim(id, "bottom_top", nz, &bt) == NC_NOERR);
  REQUIRE(nc_def_dim(id, "bottom_top_stag", nz + 1, &bts) == NC_NOERR);
  int times, xlat, xlong, ph, phb, temp;
  const int d2[2] = {t, s19}, d3[3] = {t, sn, we}, d4[4] = {t, bt, sn, we}, d4s[4] = {t, bts, sn, we};
  REQUIRE(nc_def_var(id, "Times", NC_CHAR, 2, d2, &times) == NC_NOERR);
  REQUIRE(nc_def_var(id, "XLAT", NC_FLOAT, 3, d3, &xlat) == NC_NOERR);
  REQUIRE(nc_def_var(id, "XLONG", NC_FLOAT, 3, d3, &xlong) == NC_NOERR);
  REQUIRE(nc_def_var(id, "PH", NC_FLOAT, 4, d4s, &ph) == NC_NOERR);
  REQUIRE(nc_def_var(id, "PHB", NC_FLOAT, 4, d4s, &phb) == NC_NOERR);
  REQUIRE(nc_def_var(id, "T", NC_FLOAT, 4, d4, &temp) == NC_NOERR);
  const float fdx = float(dx), ftl = float(truelat), fsl = float(standLon);
  const float pole = rotated ? poleLat : 90.0f, poleLon = rotated ? 180.0f : 0.0f;
  REQUIRE(nc_put_att_int(id, NC_GLOBAL, "MAP_PROJ", NC_INT, 1, &proj) == NC_NOERR);
  for (const char* a : {"DX", "DY"}) REQUIRE(nc_put_att_float(id, NC_GLOBAL, a, NC_FLOAT, 1, &fdx) == NC_NOERR);
  REQUIRE(nc_put_att_float(id, NC_GLOBAL, "TRUELAT1", NC_FLOAT, 1, &ftl) == NC_NOERR);
  REQUIRE(nc_put_att_float(id, NC_GLOBAL, "TRUELAT2", NC_FLOAT, 1, &ftl) == NC_NOERR);
  REQUIRE(nc_put_att_float(id, NC_GLOBAL, "STAND_LON", NC_FLOAT, 1, &fsl) == NC_NOERR);
  REQUIRE(nc_put_att_float(id, NC_GLOBAL, "POLE_LAT", NC_FLOAT, 1, &pole) == NC_NOERR);
  REQUIRE(nc_put_att_float(id, NC_GLOBAL, "POLE_LON", NC_FLOAT, 1, &poleLon) == NC_NOERR);
  REQUIRE(nc_enddef(id) == NC_NOERR);
  const char* stamps[2] = {"2020-01-01_00:00:00", "2020-01-01_06:00:00"};
  for (std::size_t step = 0; step < nt; ++step) {
    const std::size_t st[2] = {step, 0}, ct[2] = {1, 19};
    REQUIRE(nc_put_vara_text(id, times, st, ct, stamps[step]) == NC_NOERR);
    std::vector<float> la(nx * ny), lo(nx * ny);
    for (std::size_t j = 0; j < ny; ++j)
      for (std::size_t i = 0; i < nx; ++i) {
        // Grid node (i, j) of this step, cells from the plane's origin.
        const double x = (double(i) + 40.0 + double(step) * move.first) * dx;
        const double y = (double(j) - 150.0 + double(step) * move.second) * dx;
        double lat, lon;
        if (proj == 2) {  // north polar stereographic true at 60°N: ρ = R(1 + sin φ1)·tan(π/4 − φ/2)
          const double rho = std::hypot(x, y);
          lat = 90.0 - 2.0 * std::atan(rho / (R * (1.0 + std::sin(truelat * rad)))) / rad;
          lon = standLon + std::atan2(x, -y) / rad;
        } else if (rotated) {  // the grid's (λ', φ') = (180° + x/R, y/R) about its pole
          const double gl = pi + (x - 43.0 * dx) / R, gp = y / R + 150.0 * dx / R;
          const double cx = std::cos(gp) * std::cos(gl), cy = std::cos(gp) * std::sin(gl), cz = std::sin(gp);
          const double tilt = pi / 2.0 - 40.0 * rad, turn = -170.0 * rad;
          const double ax = cx * std::cos(tilt) + cz * std::sin(tilt), az = -cx * std::sin(tilt) + cz * std::cos(tilt);
          const double bx = ax * std::cos(turn) - cy * std::sin(turn), by = ax * std::sin(turn) + cy * std::cos(turn);
          lat = std::atan2(az, std::hypot(bx, by)) / rad;
          lon = std::atan2(by, bx) / rad;
        } else {  // plain lat-lon: x = R·Δλ, y = R·φ
          lat = y / R / rad;
          lon = standLon + x / R / rad;
        }
        la[i + nx * j] = float(lat);
        lo[i + nx * j] = float(lon);
      }
    const std::size_t s3[3] = {step, 0, 0}, c3[3] = {1, ny, nx};
    REQUIRE(nc_put_vara_float(id, xlat, s3, c3, la.data()) == NC_NOERR);
    REQUIRE(nc_put_vara_float(id, xlong, s3, c3, lo.data()) == NC_NOERR);
    std::vector<float> g((nz + 1) * nx * ny), zero4((nz + 1) * nx * ny, 0.0f), tt(nz * nx * ny);
    for (std::size_t p = 0; p < g.size(); ++p) g[p] = float(9.81 * 1000.0 * double(p / (nx * ny)));
    for (std::size_t p = 0; p < tt.size(); ++p) tt[p] = float(p % 11);
    const std::size_t s4[4] = {step, 0, 0, 0}, c4s[4] = {1, nz + 1, ny, nx}, c4[4] = {1, nz, ny, nx};
    REQUIRE(nc_put_vara_float(id, ph, s4, c4s, zero4.data()) == NC_NOERR);
    REQUIRE(nc_put_vara_float(id, phb, s4, c4s, g.data()) == NC_NOERR);
    REQUIRE(nc_put_vara_float(id, temp, s4, c4, tt.data()) == NC_NOERR);
  }
  REQUIRE(nc_close(id) == NC_NOERR);
  return out.string();
}

}  // namespace

TEST_CASE("WRF polar stereographic and lat-lon grids, moving, placed by their projection",
          "[data][wrf]") {
  const fs::path dir = fs::temp_directory_path() / ("atmo_wrfproj_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  for (const int proj : {2, 6}) {
    INFO("MAP_PROJ " << proj);
    const std::string path = writeWrfLike(dir / ("proj" + std::to_string(proj) + ".nc"), proj, {2, -3});
    auto d = openOk(path);
    const WrfDataset& w = wrfOf(*d);
    REQUIRE(w.mapProj() == proj);
    REQUIRE(d->mapGrid().has_value());
    // XLAT/XLONG are float32 degrees: ~1e-6° at these latitudes, well under a metre; the
    // lattice fitted to them must agree to 1 m (5e-5 of a 20 km cell).
    INFO("worst " << d->mapGrid()->worstMeters << " m");
    CHECK(d->mapGrid()->worstMeters < 1.0);
    CHECK(d->mapGrid()->placements == 2);  // the second step moved 2 cells east, 3 south
    // Both kept as the file has them: the rotated grid on its (λ′, φ′), the polar one on its
    // lattice (Dataset::lattice()); resampled onto lon/lat only when asked.
    CHECK(d->mapGrid()->exact);
    CHECK_FALSE(d->horizontalResampling().has_value());
    CHECK(d->lattice().has_value() == (proj == 2));
    if (proj == 2) {
      auto resampled = openOk(path, true);
      CHECK_FALSE(resampled->mapGrid()->exact);
      CHECK(resampled->horizontalResampling().has_value());
      CHECK_FALSE(resampled->lattice().has_value());
    }
    // The moved step's corner is step 0's node (2, −3) in the lattice.
    const auto a = w.nodeLonLat(2.0, -3.0, 0), b = w.nodeLonLat(0.0, 0.0, 1);
    CHECK(std::abs(a.lon - b.lon) < 1e-12);
    CHECK(std::abs(a.lat - b.lat) < 1e-12);
    // Heights: PHB / 9.81 at 1 km a staggered level, so the mass levels stand at 0.5, 1.5, 2.5 km.
    const auto z = w.readNative("z", 0).value();
    CHECK(double(z.values[0]) == Approx(500.0).margin(1e-3));
    CHECK(double(z.values[z.values.size() - 1]) == Approx(2500.0).margin(1e-3));
    CHECK(d->readStep("T", 1).ok());
  }
  fs::remove_all(dir);
}

TEST_CASE("WRF rotated lat-lon: the pole from POLE_LAT and the nodes, across the grid's seam",
          "[data][wrf]") {
  const fs::path dir = fs::temp_directory_path() / ("atmo_wrfrot_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  const std::string path = writeWrfLike(dir / "rotated.nc", 6, {2, -3}, true);
  auto d = openOk(path);
  const WrfDataset& w = wrfOf(*d);
  REQUIRE(w.projection().kind() == geo::MapProjection::Kind::RotatedLatLon);
  REQUIRE(d->mapGrid().has_value());
  // Every node of both steps within 1 m of XLAT/XLONG (float degrees: ~0.1 m; 5e-5 of a
  // 20 km cell), the second step 2 cells east and 3 south on the first's lattice.
  INFO("worst " << d->mapGrid()->worstMeters << " m; " << d->mapGrid()->projection);
  CHECK(d->mapGrid()->worstMeters < 1.0);
  CHECK(d->mapGrid()->placements == 2);
  const auto a = w.nodeLonLat(2.0, -3.0, 0), b = w.nodeLonLat(0.0, 0.0, 1);
  CHECK(std::abs(a.lon - b.lon) < 1e-12);
  CHECK(std::abs(a.lat - b.lat) < 1e-12);
  // The grid's pole where the file's formulas put it, to 1e-6 rad (6 m at the pole).
  const glm::dvec3 pole = w.projection().gridPole();
  CHECK(geo::degrees(std::atan2(pole.y, pole.x)) == Approx(-170.0).margin(1e-4));
  CHECK(geo::degrees(std::asin(pole.z)) == Approx(40.0).margin(1e-4));
  // A lon/lat lattice about its own pole: served as it is in the grid's (λ', φ') and placed by
  // the turn, nothing resampled; each served node lies where the lattice puts it, to 1e-9 rad
  // (6 mm), across the grid's seam (λ' runs on past 180°, ascending).
  CHECK(d->mapGrid()->exact);
  CHECK_FALSE(d->horizontalResampling().has_value());
  REQUIRE_FALSE(d->gridRotation().isIdentity());
  REQUIRE(d->longitude().values.back() > geo::kPi);  // past the grid's 180°
  const auto served = [&](std::size_t i, std::size_t j) {
    return d->gridRotation().earthOf(
        geo::Cartographic{d->longitude().values[i], d->latitude().values[j], 0.0});
  };
  const auto near = [](const geo::Cartographic& p, const geo::MapProjection::LonLat& q) {
    return std::abs(geo::wrapAngle(p.longitudeRadians - q.lon)) < 1e-9 &&
           std::abs(p.latitudeRadians - q.lat) < 1e-9;
  };
  // Step 0's place on the union of both steps' lattices (the nest moved 2 east, 3 south).
  std::size_t di = 9, dj = 9;
  for (std::size_t x = 0; x <= 3; ++x)
    for (std::size_t y = 0; y <= 3; ++y)
      if (near(served(x, y), w.nodeLonLat(0.0, 0.0, 0))) di = x, dj = y;
  REQUIRE(di <= 3);
  for (std::size_t j = 0; j < w.nativeNy(); j += 7)
    for (std::size_t i = 0; i < w.nativeNx(); i += 5) {
      INFO(i << ", " << j);
      CHECK(near(served(i + di, j + dj), w.nodeLonLat(double(i), double(j), 0)));
    }
  CHECK(d->readStep("T", 1).ok());
  // Attributes that disagree with XLAT/XLONG are refused, naming them: POLE_LAT 80 for a grid
  // whose poles are 40° apart puts this domain at the grid's 40°S, where its cells are
  // cos 40° = 0.77 as wide: its nodes land up to 0.97 cell off (measured), past the quarter
  // cell at which any projection is refused. (A few degrees of POLE_LAT stay under it on a
  // domain this small: docs/DATA.md, "Rotated lat-lon".)
  const std::string wrong = writeWrfLike(dir / "wrong.nc", 6, {0, 0}, true, 80.0f);
  auto bad = openDataset(wrong);
  REQUIRE_FALSE(bad.ok());
  INFO(bad.error().message);
  CHECK(bad.error().message.find("XLAT/XLONG lie up to") != std::string::npos);
  CHECK(bad.error().message.find("grid pole at") != std::string::npos);
  fs::remove_all(dir);
}

TEST_CASE("bad WRF files: one clear line naming the file and what was expected", "[data][wrf]") {
  const fs::path dir = fs::temp_directory_path() / ("atmo_wrf_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  // A copy of the Katrina file changed through NetCDF-C: @p edit runs in define mode.
  const auto variant = [&](const std::string& name, auto edit) {
    const fs::path out = dir / (name + ".nc");
    fs::copy_file(kKatrina, out, fs::copy_options::overwrite_existing);
    fs::permissions(out, fs::perms::owner_read | fs::perms::owner_write);
    int id = -1;
    REQUIRE(nc_open(out.c_str(), NC_WRITE, &id) == NC_NOERR);
    REQUIRE(nc_redef(id) == NC_NOERR);
    edit(id);
    REQUIRE(nc_close(id) == NC_NOERR);
    return out.string();
  };
  const auto refused = [](const std::string& path, const std::string& words) {
    auto d = openDataset(path);
    REQUIRE_FALSE(d.ok());
    INFO(d.error().message);
    REQUIRE(d.error().message.find(path) != std::string::npos);
    REQUIRE(d.error().message.find(words) != std::string::npos);
    REQUIRE(d.error().message.find('\n') == std::string::npos);
  };
  const int nine = 9;
  refused(variant("unknown_proj", [&](int id) { REQUIRE(nc_put_att_int(id, NC_GLOBAL, "MAP_PROJ", NC_INT, 1, &nine) == NC_NOERR); }),
          "MAP_PROJ 9 is not a map projection");
  // A grid spacing 20 % off: the nodes drift from XLAT/XLONG by many cells across the grid.
  // (A Mercator grid's STAND_LON only shifts it, which its XLAT/XLONG place: not an error.)
  const float wrong = 12000.0f;
  refused(variant("wrong_dx", [&](int id) { REQUIRE(nc_put_att_float(id, NC_GLOBAL, "DX", NC_FLOAT, 1, &wrong) == NC_NOERR); }),
          "the projection attributes are inconsistent");
  const int one = 1;
  refused(variant("mercator_as_lambert", [&](int id) { REQUIRE(nc_put_att_int(id, NC_GLOBAL, "MAP_PROJ", NC_INT, 1, &one) == NC_NOERR); }),
          "MAP_PROJ 1");
  refused(variant("no_ph", [&](int id) {
            int v = -1;
            REQUIRE(nc_inq_varid(id, "PH", &v) == NC_NOERR);
            REQUIRE(nc_rename_var(id, v, "PH_renamed") == NC_NOERR);
          }),
          "without PH and PHB");
  refused(variant("no_dx", [&](int id) { REQUIRE(nc_del_att(id, NC_GLOBAL, "DX") == NC_NOERR); }),
          "'DX' is missing");
  // A geopotential that is not finite is refused by name. (Found by fuzzing, tests/fuzz: the
  // two largest floats on adjacent staggered levels average, in float, to a height of
  // +infinity, which passed the order check, being above every level, and left the fixed
  // levels' spacing NaN. A non-finite value in the file itself is read as missing, so only
  // such an overflow makes one.)
  std::size_t topLevel = 0;  // the mass level under the two largest floats
  const std::string infinite = variant("infinite_ph", [&](int id) {
            REQUIRE(nc_enddef(id) == NC_NOERR);
            int v = -1, dims[4] = {-1, -1, -1, -1};
            REQUIRE(nc_inq_varid(id, "PH", &v) == NC_NOERR);
            REQUIRE(nc_inq_vardimid(id, v, dims) == NC_NOERR);
            std::size_t top = 0;
            REQUIRE(nc_inq_dimlen(id, dims[1], &top) == NC_NOERR);
            topLevel = top - 2;
            const float largest = std::numeric_limits<float>::max();
            for (const std::size_t level : {top - 2, top - 1}) {
              const std::size_t at[4] = {0, level, 0, 0};
              REQUIRE(nc_put_var1_float(id, v, at, &largest) == NC_NOERR);
            }
          });
  refused(infinite, "at column (0, 0) level " + std::to_string(topLevel) +
                        " is inf; expected a finite geopotential");
  // Levels that fold: the staggered geopotential under mass levels 3 and 4 of column (0, 0)
  // sunk far below the ground, so mass level 3 (their mean with the one below) stands under
  // level 2. The column search needs every column to rise: refused, naming column and level,
  // whether the columns are kept or resampled.
  const std::string folded = variant("folded_ph", [&](int id) {
    REQUIRE(nc_enddef(id) == NC_NOERR);
    int v = -1;
    REQUIRE(nc_inq_varid(id, "PH", &v) == NC_NOERR);
    const std::size_t at[4] = {0, 4, 0, 0};
    const float sunk = -2.0e6f;
    REQUIRE(nc_put_var1_float(id, v, at, &sunk) == NC_NOERR);
  });
  refused(folded, "the heights from PH + PHB do not increase upward at column (0, 0) level 3");
  OpenOptions resample;
  resample.resample = true;
  auto foldedResampled = openDataset(folded, resample);
  REQUIRE_FALSE(foldedResampled.ok());
  CHECK(foldedResampled.error().message.find("do not increase upward") != std::string::npos);
  // A staggered dimension of the wrong length, from CDL (tests/data/netcdf/wrf_bad_stagger.cdl).
  const fs::path stagger = dir / "bad_stagger.nc";
  REQUIRE(std::system(("ncgen -k nc4 -o '" + stagger.string() + "' '" +
                       (kCdl / "wrf_bad_stagger.cdl").string() + "'").c_str()) == 0);
  refused(stagger.string(), "dimension 'west_east_stag' has length 3; expected 4 (west_east + 1)");
  // A header that declares billions of steps no variable stores (a netCDF-4 file whose one
  // Times record is written at index 3e9: HDF5 stores only that chunk). The time axis alone
  // would need hundreds of GB; refused before anything is allocated by its length.
  const fs::path steps = dir / "billions_of_steps.nc";
  REQUIRE(std::system(("ncgen -k nc4 -o '" + steps.string() + "' '" +
                       (kCdl / "wrf_bad_stagger.cdl").string() + "'").c_str()) == 0);
  {
    int id = -1, v = -1;
    REQUIRE(nc_open(steps.c_str(), NC_WRITE, &id) == NC_NOERR);
    REQUIRE(nc_inq_varid(id, "Times", &v) == NC_NOERR);
    const std::size_t start[2] = {3000000000u, 0}, count[2] = {1, 19};
    REQUIRE(nc_put_vara_text(id, v, start, count, "2005-08-28_13:00:00") == NC_NOERR);
    REQUIRE(nc_close(id) == NC_NOERR);
  }
  refused(steps.string(), "Time has 3000000001 steps, whose dates alone need");
  fs::remove_all(dir);
}

TEST_CASE("a storm track where there is a storm: Katrina's, not the Tibetan Plateau's",
          "[data][wrf][track]") {
  // Katrina's nest follows the hurricane: every step's centre lies far below its
  // surroundings. Over the plateau (the Lambert file) the lowest near-surface pressure is the
  // highest ground's, with no depression at its own level: before, a line drawn over the
  // mountains.
  const auto katrina = openOk(kKatrina);
  auto track = computeTrack(*katrina);
  INFO((track ? "" : track.error().message));
  REQUIRE(track.ok());
  // (A hurricane's centre: measured 40-43 hPa below the ring of columns around it.)
  for (const auto& p : track->points) CHECK(p.depth >= 4.0 * kTrackMinDepthPa);
  const auto lambert = openOk(kLambert);
  auto none = computeTrack(*lambert);
  REQUIRE_FALSE(none.ok());
  CHECK(none.error().message.find("no storm in 'P'") != std::string::npos);
}
