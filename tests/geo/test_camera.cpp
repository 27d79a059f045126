#include <catch2/catch.hpp>
#include <cmath>
#include <glm/geometric.hpp>

#include "atmoglobe/geo/camera.hpp"

using namespace atmo::geo;

TEST_CASE("look-at validation", "[geo][camera]") {
  REQUIRE(LookAt::fromDegrees(0, 45, 100).ok());
  REQUIRE_FALSE(LookAt::fromDegrees(0, 95, 100).ok());
  REQUIRE_FALSE(LookAt::fromDegrees(0, 45, 0).ok());
  REQUIRE_FALSE(LookAt::fromDegrees(0, 45, -5).ok());
  REQUIRE_FALSE(LookAt::fromDegrees(0, 45, 1e9).ok());
  REQUIRE_FALSE(LookAt::fromDegrees(0, 45, 100, 0, 10).ok());
  REQUIRE(LookAt::fromDegrees(0, 95, 100).error().message.find("latitude") != std::string::npos);
}

TEST_CASE("the camera sits at the range from its target at every scale", "[geo][camera]") {
  // 1 m … 20 000 km, straight down and oblique, at the equator, mid-latitude and the pole.
  for (double rangeKm : {0.001, 0.01, 1.0, 5.0, 100.0, 2000.0, 17832.0, 20000.0}) {
    for (double lat : {0.0, 32.7, 90.0}) {
      for (double pitch : {-90.0, -30.0, 0.0}) {
        const LookAt l = LookAt::fromDegrees(-72.5, lat, rangeKm, 30.0, pitch).value();
        const Camera c = Camera::fromLookAt(l, 640, 480);
        INFO("range " << rangeKm << " km, lat " << lat << ", pitch " << pitch);
        // Double precision: both ends lie ~6.4e6 m from the centre, where one ulp is 9.3e-10 m,
        // so the range is exact to ~1e-9 m (10 ulps: 1e-8 m) plus relative 1e-12.
        REQUIRE(glm::distance(c.positionMeters(), c.targetMeters()) ==
                Approx(rangeKm * 1000.0).epsilon(1e-12).margin(1e-8));
        // The target projects to the image centre to 1e-6 px in double...
        const glm::dvec3 px = c.projectToPixel(c.targetMeters());
        REQUIRE(px.x == Approx(320.0).margin(1e-6));
        REQUIRE(px.y == Approx(240.0).margin(1e-6));
        REQUIRE(px.z > 0.0);
        REQUIRE(px.z <= 1.0);
        // ...and through the camera-relative float matrix the GPU uses, to 0.01 px: the
        // relative position is formed in double, so float never sees Earth-scale numbers.
        const glm::vec4 clip = c.viewProjectionRelative() *
                               glm::vec4(glm::vec3(c.targetMeters() - c.positionMeters()), 1.0f);
        REQUIRE(double(clip.x / clip.w) == Approx(0.0).margin(0.01 / 320.0));
        REQUIRE(double(clip.y / clip.w) == Approx(0.0).margin(0.01 / 240.0));
        // The near plane is in front of the ground.
        REQUIRE(c.nearMeters() <= std::max(c.heightAboveSphereMeters(), 2e-3));
      }
    }
  }
}

TEST_CASE("heading and pitch orient the view", "[geo][camera]") {
  const Camera down = Camera::fromLookAt(LookAt::fromDegrees(10, 20, 1000).value(), 100, 100);
  const LocalFrame f = localFrame(radians(10), radians(20));
  REQUIRE(glm::dot(down.forward(), -f.up) == Approx(1.0));
  REQUIRE(glm::dot(down.up(), f.north) == Approx(1.0));  // heading 0: north up
  const Camera east =
      Camera::fromLookAt(LookAt::fromDegrees(10, 20, 1000, 90, -90).value(), 100, 100);
  REQUIRE(glm::dot(east.up(), f.east) == Approx(1.0));  // heading 90: east up
  const Camera level =
      Camera::fromLookAt(LookAt::fromDegrees(10, 20, 1000, 0, 0).value(), 100, 100);
  REQUIRE(glm::dot(level.forward(), f.north) == Approx(1.0));
  REQUIRE(glm::dot(level.up(), f.up) == Approx(1.0));
}

TEST_CASE("reversed-Z float depth separates nearby surfaces at every range", "[geo][camera]") {
  // Two points 0.1 % apart in distance must get different float depths, nearer = larger.
  for (double rangeKm : {0.005, 1.0, 100.0, 17000.0}) {
    const Camera c = Camera::fromLookAt(LookAt::fromDegrees(0, 0, rangeKm).value(), 100, 100);
    const glm::dvec3 d = c.forward();
    const double r = rangeKm * 1000.0;
    const float nearDepth = float(c.projectToPixel(c.positionMeters() + r * d).z);
    const float farDepth = float(c.projectToPixel(c.positionMeters() + 1.001 * r * d).z);
    INFO("range " << rangeKm << " km");
    REQUIRE(nearDepth > farDepth);
    REQUIRE(farDepth > 0.0f);
  }
}

TEST_CASE("ray directions match projection", "[geo][camera]") {
  const Camera c =
      Camera::fromLookAt(LookAt::fromDegrees(-72, 30, 3000, 20, -50).value(), 320, 240);
  for (auto [x, y] : {std::pair{0.5, 0.5}, std::pair{160.0, 120.0}, std::pair{300.25, 17.75}}) {
    const glm::dvec3 p = c.positionMeters() + 1.0e6 * c.rayDirection(x, y);
    const glm::dvec3 px = c.projectToPixel(p);
    REQUIRE(px.x == Approx(x).margin(1e-6));
    REQUIRE(px.y == Approx(y).margin(1e-6));
  }
}

