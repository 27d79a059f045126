// `atmoglobe trace` as a user runs it: streamlines and pathlines of the synthetic storm and of a
// real WRF file exported as CSV and CF trajectory NetCDF (read back with NetCDF-C), and every bad
// input one line, a non-zero exit and no file written.
#include <netcdf.h>

#include <catch2/catch.hpp>
#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <sstream>
#include <vector>

#include "atmoglobe/io/image.hpp"
#include "cli.hpp"

using namespace atmo::test;

namespace {

std::vector<std::string> lines(const std::string& text) {
  std::vector<std::string> out;
  std::istringstream in(text);
  for (std::string l; std::getline(in, l);) out.push_back(l);
  return out;
}

std::vector<std::string> cells(const std::string& line) {
  std::vector<std::string> out;
  std::string c;
  std::istringstream in(line);
  while (std::getline(in, c, ',')) out.push_back(c);
  if (!line.empty() && line.back() == ',') out.push_back("");
  return out;
}

std::string textAttribute(int nc, int var, const char* name) {
  std::size_t n = 0;
  if (nc_inq_attlen(nc, var, name, &n) != NC_NOERR) return "";
  std::string s(n, '\0');
  nc_get_att_text(nc, var, name, s.data());
  return s;
}

}  // namespace

TEST_CASE("trace writes streamlines as CSV and CF trajectories", "[cli][trace]") {
  const auto csv = scratch() / "trace.csv", nc = scratch() / "trace.nc";
  std::filesystem::remove(csv);
  std::filesystem::remove(nc);
  const Run r = run("trace synthetic:isabel --grid 60x60x20 --time 3 --seeds '-75,26,2000;-72,27,5000' "
                    "--seed-line '-78,24,1000;-76,24,1000' --seed-count 3 --hours 2 --sample QCLOUD "
                    "--out '" + csv.string() + "' --out '" + nc.string() + "'");
  INFO(r.err);
  REQUIRE(r.code == 0);
  CHECK(r.out == csv.string() + "\n" + nc.string() + "\n");
  const auto rows = lines(slurp(csv));
  REQUIRE(rows.size() > 6);
  CHECK(rows[0] == "line,t_s,lon,lat,alt_m,U,V,W,QCLOUD,end");
  // Every line starts at its seed at t = 0, and its last row says why it ended.
  std::vector<std::string> ends;
  std::string last = "-1";
  for (std::size_t i = 1; i < rows.size(); ++i) {
    const auto c = cells(rows[i]);
    REQUIRE(c.size() == 10);
    if (c[0] != last) {
      CHECK(c[1] == "0");
      last = c[0];
    }
    const bool lastOfLine = i + 1 == rows.size() || cells(rows[i + 1])[0] != c[0];
    CHECK(c[9].empty() != lastOfLine);
    if (lastOfLine) ends.push_back(c[9]);
  }
  REQUIRE(ends.size() == 5);
  for (const auto& e : ends) CHECK((e == "duration" || e == "left the data"));
  const auto first = cells(rows[1]);
  CHECK(std::stod(first[2]) == Approx(-75.0));
  CHECK(std::stod(first[4]) == Approx(2000.0));
  // The NetCDF file: CF's contiguous ragged array of the same points.
  int id = -1;
  REQUIRE(nc_open(nc.c_str(), NC_NOWRITE, &id) == NC_NOERR);
  CHECK(textAttribute(id, NC_GLOBAL, "featureType") == "trajectory");
  CHECK(textAttribute(id, NC_GLOBAL, "Conventions") == "CF-1.8");
  int dim = -1, rowVar = -1, traj = -1;
  std::size_t nTraj = 0, nObs = 0;
  REQUIRE(nc_inq_dimid(id, "trajectory", &dim) == NC_NOERR);
  nc_inq_dimlen(id, dim, &nTraj);
  REQUIRE(nc_inq_dimid(id, "obs", &dim) == NC_NOERR);
  nc_inq_dimlen(id, dim, &nObs);
  CHECK(nTraj == 5);
  CHECK(nObs == rows.size() - 1);
  REQUIRE(nc_inq_varid(id, "rowSize", &rowVar) == NC_NOERR);
  CHECK(textAttribute(id, rowVar, "sample_dimension") == "obs");
  REQUIRE(nc_inq_varid(id, "trajectory", &traj) == NC_NOERR);
  CHECK(textAttribute(id, traj, "cf_role") == "trajectory_id");
  std::vector<int> sizes(nTraj);
  nc_get_var_int(id, rowVar, sizes.data());
  std::size_t total = 0;
  for (int s : sizes) total += std::size_t(s);
  CHECK(total == nObs);
  int lonVar = -1;
  REQUIRE(nc_inq_varid(id, "lon", &lonVar) == NC_NOERR);
  std::vector<double> lon(nObs);
  nc_get_var_double(id, lonVar, lon.data());
  CHECK(lon[0] == Approx(-75.0));
  nc_close(id);
}

