// The bad-input catalogue: inputs a hostile but realistic user gives, each with the exit code
// the project promises (2 for a bad option value or usage, 1 for bad data or a failing system),
// the one line it must answer with, and what must not have happened (an output left behind, an
// input or a device overwritten). A crash (a signal) is never an answer.
#include <sys/stat.h>

#include <catch2/catch.hpp>
#include <filesystem>
#include <fstream>
#include <regex>
#include <string>
#include <vector>

#include "cli.hpp"

namespace fs = std::filesystem;
using atmo::test::lineCount;
using atmo::test::run;
using atmo::test::scratch;
using atmo::test::slurp;

namespace {

struct Case {
  const char* what;                   // the class of input this stands for
  std::string args;                   // after the executable; {S} is the scratch folder
  int code;                           // the exit code promised
  std::string pattern;                // the error line matches this (ECMAScript regex)
  std::vector<std::string> absent;    // files that must not exist afterwards ({S} expanded)
  std::vector<std::string> unchanged; // files whose bytes must be as before ({S} expanded)
  std::string shell = "";             // shell commands before the executable (limits, env)
};

std::string expand(std::string s) {
  for (std::size_t at; (at = s.find("{S}")) != std::string::npos;)
    s.replace(at, 3, (scratch() / "bad").string());
  return s;
}

// The inputs the cases point at: a small NetCDF file (also under a .png name), an Isabel folder
// whose one file is a symlink loop, a FIFO, a link to /dev/null, a folder named like a picture,
// files that are not what their names say.
void prepare() {
  const fs::path d = scratch() / "bad";
  fs::remove_all(d);
  fs::create_directories(d / "loop");
  fs::create_directories(d / "picture.png");
  const std::string cdl = std::string(ATMO_SOURCE_DIR) + "/tests/data/netcdf/pressure.cdl";
  REQUIRE(std::system(("ncgen -k classic -o '" + (d / "grid.nc").string() + "' '" + cdl + "'")
                          .c_str()) == 0);
  fs::copy_file(d / "grid.nc", d / "grid.png");
  fs::create_symlink("QCLOUDf01.bin", d / "loop" / "QCLOUDf01.bin");
  // An Isabel folder whose grid file declares 4096³ points: 550 GB a step.
  fs::create_directories(d / "huge");
  std::ofstream(d / "huge" / "isabel-grid.txt") << "4096 4096 4096\n";
  std::ofstream(d / "huge" / "QCLOUDf01.bin") << "too short, and never read";
  REQUIRE(::mkfifo((d / "fifo.png").c_str(), 0600) == 0);
  fs::create_symlink("/dev/null", d / "null.png");
  std::ofstream(d / "notapng.png") << "this is not a PNG";
  std::ofstream(d / "random.nc") << "CDF\x01 and then nothing a reader can use";
  std::ofstream(d / "state.json") << "{ not json";
  std::ofstream(d / "bad_points.csv") << "lon,lat,alt_m\n1,2\n";
  std::ofstream(d / "state_method.json")
      << R"({"format": "atmoglobe view state", "version": 1, "camera": {"lon_deg": -75,
            "lat_deg": 30, "range_km": 3000}, "quality": {"method": "sideways"}})";
  std::ofstream(d / "tf.json") << R"({"opacity": [[0, 2]]})";
  std::ofstream(d / "tf_x.json") << R"({"opacity": [[-0.5, 0], [1, 0.5]]})";
  std::ofstream(d / "lines.json") << R"({"type": "LineString", "coordinates": [[0, 0], [1, 1]]})";
  // Found by fuzzing (tests/fuzz/fuzz_view_state.cpp): a "format" (or "version") of another
  // type escaped the reader as nlohmann's exception and ended the program (std::terminate).
  std::ofstream(d / "state_format.json")
      << R"({"format": {"lon_deg": -75}, "version": 1, "camera": {"lon_deg": -75,
            "lat_deg": 30, "range_km": 3000}})";
  std::ofstream(d / "state_version.json")
      << R"({"format": "atmoglobe view state", "version": "one", "camera": {"lon_deg": -75,
            "lat_deg": 30, "range_km": 3000}})";
  // Found by fuzzing (tests/fuzz): a number no double holds escaped as nlohmann's exception.
  std::ofstream(d / "huge.geojson") << R"({"type": "Point", "coordinates": [5.5e5555, 1]})";
  // Found by fuzzing (tests/fuzz, fuzz_netcdf_classic): a classic header with two dimensions of
  // one name. Written here with a placeholder name, which is then overwritten in the header
  // ("lax" → "lat", the same length). NetCDF-C opens it; a variable of that name over the first
  // dimension read as the second's coordinates overran a buffer of the second's length.
  {
    std::ofstream(d / "dup.cdl") << R"(netcdf dup {
dimensions: lev = 2 ; lon = 2 ; lat = 3 ; lax = 2 ;
variables: double lev(lev) ; lev:units = "hPa" ; lev:positive = "down" ;
  double lon(lon) ; lon:units = "degrees_east" ;
  double lat(lat) ; lat:units = "degrees_north" ; float t(lev, lax, lon) ;
data: lev = 1000, 500 ; lon = 0, 1 ; lat = 0, 1, 2 ; t = 1, 2, 3, 4, 5, 6, 7, 8 ; })";
    REQUIRE(std::system(("ncgen -k classic -o '" + (d / "dup.nc").string() + "' '" +
                         (d / "dup.cdl").string() + "'").c_str()) == 0);
    std::fstream f(d / "dup.nc", std::ios::in | std::ios::out | std::ios::binary);
    std::string bytes(std::size_t(fs::file_size(d / "dup.nc")), '\0');
    f.read(bytes.data(), std::streamsize(bytes.size()));
    const auto at = bytes.find("lax");
    REQUIRE(at != std::string::npos);
    f.seekp(std::streamoff(at));
    f.write("lat", 3);
  }
  const std::string wrf = std::string(ATMO_SOURCE_DIR) + "/tests/data/netcdf/wrf_bad_stagger.cdl";
  REQUIRE(std::system(("ncgen -k nc4 -o '" + (d / "wrf_bad_stagger.nc").string() + "' '" + wrf +
                       "'").c_str()) == 0);
  // Found by fuzzing (tests/fuzz, fuzz_netcdf_classic): a classic record count of all ones
  // ("streaming"), which NetCDF-C reads as 4 294 967 295 records; the WRF reader then sized its
  // time axis by it (an 81 GB allocation). Record count 1 overwritten (bytes 4–7).
  {
    REQUIRE(std::system(("ncgen -k classic -o '" + (d / "streaming.nc").string() + "' '" + wrf +
                         "'").c_str()) == 0);
    std::fstream f(d / "streaming.nc", std::ios::in | std::ios::out | std::ios::binary);
    f.seekp(4);
    f.write("\xff\xff\xff\xff", 4);
  }
}

