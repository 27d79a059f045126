// The globe's terrain in the G-buffer against the volume, headless, with known geometry: a ridge
// in front of the volume hides exactly the pixels where it is nearer than the ray's entry;
// terrain inside the volume cuts rays at the surface (optical depth in proportion to the path
// left); terrain and volume scale together with k; no crack between tiles shows the sky.
#include <catch2/catch.hpp>
#include <algorithm>
#include <cmath>
#include <limits>
#include <glm/geometric.hpp>

#include "atmoglobe/geo/earth.hpp"
#include "atmoglobe/globe/sphere_pass.hpp"
#include "atmoglobe/scene/renderer.hpp"
#include "headless.hpp"
#include "scene_renderer.hpp"

using namespace atmo;

namespace {

constexpr int kW = 160, kH = 100;

using test::renderer;

// A uniform volume: every voxel 1 (one corner voxel 0 so the value range is 0…1), drawn with a
// constant, light opacity so no ray saturates and optical depth is proportional to path length.
void setUniformVolume(scene::FrameSettings& frame, const geo::GeoExtent& extent, double top) {
  data::Field f{24, 24, 12, std::vector<float>(24 * 24 * 12, 1.0f)};
  f.values[0] = 0.0f;
  auto prepared = volume::PreparedVolume::prepare(f, "uniform");
  REQUIRE(prepared.ok());
  auto vol = std::make_shared<const volume::PreparedVolume>(std::move(prepared.value()));
  renderer().setVolume({vol, nullptr, 0.0}, volume::TextureFormat::R32F, false);
  renderer().setTransferFunction(volume::TransferFunction::fromStops(
      {{0.0, 1.0, 1.0, 1.0}, {1.0, 1.0, 1.0, 1.0}}, {{0.0, 0.0}, {0.5, 0.03}, {1.0, 0.03}}, 0.0,
      1.0));
  frame.placement.extent = extent;
  frame.placement.bottomMeters = 0.0;
  frame.placement.topMeters = top;
  frame.placement.nx = 24;
  frame.placement.ny = 24;
  frame.placement.nz = 12;
  frame.rayCast.earlyTermination = false;
}

struct Frame {
  std::vector<float> surface, entry, exit, volume;
  geo::Camera camera;
};

// The ray caster's entry/exit depths as camera-relative points like the G-buffer's (w = 1
// where the mesh covers the pixel): depth z lies near / z along the view axis.
std::vector<float> points(const std::vector<float>& depth, const geo::Camera& camera,
                          float uncovered) {
  std::vector<float> out(depth.size() * 4, 0.0f);
  for (std::size_t px = 0; px < depth.size(); ++px) {
    if (depth[px] == uncovered) continue;
    const int x = int(px % std::size_t(camera.widthPx())), row = int(px / std::size_t(camera.widthPx()));
    const glm::dvec3 d = camera.rayDirection(x + 0.5, camera.heightPx() - row - 0.5);
    const glm::dvec3 q = d * (camera.nearMeters() / double(depth[px]) / glm::dot(d, camera.forward()));
    out[4 * px] = float(q.x);
    out[4 * px + 1] = float(q.y);
    out[4 * px + 2] = float(q.z);
    out[4 * px + 3] = 1.0f;
  }
  return out;
}

Frame draw(const geo::Camera& camera, const scene::FrameSettings& frame) {
  REQUIRE(renderer().render(camera, frame).ok());
  if (!frame.layers.has(scene::Layer::Volume))  // no ray cast: its targets hold nothing
    return {renderer().gbuffer().position().readRgbaFloat(), {}, {}, {}, camera};
  return {renderer().gbuffer().position().readRgbaFloat(),
          points(renderer().rayCaster().entry().readDepth(), camera, 0.0f),
          points(renderer().rayCaster().exit().readDepth(), camera, 1.0f),
          renderer().rayCaster().output().readRgbaFloat(), camera};
}

double dist(const std::vector<float>& t, std::size_t px) {
  return glm::length(glm::dvec3(t[4 * px], t[4 * px + 1], t[4 * px + 2]));
}
bool covered(const std::vector<float>& t, std::size_t px) { return t[4 * px + 3] > 0.5f; }
double alpha(const Frame& f, std::size_t px) { return double(f.volume[4 * px + 3]); }

std::shared_ptr<const globe::TerrainModel> model(const std::function<double(double, double)>& h) {
  // 0.1° cells: finer than every feature below.
  return globe::TerrainModel::build(globe::Heightfield::fromFunction(3600, 1800, h), false);
}

// A 6 km ridge along 79.6°W (a Gaussian 0.3° wide), west of kBox.
std::shared_ptr<const globe::TerrainModel> ridge() {
  return model([](double lon, double) {
    const double d = (geo::degrees(lon) + 79.6) / 0.3;
    return 6000.0 * std::exp(-d * d);
  });
}

scene::FrameSettings frameWith(const std::string& layers, double k) {
  scene::FrameSettings s;
  s.layers = scene::Layers::parse(layers).value();
  s.exaggeration = k;
  return s;
}

const geo::GeoExtent kBox = geo::GeoExtent::fromDegrees(-79.0, 33.0, -75.0, 37.0).value();

// The uniform volume over kBox from 0 m to @p top, drawn with the terrain set and then over the
// plain sphere: the same rays, with and without the terrain cutting them.
std::pair<Frame, Frame> drawWithAndWithoutTerrain(const geo::Camera& camera, double k, double top) {
  auto withTerrain = frameWith("globe,terrain,volume", k);
  setUniformVolume(withTerrain, kBox, top);
  auto plain = withTerrain;
  plain.layers = scene::Layers::parse("globe,volume").value();
  Frame t = draw(camera, withTerrain);
  return {std::move(t), draw(camera, plain)};
}

}  // namespace

