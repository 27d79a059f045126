// A grid about a rotated pole (CORDEX's layout) drawn by the ray caster, its isosurfaces, a
// slice and a curtain against the CPU double-precision reference, which locates every point in
// the grid's axes itself (engine/reference/src/reference_renderer.cpp). The bar of the hard
// cases (tests/volume/test_hard_cases.cpp): over the pixels the data covers, 8-bit, RMSE ≤ 0.5,
// no pixel off by more than 8. And the turn itself: the same field on a grid with no rotation,
// seen from a camera turned with it, is the same picture (the renderers see only the turn).
#include <catch2/catch.hpp>

#include "atmoglobe/volume/isosurface.hpp"
#include "atmoglobe/volume/volume_source.hpp"
#include "comparison_scene.hpp"
#include "headless.hpp"
#include "rotated_dataset.hpp"

using namespace atmo;

namespace {

volume::LoadedVolume load(bool rotated, const std::optional<volume::SliceRequest>& slice = {},
                          const std::optional<volume::SectionRequest>& section = {},
                          double lonOffset = 0.0) {
  std::shared_ptr<const data::Dataset> d =
      std::make_shared<test::RotatedStorm>(81, 65, 31, rotated, lonOffset);
  volume::VolumeRequest r;
  r.variable = "q";
  r.slice = slice;
  r.section = section;
  auto v = volume::loadVolume(d, r);
  INFO((v ? std::string() : v.error().message));
  REQUIRE(v.ok());
  return std::move(v.value());
}

// The hard cases' function over the storm's range, clear below 0.15 of it, and their bar.
void check(const std::string& name, const volume::LoadedVolume& v, double k, const geo::LookAt& look) {
  test::checkHardCase("rotated " + name, v, k, look, test::hardCaseTransfer(0.0, 1.2, 0.15));
}

}  // namespace

TEST_CASE("a rotated-pole grid against the reference: from above, oblique at k = 20, "
          "isosurfaces, a slice and a curtain",
          "[volume][reference][rotated]") {
  const auto storm = load(true);
  // Grid (0, 0) lies at 18° E, 50.75° N.
  check("from above", storm, 1.0, geo::LookAt::fromDegrees(18.0, 50.75, 3500, 0, -90).value());
  check("oblique k = 20", storm, 20.0, geo::LookAt::fromDegrees(15.0, 49.0, 1800, 35, -35).value());
  auto iso = storm;
  iso.rayCast.iso.surfaces = volume::parseIsoList("0.5:white,0.8:orange").value();
  check("isosurfaces k = 10", iso, 10.0, geo::LookAt::fromDegrees(14.0, 50.0, 2200, -20, -45).value());
  volume::SliceRequest slice;
  slice.heightMeters = 6000.0;
  volume::SectionRequest section;
  section.points = volume::parseSectionPoints("--section", "5,46;30,56").value();
  check("a slice and a curtain k = 20", load(true, slice, section), 20.0,
        geo::LookAt::fromDegrees(18.0, 48.0, 2500, 10, -40).value());
  // Across the grid's own ±180° (grid longitudes 170..190): grid (180, 0) lies opposite grid
  // (0, 0), at 162° W, 50.75° S.
  const auto seam = load(true, {}, {}, 180.0);
  REQUIRE(seam.placement.extent.crossesAntimeridian());
  check("across the grid's ±180° k = 20", seam, 20.0,
        geo::LookAt::fromDegrees(-162.0, -50.0, 2000, 20, -45).value());
}

TEST_CASE("the turn is the only difference: a rotated grid seen by a turned camera is the "
          "unrotated grid's picture",
          "[volume][rotated]") {
  const auto rotated = load(true), plain = load(false);
  const geo::GridRotation& turn = rotated.placement.rotation;
  // A camera looking at the plain grid (about the real North Pole, centred on 0° E, 0° N), and
  // the same camera turned into geographic axes by the rotated grid's turn: it sees the rotated
  // grid as the first sees the plain one.
  const geo::Camera plainCamera = geo::Camera::fromLookAt(
      geo::LookAt::fromDegrees(-2.0, 1.0, 1800, 30, -40).value(), 160, 120, geo::radians(45.0), 20.0);
  const geo::Camera turned = geo::Camera::fromPose(
      turn.earthOf(plainCamera.positionMeters()), turn.earthOf(plainCamera.forward()),
      turn.earthOf(plainCamera.up()), 160, 120, plainCamera.verticalFovRadians());
  const auto draw = [&](const volume::LoadedVolume& v, const geo::Camera& camera) {
    scene::Renderer& renderer = test::renderer();
    renderer.setVolume(v.steps, v.format, false);
    renderer.setTransferFunction(test::hardCaseTransfer(0.0, 1.2, 0.15));
    scene::FrameSettings frame;
    frame.layers = scene::Layers::parse("volume").value();
    frame.exaggeration = 20.0;
    frame.placement = v.placement;
    frame.rayCast = v.rayCast;
    REQUIRE(renderer.render(camera, frame).ok());
    return renderer.readOutput();
  };
  const io::Image a = draw(plain, plainCamera), b = draw(rotated, turned);
  const reference::ImageError e = reference::compare(b, a).value();
  INFO("rmse " << e.rmse << " max " << e.maxError);
  WARN("rotated grid, turned camera against the plain grid: rmse " << e.rmse << " max " << e.maxError);
  // The float turn of the ray (≈ 1e-7 relative) moves a sample by millimetres: a few pixels of
  // silhouette may change by a level or two, nothing more.
  CHECK(e.rmse <= 0.25);
  CHECK(e.maxError <= 4.0);
  // And the picture is not empty: the storm covers a good part of it.
  const io::Image empty = draw(plain, geo::Camera::fromLookAt(
      geo::LookAt::fromDegrees(120.0, 1.0, 1800, 30, -40).value(), 160, 120, geo::radians(45.0), 20.0));
  CHECK(reference::compare(a, empty).value().rmse > 5.0);
}
