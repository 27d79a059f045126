// Pixel facts of the plain globe, rendered headless: geometry the camera math predicts must show
// up where it says, at every range, with no GL errors.
#include <catch2/catch.hpp>
#include <algorithm>
#include <atomic>
#include <chrono>
#include <thread>
#include <cmath>
#include <glm/geometric.hpp>

#include "atmoglobe/gl/debug.hpp"
#include "atmoglobe/globe/sphere_pass.hpp"
#include "atmoglobe/scene/renderer.hpp"
#include "headless.hpp"

using namespace atmo;

namespace {

struct Rendered {
  io::Image image;
  geo::Camera camera;
};

Rendered render(const geo::LookAt& lookAt, int w, int h, const scene::Layers& layers) {
  static std::unique_ptr<scene::Renderer> renderer = [] {
    auto r = scene::Renderer::create(test::device(), test::shaders());
    if (!r) FAIL(r.error().message);
    return std::move(r.value());
  }();
  const geo::Camera camera = geo::Camera::fromLookAt(lookAt, w, h, geo::radians(45.0));
  scene::FrameSettings settings;
  settings.layers = layers;
  REQUIRE(renderer->render(camera, settings).ok());
  return {renderer->readOutput(), camera};
}

// The sky is a fixed colour; after sRGB encoding it is these bytes (±1 for rounding).
bool isSky(const std::uint8_t* p) { return p[0] <= 12 && p[1] <= 14 && p[2] <= 26 && p[2] >= 8; }
double luma(const std::uint8_t* p) { return 0.2126 * p[0] + 0.7152 * p[1] + 0.0722 * p[2]; }

glm::dvec3 projectLonLat(const geo::Camera& c, double lonDeg, double latDeg) {
  return c.projectToPixel(geo::toCartesian(geo::Cartographic::fromDegrees(lonDeg, latDeg)));
}

}  // namespace

TEST_CASE("default framing: disc in the middle, sky in the corners", "[scene][globe]") {
  const geo::GeoExtent isabel = geo::GeoExtent::fromDegrees(-83, 23.7, -62, 41.7).value();
  const auto r = render(geo::frameExtent(isabel, geo::radians(45.0), 320.0 / 240.0), 320, 240,
                        scene::Layers::parse("globe,graticule,marker").value());
  const io::Image& img = r.image;
  REQUIRE_FALSE(isSky(img.at(160, 100)));
  for (auto [x, y] : {std::pair{0, 0}, std::pair{319, 0}, std::pair{0, 239}, std::pair{319, 239}})
    REQUIRE(isSky(img.at(x, y)));

  // Graticule: pixels on 10° lines are brighter than the cell centres beside them. The tolerance
  // is a relative one: a line pixel carries 75 % of a colour ~5× brighter than the ocean.
  const double cell = luma(
      img.at(int(projectLonLat(r.camera, -75, 35).x), int(projectLonLat(r.camera, -75, 35).y)));
  for (auto [lon, lat] : {std::pair{-80.0, 30.0}, std::pair{-70.0, 40.0}, std::pair{-75.0, 30.0},
                          std::pair{-70.0, 35.0}, std::pair{-60.0, 20.0}}) {
    const glm::dvec3 px = projectLonLat(r.camera, lon, lat);
    INFO("lon " << lon << " lat " << lat << " at " << px.x << "," << px.y);
    REQUIRE(luma(img.at(int(px.x), int(px.y))) > 2.0 * cell);
  }
  // The marker ring 7 px left of the target is yellow (right of it a graticule label may sit).
  const auto* ring = img.at(153, 120);
  REQUIRE(ring[0] > 200);
  REQUIRE(ring[1] > 150);
  REQUIRE(ring[2] < 90);
  REQUIRE(gl::debugErrorCount() == 0);
}