TEST_CASE("a ridge in front of the volume hides exactly the pixels it is nearer than",
          "[scene][terrain]") {
  // A 6 km ridge along 79.6°W, seen from the west, in front of the volume east of it.
  renderer().setTerrain(ridge());
  const double k = 4.0;
  const auto camera = geo::Camera::fromLookAt(
      geo::LookAt::fromDegrees(-77.0, 35.0, 700.0, 90.0, -6.0).value(), kW, kH,
      geo::radians(45.0), k);
  const auto [t, p] = drawWithAndWithoutTerrain(camera, k, 10000.0);

  std::size_t hidden = 0, compared = 0;
  for (std::size_t px = 0; px < std::size_t(kW * kH); ++px) {
    if (!covered(t.entry, px) || !covered(t.surface, px)) continue;
    const double tS = dist(t.surface, px), tE = dist(t.entry, px), tX = dist(t.exit, px);
    if (tS < tE * (1.0 - 1e-4)) {
      // The ridge is nearer than the volume's entry: nothing of the volume may show.
      REQUIRE(alpha(t, px) == 0.0);
      if (alpha(p, px) > 0.02) ++hidden;
    } else if (tS > tX * 1.001 && alpha(p, px) > 0.0) {
      // The surface is beyond the volume: the ridge changes nothing. 1e-3 is half an 8-bit
      // step: the same rays, sampled the same way.
      REQUIRE(std::abs(alpha(t, px) - alpha(p, px)) < 1e-3);
      ++compared;
    }
  }
  INFO("hidden " << hidden << ", compared " << compared);
  CHECK(hidden >= 100);  // not vacuous: the ridge hides a visible band of the volume
  CHECK(compared >= 100);
}

TEST_CASE("terrain inside the volume cuts rays at the surface", "[scene][terrain]") {
  // A 6 km mountain in the middle of a 10 km thick volume.
  renderer().setTerrain(model([](double lon, double lat) {
    const double dx = (geo::degrees(lon) + 77.0) / 0.8, dy = (geo::degrees(lat) - 35.0) / 0.8;
    return 6000.0 * std::exp(-dx * dx - dy * dy);
  }));
  const double k = 5.0;
  const auto camera = geo::Camera::fromLookAt(
      geo::LookAt::fromDegrees(-77.0, 35.0, 500.0, 20.0, -25.0).value(), kW, kH,
      geo::radians(45.0), k);
  const auto [t, p] = drawWithAndWithoutTerrain(camera, k, 10000.0);
  // Uniform density: optical depth τ = −ln(1 − α) grows in proportion to the path marched.
  // Where the mountain stands inside the volume, τ with terrain / τ without must be the
  // fraction of the path left before the surface. Tolerance 0.03 (median) and 0.1 (each
  // pixel): the march places its last sample within half a step of where the path ends.
  std::vector<double> errors;
  for (std::size_t px = 0; px < std::size_t(kW * kH); ++px) {
    if (!covered(t.entry, px) || !covered(t.surface, px) || !covered(p.surface, px)) continue;
    const double tE = dist(t.entry, px), tX = dist(t.exit, px);
    const double tS = dist(t.surface, px), tEnd = std::min(tX, dist(p.surface, px));
    if (!(tS > tE && tS < tEnd)) continue;
    const double expected = (tS - tE) / (tEnd - tE);
    if (expected < 0.1 || expected > 0.9 || alpha(p, px) < 0.05) continue;
    const double ratio = std::log(1.0 - alpha(t, px)) / std::log(1.0 - alpha(p, px));
    errors.push_back(std::abs(ratio - expected));
  }
  REQUIRE(errors.size() >= 100);
  std::sort(errors.begin(), errors.end());
  INFO(errors.size() << " pixels, median error " << errors[errors.size() / 2] << ", max "
                     << errors.back());
  CHECK(errors[errors.size() / 2] < 0.03);
  CHECK(errors.back() < 0.1);
}

TEST_CASE("terrain and volume scale together when k changes", "[scene][terrain]") {
  // A 3 km mesa with a flat top, inside a 6 km volume; straight down onto its centre.
  renderer().setTerrain(model([](double lon, double lat) {
    const double r = std::hypot(geo::degrees(lon) + 77.0, geo::degrees(lat) - 35.0);
    return 3000.0 / (1.0 + std::exp((r - 1.0) / 0.05));
  }));
  std::vector<double> centreTau;
  for (double k : {1.0, 3.0, 10.0}) {
    const auto camera = geo::Camera::fromLookAt(
        geo::LookAt::fromDegrees(-77.0, 35.0, 450.0, 0.0, -90.0).value(), kW, kH,
        geo::radians(45.0), k);
    auto frame = frameWith("globe,terrain,volume", k);
    setUniformVolume(frame, kBox, 6000.0);
    const Frame f = draw(camera, frame);
    const std::size_t centre = std::size_t(kW / 2 + kW * (kH / 2));
    // The mesa top is drawn at R + 3000·k: 0.5% is what the tiles' screen-space error allows
    // for at this range.
    const glm::dvec3 world = camera.positionMeters() +
                             glm::dvec3(f.surface[4 * centre], f.surface[4 * centre + 1],
                                        f.surface[4 * centre + 2]);
    INFO("k " << k);
    CHECK(glm::length(world) - geo::kEarthRadiusMeters == Approx(3000.0 * k).epsilon(0.005));
    // A plain pixel inside the extent, off the mesa: the whole column.
    const glm::dvec3 plainPx =
        camera.projectToPixel(geo::toCartesian(geo::Cartographic::fromDegrees(-78.6, 33.4), k));
    const std::size_t off = std::size_t(plainPx.x) + kW * std::size_t(kH - 1 - int(plainPx.y));
    const double tauCentre = -std::log(1.0 - alpha(f, centre));
    const double tauPlain = -std::log(1.0 - alpha(f, off));
    // Half the column stands above the mesa at every k; 5% for the ends of the march.
    CHECK(tauCentre / tauPlain == Approx(0.5).epsilon(0.05));
    centreTau.push_back(tauCentre);
  }
  // Opacity correction keeps a column's look at any k; the terrain moved with the volume, so
  // the cut column's optical depth is the same too (2%, the march's end-point error).
  CHECK(centreTau[1] == Approx(centreTau[0]).epsilon(0.02));
  CHECK(centreTau[2] == Approx(centreTau[0]).epsilon(0.02));
}

