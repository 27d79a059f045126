// The CF NetCDF reader on files written by ncgen from tests/data/netcdf/*.cdl (each convention
// docs/DATA.md lists) and on the two real files Debian ships. Expected values come from the CDL
// sources and from ncdump, never from the reader itself.
#include <unistd.h>
#include <algorithm>
#include <catch2/catch.hpp>

#include <cstdlib>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <functional>
#include <limits>
#include <sstream>

#include "atmoglobe/data/dataset.hpp"
#include "atmoglobe/data/isabel.hpp"
#include "fields.hpp"
#include "ncdump.hpp"

namespace fs = std::filesystem;
using namespace atmo;
using namespace atmo::data;

namespace {

const fs::path kCdl = ATMO_NETCDF_CDL_DIR;


// Writes tests/data/netcdf/NAME.cdl as a NetCDF file of the given kind and returns its path.
fs::path generate(const std::string& name, const std::string& kind) {
  const fs::path dir = fs::temp_directory_path() / ("atmo_nc_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  const fs::path out = dir / (name + "_" + kind + ".nc");
  const std::string cmd =
      "ncgen -k " + kind + " -o '" + out.string() + "' '" + (kCdl / (name + ".cdl")).string() + "'";
  REQUIRE(std::system(cmd.c_str()) == 0);
  return out;
}

std::unique_ptr<Dataset> open(const fs::path& p, bool resample = false) {
  OpenOptions options;
  options.resample = resample;
  auto d = openDataset(p.string(), options);
  INFO(p << ": " << (d.ok() ? std::string("ok") : d.error().message));
  REQUIRE(d.ok());
  return std::move(d.value());
}

float at(const Field& f, std::size_t i, std::size_t j, std::size_t k) {
  return f.values[i + f.nx * (j + f.ny * k)];
}


}  // namespace

TEST_CASE("packed shorts, every fill rule, descending lat, lon past 360, km heights",
          "[data][netcdf]") {
  for (const char* kind : {"classic", "64-bit-offset", "nc4"}) {
    INFO(kind);
    const auto d = open(generate("descending_packed", kind));
    REQUIRE(d->longitude().size() == 4);
    // 350, 355, 360, 365 °E are −10, −5, 0, 5.
    REQUIRE(geo::degrees(d->extent().westRadians()) == Approx(-10.0));
    REQUIRE(geo::degrees(d->extent().eastRadians()) == Approx(5.0));
    REQUIRE_FALSE(d->latitude().ascending);  // the file runs north to south
    REQUIRE(geo::degrees(d->latitude().values.front()) == Approx(20.0));
    REQUIRE(d->vertical().values.front() == Approx(1000.0));
    REQUIRE(d->vertical().values.back() == Approx(3000.0));
    REQUIRE(d->time().size() == 2);
    REQUIRE(d->timeLabels()[0] == "2003-09-17T12:00:00Z");
    REQUIRE(d->timeLabels()[1] == "2003-09-17T18:00:00Z");
    const Field f = d->readStep("q", 0).value();
    // Row lat 40 (file row 0) is served last; raw r unpacks to 10 + 0.5 r.
    REQUIRE(at(f, 0, 2, 0) == 10.0f);
    REQUIRE(at(f, 3, 2, 0) == 11.5f);
    REQUIRE(std::isnan(at(f, 2, 1, 0)));  // _FillValue −999
    REQUIRE(std::isnan(at(f, 2, 2, 1)));  // missing_value −998
    REQUIRE(std::isnan(at(f, 2, 0, 1)));  // 150 outside valid_range (packed units)
    REQUIRE(at(f, 3, 0, 1) == 21.5f);
    REQUIRE(computeStats(f).missingFraction == Approx(3.0 / 24.0));
    REQUIRE(d->readStep("q", 1).value().values[0] == 10.5f);
  }
}

TEST_CASE("float variables in CF order: fills, valid range and non-finite values are missing",
          "[data][netcdf]") {
  // The reader unpacks these in place by float intervals (its fast path); the expected values
  // are the CF rules applied by hand to tests/data/netcdf/float_fills.cdl.
  const float nan = std::numeric_limits<float>::quiet_NaN();
  const std::vector<float> q = {1, nan, nan, 1.00001e35f, 9.9e34f, nan, -999.0001f, -998.9999f,
                                nan, nan, nan, 0, -1e35f, 1e30f, 2.5f, -0.0f};
  const std::vector<float> r = {-100, 100, nan, nan, 99.5f, -99.5f, 0, nan,
                                nan, nan, nan, 50.25f, nan, nan, 3, 4};
  for (const char* kind : {"classic", "nc4"}) {
    INFO(kind);
    const auto d = open(generate("float_fills", kind));
    for (const auto& [name, expected] : {std::pair{"q", q}, std::pair{"r", r}}) {
      const Field f = d->readStep(name, 0).value();
      REQUIRE(f.values.size() == expected.size());
      for (std::size_t i = 0; i < expected.size(); ++i) {
        INFO(name << "[" << i << "] = " << f.values[i]);
        if (std::isnan(expected[i]))
          CHECK(std::isnan(f.values[i]));
        else
          CHECK(f.values[i] == expected[i]);  // exact: a float read as float
      }
    }
  }
}

TEST_CASE("netCDF-4 groups, depth axis, lon before lat in the dimensions", "[data][netcdf]") {
  const auto d = open(generate("depth_groups", "nc4"));
  REQUIRE(d->verticalKind() == VerticalKind::Depth);
  // Depths 0, 10, 50 m positive down are altitudes −50, −10, 0, served ascending.
  REQUIRE(d->vertical().values == std::vector<double>{-50.0, -10.0, 0.0});
  REQUIRE_FALSE(d->vertical().uniform);
  const Field f = d->readStep("temp", 0).value();
  // temp[depth d][x][y] = 1 + y + 2x + 6d in the CDL; altitude index k is depth 2 − k.
  for (std::size_t k = 0; k < 3; ++k)
    for (std::size_t j = 0; j < 2; ++j)
      for (std::size_t i = 0; i < 3; ++i)
        REQUIRE(at(f, i, j, k) == float(1 + j + 2 * i + 6 * (2 - k)));
}

TEST_CASE("pressure levels become standard-atmosphere altitudes", "[data][netcdf]") {
  const auto d = open(generate("pressure", "classic"));
  REQUIRE(d->verticalKind() == VerticalKind::Pressure);
  // US standard atmosphere 1976: 1000 hPa ≈ 111 m, 500 hPa ≈ 5574 m, 100 hPa ≈ 16180 m
  // (published tables, to the metre).
  REQUIRE(d->vertical().values[0] == Approx(110.9).margin(1.0));
  REQUIRE(d->vertical().values[1] == Approx(5574.0).margin(2.0));
  REQUIRE(d->vertical().values[2] == Approx(16180.0).margin(2.0));
  REQUIRE(d->readStep("t", 0).value().values[8] == 210.0f);
  REQUIRE_FALSE(d->warnings().empty());  // the standard-atmosphere assumption is said
  auto ps = d->readStep("ps", 0);
  REQUIRE_FALSE(ps.ok());
  REQUIRE(ps.error().message.find("2 dimensions") != std::string::npos);
}

TEST_CASE("netCDF-4 string attributes read as text", "[data][netcdf]") {
  // `string units = "hPa"` (NC_STRING) was read as empty, and the file refused for a vertical
  // axis with units ''.
  const auto d = open(generate("string_attributes", "nc4"));
  REQUIRE(d->verticalKind() == VerticalKind::Pressure);
  REQUIRE(d->vertical().values[1] == Approx(5574.0).margin(2.0));
  const auto t = d->variable("t");
  REQUIRE(t.ok());
  CHECK(t.value()->units == "K");
  CHECK(t.value()->longName == "air temperature");  // two strings, joined by a space
  CHECK(d->readStep("t", 0).value().values[8] == 210.0f);
}

TEST_CASE("CAM's legacy hybrid convention reads as the CF form, P0 absent meaning 100000 Pa",
          "[data][netcdf]") {
  // The same levels and values as hybrid.cdl's CF form (whose P0 is 100000): before, the axis
  // was taken as metres and the atmosphere drawn from −992 to −5 m.
  const auto legacy = open(generate("hybrid_cam_legacy", "nc4"));
  const auto cf = open(generate("hybrid", "nc4"));
  REQUIRE(legacy->verticalKind() == VerticalKind::Hybrid);
  REQUIRE(legacy->vertical().values == cf->vertical().values);
  CHECK(legacy->vertical().values.front() > 0.0);
  const Field a = legacy->readStep("T", 1).value(), b = cf->readStep("T", 1).value();
  REQUIRE(a.values.size() == b.values.size());
  for (std::size_t i = 0; i < a.values.size(); ++i)
    REQUIRE((std::isnan(a.values[i]) ? std::isnan(b.values[i]) : a.values[i] == b.values[i]));
  const auto& w = legacy->warnings();
  CHECK(std::any_of(w.begin(), w.end(), [](const std::string& s) {
    return s.find("assuming CAM's P0 = 100000 Pa") != std::string::npos;
  }));
}

TEST_CASE("a vertical axis whose units are not a length is refused, never taken as metres",
          "[data][netcdf][errors]") {
  const auto r = openDataset(generate("sigma_units", "classic").string());
  REQUIRE_FALSE(r.ok());
  CHECK(r.error().message.find("vertical 'lev' has units 'sigma', which is not a height") !=
        std::string::npos);
  CHECK(r.error().message.find("not supported yet") == std::string::npos);
}

TEST_CASE("non-CF time units open, their steps labelled by value, with a warning",
          "[data][netcdf]") {
  const auto d = open(generate("noncf_time", "classic"));
  REQUIRE(d->time().size() == 2);
  CHECK(d->timeLabels().at(1).find("2") != std::string::npos);
  const auto& w = d->warnings();
  CHECK(std::any_of(w.begin(), w.end(), [](const std::string& s) {
    return s.find("since jan 1988', not CF's") != std::string::npos;  // units lower-cased
  }));
  CHECK(d->readStep("t", 1).value().values[0] == 9.0f);
}

TEST_CASE("a file's step larger than the memory budget is refused before it is read",
          "[data][netcdf][errors]") {
  // The budget (a quarter of this machine's memory) lowered to 100 bytes: pressure.cdl's step
  // of 12 points takes 144 bytes to read (double while unpacked, then float).
  const auto d = open(generate("pressure", "classic"));
  ::setenv("ATMOGLOBE_MEMORY_BUDGET_BYTES", "100", 1);
  const auto step = d->readStep("t", 0);
  ::unsetenv("ATMOGLOBE_MEMORY_BUDGET_BYTES");
  REQUIRE_FALSE(step.ok());
  CHECK(step.error().message.find("one step of 't' is 2x2x3 points") != std::string::npos);
  CHECK(step.error().message.find("more than a quarter of this machine's memory") !=
        std::string::npos);
  CHECK(d->readStep("t", 0).ok());  // within the machine's own budget
}

TEST_CASE("bad NetCDF input: one clear error each", "[data][netcdf][errors]") {
  auto message = [](const std::string& path) {
    auto r = openDataset(path);
    REQUIRE_FALSE(r.ok());
    return r.error().message;
  };
  CHECK(message(generate("bad_axis", "classic").string()).find("not monotonic") !=
        std::string::npos);
  // 2D lat/lon with no grid mapping: no lattice to read it on, and that is said.
  const std::string curvilinear = message(generate("curvilinear", "classic").string());
  CHECK(curvilinear.find("curvilinear") != std::string::npos);
  CHECK(curvilinear.find("names no grid_mapping") != std::string::npos);
  const fs::path text = fs::temp_directory_path() / "atmo_not_netcdf.nc";
  { std::ofstream(text) << "just text\n"; }
  CHECK(message(text.string()).find("not a NetCDF file") != std::string::npos);
  // Truncated: the classic header survives, the data does not.
  const fs::path full = generate("descending_packed", "classic");
  const fs::path cut = full.string() + ".cut";
  fs::copy_file(full, cut, fs::copy_options::overwrite_existing);
  fs::resize_file(cut, fs::file_size(full) - 40);
  CHECK(message(cut.string()).find("truncated") != std::string::npos);
  const fs::path nc4 = generate("depth_groups", "nc4");
  const fs::path cut4 = nc4.string() + ".cut";
  fs::copy_file(nc4, cut4, fs::copy_options::overwrite_existing);
  fs::resize_file(cut4, fs::file_size(nc4) / 2);
  CHECK(message(cut4.string()).find(cut4.string()) != std::string::npos);
  // All missing: opens (info reports it), a step reads as all NaN.
  const auto d = open(generate("all_missing", "classic"));
  CHECK(computeStats(d->readStep("v", 0).value()).missingFraction == 1.0);
}

TEST_CASE("real file: ECHAM5 on Gaussian latitudes and pressure levels", "[data][netcdf][real]") {
  const std::string file = "/usr/share/ncarg/data/nug/rectilinear_grid_3D.nc";
  const auto d = open(file);
  REQUIRE(d->longitude().size() == 192);
  REQUIRE(d->latitude().size() == 96);
  REQUIRE(d->vertical().size() == 17);
  REQUIRE(d->longitude().wraps);
  REQUIRE(d->extent().isGlobal());
  REQUIRE_FALSE(d->latitude().uniform);    // Gaussian
  REQUIRE_FALSE(d->latitude().ascending);  // north to south in the file
  REQUIRE(d->verticalKind() == VerticalKind::Pressure);
  REQUIRE(d->timeLabels().front() == "2001-01-01T00:00:00Z");
  // The file's first values are t at 1000 hPa, the northernmost row, lon −180 eastward.
  const auto expected = test::ncdumpValues(file, "t", 3);
  const Field f = d->readStep("t", 0).value();
  for (std::size_t i = 0; i < 3; ++i)
    REQUIRE(double(at(f, i, 95, 0)) == Approx(expected[i]).epsilon(1e-6));
  // A window across the seam of its wrapping longitude (columns 185 .. 191, then 0 .. 6),
  // read as two hyperslabs of its flipped latitudes: the step's own columns.
  const ColumnWindow w{185, 14, 80, 12};
  const Field part = d->readWindow("t", 0, w, 3, 5).value();
  for (std::size_t k = 0; k < 5; ++k)
    for (std::size_t j = 0; j < 12; ++j)
      for (std::size_t i = 0; i < 14; ++i)
        REQUIRE(at(part, i, j, k) == at(f, (185 + i) % 192, 80 + j, 3 + k));
}

TEST_CASE("real file: Ferret ocean atlas with depths, fill values, lon past 360",
          "[data][netcdf][real]") {
  const std::string file = "/usr/share/ferret-vis/data/ocean_atlas_subset.nc";
  const auto d = open(file);
  REQUIRE(d->time().size() == 12);
  REQUIRE(d->verticalKind() == VerticalKind::Depth);
  REQUIRE(d->vertical().values.back() == Approx(0.0).margin(1e-9));
  REQUIRE(d->vertical().values.front() < -500.0);
  REQUIRE(d->longitude().wraps);
  const Field f = d->readStep("TEMP", 0).value();
  const FieldStats s = computeStats(f);
  REQUIRE(s.missingFraction > 0.2);  // land
  REQUIRE(s.missingFraction < 0.6);
  // ncdump's first values: the shallowest level, southernmost row (land: fill −1e34).
  const auto expected = test::ncdumpValues(file, "TEMP", 4);
  const std::size_t top = f.nz - 1;  // depth 0 is the highest altitude
  for (std::size_t i = 0; i < 4; ++i) {
    if (expected[i] < -1e33)
      REQUIRE(std::isnan(at(f, i, 0, top)));
    else
      REQUIRE(double(at(f, i, 0, top)) == Approx(expected[i]).epsilon(1e-6));
  }
}

TEST_CASE("make-isabel's NetCDF reads back exactly", "[data][netcdf]") {
  const auto synth = isabel::openSynthetic(GridSize{40, 30, 12});
  const fs::path file =
      fs::temp_directory_path() / ("atmo_written_" + std::to_string(::getpid()) + ".nc");
  REQUIRE(isabel::writeNetcdf(*synth, file, {"QCLOUD", "W"}, 3, 5).ok());
  const auto d = open(file);
  REQUIRE(d->time().size() == 3);
  REQUIRE(d->timeLabels().front() == "2003-09-17T04:00:00Z");  // step 3 is hour 4
  for (std::size_t t = 0; t < 3; ++t) {
    test::requireSameField(synth->readStep("W", 3 + t).value(), d->readStep("W", t).value());
  }
  // Its chunks of 10 levels (data/isabel.hpp's layout) are what a slab of levels reads whole;
  // a classic file (no chunks) has no preference.
  const std::size_t level = 40 * 30 * sizeof(float);
  CHECK(d->levelsPerChunk("W") == 10);
  CHECK(d->levelSlab("W") == 12);               // 64 MB of this grid: all its 12 levels
  CHECK(d->levelSlab("W", 11 * level) == 10);   // rounded down to whole chunks
  CHECK(d->levelSlab("W", 3 * level) == 10);    // never less than one chunk
  CHECK(open(generate("descending_packed", "classic"))->levelsPerChunk("q") == 0);
  // No temporary file is left beside it.
  for (const auto& e : fs::directory_iterator(file.parent_path()))
    REQUIRE(e.path().filename().string().find(".atmo_written_" + std::to_string(::getpid()) +
                                              ".nc.tmp") == std::string::npos);
}

TEST_CASE("hybrid levels that do not rise in a column are refused, naming the column",
          "[data][netcdf]") {
  // Found by fuzzing (tests/fuzz, fuzz_netcdf_classic): a B coefficient of −1.2e43 put a level's
  // pressure below zero, its altitude NaN, and the column interpolation then read past its
  // column. hybrid_cam_legacy.cdl with that coefficient at level 2 (and, second, levels out of
  // order: B at level 3 below level 2's, so that going up from the ground (the file runs top
  // down) level 3 is at 33 500 Pa and level 2, next, at 72 250 Pa: the column falls there).
  std::ifstream in(kCdl / "hybrid_cam_legacy.cdl");
  std::stringstream whole;
  whole << in.rdbuf();
  const std::string cdl = whole.str();
  const std::string good = "hybm = 0.05, 0.25, 0.55, 0.85, 1.0 ;";
  REQUIRE(cdl.find(good) != std::string::npos);
  const fs::path dir = fs::temp_directory_path() / ("atmo_nc_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  int n = 0;
  for (const auto& [bad, level] : {std::pair<std::string, std::string>{"hybm = 0.05, 0.25, -1.2e43, 0.85, 1.0 ;", "level 2"},
                                   {"hybm = 0.05, 0.25, 0.55, 0.3, 1.0 ;", "level 2 is at 72250 Pa"}}) {
    std::string text = cdl;
    text.replace(text.find(good), good.size(), bad);
    const fs::path cdlPath = dir / ("hybrid_bad" + std::to_string(n) + ".cdl");
    const fs::path nc = dir / ("hybrid_bad" + std::to_string(n++) + ".nc");
    std::ofstream(cdlPath) << text;
    REQUIRE(std::system(("ncgen -k classic -o '" + nc.string() + "' '" + cdlPath.string() + "'").c_str()) == 0);
    auto d = openDataset(nc.string());
    REQUIRE_FALSE(d.ok());
    INFO(d.error().message);
    CHECK(d.error().message.find("hybrid levels give no rising column at lon index 0, lat index 0, step 0: " + level) !=
          std::string::npos);
  }
}

TEST_CASE("hybrid sigma-pressure levels are kept in their columns, each node at its height",
          "[data][netcdf]") {
  // Each node's height is the standard-atmosphere altitude of its pressure a·P0 + b·PS, the
  // formula written out here (hybrid.cdl: P0 100000 Pa), and its value is the file's: nothing
  // is resampled (the renderers find a point's level in its column, docs/RENDERING.md).
  const auto d = open(generate("hybrid", "nc4"));
  REQUIRE(d->columnLevels());
  REQUIRE(d->verticalKind() == VerticalKind::Hybrid);
  CHECK_FALSE(d->verticalResampling().has_value());
  const double a[5] = {0.2, 0.3, 0.2, 0.05, 0.0}, b[5] = {0.05, 0.25, 0.55, 0.85, 1.0};
  for (std::size_t step : {0u, 1u}) {
    const Field t = d->readStep("T", step).value();
    REQUIRE(t.heights);
    REQUIRE(t.nz == 5);
    const std::vector<float> ps = {95000, 96000, 97000, 98000, 96000, 97000,
                                   98000, 99000, 97000, 98000, 99000, 100000};
    for (std::size_t k = 0; k < 5; ++k)  // ascending: the file's last level first
      for (std::size_t p = 0; p < 12; ++p) {
        const double pressure = 100000.0 * a[4 - k] + b[4 - k] * (double(ps[p]) + 500.0 * double(step));
        const double z = double((*t.heights)[p + 12 * k]);
        // 1e-3 m: float storage of heights up to 11 km (6e-4 m a step).
        REQUIRE(z == Approx(pressureToAltitude(pressure)).margin(1e-3));
        // T is 288.15·(p/101325)^0.190263, linear in that height: the node's own value.
        REQUIRE(double(t.values[p + 12 * k]) == Approx(288.15 - 0.0065 * z).margin(1e-3));
      }
  }
  // The hull holds every column's levels (step 0's, widened for the later steps).
  const auto [lowest, highest] = d->levelBounds();
  CHECK(lowest < d->vertical().values.front());
  CHECK(highest > d->vertical().values.back());
}

TEST_CASE("hybrid height and SLEVE levels are kept in their columns", "[data][netcdf][hybrid]") {
  // hybrid_height.cdl (the UM's layout: the formula on level_height beside model_level_number)
  // and sleve.cdl (levels top down, ztop in km): theta = 290 + 0.004·z + step at each node, so
  // a node's height follows from its value; here each node's height, written out from the
  // CDL's coefficients, must be the reader's, and the value beside it the file's.
  struct Form {
    const char* file;
    std::function<double(std::size_t k, std::size_t c)> z;  // ascending level k, column c
  };
  const double orog[12] = {0, 500, 1500, 3000, 100, 700, 2000, 2500, 0, 0, 300, 800};
  const double zs1[12] = {0, 400, 1200, 2000, 100, 500, 1400, 1800, 0, 0, 200, 500};
  const Form forms[] = {
      {"hybrid_height",
       [&](std::size_t k, std::size_t c) {
         const double a[5] = {20, 200, 800, 3000, 12000}, b[5] = {1, 0.95, 0.8, 0.4, 0};
         return a[k] + b[k] * orog[c];
       }},
      {"sleve", [&](std::size_t k, std::size_t c) {
         const double a[5] = {0.001, 0.01, 0.04, 0.15, 0.6}, b1[5] = {1, 0.97, 0.85, 0.5, 0},
                      b2[5] = {1, 0.9, 0.6, 0.2, 0};
         return a[k] * 20000.0 + b1[k] * zs1[c] + b2[k] * (orog[c] - zs1[c]);
       }}};
  for (const Form& form : forms)
    for (const char* kind : {"classic", "nc4"}) {
      INFO(form.file << " " << kind);
      const auto d = open(generate(form.file, kind));
      REQUIRE(d->columnLevels());
      CHECK(d->verticalKind() == VerticalKind::TerrainFollowing);
      REQUIRE(d->vertical().size() == 5);
      for (std::size_t step : {0u, 1u}) {
        const Field f = d->readStep("theta", step).value();
        REQUIRE(f.heights);
        for (std::size_t k = 0; k < 5; ++k)
          for (std::size_t c = 0; c < 12; ++c) {
            const double z = double((*f.heights)[c + 12 * k]);
            // 1e-3 m: float heights up to 12 km (5e-4 m a step).
            REQUIRE(z == Approx(form.z(k, c)).margin(1e-3));
            // 3e-5 K: float values near 300 K.
            REQUIRE(double(f.values[c + 12 * k]) ==
                    Approx(290.0 + 0.004 * z + double(step)).margin(3e-5 + 0.004 * 1e-3));
          }
      }
    }
  // --resample: onto fixed heights (each level's over the mean surfaces), where theta, linear
  // in height, is exact wherever the column reaches.
  const auto r = open(generate("hybrid_height", "nc4"), true);
  CHECK_FALSE(r->columnLevels());
  const Field f = r->readStep("theta", 1).value();
  std::size_t valid = 0;
  for (std::size_t k = 0; k < f.nz; ++k)
    for (std::size_t c = 0; c < 12; ++c)
      if (const float v = f.values[c + 12 * k]; !std::isnan(v)) {
        ++valid;
        REQUIRE(double(v) == Approx(291.0 + 0.004 * r->vertical().values[k]).margin(1e-4));
      }
  CHECK(valid >= 12 * 3);
  REQUIRE(r->verticalResampling());
  CHECK(r->verticalResampling()->method.find("hybrid height levels resampled per column") == 0);
}

TEST_CASE("hybrid height levels that fold are refused, naming the column and level",
          "[data][netcdf][hybrid][errors]") {
  // Level 3's a lowered to 1000 m: from 500 m of orography up it lies no higher than level 2
  // (the first such column, lon index 1, lat index 0: 1000 + 0.4·500 = 1200 m against
  // 800 + 0.8·500 = 1200 m; over the 3 km peak 2200 m below 3200 m).
  std::ifstream in(kCdl / "hybrid_height.cdl");
  std::stringstream whole;
  whole << in.rdbuf();
  std::string cdl = whole.str();
  const std::string good = "level_height = 20, 200, 800, 3000, 12000 ;";
  REQUIRE(cdl.find(good) != std::string::npos);
  cdl.replace(cdl.find(good), good.size(), "level_height = 20, 200, 800, 1000, 12000 ;");
  const fs::path dir = fs::temp_directory_path() / ("atmo_nc_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  const fs::path cdlPath = dir / "hybrid_height_fold.cdl", nc = dir / "hybrid_height_fold.nc";
  std::ofstream(cdlPath) << cdl;
  REQUIRE(std::system(("ncgen -k classic -o '" + nc.string() + "' '" + cdlPath.string() + "'").c_str()) == 0);
  for (bool resample : {false, true}) {
    OpenOptions options;
    options.resample = resample;
    auto d = openDataset(nc.string(), options);
    REQUIRE_FALSE(d.ok());
    INFO(d.error().message);
    CHECK(d.error().message.find("hybrid height levels give no rising column at lon index 1, lat "
                                 "index 0, step 0: level 3 is at 1200 m, not above the level "
                                 "below it (1200 m)") != std::string::npos);
  }
}

TEST_CASE("hybrid sigma-pressure levels are resampled per column with --resample, and the cost "
          "is reported",
          "[data][netcdf]") {
  const auto d = open(generate("hybrid", "nc4"), true);
  CHECK_FALSE(d->columnLevels());
  REQUIRE(d->verticalKind() == VerticalKind::Hybrid);
  REQUIRE(d->vertical().size() == 5);
  // Ascending altitudes (the file runs top to bottom).
  for (std::size_t k = 1; k < 5; ++k) REQUIRE(d->vertical().values[k] > d->vertical().values[k - 1]);
  // T is linear in standard-atmosphere height, so on the fixed heights it is exactly
  // 288.15 − 0.0065·z wherever the column reaches (1e-3 K: float storage of ~300 K values).
  for (std::size_t step : {0u, 1u}) {
    const Field t = d->readStep("T", step).value();
    std::size_t valid = 0;
    for (std::size_t k = 0; k < t.nz; ++k)
      for (std::size_t p = 0; p < t.nx * t.ny; ++p) {
        const float v = t.values[p + t.nx * t.ny * k];
        if (std::isnan(v)) continue;
        ++valid;
        REQUIRE(double(v) == Approx(288.15 - 0.0065 * d->vertical().values[k]).margin(1e-3));
      }
    // Columns whose surface pressure is far from the mean lack the lowest or highest fixed
    // level (no data there: NaN), the rest are filled.
    CHECK(valid >= t.nx * t.ny * (t.nz - 2));
  }
  // The error report: measured on the first variable (PS is 2D and not a field here).
  REQUIRE(d->verticalResampling().has_value());
  const auto& r = *d->verticalResampling();
  CHECK(r.variable == "T");
  CHECK(r.max < 1e-3);  // exact for T
  bool said = false;
  for (const auto& w : d->warnings()) said = said || w.find("resampled per column") != std::string::npos;
  CHECK(said);
  // Q decays exponentially with height: linear interpolation between a column's levels (1–3 km
  // apart) departs from the curve by up to Δz²/8 · Q'' ≈ 20% of Q here, and is never exact
  // where a fixed height falls between native ones.
  const Field q = d->readStep("Q", 0).value();
  double worst = 0.0;
  for (std::size_t k = 0; k < q.nz; ++k)
    for (std::size_t p = 0; p < q.nx * q.ny; ++p) {
      const float v = q.values[p + q.nx * q.ny * k];
      if (std::isnan(v)) continue;
      const double truth = 0.01 * std::exp(-d->vertical().values[k] / 2000.0);
      worst = std::max(worst, std::abs(double(v) - truth) / truth);
    }
  CHECK(worst < 0.25);
  CHECK(worst > 1e-3);
}

TEST_CASE("pressure levels take their height from geopotential where the file has it",
          "[data][netcdf]") {
  const auto d = open(generate("geopotential", "classic"));
  REQUIRE(d->verticalKind() == VerticalKind::Pressure);
  // The per-level means of zg in the CDL, exactly (sums of four float-exact values).
  REQUIRE(d->vertical().values[0] == Approx(120.0).margin(1e-9));
  REQUIRE(d->vertical().values[1] == Approx(5600.0).margin(1e-9));
  REQUIRE(d->vertical().values[2] == Approx(16300.0).margin(1e-9));
  REQUIRE(d->verticalResampling().has_value());
  CHECK(d->verticalResampling()->max == Approx(20.0));  // 140 − 120: the spread within a level
  bool said = false;
  for (const auto& w : d->warnings()) said = said || w.find("geopotential") != std::string::npos;
  CHECK(said);
}

TEST_CASE("a time origin too large for any integer labels steps by value, never throws",
          "[data][netcdf]") {
  const auto d = open(generate("huge_year", "classic"));
  REQUIRE(d->time().size() == 2);
  // Not a date (the year does not fit): the raw values with the file's units.
  REQUIRE(d->timeLabels()[1].find("hours since 99999999999999999999") != std::string::npos);
  REQUIRE(d->timeLabels()[1].rfind("6 ", 0) == 0);
}

TEST_CASE("a time no calendar date can name is labelled by its value", "[data][netcdf]") {
  const auto d = open(generate("huge_time", "classic"));
  REQUIRE(d->time().size() == 2);
  REQUIRE(d->timeLabels()[0] == "1970-01-01T00:00:00Z");
  REQUIRE(d->timeLabels()[1] == "1e+300 s since 1970-01-01");
}

TEST_CASE("readLevels reads a hyperslab of levels, equal to the step's levels", "[data][netcdf]") {
  // descending_packed.cdl's vertical axis is flipped in the file (km heights, highest first) and
  // its values packed: every range of levels must be the step's own, in ascending order.
  for (const char* kind : {"classic", "nc4"}) {
    const auto d = open(generate("descending_packed", kind));
    const std::string name = d->variables().front().name;
    const Field whole = d->readStep(name, 0).value();
    const std::size_t nz = d->vertical().size(), plane = whole.nx * whole.ny;
    for (std::size_t first = 0; first < nz; ++first)
      for (std::size_t count = 1; first + count <= nz; ++count) {
        INFO(kind << " levels " << first << " + " << count);
        const Field part = d->readLevels(name, 0, first, count).value();
        REQUIRE(part.nz == count);
        for (std::size_t p = 0; p < plane * count; ++p) {
          const float a = part.values[p], b = whole.values[first * plane + p];
          REQUIRE(((std::isnan(a) && std::isnan(b)) || a == b));
        }
      }
    REQUIRE_FALSE(d->readLevels(name, 0, nz - 1, 2).ok());
  }
}

TEST_CASE("readWindow reads a hyperslab of columns, equal to the step's columns",
          "[data][netcdf][window]") {
  // descending_packed.cdl: latitudes and levels flipped in the file, values packed, longitudes
  // past 360; every window of every range of levels must be the step's own columns.
  for (const char* kind : {"classic", "nc4"}) {
    const auto d = open(generate("descending_packed", kind));
    const std::string name = d->variables().front().name;
    const Field whole = d->readStep(name, 0).value();
    const std::size_t nx = whole.nx, ny = whole.ny, nz = whole.nz;
    for (std::size_t x0 = 0; x0 < nx; ++x0)
      for (std::size_t wx = 1; x0 + wx <= nx; ++wx)
        for (std::size_t y0 = 0; y0 < ny; ++y0)
          for (std::size_t wy = 1; y0 + wy <= ny; ++wy) {
            INFO(kind << " window " << x0 << "+" << wx << " x " << y0 << "+" << wy);
            const std::size_t first = (x0 + y0) % nz, count = nz - first;
            const Field part =
                d->readWindow(name, 0, ColumnWindow{x0, wx, y0, wy}, first, count).value();
            REQUIRE(part.nx == wx);
            REQUIRE(part.ny == wy);
            REQUIRE(part.nz == count);
            for (std::size_t k = 0; k < count; ++k)
              for (std::size_t j = 0; j < wy; ++j)
                for (std::size_t i = 0; i < wx; ++i) {
                  const float a = at(part, i, j, k), b = at(whole, x0 + i, y0 + j, first + k);
                  REQUIRE(((std::isnan(a) && std::isnan(b)) || a == b));
                }
          }
    REQUIRE_FALSE(d->readWindow(name, 0, ColumnWindow{nx - 1, 2, 0, 1}, 0, 1).ok());
  }
}

TEST_CASE("bytesRead counts what a read took from the file, at its own bytes per value",
          "[data][netcdf][window]") {
  // descending_packed.cdl stores packed shorts: a window of 2 x 3 columns over 2 levels is 12
  // values, 24 bytes of the file (what the scale benchmark reports per picture).
  const auto d = open(generate("descending_packed", "nc4"));
  const std::string name = d->variables().front().name;
  const std::uint64_t before = atmo::data::bytesRead();
  REQUIRE(d->readWindow(name, 0, ColumnWindow{1, 2, 0, 3}, 0, 2).ok());
  CHECK(atmo::data::bytesRead() - before == 2 * 3 * 2 * sizeof(std::int16_t));
  // A read refused reads nothing.
  const std::uint64_t after = atmo::data::bytesRead();
  REQUIRE_FALSE(d->readWindow(name, 0, ColumnWindow{0, 1, 0, 1}, 0, 99).ok());
  CHECK(atmo::data::bytesRead() == after);
}

namespace {

// tests/data/netcdf/rotated_pole.cdl with each (from, to) replaced, written as a classic file.
fs::path rotatedVariant(const std::string& name,
                        const std::vector<std::pair<std::string, std::string>>& edits) {
  std::ifstream in(kCdl / "rotated_pole.cdl");
  std::stringstream text;
  text << in.rdbuf();
  std::string cdl = text.str();
  for (const auto& [from, to] : edits) {
    const auto at = cdl.find(from);
    REQUIRE(at != std::string::npos);
    cdl.replace(at, from.size(), to);
  }
  const fs::path dir = fs::temp_directory_path() / ("atmo_nc_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  const fs::path cdlPath = dir / (name + ".cdl"), out = dir / (name + ".nc");
  { std::ofstream(cdlPath) << cdl; }
  const std::string cmd = "ncgen -k classic -o '" + out.string() + "' '" + cdlPath.string() + "'";
  REQUIRE(std::system(cmd.c_str()) == 0);
  return out;
}

}  // namespace

TEST_CASE("a CF rotated-pole grid (CORDEX's layout) is kept in its own coordinates, placed "
          "about its pole",
          "[data][netcdf][rotated]") {
  for (const char* kind : {"classic", "nc4"}) {
    INFO(kind);
    const auto d = open(generate("rotated_pole", kind));
    // The axes are the grid's own rlon/rlat (the CDL's values), not resampled.
    REQUIRE(d->longitude().size() == 6);
    REQUIRE(d->latitude().size() == 5);
    CHECK(geo::degrees(d->longitude().values.front()) == Approx(-10.0));
    CHECK(geo::degrees(d->latitude().values.back()) == Approx(8.0));
    CHECK(d->extent() == geo::GeoExtent::fromDegrees(-10.0, -8.0, 10.0, 8.0).value());
    REQUIRE_FALSE(d->gridRotation().isIdentity());
    // Where the data lies: the bounds of the CDL's own 2D lat/lon (written by the CF formulas),
    // -0.658..36.658° E, from 41.848° N, within the thousandth of the box the bounds widen by
    // (0.02°) and never inside them.
    const geo::GeoExtent where = geo::geographicBounds(d->extent(), d->gridRotation());
    CHECK(geo::degrees(where.westRadians()) == Approx(-0.658106).margin(0.03));
    CHECK(geo::degrees(where.westRadians()) <= -0.658106);
    CHECK(geo::degrees(where.eastRadians()) == Approx(36.658106).margin(0.03));
    CHECK(geo::degrees(where.southRadians()) == Approx(41.847516).margin(0.03));
    // The north edge bows poleward between the nodes: its middle, grid (0, 8), lies on the
    // grid's meridian 0, the geographic 18° E, 8° north of grid (0, 0): 58.75° N.
    CHECK(geo::degrees(where.northRadians()) == Approx(58.75).margin(0.03));
    CHECK(geo::degrees(where.northRadians()) >= 58.75);
    // Checked against the file's own 2D lat/lon (rounded to 1e-6° in the CDL: 2.5e-7 of a 4°
    // cell), the worst node reported as for WRF's XLAT/XLONG.
    REQUIRE(d->mapGrid());
    CHECK(d->mapGrid()->checked);
    CHECK(d->mapGrid()->coordinates == "'lat'/'lon'");
    CHECK(d->mapGrid()->worstCells < 1e-5);
    // Values as the file has them: ta = rlon + 2 rlat + 0.01 height.
    const Field f = d->readStep("ta", 0).value();
    CHECK(at(f, 0, 0, 0) == Approx(-26.0));
    CHECK(at(f, 5, 4, 2) == Approx(46.0));
  }
}

TEST_CASE("rotated-pole files that cannot be placed are refused, naming what is missing",
          "[data][netcdf][rotated][errors]") {
  const auto message = [](const fs::path& p) {
    auto d = openDataset(p.string());
    REQUIRE_FALSE(d.ok());
    return d.error().message;
  };
  // grid_longitude axes with no grid mapping: placing them as geographic would put Europe's data
  // off West Africa, silently.
  const std::string none =
      message(rotatedVariant("rp_no_mapping", {{"ta:grid_mapping = \"rotated_pole\" ;", ""}}));
  CHECK(none.find("grid_longitude") != std::string::npos);
  CHECK(none.find("rotated_latitude_longitude") != std::string::npos);
  // The mapping without its pole.
  const std::string noPole = message(rotatedVariant(
      "rp_no_pole", {{"rotated_pole:grid_north_pole_latitude = 39.25 ;", ""}}));
  CHECK(noPole.find("grid_north_pole_latitude") != std::string::npos);
  // A grid pole on the South Pole (the North Pole's is a turn of longitudes, opened).
  const std::string polar = message(rotatedVariant(
      "rp_polar", {{"grid_north_pole_latitude = 39.25", "grid_north_pole_latitude = -90."}}));
  CHECK(polar.find("geographic pole") != std::string::npos);
  // A pole 2° off the one the 2D lat/lon were made with: its nodes lie half a cell from them.
  const std::string moved = message(rotatedVariant(
      "rp_moved", {{"grid_north_pole_latitude = 39.25", "grid_north_pole_latitude = 41.25"}}));
  CHECK(moved.find("fit no lattice") != std::string::npos);
  // A Lambert plane whose mapping has none of its parameters: refused, naming the first.
  const std::string plane = message(rotatedVariant(
      "rp_plane", {{"rlon:standard_name = \"grid_longitude\"", "rlon:standard_name = \"projection_x_coordinate\""},
                   {"\"rotated_latitude_longitude\"", "\"lambert_conformal_conic\""}}));
  CHECK(plane.find("lambert_conformal_conic") != std::string::npos);
  CHECK(plane.find("standard_parallel") != std::string::npos);
  // A plane this reader has no formulas for: refused by name, not read as degrees.
  const std::string other = message(rotatedVariant(
      "rp_other", {{"rlon:standard_name = \"grid_longitude\"", "rlon:standard_name = \"projection_x_coordinate\""},
                   {"\"rotated_latitude_longitude\"", "\"albers_conical_equal_area\""}}));
  CHECK(other.find("map projection's plane") != std::string::npos);
  CHECK(other.find("albers_conical_equal_area") != std::string::npos);
}