TEST_CASE("trace follows pathlines through the steps, and on a Lambert WRF grid", "[cli][trace]") {
  const auto csv = scratch() / "paths.csv";
  const Run r = run("trace synthetic:isabel --grid 40x40x10 --time 10 --pathlines --hours 5 "
                    "--seed-box '-76,25,1000;-72,28,6000' --seed-grid 2x2x2 --out '" + csv.string() + "'");
  INFO(r.err);
  REQUIRE(r.code == 0);
  const auto rows = lines(slurp(csv));
  REQUIRE(rows.size() > 8);
  double latest = 0.0;
  for (std::size_t i = 1; i < rows.size(); ++i) latest = std::max(latest, std::stod(cells(rows[i])[1]));
  CHECK(latest == Approx(5 * 3600.0));  // some line ran its whole 5 hours through 5 steps
  // A real WRF file on a Lambert lattice, its terrain-following levels kept; its wind is the
  // grid's and is said to be turned.
  const auto wrf = scratch() / "wrf.csv";
  const Run w = run("trace '" ATMO_SOURCE_DIR "/tests/data/wrf/lambert_d01_cropped.nc' --wind U,V,W "
                    "--seeds '87,30,8000' --pathlines --hours 3 --out '" + wrf.string() + "'");
  INFO(w.err);
  REQUIRE(w.code == 0);
  CHECK(w.err.find("turned from the grid's axes to east and north") != std::string::npos);
  CHECK(lines(slurp(wrf)).size() > 3);
}