TEST_CASE("no crack between terrain tiles shows the sky", "[scene][terrain]") {
  // Rough terrain, strongly exaggerated, seen low towards the horizon with a coarse error
  // budget: many tiles of different levels meet in view.
  auto rough = model([](double lon, double lat) {
    return 600.0 * (1.0 + std::sin(lon * 720.0) * std::cos(lat * 600.0));
  });
  renderer().setTerrain(rough);
  const double k = 5.0;
  const auto camera = geo::Camera::fromLookAt(
      geo::LookAt::fromDegrees(-77.0, 35.0, 150.0, 10.0, -6.0).value(), kW * 2, kH * 2,
      geo::radians(45.0), k);
  auto frame = frameWith("globe,terrain", k);
  frame.terrain.maxScreenErrorPx = 8.0;
  const auto sel = globe::selectTiles(*rough, camera, k, frame.terrain);
  int shallowest = 99;
  for (const auto& key : sel.tiles) shallowest = std::min(shallowest, key.level);
  REQUIRE(sel.deepestLevel - shallowest >= 3);
  REQUIRE(renderer().render(camera, frame).ok());
  const auto surface = renderer().gbuffer().position().readRgbaFloat();
  // A heightfield has no overhangs: going up a column (rows bottom to top in GL order) the
  // surface ends once, at the skyline. A sky pixel below a surface pixel is a crack.
  std::size_t skyline = 0;
  for (int x = 0; x < kW * 2; ++x) {
    bool sky = false;
    for (int y = 0; y < kH * 2; ++y) {
      const bool s = surface[4 * std::size_t(x + kW * 2 * y) + 3] > 0.5f;
      if (!s) sky = true;
      INFO("column " << x << " row " << y);
      REQUIRE_FALSE((s && sky));
    }
    skyline += sky ? 1 : 0;
  }
  CHECK(skyline > std::size_t(kW));  // the horizon is in view: a crack could show sky
  CHECK(renderer().terrainStats().tilesDrawn == renderer().terrainStats().tilesWanted);
}

TEST_CASE("a translucent globe shows data below the surface", "[scene][terrain]") {
  // A uniform volume from 6 km to 1 km below sea level: under an opaque globe it is hidden
  // (every ray's surface is nearer than its entry); under a translucent one it shows, behind
  // the ground's own share.
  renderer().setTerrain(nullptr);
  const auto camera = geo::Camera::fromLookAt(
      geo::LookAt::fromDegrees(-77.0, 35.0, 900.0, 0.0, -70.0).value(), kW, kH,
      geo::radians(45.0), 50.0);
  auto frame = frameWith("globe,volume", 50.0);
  setUniformVolume(frame, kBox, -1000.0);
  frame.placement.bottomMeters = -6000.0;
  const Frame opaque = draw(camera, frame);
  frame.globeOpacity = 0.3;
  const Frame clear = draw(camera, frame);
  std::size_t shown = 0;
  for (std::size_t px = 0; px < std::size_t(kW * kH); ++px) {
    REQUIRE(alpha(opaque, px) == 0.0);
    if (!covered(clear.entry, px) && !covered(clear.exit, px)) continue;
    // The ground contributes 0.3 where the ray crosses it; the volume below adds to it.
    if (alpha(clear, px) > 0.3 + 0.02) ++shown;
  }
  CHECK(shown >= 200);
}

namespace {
// The camera 20 000 km above (0°, 0°) at exaggeration k, and a user line 10 km up (drawn 10k km
// up) that follows the limb of the sphere raised to its height, seen from that camera.
geo::Camera farCamera(double k) {
  return geo::Camera::fromLookAt(geo::LookAt::fromDegrees(0.0, 0.0, 20000.0).value(), kW, kH,
                                 geo::radians(45.0), k);
}

globe::Polyline lineAlongLimb(double k) {
  const double lineHeight = 10000.0;
  const double fromCentre = geo::kEarthRadiusMeters + 20000.0e3;
  const double limb = std::acos((geo::kEarthRadiusMeters + lineHeight * k) / fromCentre) - 1e-4;
  globe::Polyline line;
  for (double phi = -1.2; phi <= 1.2; phi += 0.05)
    line.points.push_back({geo::degrees(std::atan2(std::sin(limb) * std::cos(phi), std::cos(limb))),
                           geo::degrees(std::asin(std::sin(limb) * std::sin(phi))), lineHeight});
  return line;
}
}  // namespace