// A small synthetic storm: every case answers in well under a second.
const std::string kGrid = " --grid 20x20x6 --log-level error";

const std::vector<Case>& catalogue() {
  static const std::vector<Case> cases = {
      // Outputs that must not destroy anything.
      {"output is a FIFO", "render --out {S}/fifo.png" + kGrid, 2, "not a regular file", {}, {}},
      {"output is a link to a device", "render --out {S}/null.png" + kGrid, 2,
       "not a regular file", {}, {}},
      {"output is a folder", "render --out {S}/picture.png" + kGrid, 2, "is a folder", {}, {}},
      {"output is the input", "render {S}/grid.png --out {S}/grid.png --log-level error", 2,
       "is an input of this command", {}, {"{S}/grid.png"}},
      {"two outputs are one file", "render --out {S}/x.png --stats {S}/x.png" + kGrid, 2,
       "expected a file name ending in .json", {"{S}/x.png"}, {}},
      {"an output over another option's input",
       "render --out {S}/y.png --stats {S}/lines.json --overlay {S}/lines.json" + kGrid, 2,
       "is an input of this command", {"{S}/y.png"}, {"{S}/lines.json"}},
      {"two outputs one file",
       "view --frames 1 --save-state {S}/v.json --stats {S}/v.json" + kGrid, 2,
       "is also the file of --save-state", {"{S}/v.json"}, {}},
      {"picture under another format's name", "render --out {S}/x.jpg" + kGrid, 2,
       "ending in .png", {"{S}/x.jpg"}, {}},
      {"empty output name", "render --out ''" + kGrid, 2, "expected a file name", {}, {}},
      {"output folder missing", "render --out {S}/no/such/x.png" + kGrid, 2, "does not exist", {},
       {}},
      {"screenshot and state into one file",
       "view --frames 1 --screenshot {S}/s.png --save-state {S}/s.png" + kGrid, 2,
       "ending in .json", {"{S}/s.png"}, {}},
      {"screenshot under another name", "view --frames 1 --screenshot {S}/s.json" + kGrid, 2,
       "ending in .png", {"{S}/s.json"}, {}},
      {"bad --compare leaves no picture", "render --out {S}/c.png --compare {S}/notapng.png" + kGrid,
       1, "--compare", {"{S}/c.png"}, {"{S}/notapng.png"}},
      // Values out of their range (exit 2, the option named).
      {"heading beyond any sense", "render --out {S}/h.png --camera 0,0,1000,1e308,-90" + kGrid, 2,
       "heading", {"{S}/h.png"}, {}},
      {"longitude beyond any sense", "render --out {S}/h.png --camera 1e300,0,1000" + kGrid, 2,
       "longitude", {"{S}/h.png"}, {}},
      {"time past the last step", "render --out {S}/t.png --time 48" + kGrid, 2, "--time 48",
       {"{S}/t.png"}, {}},
      {"negative time", "render --out {S}/t.png --time -1" + kGrid, 2, "--time", {"{S}/t.png"}, {}},
      {"unknown transfer function", "render --out {S}/t.png --tf nosuchtf" + kGrid, 2, "--tf",
       {"{S}/t.png"}, {}},
      {"unknown variable", "render --out {S}/t.png --var NOSUCH" + kGrid, 2, "--var",
       {"{S}/t.png"}, {}},
      {"exaggeration zero", "render --out {S}/t.png --vscale 0" + kGrid, 2, "--vscale", {}, {}},
      {"exaggeration huge", "render --out {S}/t.png --vscale 1e9" + kGrid, 2, "--vscale", {}, {}},
      {"picture of no pixels", "render --out {S}/t.png --size 0x10" + kGrid, 2, "--size", {}, {}},
      {"no samples", "render --out {S}/t.png --method paper --samples 0" + kGrid, 2, "--samples",
       {}, {}},
      {"step too long", "render --out {S}/t.png --step 100" + kGrid, 2, "--step", {}, {}},
      {"level not a number", "render --out {S}/t.png --level fine" + kGrid, 2,
       "--level 'fine': expected auto, bricks or 0 .. 12", {}, {}},
      {"level past the coarsest", "render --out {S}/t.png --level 13" + kGrid, 2,
       "--level '13': expected auto, bricks or 0 .. 12", {}, {}},
      {"pixel error of nothing", "render --out {S}/t.png --pixel-error 0" + kGrid, 2,
       "--pixel-error 0: expected 0.1 .. 64 pixels", {}, {}},
      {"pixel error not a number", "render --out {S}/t.png --pixel-error nan" + kGrid, 2,
       "--pixel-error", {}, {}},
      {"range reversed", "render --out {S}/t.png --range 5,1" + kGrid, 2, "--range", {}, {}},
      {"extent of three numbers", "render --out {S}/t.png --extent 1,2,3" + kGrid, 2, "--extent",
       {}, {}},
      {"unknown layer", "render --out {S}/t.png --layers volume,nosuch" + kGrid, 2, "nosuch", {},
       {}},
      {"unknown texture format", "render --out {S}/t.png --format r12" + kGrid, 2, "--format", {},
       {}},
      {"unknown method", "render --out {S}/t.png --method fast" + kGrid, 2, "--method", {}, {}},
      {"unknown renderer", "render --out {S}/t.png --renderer cpu" + kGrid, 2, "--renderer", {},
       {}},
      {"a mistyped command", "rendr --out {S}/t.png", 2, "unknown command 'rendr'",
       {"{S}/t.png"}, {}},
      {"an option's value missing", "render --vscale --out {S}/t.png" + kGrid, 2,
       "--vscale '--out': expected a value, not an option", {"{S}/t.png"}, {}},
      {"a string option's value missing", "render --camera --out {S}/t.png" + kGrid, 2,
       "--camera '--out': expected a value, not an option", {"{S}/t.png"}, {}},
      {"an empty variable list", "make-isabel --out {S}/mkv --vars ''" + kGrid, 2,
       "--vars '': an empty name", {"{S}/mkv"}, {}},
      {"a list with an empty name", "make-isabel --out {S}/mkv --vars QCLOUD,,W" + kGrid, 2,
       "--vars 'QCLOUD,,W': an empty name", {"{S}/mkv"}, {}},
      {"a wrong value in a state file", "render --out {S}/t.png --state {S}/state_method.json" + kGrid,
       2, "--state .*state_method.json: its value for --method is wrong", {"{S}/t.png"},
       {"{S}/state_method.json"}},
      {"probe with no point", "probe synthetic:isabel" + kGrid, 2, "--at LON,LAT,ALT_M", {}, {}},
      {"probe point of two numbers", "probe synthetic:isabel --at 1,2" + kGrid, 2,
       "--at '1,2': expected LON,LAT,ALT_M", {}, {}},
      {"probe latitude beyond the pole", "probe synthetic:isabel --at 0,95,0" + kGrid, 2,
       "latitude 95", {}, {}},
      {"probe points file missing", "probe synthetic:isabel --points {S}/nosuch.csv" + kGrid, 1,
       "nosuch.csv: cannot open", {}, {}},
      {"probe points file with a bad line",
       "probe synthetic:isabel --points {S}/bad_points.csv" + kGrid, 1, "bad_points.csv line 2",
       {}, {"{S}/bad_points.csv"}},
      {"probe of an unknown variable", "probe synthetic:isabel --var NOSUCH --at 0,0,0" + kGrid, 2,
       "NOSUCH", {}, {}},
      {"an option given twice", "render --out {S}/t.png --vscale 2 --vscale 3" + kGrid, 2,
       "^atmoglobe render: error: --vscale: given 2 times; expected it once", {"{S}/t.png"}, {}},
      {"an output given twice", "render --out {S}/t.png --out {S}/u.png" + kGrid, 2,
       "--out: given 2 times; expected it once", {"{S}/t.png", "{S}/u.png"}, {}},
      {"a number that is not one", "render --out {S}/t.png --samples x" + kGrid, 2,
       "--samples 'x': expected a number", {"{S}/t.png"}, {}},
      {"grid too large to hold a step", "info synthetic:isabel --grid 4096x4096x4096", 2, "--grid",
       {}, {}},
      {"grid too large, make-isabel writes nothing",
       "make-isabel --out {S}/mk --grid 4096x4096x4096", 2, "--grid", {"{S}/mk/isabel-grid.txt"},
       {}},
      {"grid of one point", "info synthetic:isabel --grid 1x10x10", 2, "--grid", {}, {}},
      // The largest picture the options allow, against a 4 GB budget (a machine of 16 GB):
      // refused before anything is allocated, where it ran 13 s to 3.2 GB and failed in GL.
      {"a picture whose buffers exceed the memory", "render --out {S}/big.png --size 16384x16384" + kGrid,
       2, "--size 16384x16384: the frame needs 20.40 GB of buffers, more than the memory budget",
       {"{S}/big.png"}, {}, "ATMOGLOBE_MEMORY_BUDGET_BYTES=4000000000"},
      {"a recording whose supersampled frames exceed the memory",
       "record " + std::string(ATMO_SOURCE_DIR) + "/assets/paths/isabel_eye.json --out {S}/recbig "
       "--size 4096x4096 --supersample 4" + kGrid,
       2, "--size times --supersample 16384x16384: the frame needs", {"{S}/recbig"}, {},
       "ATMOGLOBE_MEMORY_BUDGET_BYTES=4000000000"},
      {"bench label unknown", "bench --out {S}/bench --only nosuch/1" + kGrid, 2, "nosuch",
       {"{S}/bench"}, {}},
      // Bad data and missing files (exit 1, the file named).
      {"no such file", "info {S}/nosuch.nc", 1, "nosuch.nc", {}, {}},
      {"not a NetCDF file", "info {S}/random.nc", 1, "random.nc", {}, {}},
      {"bench with a workload its suite does not have",
       "bench --suite fig13 --workloads nope --out {S}/bench_w --log-level error", 2,
       "--workloads: no workload 'nope' in --suite fig13 \\(expected one of: ", {"{S}/bench_w"}, {}},
      {"a classic header whose record count is all ones (streaming)",
       "info {S}/streaming.nc --log-level error", 1,
       "streaming.nc: truncated: the header needs [0-9]+ bytes, the file has [0-9]+", {},
       {"{S}/streaming.nc"}},
      {"a classic header with two dimensions of one name", "info {S}/dup.nc --log-level error",
       1, "corrupt NetCDF header: two dimensions are named 'lat'", {}, {"{S}/dup.nc"}},
      {"an Isabel folder whose file is a symlink loop", "info {S}/loop", 1, "no Isabel files", {},
       {}},
      {"an Isabel folder whose grid's step exceeds the memory", "info {S}/huge", 1,
       "huge: one step of its 4096x4096x4096 grid needs 549.76 GB to read", {},
       {"{S}/huge/QCLOUDf01.bin"}},
      {"state file not JSON", "render --out {S}/t.png --state {S}/state.json" + kGrid, 1,
       "state.json", {"{S}/t.png"}, {"{S}/state.json"}},
      {"a state file whose format is not a string", "render --out {S}/t.png --state {S}/state_format.json" + kGrid, 1,
       "state_format.json: not an atmoglobe view state", {"{S}/t.png"}, {"{S}/state_format.json"}},
      {"a state file whose version is not a number", "render --out {S}/t.png --state {S}/state_version.json" + kGrid, 1,
       "state_version.json: unsupported version", {"{S}/t.png"}, {"{S}/state_version.json"}},
      {"transfer function out of range", "render --out {S}/t.png --tf {S}/tf.json" + kGrid, 1,
       "tf.json", {"{S}/t.png"}, {"{S}/tf.json"}},
      {"transfer function stop outside its range", "render --out {S}/t.png --tf {S}/tf_x.json" + kGrid,
       1, "x must lie in 0..1", {"{S}/t.png"}, {"{S}/tf_x.json"}},
      {"terrain file missing", "render --out {S}/t.png --terrain {S}/nosuch.nc" + kGrid, 1,
       "nosuch.nc", {"{S}/t.png"}, {}},
      {"imagery that is no raster", "render --out {S}/t.png --imagery {S}/state.json" + kGrid, 1,
       "--imagery .*state.json: not a raster GDAL can read", {"{S}/t.png"}, {"{S}/state.json"}},
      {"a DEM that is no raster", "render --out {S}/t.png --terrain {S}/state.json" + kGrid, 1,
       "--terrain .*state.json: not a raster GDAL can read", {"{S}/t.png"}, {"{S}/state.json"}},
      {"overlay not GeoJSON", "render --out {S}/t.png --overlay {S}/state.json" + kGrid, 1,
       "state.json", {"{S}/t.png"}, {"{S}/state.json"}},
      {"an overlay with a number no double holds",
       "render --out {S}/t.png --overlay {S}/huge.geojson" + kGrid, 1,
       "huge.geojson: not valid JSON: .*number overflow", {"{S}/t.png"}, {"{S}/huge.geojson"}},
      {"a WRF file whose staggered dimension is not its mass dimension + 1",
       "info {S}/wrf_bad_stagger.nc", 1,
       "dimension 'west_east_stag' has length 3; expected 4 \\(west_east \\+ 1\\)", {}, {}},
      {"a camera path file missing", "record {S}/nosuch.json --out {S}/rec" + kGrid, 1,
       "nosuch.json: cannot open", {"{S}/rec"}, {}},
      {"hours reversed", "make-isabel --out {S}/mks --steps 5-2" + kGrid, 2,
       "--steps '5-2': expected A-B", {"{S}/mks"}, {}},
      {"probe time past the last step", "probe synthetic:isabel --time 99 --at 0,0,0" + kGrid, 2,
       "--time 99", {}, {}},
      // A full disk, as a file-size limit (ulimit -f, in 512- or 1024-byte blocks: 1 or 2 MB,
      // against a 10 MB upper bound of the file): refused before anything is written, and,
      // with that check skipped, failing inside HDF5 when the file is closed, which crashed
      // at exit before (SIGSEGV after the error line). Either way the folder make-isabel made
      // is taken back.
      {"a NetCDF file larger than the process may write",
       "make-isabel --out {S}/nc1 --format nc --grid 100x100x40 --steps 1-3 --vars QCLOUD,U "
       "--log-level error",
       1, "needs up to [0-9.]+ MB, this process may write files of at most", {"{S}/nc1"},
       {}, "ulimit -f 2000; trap '' XFSZ;"},
      {"a disk that fills while the file is written",
       "make-isabel --out {S}/nc2 --format nc --grid 100x100x40 --steps 1-3 --vars QCLOUD,U "
       "--log-level error",
       1, "isabel.nc: cannot (finish|write)", {"{S}/nc2"}, {},
       "ulimit -f 2000; trap '' XFSZ; ATMOGLOBE_SKIP_SPACE_CHECK=1"},
  };
  return cases;
}

}  // namespace