TEST_CASE("trace's bad inputs: one line, exit 2 or 1, nothing written", "[cli][trace]") {
  const auto out = scratch() / "never.csv";
  std::filesystem::remove(out);
  const std::string to = " --out '" + out.string() + "'";
  struct Case {
    std::string args, says;
    int code;
  };
  const Case cases[] = {
      {"trace synthetic:isabel --grid 20x20x5 --seeds '10,10,1000'" + to, "seed 1 (10.0000,10.0000,1000 m) lies outside the data", 2},
      {"trace synthetic:isabel --grid 20x20x5 --seeds '-75,26,99000'" + to, "lies outside the data", 2},
      {"trace synthetic:isabel --grid 20x20x5" + to, "expected seeds", 2},
      {"trace synthetic:isabel --grid 20x20x5 --seeds '-75,26'" + to, "--seeds '-75,26'", 2},
      {"trace synthetic:isabel --grid 20x20x5 --seeds '-75,26,1000' --wind U,NOPE" + to, "--wind", 2},
      {"trace synthetic:isabel --grid 20x20x5 --seeds '-75,26,1000' --wind U,QCLOUD" + to, "expected a wind in m s-1", 2},
      {"trace synthetic:isabel --grid 20x20x5 --seeds '-75,26,1000' --time 99" + to, "--time", 2},
      {"trace synthetic:isabel --grid 20x20x5 --seeds '-75,26,1000' --hours 0" + to, "--hours", 2},
      {"trace synthetic:isabel --grid 20x20x5 --seeds '-75,26,1000' --sample NOPE" + to, "--sample", 2},
      {"trace synthetic:isabel --grid 20x20x5 --seed-box '-76,25,1000;-72,28,6000' --seed-grid 0x2x2" + to, "--seed-grid", 2},
      {"trace synthetic:isabel --grid 20x20x5 --seeds '-75,26,1000' --out x.txt", "--out 'x.txt'", 2},
      {"trace /nonexistent/file.nc --seeds '-75,26,1000'" + to, "/nonexistent/file.nc", 1},
  };
  for (const Case& c : cases) {
    INFO(c.args);
    const Run r = run(c.args);
    CHECK(r.code == c.code);
    CHECK(r.err.find(c.says) != std::string::npos);
    CHECK(lineCount(r.err) == 1);
    CHECK_FALSE(std::filesystem::exists(out));
  }
  // A CF file whose upward wind lies on other levels than its horizontal wind
  // (tests/data/netcdf/staggered_wind.cdl): named, it is refused in one line; found by its
  // standard name, it is left out and the lines keep their height (10 and 5 m/s for 6 h:
  // 216 km east, 108 km north, at 21.5°N).
  const auto staggered = scratch() / "staggered_wind.nc";
  REQUIRE(std::system(("ncgen -4 -o '" + staggered.string() + "' '" ATMO_SOURCE_DIR
                       "/tests/data/netcdf/staggered_wind.cdl'").c_str()) == 0);
  const Run w = run("trace '" + staggered.string() + "' --seeds '-79.5,20.5,2000' --wind u,v,w" + to);
  CHECK(w.code == 2);
  CHECK(w.err.find("variable 'w' lies on another grid") != std::string::npos);
  CHECK(lineCount(w.err) == 1);
  CHECK_FALSE(std::filesystem::exists(out));
  const Run uv = run("trace '" + staggered.string() + "' --seeds '-79.5,20.5,2000' --log-level warn" + to);
  REQUIRE(uv.code == 0);
  CHECK(uv.err.find("variable 'w' lies on another grid") != std::string::npos);  // said, as a warning
  CHECK(uv.err.find("no upward wind, the lines keep their height") != std::string::npos);
  const auto rows = lines(slurp(out));
  CHECK(rows.front() == "line,t_s,lon,lat,alt_m,u,v,end");
  const auto last = cells(rows.back());
  CHECK(std::stod(last[1]) == Approx(6 * 3600.0));
  CHECK(std::stod(last[2]) == Approx(-79.5 + 2.0824).margin(0.01));
  CHECK(std::stod(last[3]) == Approx(20.5 + 0.9710).margin(0.01));
  CHECK(std::stod(last[4]) == Approx(2000.0));
  std::filesystem::remove(out);
}

TEST_CASE("render draws streamlines as tubes, merged by depth with the volume, as the reference does",
          "[cli][trace][render][reference]") {
  // The comparison scene (--layers volume) at the storm's oblique view, k = 20: the tubes run
  // through and around the cloud at 1–9 km. The reference intersects the same triangles exactly;
  // the GPU rasterises them, so a pixel centre within GL's sub-pixel snapping of a tube's edge
  // may fall on the other side of it (tests/app/test_models.cpp): the covered p99 ≤ 8 (the hard
  // cases' bound), and pixels more than 8 apart at most 0.2 % of the picture, the tubes'
  // silhouettes (measured 17 of 76 800).
  const std::string view = " synthetic:isabel --grid 100x100x30 --size 320x240 --vscale 20 "
                           "--camera=-72,27,1500,20,-45 --layers volume --no-legend "
                           "--streamlines 'box:-78,24,1000;-66,34,9000:4x4x2' --line-hours 4 --tube-km 8";
  const auto ref = scratch() / "lines_ref.png", gpu = scratch() / "lines_gpu.png";
  const Run r = run("render" + view + " --renderer reference --out '" + ref.string() + "'");
  INFO(r.err);
  REQUIRE(r.code == 0);
  CHECK(r.err.find("streamlines: 32 lines") != std::string::npos);
  const Run g = run("render" + view + " --out '" + gpu.string() + "' --compare '" + ref.string() + "'");
  INFO(g.out << g.err);
  REQUIRE(g.code == 0);
  const auto c = coveredOf(g.out + g.err);
  REQUIRE(c);
  CHECK(c->p99 <= 8.0);
  const atmo::io::Image a = atmo::io::readImage(gpu).value(), b = atmo::io::readImage(ref).value();
  int apart = 0, tube = 0;
  for (int y = 0; y < a.height; ++y)
    for (int x = 0; x < a.width; ++x) {
      const std::uint8_t *p = a.at(x, y), *q = b.at(x, y);
      int most = 0;
      for (int i = 0; i < 3; ++i) most = std::max(most, std::abs(int(p[i]) - int(q[i])));
      apart += most > 8 ? 1 : 0;
      // Viridis' blues and purples and its yellows: no grey of the cloud or the background.
      tube += (p[2] > p[1] + 25 && p[2] > p[0] + 10) || (p[0] > 150 && p[1] > 150 && p[2] < 100) ? 1 : 0;
    }
  CHECK(apart <= a.width * a.height / 500);
  CHECK(tube > 1000);
}