TEST_CASE("the present pass runs wherever pass 1 drew: raised terrain, lines above it, marker",
          "[scene][terrain]") {
  // Outside the rectangle the present pass runs in, the image is only cleared to the sky. Two
  // scenes from 20 000 km at k = 100 put what pass 1 draws outside the sphere's own footprint:
  // an 8 km plateau (drawn 800 km up), and, over the plain sphere, a user line 10 km up (drawn
  // 1 000 km up) that follows the limb of that raised sphere, so that its anti-aliased quad
  // reaches past the limb. Every pixel the G-buffer holds must lie in the rectangle, and the
  // sky must read the same inside and outside it (no seam). No graticule: its labels are drawn
  // over the sky after the present pass.
  const double k = 100.0;
  const geo::Camera camera = farCamera(k);
  const globe::Polyline high = lineAlongLimb(k);
  for (const bool terrain : {true, false}) {
    INFO((terrain ? "plateau" : "line along the limb"));
    renderer().setTerrain(terrain ? model([](double, double) { return 8000.0; }) : nullptr);
    std::vector<scene::OverlayLevel> line;
    if (!terrain) line.push_back({0.0, {high}});
    renderer().setOverlay(scene::Overlay::User, line);
    REQUIRE(renderer().render(camera, frameWith("globe,terrain,marker", k)).ok());
    const gl::Scissor rect = renderer().presentRect();
    const gl::Scissor sphere = globe::sphereFootprint(camera, geo::kEarthRadiusMeters);
    INFO("present rectangle " << rect.x << "," << rect.y << " " << rect.width << "x"
                              << rect.height << ", sphere " << sphere.x << "," << sphere.y << " "
                              << sphere.width << "x" << sphere.height);
    const std::vector<float> color = renderer().gbuffer().color().readRgbaFloat();  // rows up
    const io::Image image = renderer().readOutput();                                  // rows down
    auto inside = [](const gl::Scissor& s, int x, int y) {
      return x >= s.x && x < s.x + s.width && y >= s.y && y < s.y + s.height;
    };
    auto drawn = [&](int x, int y) {
      return color[4 * (std::size_t(y) * kW + std::size_t(x)) + 3] > 0.0f;
    };
    std::size_t beyondSphere = 0, skyInside = 0;
    const std::uint8_t* skyOut = nullptr;
    for (int y = 0; y < kH; ++y)
      for (int x = 0; x < kW; ++x) {
        if (drawn(x, y)) {
          if (!inside(sphere, x, y)) ++beyondSphere;
          INFO("G-buffer pixel " << x << "," << y);
          REQUIRE(inside(rect, x, y));
        } else if (!inside(rect, x, y)) {
          skyOut = image.at(x, kH - 1 - y);
        }
      }
    REQUIRE(skyOut != nullptr);
    for (int y = 0; y < kH; ++y)
      for (int x = 0; x < kW; ++x) {
        if (!inside(rect, x, y) || drawn(x, y) || std::hypot(x - kW / 2, y - kH / 2) < 14.0)
          continue;  // the marker's ring is at the centre
        const std::uint8_t* out = image.at(x, kH - 1 - y);
        ++skyInside;
        INFO("sky pixel " << x << "," << y << ": " << int(out[0]) << " " << int(out[1]) << " "
                          << int(out[2]) << " against " << int(skyOut[0]) << " "
                          << int(skyOut[1]) << " " << int(skyOut[2]));
        REQUIRE(std::equal(out, out + 3, skyOut));
      }
    CHECK(beyondSphere > 10);  // the raise is exercised
    CHECK(skyInside > 50);
  }
  renderer().setOverlay(scene::Overlay::User, {});
  renderer().setTerrain(nullptr);
}

TEST_CASE("a texture read back holds this frame's pixels, not the frame before's",
          "[scene][gl]") {
  // The sphere and the sphere with the line of the test before, drawn in turn, the G-buffer's
  // colour read after each frame (after the present pass has sampled it, as the tests here read
  // it). On llvmpipe 22.3, without the wait gl::Texture's reads now make, the read of frame 2
  // returned frame 1's pixels in 10 runs of 10 (session 17; in the test before's scenes, 9
  // line frames of 60). Rasterisation is deterministic, so every read of a scene must equal
  // its first to the bit.
  const geo::Camera camera = farCamera(100.0);
  const globe::Polyline line = lineAlongLimb(100.0);
  std::vector<float> first[2];
  for (int frame = 0; frame < 40; ++frame) {
    const int scene = frame % 2;
    INFO("frame " << frame << ", " << (scene == 0 ? "the sphere" : "the sphere and a line"));
    std::vector<scene::OverlayLevel> levels;
    if (scene == 1) levels.push_back({0.0, {line}});
    renderer().setOverlay(scene::Overlay::User, levels);
    REQUIRE(renderer().render(camera, frameWith("globe,terrain,marker", 100.0)).ok());
    const std::vector<float> color = renderer().gbuffer().color().readRgbaFloat();
    if (frame < 2) {
      first[scene] = color;
      continue;
    }
    REQUIRE(color == first[scene]);
  }
  REQUIRE(first[0] != first[1]);  // the two scenes can be told apart
  renderer().setOverlay(scene::Overlay::User, {});
}