TEST_CASE("stable sphere intersection near the surface and at grazing", "[geo][camera]") {
  // Camera 1 m above the surface looking straight down hits at 1 m.
  const glm::dvec3 o(kEarthRadiusMeters + 1.0, 0.0, 0.0);
  REQUIRE(intersectSphere(o, {-1, 0, 0}, kEarthRadiusMeters) == Approx(1.0).epsilon(1e-9));
  // Looking up from 1 m: miss.
  REQUIRE(intersectSphere(o, {1, 0, 0}, kEarthRadiusMeters) < 0.0);
  // From far away at the exact tangent the hit is at the tangent distance.
  const double h = 1.0e7;
  const glm::dvec3 far(kEarthRadiusMeters + h, 0, 0);
  const double tangent = std::sqrt((kEarthRadiusMeters + h) * (kEarthRadiusMeters + h) -
                                   kEarthRadiusMeters * kEarthRadiusMeters);
  const double angle = std::asin(kEarthRadiusMeters / (kEarthRadiusMeters + h));
  const glm::dvec3 dirInside(-std::cos(angle - 1e-9), std::sin(angle - 1e-9), 0);
  REQUIRE(intersectSphere(far, dirInside, kEarthRadiusMeters) == Approx(tangent).epsilon(1e-3));
  const glm::dvec3 dirOutside(-std::cos(angle + 1e-9), std::sin(angle + 1e-9), 0);
  REQUIRE(intersectSphere(far, dirOutside, kEarthRadiusMeters) < 0.0);
}

TEST_CASE("frameExtent looks straight down at the centre", "[geo][camera]") {
  const GeoExtent e = GeoExtent::fromDegrees(-83, 23.7, -62, 41.7).value();
  const LookAt l = frameExtent(e, radians(45.0), 4.0 / 3.0);
  REQUIRE(degrees(l.longitudeRadians) == Approx(-72.5));
  REQUIRE(degrees(l.latitudeRadians) == Approx(32.7));
  REQUIRE(l.pitchRadians == Approx(-0.5 * kPi));
  // The extent's height (2000 km) fills ~35 % of the view's height.
  const double visible = 2.0 * l.rangeMeters * std::tan(radians(22.5));
  REQUIRE(e.heightRadians() * kEarthRadiusMeters / visible == Approx(0.35).epsilon(0.01));
}

TEST_CASE("frameExtentIn puts the extent's centre in the middle of the columns given",
          "[geo][camera]") {
  // The storm's extent in a 1280×720 window whose left 456 columns a panel covers, from near
  // (the storm filling the part) to far (a global extent): the centre within a pixel of the
  // part's middle column and on the middle row, the range as frameExtent's for the part's
  // aspect.
  for (const auto& [w, s, e, n] :
       {std::array<double, 4>{-83, 23.7, -62, 41.7}, std::array<double, 4>{85.6, 29.0, 88.4, 30.9},
        std::array<double, 4>{-180, -80, 180, 80}}) {
    const GeoExtent extent = GeoExtent::fromDegrees(w, s, e, n).value();
    const LookAt l = frameExtentIn(extent, radians(45.0), 1280, 720, 456.0, 1280.0, 0.6);
    const Camera c = Camera::fromLookAt(l, 1280, 720, radians(45.0), 1.0);
    const glm::dvec3 p = c.projectToPixel(
        toCartesian({extent.centerLongitudeRadians(), extent.centerLatitudeRadians(), 0.0}));
    INFO(w << " " << s << ": centre drawn at " << p.x << ", " << p.y);
    if (extent.widthRadians() < 3.0) {
      CHECK(std::abs(p.x - 868.0) <= 1.0);
      CHECK(std::abs(p.y - 360.0) <= 40.0);  // the look-at slides along the screen's row
    } else {
      // A whole globe from 3 R: the centre as far right as the disc lets it go.
      CHECK(p.x > 640.0);
    }
    CHECK(l.rangeMeters == Approx(frameExtent(extent, radians(45.0), 824.0 / 720.0, 0.6).rangeMeters));
  }
}

TEST_CASE("groundAt: the sea-level point under a pixel, none in the sky", "[geo][camera]") {
  const Camera c = Camera::fromLookAt(LookAt::fromDegrees(-75.0, 35.0, 2000.0).value(),
                                                640, 360, radians(45.0));
  // The middle looks at the target: within 1 m (the pixel centre is the image's centre).
  const auto middle = c.groundAt(320.0, 180.0);
  REQUIRE(middle);
  CHECK(glm::length(*middle - toCartesian(Cartographic::fromDegrees(-75.0, 35.0))) < 1.0);
  CHECK(std::abs(glm::length(*middle) - kEarthRadiusMeters) < 1e-6 * kEarthRadiusMeters);
  // From 20 000 km up the globe is a disc in the middle: the corners are sky.
  const Camera far = Camera::fromLookAt(LookAt::fromDegrees(0.0, 0.0, 20000.0).value(),
                                                  640, 360, radians(45.0));
  CHECK_FALSE(far.groundAt(0.0, 0.0));
  CHECK(far.groundAt(320.0, 180.0));
}
