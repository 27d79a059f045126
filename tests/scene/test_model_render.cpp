// glTF models in the G-buffer, headless: a box of known size at a known place covers exactly
// the pixels the camera's projection of its corners says (its screen box within 1 px), at
// k = 1 and 20; the volume stops at it. A BLEND model is a translucent layer over what lies
// behind it.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>
#include <string>
#include <vector>

#include "atmoglobe/data/dataset.hpp"
#include "atmoglobe/geo/earth.hpp"
#include "atmoglobe/gl/debug.hpp"
#include "atmoglobe/globe/model.hpp"
#include "atmoglobe/globe/terrain.hpp"
#include "atmoglobe/scene/renderer.hpp"
#include "atmoglobe/volume/volume_source.hpp"
#include "gltf.hpp"
#include "headless.hpp"
#include "scene_renderer.hpp"

using namespace atmo;

namespace {

using test::renderer;

bool isBox(const std::uint8_t* p) { return p[0] > p[1] + 40 && p[0] > p[2] + 40; }

// @p box written as a .gltf under @p name and read back.
std::shared_ptr<const globe::Model> boxModel(const std::string& name, const test::BoxGltf& box) {
  const auto path = test::writeBox(std::filesystem::temp_directory_path() / "atmoglobe_test_model_render", name, box);
  auto model = globe::loadGltf(path.string());
  REQUIRE(model.ok());
  return model.value();
}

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
  const std::shared_ptr<const globe::Model> model = boxModel("box", box);
  const globe::ModelPlacement place{-75.0, 35.0, 3000.0, 30.0, 0.0, 0.0, 1.0};
  renderer().setModels({{model, place, true}});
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
  const std::shared_ptr<const globe::Model> model = boxModel("small", box);
  const geo::Camera camera = geo::Camera::fromLookAt(
      geo::LookAt::fromDegrees(-75.0, 35.0, 3000.0).value(), 320, 240, geo::radians(45.0));
  scene::FrameSettings settings;
  settings.layers = scene::Layers::parse("globe").value();
  auto width = [&](double minimumPixels) {
    globe::ModelPlacement place{-75.0, 35.0, 0.0, 0.0, 0.0, 0.0, 1.0};
    place.minimumPixels = minimumPixels;
    renderer().setModels({{model, place, true}});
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

namespace {

// A flat 80 × 80 km square (model +Y up), one colour, alphaMode @p mode at alpha @p alpha.
std::shared_ptr<const globe::Model> square(const std::string& name, const std::string& mode,
                                           double alpha) {
  test::BoxGltf quad;
  quad.colour = {0.1, 0.3, 0.9, alpha};
  quad.positions = {-40000.0f, 0.0f, -40000.0f, 40000.0f, 0.0f, -40000.0f,
                    40000.0f,  0.0f, 40000.0f,  -40000.0f, 0.0f, 40000.0f};
  quad.indices = {0, 1, 2, 0, 2, 3};
  const auto path = test::writeBox(std::filesystem::temp_directory_path() / "atmoglobe_test_model_render",
                                   name, quad, [&](nlohmann::json& j) {
                                     j["materials"][0]["alphaMode"] = mode;
                                   });
  auto model = globe::loadGltf(path.string());
  REQUIRE(model.ok());
  return model.value();
}

double srgbToLinear(std::uint8_t c) {
  const double v = double(c) / 255.0;
  return v <= 0.04045 ? v / 12.92 : std::pow((v + 0.055) / 1.055, 2.4);
}

}  // namespace

TEST_CASE("a BLEND model is a translucent layer: over what lies behind it, by its alpha", "[scene][model][translucent]") {
  // The square 30 km above the storm, seen from above: where it covers the picture, the
  // BLEND square's pixel is α·(the OPAQUE square's) + (1 − α)·(the picture without it), in
  // linear light, the volume and the globe behind it included (frame::TranslucentLayers, one
  // peel pass). The tolerance: three pictures' sRGB rounding, each within half a level, is
  // 2 levels after the linear blend is encoded again.
  scene::Renderer& r = renderer();
  data::OpenOptions small;
  small.syntheticGrid = data::GridSize{60, 60, 20};
  auto d = std::shared_ptr<const data::Dataset>(data::openDataset("synthetic:isabel", small).value());
  volume::VolumeRequest request;
  request.variable = "QCLOUD";
  request.time = 24.0;
  auto v = volume::loadVolume(d, request);
  REQUIRE(v.ok());
  r.setVolume(v->steps, v->format, false);
  r.setTransferFunction(v->transfer);
  const geo::Camera camera = geo::Camera::fromLookAt(
      geo::LookAt::fromDegrees(-74.5, 30.5, 400.0, 0.0, -80.0).value(), 160, 120, geo::radians(45.0), 5.0);
  scene::FrameSettings settings;
  settings.layers = scene::Layers::parse("globe,volume").value();
  settings.exaggeration = 5.0;
  settings.placement = v->placement;
  settings.rayCast = v->rayCast;
  const globe::ModelPlacement place{-74.5, 30.5, 30000.0, 0.0, 0.0, 0.0, 1.0};
  auto picture = [&](std::shared_ptr<const globe::Model> model) {
    r.setModels(model ? std::vector<globe::PlacedModel>{{model, place, true}}
                      : std::vector<globe::PlacedModel>{});
    REQUIRE(r.render(camera, settings).ok());
    return r.readOutput();
  };
  const io::Image behind = picture(nullptr);
  const io::Image opaque = picture(square("opaque_square", "OPAQUE", 1.0));
  REQUIRE(r.translucentLayersDrawn() == 0);
  const double alpha = 0.4;
  const io::Image blended = picture(square("blend_square", "BLEND", alpha));
  REQUIRE(r.translucentLayersDrawn() == frame::TranslucentLayers::kDefaultLayers);
  std::size_t covered = 0;
  double worst = 0.0;
  for (int y = 0; y < behind.height; ++y)
    for (int x = 0; x < behind.width; ++x) {
      const std::uint8_t *b = behind.at(x, y), *o = opaque.at(x, y), *m = blended.at(x, y);
      if (std::equal(b, b + 3, o)) continue;  // the square does not cover it
      ++covered;
      for (int c = 0; c < 3; ++c) {
        const double lin = alpha * srgbToLinear(o[c]) + (1.0 - alpha) * srgbToLinear(b[c]);
        const double expected = 255.0 * (lin <= 0.0031308 ? 12.92 * lin : 1.055 * std::pow(lin, 1.0 / 2.4) - 0.055);
        worst = std::max(worst, std::abs(expected - double(m[c])));
      }
    }
  INFO("covered " << covered << " px, worst " << worst << " levels");
  CHECK(covered >= 1500);
  CHECK(worst <= 2.0);
  r.setModels({});
  REQUIRE(gl::debugErrorCount() == 0);
}

TEST_CASE("a model on the ground stands on the terrain drawn: a plateau, then the sea-level sphere",
          "[scene][model][terrain]") {
  // A 3 km plateau (a Gaussian 2° wide about 75°W 35°N, 0.1° cells). A box clamped to the ground
  // is drawn exactly as the same box placed at the terrain's height under it (bit for bit: the
  // same matrix), one 500 m above the ground as the box at that height + 500; with the
  // terrain layer off the ground is the sea-level sphere and both stand there.
  const auto terrain = globe::TerrainModel::build(
      globe::Heightfield::fromFunction(3600, 1800,
                                       [](double lon, double lat) {
                                         const double dx = geo::degrees(lon) + 75.0;
                                         const double dy = geo::degrees(lat) - 35.0;
                                         return 3000.0 * std::exp(-(dx * dx + dy * dy) / 4.0);
                                       }),
      false);
  renderer().setTerrain(terrain);
  test::BoxGltf box;
  box.halfX = box.halfZ = 8000.0;
  box.height = 4000.0;
  const std::shared_ptr<const globe::Model> model = boxModel("ground", box);
  const double k = 5.0;
  const geo::Camera camera = geo::Camera::fromLookAt(
      geo::LookAt::fromDegrees(-75.0, 35.0, 200.0, 30.0, -40.0).value(), 320, 240,
      geo::radians(45.0), k);
  auto maxDifference = [](const io::Image& a, const io::Image& b) {
    int worst = 0;
    for (std::size_t i = 0; i < a.rgba.size(); ++i) worst = std::max(worst, std::abs(int(a.rgba[i]) - int(b.rgba[i])));
    return double(worst);
  };
  auto picture = [&](const globe::ModelPlacement& p, const std::string& layers) {
    renderer().setModels({{model, p, true}});
    scene::FrameSettings settings;
    settings.layers = scene::Layers::parse(layers).value();
    settings.exaggeration = k;
    REQUIRE(renderer().render(camera, settings).ok());
    return renderer().readOutput();
  };
  globe::ModelPlacement ground{-75.3, 35.2, 0.0, 20.0, 0.0, 0.0, 1.0};
  ground.height = globe::HeightReference::Ground;
  globe::ModelPlacement above = ground;
  above.height = globe::HeightReference::AboveGround;
  above.altitudeMeters = 500.0;
  // The DEM's value there, as the renderer samples it (about 2.9 km).
  const double h = terrain->heightfield().sample(geo::radians(-75.3), geo::radians(35.2));
  CHECK(h > 2800.0);
  globe::ModelPlacement at = ground;
  at.height = globe::HeightReference::Sea;
  at.altitudeMeters = h;
  const io::Image onGround = picture(ground, "globe,terrain");
  CHECK(maxDifference(onGround, picture(at, "globe,terrain")) == 0.0);
  at.altitudeMeters = h + 500.0;
  const io::Image raised = picture(above, "globe,terrain");
  CHECK(maxDifference(raised, picture(at, "globe,terrain")) == 0.0);
  CHECK(maxDifference(raised, onGround) > 0.0);  // 500 m·k apart
  // No terrain drawn: at sea level (the box at 0 m), and not at the plateau's height.
  at.altitudeMeters = 0.0;
  const io::Image flat = picture(ground, "globe");
  CHECK(maxDifference(flat, picture(at, "globe")) == 0.0);
  at.altitudeMeters = h;
  CHECK(maxDifference(flat, picture(at, "globe")) > 0.0);
  renderer().setModels({});
  renderer().setTerrain(nullptr);
  REQUIRE(gl::debugErrorCount() == 0);
}

TEST_CASE("far away a model is drawn from a coarser level, its picture the full model's within a pixel",
          "[scene][model]") {
  // Khronos' 2CylinderEngine (121 496 triangles), 50 km across (scale 60): its levels halve
  // the triangles or better and keep the model's own vertices (vertex clustering). Seen from
  // 500 km it is ~25 px across: a level is drawn whose cells' diagonal spans under a pixel, so
  // its silhouette is the full model's but for pixels along its edge (each vertex moved under
  // a pixel). Inside it, which of the engine's overlapping parts is in front of a pixel may
  // change (parts within a pixel of each other): colours there are not compared. Close up, the
  // full model is drawn.
  const std::string file = "/usr/share/assimp/models/glTF2/2CylinderEngine-glTF-Binary/2CylinderEngine.glb";
  auto loaded = globe::loadGltf(file);
  REQUIRE(loaded.ok());
  const std::shared_ptr<const globe::Model> model = loaded.value();
  REQUIRE_FALSE(model->levels.empty());
  std::size_t previous = model->triangles;
  for (const globe::ModelLevel& level : model->levels) {
    CHECK(level.triangles * 2 <= previous);
    previous = level.triangles;
  }
  auto full = std::make_shared<globe::Model>(*model);
  full->levels.clear();
  const globe::ModelPlacement place{-75.0, 35.0, 20000.0, 30.0, 0.0, 0.0, 60.0};
  scene::FrameSettings settings;
  settings.layers = scene::Layers::parse("globe").value();
  auto picture = [&](const std::shared_ptr<const globe::Model>& m, double rangeKm) {
    renderer().setModels({{m, place, true}});
    const geo::Camera camera = geo::Camera::fromLookAt(
        geo::LookAt::fromDegrees(-75.0, 35.0, rangeKm, 0.0, -60.0).value(), 320, 240, geo::radians(45.0));
    REQUIRE(renderer().render(camera, settings).ok());
    return std::pair{renderer().readOutput(), renderer().modelTrianglesDrawn()};
  };
  const auto [coarse, coarseTriangles] = picture(model, 500.0);
  const auto [fine, fineTriangles] = picture(full, 500.0);
  CHECK(fineTriangles == model->triangles);
  CHECK(coarseTriangles * 4 <= fineTriangles);
  // Its silhouette: the pixels each picture's model covers (differs from the empty view).
  std::size_t covered = 0, either = 0;
  const io::Image empty = picture(nullptr, 500.0).first;
  for (std::size_t i = 0; i < fine.rgba.size(); i += 4) {
    bool inFine = false, inCoarse = false;
    for (std::size_t c = 0; c < 3; ++c) {
      inFine = inFine || fine.rgba[i + c] != empty.rgba[i + c];
      inCoarse = inCoarse || coarse.rgba[i + c] != empty.rgba[i + c];
    }
    covered += inFine ? 1 : 0;
    either += inFine != inCoarse ? 1 : 0;
  }
  INFO(coarseTriangles << " of " << fineTriangles << " triangles; " << either << " of " << covered
                       << " silhouette pixels differ");
  CHECK(covered >= 150);
  CHECK(either * 10 <= covered);
  WARN("2CylinderEngine from 500 km: " << coarseTriangles << " of " << fineTriangles
       << " triangles, " << either << " of " << covered << " covered pixels in one silhouette only");
  // Close up (the model fills much of the view) the full model.
  CHECK(picture(model, 120.0).second == model->triangles);
  renderer().setModels({});
  REQUIRE(gl::debugErrorCount() == 0);
}