TEST_CASE("the silhouette matches the exact sphere from 20 000 km", "[scene][globe]") {
  const auto r = render(geo::LookAt::fromDegrees(0, 0, 20000).value(), 256, 256,
                        scene::Layers::parse("globe").value());
  // Angular radius of the sphere seen from distance d: asin(R/d); its pixel radius follows from
  // the projection. Tolerance 1 px: the edge pixel may be covered or not.
  const double d = geo::kEarthRadiusMeters + 2.0e7;
  const double angle = std::asin(geo::kEarthRadiusMeters / d);
  const double radiusPx = std::tan(angle) / std::tan(geo::radians(22.5)) * 128.0;
  int first = -1, last = -1;
  for (int x = 0; x < 256; ++x) {
    if (!isSky(r.image.at(x, 128))) {
      if (first < 0) first = x;
      last = x;
    }
  }
  REQUIRE(first >= 0);
  REQUIRE(double(last - first + 1) == Approx(2.0 * radiusPx).margin(1.5));
  REQUIRE(double(first + last + 1) * 0.5 == Approx(128.0).margin(1.0));
}

TEST_CASE("close views: 1 m straight down fills the screen, level view shows the horizon",
          "[scene][globe]") {
  {
    const auto r = render(geo::LookAt::fromDegrees(-75, 35, 0.001).value(), 64, 48,
                          scene::Layers::parse("globe").value());
    for (int y = 0; y < 48; y += 7)
      for (int x = 0; x < 64; x += 7) REQUIRE_FALSE(isSky(r.image.at(x, y)));
  }
  {
    // Looking level from 5 km at a point 5 km away: the horizon is just above the centre.
    const auto r = render(geo::LookAt::fromDegrees(-75, 35, 5.0, 0, 0).value(), 64, 48,
                          scene::Layers::parse("globe").value());
    REQUIRE(isSky(r.image.at(32, 2)));
    REQUIRE_FALSE(isSky(r.image.at(32, 45)));
  }
  REQUIRE(gl::debugErrorCount() == 0);
}

TEST_CASE("no globe layer: nothing but sky", "[scene][globe]") {
  const auto r = render(geo::LookAt::fromDegrees(0, 0, 20000).value(), 32, 32,
                        scene::Layers::parse("marker").value());
  for (int y = 0; y < 32; ++y)
    for (int x = 0; x < 32; ++x)
      if (std::hypot(x - 16, y - 16) > 12) REQUIRE(isSky(r.image.at(x, y)));
}

TEST_CASE("the sphere's footprint holds every pixel the sphere covers, and little else",
          "[scene][globe]") {
  // Brute force: a double-precision ray per pixel centre. The footprint must contain every
  // hit (else the G-buffer loses globe pixels); it may exceed the hits' bounding box by at most
  // 2 px per side (the 1 px rounding margin plus the pixel the edge can land in), unless the
  // function falls back to the whole image, which it must only do when a tangent point of the
  // sphere lies behind the camera (the projection is then unbounded) or the camera is inside.
  struct View {
    double lon, lat, rangeKm, heading, pitch;
  };
  const View views[] = {{-72, 32, 17832, 0, -90}, {-72, 32, 40000, 30, -60}, {10, 70, 9000, 0, -35},
                        {0, 0, 3000, 45, -20},    {150, -40, 800, 0, -5},    {0, 0, 60000, 0, -89}};
  const int w = 160, h = 120;
  for (const View& v : views) {
    const geo::Camera cam = geo::Camera::fromLookAt(
        geo::LookAt::fromDegrees(v.lon, v.lat, v.rangeKm, v.heading, v.pitch).value(), w, h);
    const gl::Scissor f = globe::sphereFootprint(cam, geo::kEarthRadiusMeters);
    int x0 = w, x1 = -1, y0 = h, y1 = -1;
    for (int y = 0; y < h; ++y)
      for (int x = 0; x < w; ++x) {
        const glm::dvec3 d = cam.rayDirection(x + 0.5, y + 0.5);
        const glm::dvec3 o = cam.positionMeters();
        const double b = glm::dot(o, d);
        const double c = glm::dot(o, o) - geo::kEarthRadiusMeters * geo::kEarthRadiusMeters;
        if (b * b - c < 0.0 || (c > 0.0 && b > 0.0)) continue;  // missed, or sphere behind
        const int gy = h - 1 - y;                               // GL rows run bottom to top
        x0 = std::min(x0, x);
        x1 = std::max(x1, x);
        y0 = std::min(y0, gy);
        y1 = std::max(y1, gy);
        INFO("view range " << v.rangeKm << " km, pixel " << x << "," << gy);
        REQUIRE(x >= f.x);
        REQUIRE(x < f.x + f.width);
        REQUIRE(gy >= f.y);
        REQUIRE(gy < f.y + f.height);
      }
    INFO("view range " << v.rangeKm << " km: footprint " << f.x << "," << f.y << " " << f.width
                       << "x" << f.height << ", hits " << x0 << ".." << x1 << ", " << y0 << ".."
                       << y1);
    REQUIRE(x1 >= 0);
    const bool whole = f.x == 0 && f.y == 0 && f.width == w && f.height == h;
    if (!whole || v.rangeKm > 5000) {  // the near, tilted views see the horizon: unbounded
      REQUIRE(f.x >= x0 - 2);
      REQUIRE(f.x + f.width <= x1 + 1 + 2);
      REQUIRE(f.y >= y0 - 2);
      REQUIRE(f.y + f.height <= y1 + 1 + 2);
    }
  }
}

