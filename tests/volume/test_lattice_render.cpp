// Grids on a cone's lattice (geo/lattice.hpp: Lambert conformal, polar stereographic) drawn by
// the ray caster, its isosurfaces, a slice and a curtain against the CPU double-precision
// reference, which takes every point to the lattice through the projection in double
// (engine/reference/src/reference_renderer.cpp). The GPU does it in float
// (shaders/common_volume.glsl, latticeLocate). The bar of the hard cases
// (tests/volume/test_hard_cases.cpp): over the pixels the data covers, 8-bit, RMSE ≤ 0.5, no
// pixel off by more than 8.
#include <catch2/catch.hpp>

#include "atmoglobe/volume/isosurface.hpp"
#include "atmoglobe/volume/volume_source.hpp"
#include "comparison_scene.hpp"
#include "headless.hpp"
#include "lattice_dataset.hpp"

using namespace atmo;

namespace {

volume::LoadedVolume load(const geo::MapProjection& projection, double lon, double lat,
                          const std::optional<volume::SliceRequest>& slice = {},
                          const std::optional<volume::SectionRequest>& section = {}) {
  std::shared_ptr<const data::Dataset> d =
      std::make_shared<test::LatticeStorm>(projection, lon, lat, 2400.0, 1900.0, 97, 77, 31);
  volume::VolumeRequest r;
  r.variable = "q";
  r.slice = slice;
  r.section = section;
  auto v = volume::loadVolume(d, r);
  INFO((v ? std::string() : v.error().message));
  REQUIRE(v.ok());
  REQUIRE(v->placement.lattice.has_value());
  return std::move(v.value());
}

// The hard cases' function over the storm's range, clear below 0.15 of it, and their bar.
void check(const std::string& name, const volume::LoadedVolume& v, double k, const geo::LookAt& look) {
  test::checkHardCase("lattice " + name, v, k, look, test::hardCaseTransfer(0.0, 1.2, 0.15));
}

geo::MapProjection lambert(double t1, double t2, double standLon) {
  return geo::MapProjection::lambert(geo::radians(t1), geo::radians(t2), geo::radians(standLon)).value();
}

}  // namespace

TEST_CASE("a Lambert lattice across 60° N against the reference: from above, oblique at "
          "k = 20, isosurfaces, a slice and a curtain",
          "[volume][reference][lattice]") {
  // True latitudes 50° and 70°, standard longitude 10° E; the domain's middle at 25° E, 60° N:
  // its lines are turned 8° from the meridians there and curve across the parallels.
  const auto storm = load(lambert(50.0, 70.0, 10.0), 25.0, 60.0);
  check("from above", storm, 1.0, geo::LookAt::fromDegrees(25.0, 60.0, 3800, 0, -90).value());
  check("oblique k = 20", storm, 20.0, geo::LookAt::fromDegrees(22.0, 58.0, 2000, 35, -35).value());
  auto iso = storm;
  iso.rayCast.iso.surfaces = volume::parseIsoList("0.5:white,0.8:orange").value();
  check("isosurfaces k = 10", iso, 10.0, geo::LookAt::fromDegrees(24.0, 59.0, 2400, -20, -45).value());
  volume::SliceRequest slice;
  slice.heightMeters = 6000.0;
  volume::SectionRequest section;
  section.points = volume::parseSectionPoints("--section", "12,55;38,65").value();
  check("a slice and a curtain k = 20", load(lambert(50.0, 70.0, 10.0), 25.0, 60.0, slice, section),
        20.0, geo::LookAt::fromDegrees(25.0, 57.0, 2600, 10, -40).value());
}

TEST_CASE("a polar stereographic lattice over the North Pole, and a southern Lambert one, "
          "against the reference",
          "[volume][reference][lattice]") {
  const auto polar = load(geo::MapProjection::polarStereographic(geo::radians(60.0),
                                                                 geo::radians(-45.0)).value(),
                          0.0, 90.0);
  REQUIRE(polar.placement.extent.northRadians() == Approx(geo::kPi / 2.0));
  check("over the pole", polar, 1.0, geo::LookAt::fromDegrees(0.0, 89.0, 4200, 0, -90).value());
  check("over the pole oblique k = 20", polar, 20.0,
        geo::LookAt::fromDegrees(60.0, 80.0, 2200, 200, -35).value());
  const auto south = load(lambert(-30.0, -60.0, 140.0), 150.0, -45.0);
  check("southern Lambert k = 10", south, 10.0,
        geo::LookAt::fromDegrees(150.0, -47.0, 2600, 10, -40).value());
}