TEST_CASE("every pass sets only uniforms its shaders declare", "[scene][gl]") {
  // A frame of each kind through every pass: terrain tiles with lines, labels and the marker,
  // the plain sphere, the comparison scene; each ray-cast variant (adaptive and paper, time
  // blend, translucent globe, non-uniform axis) and the Cartesian baseline. A misspelt name, or
  // one left behind when a uniform moved into a block, is recorded by gl::Program in release
  // builds too (debug builds assert at the call).
  const std::size_t before = gl::unknownUniforms().size();
  renderer().setTerrain(model([](double, double) { return 500.0; }));
  const geo::Camera camera = geo::Camera::fromLookAt(
      geo::LookAt::fromDegrees(-77.0, 35.0, 900.0, 0.0, -60.0).value(), kW, kH,
      geo::radians(45.0), 20.0);
  std::vector<double> levels;
  for (int i = 0; i < 12; ++i) levels.push_back((i / 11.0) * (i / 11.0));
  for (const char* layers : {"globe,terrain,graticule,marker,volume", "globe,graticule,volume", "volume"})
    for (auto method : {volume::Method::Adaptive, volume::Method::Paper})
      for (int variant = 0; variant < 3; ++variant) {
        auto frame = frameWith(layers, 20.0);
        setUniformVolume(frame, kBox, 15000.0);
        frame.rayCast.method = method;
        if (variant == 1) frame.globeOpacity = 0.5;
        if (variant == 2) frame.placement.axes[2] = volume::AxisMap(levels, false);
        REQUIRE(renderer().render(camera, frame).ok());
      }
  auto frame = frameWith("volume", 20.0);
  setUniformVolume(frame, kBox, 15000.0);
  data::Field f{24, 24, 12, std::vector<float>(24 * 24 * 12, 1.0f)};
  f.values[0] = 0.0f;
  auto step = std::make_shared<const volume::PreparedVolume>(
      volume::PreparedVolume::prepare(f, "uniform").value());
  renderer().setVolume({step, step, 0.5}, volume::TextureFormat::R32F, false);  // time blend
  REQUIRE(renderer().render(camera, frame).ok());
  auto box = volume::resampleCartesian(*step, frame.placement, 20.0, 1.0, std::size_t(1) << 22);
  REQUIRE(box.ok());
  renderer().setVolume({box->volume, nullptr, 0.0}, volume::TextureFormat::R32F, false);
  frame.cartesian = box->box;
  REQUIRE(renderer().render(camera, frame).ok());
  renderer().setTerrain(nullptr);

  const auto unknown = gl::unknownUniforms();
  std::string names;
  for (std::size_t i = before; i < unknown.size(); ++i) names += unknown[i] + " ";
  INFO("uniforms no shader of their program declares: " << names);
  CHECK(unknown.size() == before);
}

namespace {

// A slice of the uniform volume (value 1 everywhere but one corner) at @p heightMeters, one
// colour (its range puts 1 at the top of the table).
volume::Slice sliceAt(double heightMeters) {
  volume::Slice s;
  s.heightMeters = heightMeters;
  s.transfer = volume::TransferFunction::preset("viridis", 0.0, 1.0).value();
  return s;
}

}  // namespace

TEST_CASE("a slice is a surface at R + H·k that terrain above it hides", "[scene][terrain][slice]") {
  // A 4 km plateau over the west half of kBox; the slice at 2 km; k = 10. Straight down on the
  // box's centre from 600 km: over the plateau the G-buffer holds the terrain at 4 km · k, off
  // it the slice at 2 km · k, each at the distance known from the geometry (the camera's
  // height above the sphere less the surface's drawn height, along the ray).
  renderer().setTerrain(model([](double lon, double) {
    return geo::degrees(lon) < -77.0 ? 4000.0 : 0.0;
  }));
  const double k = 10.0;
  const auto camera = geo::Camera::fromLookAt(geo::LookAt::fromDegrees(-77.0, 35.0, 600.0).value(),
                                              kW, kH, geo::radians(45.0), k);
  auto frame = frameWith("globe,terrain", k);
  setUniformVolume(frame, kBox, 10000.0);
  frame.slice = sliceAt(2000.0);
  const Frame f = draw(camera, frame);
  const glm::dvec3 eye = camera.positionMeters();
  std::size_t onSlice = 0, onPlateau = 0;
  for (int row = 0; row < kH; ++row)
    for (int x = 0; x < kW; ++x) {
      const std::size_t px = std::size_t(row) * kW + std::size_t(x);
      if (!covered(f.surface, px)) continue;
      const glm::dvec3 d = camera.rayDirection(x + 0.5, kH - row - 0.5);
      const double t = dist(f.surface, px);
      const geo::Cartographic at = geo::toCartographic(eye + t * d, k);
      if (!kBox.contains(at.longitudeRadians, at.latitudeRadians)) continue;
      // Within the box the surface is the slice, exactly 2 km (to 0.5 m: float positions at
      // 600 km), or where the plateau rises above it the terrain (4 km less its tiles'
      // tessellation error, which the terrain's own tests bound: here within 50 m).
      const double lon = geo::degrees(at.longitudeRadians);
      if (lon < -77.15) {  // off the cliff, which the 0.1° heightfield ramps over a cell
        CHECK(at.heightMeters == Approx(4000.0).margin(50.0));
        ++onPlateau;
      } else if (lon > -76.95) {
        CHECK(at.heightMeters == Approx(2000.0).margin(0.5));
        ++onSlice;
      }
    }
  INFO(onSlice << " pixels on the slice, " << onPlateau << " on the plateau");
  CHECK(onSlice > 500);
  CHECK(onPlateau > 500);
  renderer().setTerrain(nullptr);
}