TEST_CASE("coastlines at 50 km come from GSHHG's full resolution, read by cell",
          "[scene][globe][coastlines]") {
  auto levels = globe::readGshhgLevels("/usr/share/gmt-gshhg", globe::GshhgKind::Shorelines);
  REQUIRE(levels.ok());
  REQUIRE(levels->size() == 5);  // full, high (by cell), intermediate, low, crude
  REQUIRE(levels->front().bins);
  std::vector<scene::OverlayLevel> overlay;
  for (auto& l : levels.value()) {
    scene::OverlayLevel o{l.toleranceMeters, std::move(l.lines), {}};
    if (l.bins) o.cells = [bins = l.bins](int cell) { return bins->near(cell); };
    overlay.push_back(std::move(o));
  }
  static std::unique_ptr<scene::Renderer> renderer = [] {
    auto r = scene::Renderer::create(test::device(), test::shaders());
    if (!r) FAIL(r.error().message);
    return std::move(r.value());
  }();
  renderer->setOverlay(scene::Overlay::Coastlines, std::move(overlay));
  scene::FrameSettings settings;
  settings.layers = scene::Layers::parse("globe,coastlines").value();
  auto draw = [&](double rangeKm) {
    const geo::Camera camera = geo::Camera::fromLookAt(
        geo::LookAt::fromDegrees(-75.6, 35.3, rangeKm).value(), 640, 360, geo::radians(45.0));
    REQUIRE(renderer->render(camera, settings).ok());
    return std::pair{camera, renderer->overlayLevelSegments(scene::Overlay::Coastlines)};
  };
  // From 50 km the cell under the camera draws from the full resolution (it serves every cell
  // nearer than 87 km at 360 px high, where the high one's 200 m would be more than a pixel);
  // the cells at the picture's edges, farther, from the high and intermediate ones.
  const auto [near, nearLevels] = draw(50.0);
  REQUIRE(nearLevels.size() == 5);
  CHECK(nearLevels[0] > 500);
  const int under = int(std::floor((-75.6 + 180.0) / 2.5)) + 144 * int(std::floor((35.3 + 90.0) / 2.5));
  const double pixelsPerRadian = 0.5 * 360.0 / std::tan(0.5 * near.verticalFovRadians());
  CHECK(globe::lineLevelOf({50.0, 200.0, 1e3, 5e3, 25e3}, under, near.positionMeters(),
                           pixelsPerRadian) == 0);
  // The full resolution's points are on the picture's coastline pixels: of those that project
  // into the picture, nine in ten have a coastline-coloured pixel (sRGB red over 120, over its
  // blue: the line is a pale yellow on the dark ocean) within 1 px.
  const io::Image image = renderer->readOutput();
  auto cell = globe::GshhgBins::open("/usr/share/gmt-gshhg/binned_GSHHS_f.nc", 2, 0.0, 50.0).value()->near(
      int(std::floor((-75.6 + 180.0) / 2.5)) + 144 * int(std::floor((35.3 + 90.0) / 2.5)));
  REQUIRE(cell.ok());
  int inside = 0, onLine = 0;
  for (const auto& line : cell.value())
    for (const auto& p : line.points) {
      const glm::dvec3 px = projectLonLat(near, p.x, p.y);
      if (px.z <= 0.0 || px.x < 2 || px.y < 2 || px.x > 637 || px.y > 357) continue;
      ++inside;
      bool found = false;
      for (int dy = -1; dy <= 1 && !found; ++dy)
        for (int dx = -1; dx <= 1 && !found; ++dx) {
          const auto* c = image.at(int(px.x) + dx, int(px.y) + dy);
          found = c[0] > 120 && c[0] > c[2] + 20;
        }
      onLine += found ? 1 : 0;
    }
  INFO(onLine << " of " << inside);
  CHECK(inside > 200);
  CHECK(onLine >= 0.9 * inside);
  // From 3000 km the full resolution draws nothing: coarser levels serve every cell.
  const auto [far, farLevels] = draw(3000.0);
  CHECK(farLevels[0] == 0);
  CHECK(farLevels[2] + farLevels[3] + farLevels[4] > 0);
  REQUIRE(gl::debugErrorCount() == 0);
}