TEST_CASE("the bad-input catalogue: one line, the promised exit code, nothing destroyed",
          "[cli][bad-inputs]") {
  prepare();
  const fs::path d = scratch() / "bad";
  for (const Case& c : catalogue()) {
    const std::string args = expand(c.args);
    INFO(c.what << ": atmoglobe " << args);
    std::vector<std::string> before;
    for (const auto& f : c.unchanged) before.push_back(slurp(expand(f)));
    const auto r = run(args, c.shell);
    INFO("exit " << r.code << ", stderr: " << r.err);
    CHECK(r.code == c.code);  // -1 would be a crash
    CHECK(lineCount(r.err) == 1);
    CHECK(std::regex_search(r.err, std::regex(c.pattern)));
    for (const auto& f : c.absent) CHECK_FALSE(fs::exists(expand(f)));
    for (std::size_t i = 0; i < c.unchanged.size(); ++i)
      CHECK(slurp(expand(c.unchanged[i])) == before[i]);
  }
  // The devices and special files are still what they were.
  CHECK(fs::is_fifo(d / "fifo.png"));
  CHECK(fs::is_character_file("/dev/null"));
  CHECK(fs::is_directory(d / "picture.png"));
  CHECK(catalogue().size() >= 60);
}

TEST_CASE("a grid beyond the GL's 3D texture limit: a picture draws a level within it, the "
          "benchmark refuses it before anything is uploaded",
          "[cli][bad-inputs]") {
  // The limit is lowered to 64 through the environment, so that the check is exercised on any
  // GL (llvmpipe's 2048, a GPU's 16384); without the check the upload failed with GL errors and
  // drew a picture without the volume (exit 0). A picture now draws the finest level within it
  // (data/levels.hpp: 80 points, 79 cells, become 41 at level 1); the benchmark measures the
  // grid it is given, so it still refuses it.
  prepare();
  const fs::path d = scratch() / "bad";
  const std::string env = "ATMOGLOBE_MAX_3D_TEXTURE_SIZE=64";
  const auto bench =
      run("bench --out '" + (d / "bigbench").string() + "' --quick --grid 80x8x4 --log-level error",
          env);
  INFO("exit " << bench.code << ", stderr: " << bench.err);
  CHECK(bench.code == 2);
  CHECK(lineCount(bench.err) == 1);
  CHECK(bench.err.find("--grid: the grid 80x8x4 exceeds this GPU's 3D texture limit of 64") !=
        std::string::npos);
  CHECK_FALSE(fs::exists(d / "bigbench"));  // a failed bench leaves no folder it made
  const fs::path stats = d / "g.json";
  const auto levelled = run("render --out '" + (d / "g.png").string() + "' --stats '" +
                                stats.string() + "' --grid 80x8x4 --log-level error",
                            env);
  INFO("exit " << levelled.code << ", stderr: " << levelled.err);
  REQUIRE(levelled.code == 0);
  const std::string json = slurp(stats);
  CHECK(json.find("\"level\": 1") != std::string::npos);
  CHECK(json.find("\"finest_fitting\": 1") != std::string::npos);
  // Asked for the file's level, the GL's limit refuses it, and nothing is written.
  fs::remove(d / "g.png");
  const auto forced = run("render --out '" + (d / "g.png").string() +
                              "' --grid 80x8x4 --level 0 --log-level error",
                          env);
  CHECK(forced.code == 2);
  CHECK(forced.err.find("exceeds this GPU's 3D texture limit of 64") != std::string::npos);
  CHECK_FALSE(fs::exists(d / "g.png"));
  // Within the limit, the same grid draws at its own level.
  const auto ok = run("render --out '" + (d / "g.png").string() +
                      "' --grid 60x8x4 --log-level error", env);
  CHECK(ok.code == 0);
}

TEST_CASE("netCDF-4 files on which HDF5 crashes or loops are refused, not fatal",
          "[cli][bad-inputs]") {
  // One byte of an ncgen'd netCDF-4 file flipped (offsets 2073 and 2072 of the global heap's
  // neighbourhood): ncdump dies with SIGSEGV on the first and never finishes the second, and so
  // did atmoglobe (exit 139, and a hang). The probe reads the metadata in a child first; its
  // limit is lowered here so that the looping file costs 3 s, not 20.
  const std::string dir = std::string(ATMO_SOURCE_DIR) + "/tests/data/netcdf/";
  for (const char* file : {"hdf5_metadata_crash.nc", "hdf5_metadata_loop.nc"}) {
    INFO(file);
    const auto r = run("info '" + dir + file + "'", "ATMOGLOBE_NETCDF4_PROBE_SECONDS=3");
    INFO("exit " << r.code << ", stderr: " << r.err);
    CHECK(r.code == 1);  // -1: the process itself crashed
    CHECK(lineCount(r.err) == 1);
    CHECK(r.err.find("corrupt netCDF-4 file") != std::string::npos);
  }
}
