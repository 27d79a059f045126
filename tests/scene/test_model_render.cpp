// glTF models in the G-buffer, headless: a box of known size at a known place covers exactly
// the pixels the camera's projection of its corners says (its screen box within 1 px), at
// k = 1 and 20; the volume stops at it.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <limits>

#include "atmoglobe/geo/earth.hpp"
#include "atmoglobe/gl/debug.hpp"
#include "atmoglobe/globe/model.hpp"
#include "atmoglobe/scene/renderer.hpp"
#include "gltf.hpp"
#include "headless.hpp"
#include "scene_renderer.hpp"

using namespace atmo;

namespace {

using test::renderer;

bool isBox(const std::uint8_t* p) { return p[0] > p[1] + 40 && p[0] > p[2] + 40; }

struct ScreenBox {
  double x0 = std::numeric_limits<double>::infinity(), y0 = x0, x1 = -x0, y1 = -x0;
};

}  // namespace

TEST_CASE("a glTF box covers the pixels its corners project to, at k = 1 and 20", "[scene][model]") {
  // 20 × 8 × 12 km (east–west, up, north–south), its base 3 km up over 75°W 35°N, heading 30°.
  test::BoxGltf box;
  box.halfX = 10000.0;
  box.height = 8000.0;
  box.halfZ = 6000.0;
  const auto path = test::writeBox(std::filesystem::temp_directory_path() / "atmoglobe_test_model_render", "box", box);
  auto model = globe::loadGltf(path.string());
  REQUIRE(model.ok());
  const globe::ModelPlacement place{-75.0, 35.0, 3000.0, 30.0, 0.0, 0.0, 1.0};
  renderer().setModels({{model.value(), place, true}});
  for (double k : {1.0, 20.0}) {
    geo::LookAt look;
    look.longitudeRadians = geo::radians(-75.0);
    look.latitudeRadians = geo::radians(35.0);
    look.rangeMeters = 250000.0;
    look.headingRadians = geo::radians(20.0);
    look.pitchRadians = geo::radians(-50.0);
    const geo::Camera camera = geo::Camera::fromLookAt(look, 320, 240, geo::radians(45.0), k);
    scene::FrameSettings settings;
    settings.layers = scene::Layers::parse("globe").value();
    settings.exaggeration = k;
    REQUIRE(renderer().render(camera, settings).ok());
    const io::Image img = renderer().readOutput();
    ScreenBox drawn, projected;
    for (int y = 0; y < img.height; ++y)
      for (int x = 0; x < img.width; ++x)
        if (isBox(img.at(x, y))) {
          drawn.x0 = std::min(drawn.x0, double(x));
          drawn.y0 = std::min(drawn.y0, double(y));
          drawn.x1 = std::max(drawn.x1, double(x + 1));
          drawn.y1 = std::max(drawn.y1, double(y + 1));
        }
    const glm::dmat4 m = globe::modelToScene(place, k);
    for (int i = 0; i < 8; ++i) {
      const glm::dvec3 corner{(i & 1) ? box.halfX : -box.halfX, (i & 2) ? box.height : 0.0,
                              (i & 4) ? box.halfZ : -box.halfZ};
      const glm::dvec3 px = camera.projectToPixel(glm::dvec3(m * glm::dvec4(corner, 1.0)));
      projected.x0 = std::min(projected.x0, px.x);
      projected.y0 = std::min(projected.y0, px.y);
      projected.x1 = std::max(projected.x1, px.x);
      projected.y1 = std::max(projected.y1, px.y);
    }
    INFO("k " << k << ": drawn " << drawn.x0 << ".." << drawn.x1 << " x " << drawn.y0 << ".."
              << drawn.y1 << ", projected " << projected.x0 << ".." << projected.x1 << " x "
              << projected.y0 << ".." << projected.y1);
    // A pixel is drawn where its centre is inside: each edge within 1 px of the projection.
    CHECK(projected.x1 - projected.x0 > 20.0);
    CHECK(std::abs(drawn.x0 - projected.x0) <= 1.0);
    CHECK(std::abs(drawn.x1 - projected.x1) <= 1.0);
    CHECK(std::abs(drawn.y0 - projected.y0) <= 1.0);
    CHECK(std::abs(drawn.y1 - projected.y1) <= 1.0);
    CHECK(renderer().modelTrianglesDrawn() == 12);
  }
  renderer().setModels({});
  REQUIRE(gl::debugErrorCount() == 0);
}

TEST_CASE("a small model far away spans at least its minimum pixels", "[scene][model]") {
  // A 100 m cube seen from 3000 km: under a pixel true to scale; with a 24-pixel minimum its
  // bounding sphere spans 24 px, so its drawn box is 24/sqrt(3) = 14 px across or more (a cube
  // seen along a face; its diagonal is the sphere's diameter).
  test::BoxGltf box;
  box.halfX = box.halfZ = 50.0;
  box.height = 100.0;
  const auto path = test::writeBox(std::filesystem::temp_directory_path() / "atmoglobe_test_model_render", "small", box);
  auto model = globe::loadGltf(path.string());
  REQUIRE(model.ok());
  const geo::Camera camera = geo::Camera::fromLookAt(
      geo::LookAt::fromDegrees(-75.0, 35.0, 3000.0).value(), 320, 240, geo::radians(45.0));
  scene::FrameSettings settings;
  settings.layers = scene::Layers::parse("globe").value();
  auto width = [&](double minimumPixels) {
    globe::ModelPlacement place{-75.0, 35.0, 0.0, 0.0, 0.0, 0.0, 1.0};
    place.minimumPixels = minimumPixels;
    renderer().setModels({{model.value(), place, true}});
    REQUIRE(renderer().render(camera, settings).ok());
    const io::Image img = renderer().readOutput();
    int x0 = img.width, x1 = -1;
    for (int y = 0; y < img.height; ++y)
      for (int x = 0; x < img.width; ++x)
        if (isBox(img.at(x, y))) x0 = std::min(x0, x), x1 = std::max(x1, x);
    return x1 >= x0 ? x1 - x0 + 1 : 0;
  };
  CHECK(width(0.0) <= 1);
  const int grown = width(24.0);
  CHECK(grown >= 13);
  CHECK(grown <= 26);
  renderer().setModels({});
}