TEST_CASE("the volume is drawn down to a slice and not below it", "[scene][slice]") {
  // Uniform density: optical depth τ = −ln(1 − α) is proportional to the path marched.
  // Straight down, the path to a slice at H in a volume from 0 to top is (top − H)·k of the
  // top·k without it: τ with the slice / τ without = (top − H) / top. Tolerance 0.01: the
  // march ends its last segment at the surface exactly (a level), so only float rounding of
  // the depths remains.
  const double k = 5.0, top = 10000.0, h = 4000.0;
  const auto camera = geo::Camera::fromLookAt(geo::LookAt::fromDegrees(-77.0, 35.0, 800.0).value(),
                                              kW, kH, geo::radians(45.0), k);
  auto withSlice = frameWith("globe,volume", k);
  setUniformVolume(withSlice, kBox, top);
  auto without = withSlice;
  withSlice.slice = sliceAt(h);
  const Frame s = draw(camera, withSlice);
  const Frame p = draw(camera, without);
  std::vector<double> errors;
  for (std::size_t px = 0; px < std::size_t(kW * kH); ++px) {
    if (alpha(p, px) < 0.05 || alpha(s, px) <= 0.0) continue;
    const int x = int(px % kW), row = int(px / kW);
    const glm::dvec3 d = camera.rayDirection(x + 0.5, kH - row - 0.5);
    if (glm::dot(d, camera.forward()) < 0.999) continue;  // near the centre: nearly vertical
    const double ratio = std::log(1.0 - alpha(s, px)) / std::log(1.0 - alpha(p, px));
    errors.push_back(std::abs(ratio - (top - h) / top));
  }
  REQUIRE(errors.size() >= 20);
  std::sort(errors.begin(), errors.end());
  INFO(errors.size() << " pixels, median error " << errors[errors.size() / 2] << ", max "
                     << errors.back());
  CHECK(errors.back() < 0.01);
}

namespace {

// A curtain along the meridian at 77° W across kBox (33.5° .. 36.5° N) through the uniform
// volume, one colour; its plane's unit normal (east at 77° W).
volume::Section curtainAt77W() {
  volume::Section s;
  s.points = volume::parseSectionPoints("--section", "-77,33.5;-77,36.5").value();
  s.transfer = volume::TransferFunction::preset("viridis", 0.0, 1.0).value();
  return s;
}
const glm::dvec3 kCurtainNormal = geo::localFrame(geo::radians(-77.0), 0.0).east;

// Distance of a scene point from the curtain's plane, metres.
double offPlane(const glm::dvec3& p) { return std::abs(glm::dot(kCurtainNormal, p)); }

}  // namespace

TEST_CASE("a curtain is a vertical surface at R + h·k that terrain in front of it hides",
          "[scene][terrain][section]") {
  // A 4 km plateau east of 76.5° W; the curtain at 77° W from 0 to 10 km; k = 10. Looking west
  // from above the plateau, rays that meet the curtain low pass the plateau's edge first. Every
  // pixel the G-buffer holds: on the curtain's plane (to 1 m: float positions at 500 km) within
  // its latitudes and heights, with no terrain above the ray between it and the camera; or,
  // where the ray crosses the curtain's rectangle, terrain in front of it. Terrain heights
  // carry their tiles' tessellation error, which the terrain's own tests bound: within 50 m,
  // 500 m at k = 10.
  renderer().setTerrain(model([](double lon, double) {
    return geo::degrees(lon) > -76.5 ? 4000.0 : 0.0;
  }));
  const double k = 10.0, top = 10000.0;
  const auto camera = geo::Camera::fromLookAt(
      geo::LookAt::fromDegrees(-77.0, 35.0, 500.0, 270.0, -30.0).value(), kW, kH,
      geo::radians(45.0), k);
  auto frame = frameWith("globe,terrain", k);
  setUniformVolume(frame, kBox, top);
  frame.section = curtainAt77W();
  const Frame f = draw(camera, frame);
  const glm::dvec3 eye = camera.positionMeters();
  std::size_t onCurtain = 0, hidden = 0, missed = 0, underTerrain = 0;
  for (int row = 0; row < kH; ++row)
    for (int x = 0; x < kW; ++x) {
      const std::size_t px = std::size_t(row) * kW + std::size_t(x);
      if (!covered(f.surface, px)) continue;
      const glm::dvec3 d = camera.rayDirection(x + 0.5, kH - row - 0.5);
      const double t = dist(f.surface, px);
      const glm::dvec3 p = eye + t * d;
      // Where the ray meets the curtain's plane, and whether that is on the curtain (away
      // from its edges by a pixel's worth).
      const double tPlane = -glm::dot(kCurtainNormal, eye) / glm::dot(kCurtainNormal, d);
      const geo::Cartographic c = geo::toCartographic(eye + tPlane * d, k);
      const double lat = geo::degrees(c.latitudeRadians);
      const bool crossesCurtain = tPlane > 0.0 && lat > 33.55 && lat < 36.45 &&
                                  c.heightMeters > 100.0 && c.heightMeters < top - 100.0;
      if (offPlane(p) <= 1.0) {
        ++onCurtain;
        const geo::Cartographic at = geo::toCartographic(p, k);
        CHECK(at.heightMeters >= -1.0);
        CHECK(at.heightMeters <= top + 1.0);
        CHECK(geo::degrees(at.latitudeRadians) == Approx(35.0).margin(1.5 + 1e-3));
        // No plateau above the ray between the camera and the curtain (its flat top, a tile
        // cell, 0.2°, away from the cliff, which the tiles draw as a ramp across that cell).
        for (int i = 1; i < 200; ++i) {
          const geo::Cartographic q = geo::toCartographic(eye + (t * i / 200.0) * d, k);
          if (geo::degrees(q.longitudeRadians) > -76.3 && q.heightMeters < 4000.0 - 50.0)
            ++underTerrain;
        }
      } else if (crossesCurtain) {
        // Something in front of the curtain: the plateau (never the ground behind it).
        if (t < tPlane)
          ++hidden;
        else
          ++missed;
      }
    }
  INFO(onCurtain << " pixels on the curtain, " << hidden << " where terrain hides it, " << missed
                 << " where what lies behind it shows, " << underTerrain
                 << " curtain rays under the plateau");
  CHECK(onCurtain > 1000);
  CHECK(hidden > 100);
  CHECK(missed == 0);
  CHECK(underTerrain == 0);
  renderer().setTerrain(nullptr);
}