TEST_CASE("a streamed coastline cell still being read is drawn from the finest built level",
          "[scene][globe][coastlines]") {
  // A streamed level whose reads take 300 ms (a slow disk), over a built coarse level: a
  // frame that does not wait draws the cell coarse and says it is not final; once read, the
  // next frame draws it fine. A frame that waits (render, record) draws it fine at once.
  auto levels = globe::readGshhgLevels("/usr/share/gmt-gshhg", globe::GshhgKind::Shorelines);
  REQUIRE(levels.ok());
  REQUIRE(levels->front().bins);
  std::vector<scene::OverlayLevel> overlay;
  std::atomic<int> reads{0};
  {
    auto bins = levels->front().bins;
    overlay.push_back({levels->front().toleranceMeters, {}, [bins, &reads](int cell) {
                         std::this_thread::sleep_for(std::chrono::milliseconds(300));
                         ++reads;
                         return bins->near(cell);
                       }});
    // The intermediate resolution, built: levels[2].
    overlay.push_back({(*levels)[2].toleranceMeters, std::move((*levels)[2].lines), {}});
  }
  static std::unique_ptr<scene::Renderer> renderer = [] {
    auto r = scene::Renderer::create(test::device(), test::shaders());
    if (!r) FAIL(r.error().message);
    return std::move(r.value());
  }();
  renderer->setOverlay(scene::Overlay::Coastlines, std::move(overlay));
  scene::FrameSettings settings;
  settings.layers = scene::Layers::parse("globe,coastlines").value();
  settings.waitForTiles = false;
  const geo::Camera camera = geo::Camera::fromLookAt(
      geo::LookAt::fromDegrees(-75.6, 35.3, 50.0).value(), 640, 360, geo::radians(45.0));
  REQUIRE(renderer->render(camera, settings).ok());
  auto perLevel = renderer->overlayLevelSegments(scene::Overlay::Coastlines);
  REQUIRE(perLevel.size() == 2);
  CHECK(perLevel[0] == 0);  // asked for, not read yet
  CHECK(perLevel[1] > 0);   // drawn from the intermediate resolution meanwhile
  CHECK(renderer->overlayCellsPending() > 0);
  CHECK_FALSE(renderer->lastFrameFinal());
  // Frames keep coming while the reads go on; within a few seconds every cell is in.
  for (int i = 0; i < 100 && (i == 0 || renderer->overlayCellsPending() > 0); ++i) {
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
    REQUIRE(renderer->render(camera, settings).ok());
  }
  CHECK(renderer->overlayCellsPending() == 0);
  perLevel = renderer->overlayLevelSegments(scene::Overlay::Coastlines);
  CHECK(perLevel[0] > 500);
  const int readsSoFar = reads.load();
  CHECK(readsSoFar > 0);
  // A frame that waits draws the same from what is read: no read again.
  settings.waitForTiles = true;
  REQUIRE(renderer->render(camera, settings).ok());
  CHECK(renderer->overlayLevelSegments(scene::Overlay::Coastlines)[0] == perLevel[0]);
  CHECK(reads.load() == readsSoFar);
  renderer->setOverlay(scene::Overlay::Coastlines, {});  // before `reads` goes out of scope
  REQUIRE(gl::debugErrorCount() == 0);
}