TEST_CASE("the viewer draws streamlines, and bad lines options stop it first", "[cli][trace][window]") {
  const char* display = std::getenv("DISPLAY");  // scripts/test.sh starts Xvfb; no skip
  if (display == nullptr || *display == '\0') FAIL("this test needs an X display");
  const auto shot = scratch() / "lines_view.png", state = scratch() / "lines_state.json";
  std::filesystem::remove(state);
  const Run v = run("view synthetic:isabel --grid 60x60x20 --size 320x180 --vscale 20 --frames 3 "
                    "--camera=-72,27,1500,20,-45 --streamlines 'line:-78,26,2000;-66,30,2000:8' "
                    "--line-hours 2 --barbs 850hPa --barb-style arrows --screenshot '" + shot.string() +
                    "' --save-state '" + state.string() + "'");
  INFO(v.err);
  REQUIRE(v.code == 0);
  CHECK(v.err.find("streamlines: 8 lines") != std::string::npos);
  REQUIRE(std::filesystem::exists(shot));
  // The state keeps the lines and the barbs; render draws them again from it alone.
  const std::string text = slurp(state);
  INFO(text);
  CHECK(text.find("\"streamlines\": \"line:-78,26,2000;-66,30,2000:8\"") != std::string::npos);
  CHECK(text.find("\"barb_style\": \"arrows\"") != std::string::npos);
  const Run again = run("render --state '" + state.string() + "' --size 320x180 --out '" +
                        (scratch() / "lines_from_state.png").string() + "'");
  INFO(again.err);
  CHECK(again.code == 0);
  CHECK(again.err.find("streamlines: 8 lines") != std::string::npos);
  CHECK(again.err.find("barbs: arrows at 1457 m") != std::string::npos);
  // Bad lines options stop the window before it opens: one line, exit 2.
  const Run bad = run("view synthetic:isabel --grid 20x20x5 --frames 1 --streamlines '10,10,1000'");
  CHECK(bad.code == 2);
  CHECK(bad.err.find("--streamlines") == std::string::npos);  // the seed is named instead
  CHECK(bad.err.find("seed 1 (10.0000,10.0000,1000 m) lies outside the data") != std::string::npos);
  CHECK(lineCount(bad.err) == 1);
  const Run both = run("render synthetic:isabel --grid 20x20x5 --streamlines '-75,26,1000' "
                       "--trajectories '-75,26,1000' --out '" + (scratch() / "never.png").string() + "'");
  CHECK(both.code == 2);
  CHECK(both.err.find("--streamlines and --trajectories: expected one of them") != std::string::npos);
}