TEST_CASE("the volume is drawn in front of a curtain and not behind it", "[scene][section]") {
  // Uniform density: optical depth τ = −ln(1 − α) is proportional to the path marched. A ray
  // that meets the curtain marches from its entry to the curtain, L_c; without the curtain to
  // the ground, L_g: τ with / τ without = L_c / L_g, the lengths from the G-buffer and the
  // exact entry through the top shell (the march clips to the shell, not to the bounding
  // mesh's chords; rays that enter through a side wall are left out). Tolerance 0.01, the
  // slice's: the march ends its last segment at the surface exactly, so only float rounding of
  // the depths remains.
  const double k = 5.0, top = 10000.0;
  const auto camera = geo::Camera::fromLookAt(
      geo::LookAt::fromDegrees(-77.5, 35.0, 300.0, 270.0, -40.0).value(), kW, kH,
      geo::radians(45.0), k);
  auto withCurtain = frameWith("globe,volume", k);
  setUniformVolume(withCurtain, kBox, top);
  auto without = withCurtain;
  withCurtain.section = curtainAt77W();
  const Frame s = draw(camera, withCurtain);
  const Frame p = draw(camera, without);
  const glm::dvec3 eye = camera.positionMeters();
  std::vector<double> errors;
  for (std::size_t px = 0; px < std::size_t(kW * kH); ++px) {
    if (!covered(s.surface, px) || !covered(p.surface, px)) continue;
    if (alpha(p, px) < 0.05 || alpha(s, px) <= 0.0) continue;
    const int x = int(px % kW), row = int(px / kW);
    const glm::dvec3 d = camera.rayDirection(x + 0.5, kH - row - 0.5);
    const double te = geo::intersectSphere(eye, d, geo::kEarthRadiusMeters + top * k);
    const geo::Cartographic e = geo::toCartographic(eye + te * d, k);
    if (!kBox.contains(e.longitudeRadians, e.latitudeRadians)) continue;  // enters by a side
    const double tc = dist(s.surface, px), tg = dist(p.surface, px);
    if (offPlane(eye + tc * d) > 1.0) continue;  // not on the curtain
    const geo::Cartographic g = geo::toCartographic(eye + tg * d, k);
    if (!kBox.contains(g.longitudeRadians, g.latitudeRadians)) continue;  // exits by a side
    const double ratio = std::log(1.0 - alpha(s, px)) / std::log(1.0 - alpha(p, px));
    errors.push_back(std::abs(ratio - (tc - te) / (tg - te)));
  }
  REQUIRE(errors.size() >= 100);
  std::sort(errors.begin(), errors.end());
  INFO(errors.size() << " pixels, median error " << errors[errors.size() / 2] << ", max "
                     << errors.back());
  CHECK(errors.back() < 0.01);
}

TEST_CASE("a slice above ground stands at R + (g + H)·k over the data's ground",
          "[scene][slice]") {
  // The uniform volume's 24×24 columns over kBox with a ground of 0 m in the west half and
  // 3 000 m in the east half; the slice 1 km above it; k = 10; straight down from 600 km. Away
  // from the step (which the bilinear ground ramps over one cell) every pixel of the box
  // holds the slice at 1 000 m or 4 000 m, to the mesh's chord sag below the sphere across a
  // cell's diagonal (19 km × 19 km cells: (27 km)² / 8R = 15 m drawn, 1.5 m true at k = 10)
  // and 0.5 m of float positions at 600 km. (The fragments sample the exact surface; only the
  // depth they are drawn at carries the sag.)
  const double k = 10.0;
  const auto camera = geo::Camera::fromLookAt(geo::LookAt::fromDegrees(-77.0, 35.0, 600.0).value(),
                                              kW, kH, geo::radians(45.0), k);
  auto frame = frameWith("globe", k);
  setUniformVolume(frame, kBox, 10000.0);
  auto ground = std::make_shared<std::vector<float>>(24 * 24, 0.0f);
  for (std::size_t j = 0; j < 24; ++j)
    for (std::size_t i = 12; i < 24; ++i) (*ground)[i + 24 * j] = 3000.0f;
  volume::Slice slice = sliceAt(1000.0);
  slice.groundMeters = ground;
  frame.slice = slice;
  const Frame f = draw(camera, frame);
  const glm::dvec3 eye = camera.positionMeters();
  std::size_t low = 0, high = 0;
  const double west = -79.0, cell = 4.0 / 23.0;  // degrees per column
  const double cellMeters = geo::radians(cell) * geo::kEarthRadiusMeters;
  const double sag = 2.0 * cellMeters * cellMeters / (8.0 * geo::kEarthRadiusMeters) / k;
  const double tolerance = sag + 0.5;
  for (int row = 0; row < kH; ++row)
    for (int x = 0; x < kW; ++x) {
      const std::size_t px = std::size_t(row) * kW + std::size_t(x);
      if (!covered(f.surface, px)) continue;
      const glm::dvec3 d = camera.rayDirection(x + 0.5, kH - row - 0.5);
      const geo::Cartographic at = geo::toCartographic(eye + dist(f.surface, px) * d, k);
      if (!kBox.contains(at.longitudeRadians, at.latitudeRadians)) continue;
      const double column = (geo::degrees(at.longitudeRadians) - west) / cell;
      if (column < 10.9) {
        CHECK(at.heightMeters == Approx(1000.0).margin(tolerance));
        ++low;
      } else if (column > 12.1) {
        CHECK(at.heightMeters == Approx(4000.0).margin(tolerance));
        ++high;
      }
    }
  INFO(low << " pixels over the low ground, " << high << " over the high");
  CHECK(low > 500);
  CHECK(high > 500);
}

