// With no option but the file, `render` shows the data (issue 41's first check): the default
// variable, colours and range (volume/transfer_defaults.hpp) leave a real share of the picture
// changed by the volume, on the two WRF files in the tree and Debian's ECHAM5 and Levitus files.
#include <catch2/catch.hpp>

#include <filesystem>
#include <string>

#include "atmoglobe/io/image.hpp"
#include "cli.hpp"
#include "pixels.hpp"

namespace fs = std::filesystem;
using atmo::test::run;
using atmo::test::Run;
using atmo::test::scratch;

namespace {

// The share of pixels where the two pictures differ by more than 10 levels in a channel (4 %:
// beyond any rounding between two draws of the same scene, which are identical here).
double changedShare(const atmo::io::Image& a, const atmo::io::Image& b) {
  return atmo::test::differingShare(a, b, 10);
}

}  // namespace

TEST_CASE("render with no option but the file shows its data", "[cli][render][defaults]") {
  const std::string wrf = std::string(ATMO_SOURCE_DIR) + "/tests/data/wrf/";
  struct Case {
    std::string file;
    double least;  // the share measured in session 22, halved: what the defaults must keep
  };
  // Measured at 640x360 (docs/USER_GUIDE.md, "Your own file, with no options"): Lambert 2.1 %
  // (a small cloud at its first step, white over the bright plateau), Katrina 1.0 % (the
  // storm's core at its first step), ECHAM5 14.6 %, Levitus 13.9 %.
  const Case cases[] = {{wrf + "lambert_d01_cropped.nc", 0.010},
                        {wrf + "katrina_mercator_d02.nc", 0.005},
                        {"/usr/share/ncarg/data/nug/rectilinear_grid_3D.nc", 0.07},
                        {"/usr/share/ferret-vis/data/levitus_climatology.cdf", 0.07}};
  for (const Case& c : cases) {
    INFO(c.file);
    REQUIRE(fs::is_regular_file(c.file));  // scripts/deps.sh installs the Debian ones
    const fs::path with = scratch() / "defaults_with.png", without = scratch() / "defaults_without.png";
    const Run a = run("render '" + c.file + "' --size 640x360 --no-legend --log-level error --out '" +
                      with.string() + "'");
    REQUIRE(a.code == 0);
    const Run b = run("render '" + c.file +
                      "' --size 640x360 --log-level error --layers "
                      "globe,terrain,imagery,coastlines,borders,graticule,track --out '" +
                      without.string() + "'");
    REQUIRE(b.code == 0);
    const double share = changedShare(atmo::io::readImage(with).value(), atmo::io::readImage(without).value());
    INFO("changed " << 100.0 * share << " % of the pixels");
    CHECK(share >= c.least);
  }
}