TEST_CASE("record rebuilds the tubes at each frame's k: its k = 40 frame is render's", "[cli][trace][record]") {
  // A path from k = 1 to k = 40 at one camera: the tubes' centres stand at R + h·k, so a tube
  // model kept from the first frame would stand 40 times too low at the last.
  const auto path = scratch() / "k_path.json", dir = scratch() / "k_frames", png = scratch() / "k40.png";
  std::filesystem::remove_all(dir);
  const std::string key = R"("camera": {"lon_deg": -72, "lat_deg": 27, "range_km": 1500, "heading_deg": 20, "pitch_deg": -45}, "data_time": 0)";
  std::ofstream(path) << R"({"format": "atmoglobe camera path", "version": 1, "film": {"fps": 2, "size": "320x240"}, "keys": [)"
                      << R"({"time_s": 0, )" << key << R"(, "vscale": 1}, {"time_s": 1, )" << key << R"(, "vscale": 40}]})";
  const std::string common = " synthetic:isabel --grid 60x60x20 --layers volume --no-legend "
                             "--streamlines 'line:-78,26,2000;-66,30,2000:8' --log-level warn";
  const Run r = run("record '" + path.string() + "'" + common + " --out '" + dir.string() + "'");
  INFO(r.err);
  REQUIRE(r.code == 0);
  const Run g = run("render" + common + " --size 320x240 --vscale 40 --camera=-72,27,1500,20,-45 --out '" +
                    png.string() + "'");
  REQUIRE(g.code == 0);
  const atmo::io::Image last = atmo::io::readImage(dir / "frame_000002.png").value();
  const atmo::io::Image first = atmo::io::readImage(dir / "frame_000000.png").value();
  const atmo::io::Image k40 = atmo::io::readImage(png).value();
  CHECK(last.rgba == k40.rgba);
  CHECK(first.rgba != k40.rgba);
}

TEST_CASE("render and the viewer draw the wind's barbs on a level, and bad levels are one line",
          "[cli][trace][barbs][window]") {
  // The same view with and without barbs at 850 hPa: the barbs add white strokes (the overlay's
  // colour) over the sea, and nothing else changes the picture.
  const std::string scene = " synthetic:isabel --grid 60x60x20 --time 24 --size 480x270 --vscale 20 "
                            "--camera=-74.0,31.0,1300,-15,-42 --log-level warn";
  const std::string view = scene + " --no-legend";
  const auto with = scratch() / "barbs.png", without = scratch() / "no_barbs.png";
  REQUIRE(run("render" + view + " --barbs 850hPa --out '" + with.string() + "'").code == 0);
  REQUIRE(run("render" + view + " --out '" + without.string() + "'").code == 0);
  const atmo::io::Image a = atmo::io::readImage(with).value(), b = atmo::io::readImage(without).value();
  int white = 0;
  for (int y = 0; y < a.height; ++y)
    for (int x = 0; x < a.width; ++x) {
      const std::uint8_t *p = a.at(x, y), *q = b.at(x, y);
      const bool changed = p[0] != q[0] || p[1] != q[1] || p[2] != q[2];
      white += changed && p[0] > 180 && p[1] > 180 && p[2] > 180 ? 1 : 0;
    }
  CHECK(white > 1500);
  const char* display = std::getenv("DISPLAY");  // scripts/test.sh starts Xvfb; no skip
  if (display == nullptr || *display == '\0') FAIL("this test needs an X display");
  const Run v = run("view" + scene + " --frames 2 --barbs ground --barb-style arrows");
  INFO(v.err);
  CHECK(v.code == 0);
  const auto never = " --out '" + (scratch() / "never.png").string() + "'";
  const std::pair<std::string, std::string> bad[] = {
      {"--barbs 99999", "--barbs '99999': 99999 m lies outside the data's heights"},
      {"--barbs high", "--barbs 'high': expected a height in metres above sea level, ground or NNNhPa"},
      {"--barbs 2000hPa", "--barbs '2000hPa': expected a pressure in (0, 1100] hPa"},
      {"--barbs 3000 --barb-style feathers", "--barb-style 'feathers': expected barbs or arrows"},
      {"--barbs 3000 --barb-spacing 2", "--barb-spacing"},
      {"--barbs 3000 --wind U,QCLOUD", "expected a wind in m s-1"},
  };
  for (const auto& [args, says] : bad) {
    INFO(args);
    const Run r = run("render synthetic:isabel --grid 20x20x5 " + args + never);
    CHECK(r.code == 2);
    CHECK(r.err.find(says) != std::string::npos);
    CHECK(lineCount(r.err) == 1);
  }
}