TEST_CASE("a volume cast at reduced resolution stays within what the full one holds nearby "
          "and never bleeds over a ridge in front of it",
          "[scene][terrain][moving]") {
  // A 6 km ridge along 79.6°W, 60 km in front of a camera looking east into a uniform volume
  // behind it: the ridge hides the volume's lower part. The same frame at reduction 1, 2 and 3
  // (FrameSettings::volumeReduction): the globe is drawn at full resolution in all three, only
  // the volume is cast on fewer pixels and upsampled against the G-buffer.
  renderer().setTerrain(ridge());
  const double k = 4.0;
  constexpr int w = 320, h = 200;
  const auto camera = geo::Camera::fromLookAt(
      geo::LookAt::fromDegrees(-77.0, 35.0, 300.0, 90.0, -3.0).value(), w, h,
      geo::radians(45.0), k);
  auto frame = frameWith("globe,terrain,volume", k);
  setUniformVolume(frame, kBox, 10000.0);
  const Frame full = draw(camera, frame);
  const io::Image fullImage = renderer().readOutput();
  // Per pixel: 0 the volume hidden by the ridge (the surface nearer than the ray's entry),
  // 1 the volume in front of everything (the surface beyond the exit, or none), 2 anything
  // else (partly hidden, outside the volume).
  std::vector<int> kind(std::size_t(w * h), 2);
  for (std::size_t px = 0; px < kind.size(); ++px) {
    if (!covered(full.entry, px)) continue;
    const double tE = dist(full.entry, px), tX = dist(full.exit, px);
    if (covered(full.surface, px) && dist(full.surface, px) < tE * (1.0 - 1e-4)) kind[px] = 0;
    else if (!covered(full.surface, px) || dist(full.surface, px) > tX * 1.001) kind[px] = 1;
  }
  // Rows of the readback run top down; the G-buffer's bottom up.
  auto byte = [&](const io::Image& im, int x, int y, int c) { return int(im.at(x, h - 1 - y)[c]); };
  for (const int r : {2, 3}) {
    frame.volumeReduction = r;
    REQUIRE(renderer().render(camera, frame).ok());
    REQUIRE(renderer().volumeReduction() == r);
    REQUIRE(renderer().rayCaster().width() == (w + r - 1) / r);
    const io::Image reduced = renderer().readOutput();
    // Interior pixels: their whole (2r+1)² neighbourhood is of one kind, so every reduced ray
    // the upsampling reads stopped where this pixel's would.
    std::size_t hiddenChecked = 0, openChecked = 0, edgeHidden = 0, edgeKept = 0;
    int worstOpen = 0;
    for (int y = r; y < h - r; ++y)
      for (int x = r; x < w - r; ++x) {
        const std::size_t px = std::size_t(y) * w + std::size_t(x);
        if (kind[px] == 2) continue;
        bool uniform = true, nearOpen = false;
        for (int dy = -r; dy <= r; ++dy)
          for (int dx = -r; dx <= r; ++dx) {
            const int other = kind[std::size_t(y + dy) * w + std::size_t(x + dx)];
            uniform = uniform && other == kind[px];
            nearOpen = nearOpen || other == 1;
          }
        if (!uniform) {
          // The ridge's edge: a hidden pixel within r of the open volume. A plain bilinear
          // upsampling would spread the volume over it; the depth test keeps it the ridge's.
          if (kind[px] == 0 && nearOpen) {
            ++edgeHidden;
            bool same = true;
            for (int c = 0; c < 3; ++c) same = same && byte(reduced, x, y, c) == byte(fullImage, x, y, c);
            edgeKept += same ? 1 : 0;
          }
          continue;
        }
        INFO("reduction " << r << ", pixel " << x << "," << y << " kind " << kind[px]);
        for (int c = 0; c < 3; ++c) {
          const int v = byte(reduced, x, y, c);
          if (kind[px] == 0) {
            // Behind the ridge: no reduced ray there carries volume; the pixel is the ridge's
            // own colour, byte for byte.
            REQUIRE(v == byte(fullImage, x, y, c));
            continue;
          }
          // In front: a weighted mean of reduced rays through points of the neighbourhood,
          // so within what the full picture holds there, ±1 for each side's 8-bit rounding.
          int lo = 255, hi = 0;
          for (int dy = -r; dy <= r; ++dy)
            for (int dx = -r; dx <= r; ++dx) {
              lo = std::min(lo, byte(fullImage, x + dx, y + dy, c));
              hi = std::max(hi, byte(fullImage, x + dx, y + dy, c));
            }
          const int outside = std::max({lo - v, v - hi, 0});
          worstOpen = std::max(worstOpen, outside);
          REQUIRE(outside <= 2);
        }
        ++(kind[px] == 0 ? hiddenChecked : openChecked);
      }
    INFO("reduction " << r << ": " << hiddenChecked << " hidden and " << openChecked
                      << " open interior pixels, worst step outside the neighbourhood "
                      << worstOpen);
    INFO(edgeKept << " of " << edgeHidden << " hidden pixels at the ridge's edge kept");
    CHECK(hiddenChecked >= 200);  // not vacuous: both regions are there
    CHECK(openChecked >= 200);
    // At the edge the reduced rays nearest a pixel may all lie across it (a sliver of ridge
    // narrower than a reduced pixel): then the nearest in distance stands in. 95 %: measured
    // 100 % at both reductions; bilinear weights without the depth test keep 8 % (r = 2) and
    // 61 % (r = 3) (scene_present.frag's depth weight replaced by 1, by hand).
    CHECK(edgeHidden >= 100);
    CHECK(double(edgeKept) >= 0.95 * double(edgeHidden));
  }
  renderer().setTerrain(nullptr);
}
