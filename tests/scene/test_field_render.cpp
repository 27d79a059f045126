// A 2D field over the sphere (globe::FieldLayer), rendered headless and checked pixel by pixel
// against the CPU's rule (data/surface_grid.hpp) and the transfer function's colours: across a
// wrapping grid's seam, around missing values, a regional grid across the antimeridian and
// the blend of two steps.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>

#include <fmt/format.h>

#include "atmoglobe/data/surface_grid.hpp"
#include "atmoglobe/geo/earth.hpp"
#include "atmoglobe/gl/debug.hpp"
#include "atmoglobe/io/srgb.hpp"
#include "atmoglobe/scene/renderer.hpp"
#include "atmoglobe/volume/transfer_function.hpp"
#include "headless.hpp"

using namespace atmo;

namespace {

constexpr float kMissing = std::numeric_limits<float>::quiet_NaN();

scene::Renderer& renderer() {
  static std::unique_ptr<scene::Renderer> r = [] {
    auto made = scene::Renderer::create(test::device(), test::shaders());
    if (!made) FAIL(made.error().message);
    return std::move(made.value());
  }();
  return *r;
}

std::vector<double> nodes(double first, std::size_t n, double step) {
  std::vector<double> v;
  for (std::size_t i = 0; i < n; ++i) v.push_back(first + double(i) * step);
  return v;
}

// The sphere alone, with the field set or without (@p field empty).
io::Image render(const geo::Camera& camera, std::optional<globe::FieldStyle> field) {
  scene::FrameSettings settings;
  settings.layers = scene::Layers::parse("globe").value();
  settings.field = field;
  REQUIRE(renderer().render(camera, settings).ok());
  return renderer().readOutput();
}

// The ground under pixel (x, y)'s centre, or none where its ray misses the sphere or grazes it
// (within 0.3 of the limb's cosine, where a pixel spans a long way).
std::optional<geo::Cartographic> groundAt(const geo::Camera& c, int x, int y) {
  const glm::dvec3 d = c.rayDirection(x + 0.5, y + 0.5);
  const double t = geo::intersectSphere(c.positionMeters(), d, geo::kEarthRadiusMeters);
  if (t <= 0.0) return std::nullopt;
  const glm::dvec3 p = c.positionMeters() + t * d;
  if (-glm::dot(glm::normalize(p), d) < 0.3) return std::nullopt;
  return geo::toCartographic(p);
}

int channelError(const std::uint8_t* px, const glm::dvec4& linear) {
  int worst = 0;
  for (int i = 0; i < 3; ++i)
    worst = std::max(worst, std::abs(int(px[i]) - int(io::srgbByte(std::clamp(linear[i], 0.0, 1.0)))));
  return worst;
}

int imageError(const std::uint8_t* a, const std::uint8_t* b) {
  return std::max({std::abs(a[0] - b[0]), std::abs(a[1] - b[1]), std::abs(a[2] - b[2])});
}

// The transfer function's colour at @p v, clamped to its range as the layer clamps.
glm::dvec4 colourOf(const volume::TransferFunction& tf, double v) {
  return tf.evaluate(std::clamp(v, tf.minValue(), tf.maxValue()));
}

// Every pixel of @p with (the field drawn) whose ground the CPU rule gives a value: its colour's
// worst error; where it gives none, the worst difference from @p without (no field drawn). A
// pixel within 0.05° of where the rule's answer changes (a missing node's reach, the grid's
// edge) is counted as an edge and left out.
struct PixelCheck {
  int field = 0, ground = 0, edge = 0, worstField = 0, worstGround = 0;
};
PixelCheck checkPixels(const geo::Camera& camera, const data::SurfaceGrid& grid,
                       const std::vector<float>& values, const volume::TransferFunction& tf,
                       const io::Image& with, const io::Image& without) {
  PixelCheck c;
  for (int y = 0; y < camera.heightPx(); ++y)
    for (int x = 0; x < camera.widthPx(); ++x) {
      const auto g = groundAt(camera, x, y);
      if (!g) continue;
      const double lon = geo::degrees(g->longitudeRadians), lat = geo::degrees(g->latitudeRadians);
      const double v = data::sampleSurface(grid, values, lon, lat);
      bool stable = true;
      for (auto [dx, dy] : {std::pair{0.05, 0.0}, {-0.05, 0.0}, {0.0, 0.05}, {0.0, -0.05}})
        stable = stable && std::isnan(data::sampleSurface(grid, values, lon + dx, lat + dy)) == std::isnan(v);
      if (!stable) {
        ++c.edge;
      } else if (std::isfinite(v)) {
        ++c.field;
        c.worstField = std::max(c.worstField, channelError(with.at(x, y), colourOf(tf, v)));
      } else {
        ++c.ground;
        c.worstGround = std::max(c.worstGround, imageError(with.at(x, y), without.at(x, y)));
      }
    }
  return c;
}

}  // namespace

// Tolerance: 2 levels of 8 bits a channel. The G-buffer keeps colour as half floats (11-bit
// mantissa: under 1 level after sRGB encoding), the output rounds to 8 bits (½ level), the GPU's
// bilinear weights have 8 bits (a value off by 1/512 of a cell's difference: here under 0.02 of
// 200 across the colours). A pixel whose value lies within 0.05° of a missing node's reach may
// flip between the field and the ground, so those are left out, and counted.
TEST_CASE("a global 2D field over the sphere: the CPU rule's colours across the seam and "
          "around missing values",
          "[scene][field]") {
  const data::SurfaceGrid grid{nodes(0.0, 144, 2.5), nodes(-90.0, 73, 2.5), true, {}};
  std::vector<float> values;
  for (double lat : grid.latDeg)
    for (double lon : grid.lonDeg) {
      const bool hole = lon >= 20.0 && lon <= 40.0 && lat >= -10.0 && lat <= 10.0;
      values.push_back(hole ? kMissing : float(lat + 30.0 * std::sin(geo::radians(2.0 * lon))));
    }
  auto tf = volume::TransferFunction::preset("viridis", -100.0, 100.0);
  REQUIRE(tf);
  REQUIRE(renderer().setField(grid, std::make_shared<const std::vector<float>>(values)).ok());
  renderer().setFieldColours(tf.value());
  // Looking at 10°E from 4000 km: the seam at 0° runs down the middle, the hole to the east.
  const geo::Camera camera = geo::Camera::fromLookAt(geo::LookAt::fromDegrees(10, 0, 4000).value(),
                                                     320, 240, geo::radians(45.0));
  const io::Image with = render(camera, globe::FieldStyle{1.0, 0.0});
  const io::Image without = render(camera, std::nullopt);
  const PixelCheck c = checkPixels(camera, grid, values, tf.value(), with, without);
  INFO("field " << c.field << " ground " << c.ground << " edge " << c.edge);
  CHECK(c.field > 30000);
  CHECK(c.ground > 500);  // the hole, 20° by 20°
  CHECK(c.edge < c.field / 50);
  CHECK(c.worstField <= 2);
  CHECK(c.worstGround <= 1);
  REQUIRE(gl::debugErrorCount() == 0);
}

TEST_CASE("a regional 2D field across the antimeridian ends half a cell beyond its nodes, and "
          "two steps blend",
          "[scene][field]") {
  // 170°E .. 200°E (160°W) by 10°N .. 40°N, 2° cells; the steps hold 10 and 30 everywhere.
  const data::SurfaceGrid grid{nodes(170.0, 16, 2.0), nodes(10.0, 16, 2.0), false, {}};
  const auto step = std::make_shared<const std::vector<float>>(256, 10.0f);
  const auto next = std::make_shared<const std::vector<float>>(256, 30.0f);
  auto tf = volume::TransferFunction::preset("viridis", 0.0, 40.0);
  REQUIRE(tf);
  REQUIRE(renderer().setField(grid, step, next).ok());
  renderer().setFieldColours(tf.value());
  const geo::Camera camera = geo::Camera::fromLookAt(geo::LookAt::fromDegrees(185, 25, 7000).value(),
                                                     320, 240, geo::radians(45.0));
  const io::Image with = render(camera, globe::FieldStyle{1.0, 0.25});
  const io::Image without = render(camera, std::nullopt);
  int inside = 0, outside = 0, worstInside = 0, worstOutside = 0;
  for (int y = 0; y < 240; ++y)
    for (int x = 0; x < 320; ++x) {
      const auto g = groundAt(camera, x, y);
      if (!g) continue;
      double lon = geo::degrees(g->longitudeRadians);
      if (lon < 0.0) lon += 360.0;
      const double lat = geo::degrees(g->latitudeRadians);
      // The field's reach: 169°..201°, 9°..41°; 0.1° either side of it is left out.
      const double beyond = std::max({169.0 - lon, lon - 201.0, 9.0 - lat, lat - 41.0});
      if (std::abs(beyond) < 0.1) continue;
      if (beyond < 0.0) {
        ++inside;
        worstInside = std::max(worstInside, channelError(with.at(x, y), colourOf(tf.value(), 15.0)));
      } else {
        ++outside;
        worstOutside = std::max(worstOutside, imageError(with.at(x, y), without.at(x, y)));
      }
    }
  INFO("inside " << inside << " outside " << outside);
  CHECK(inside > 3000);
  CHECK(outside > 3000);
  CHECK(worstInside <= 2);
  CHECK(worstOutside <= 1);
  renderer().clearField();
  REQUIRE(gl::debugErrorCount() == 0);
}

TEST_CASE("a 2D field beyond the GL's 2D texture limit is refused with its size",
          "[scene][field]") {
  const int most = test::device().limits().maxTextureSize;
  REQUIRE(most > 0);
  std::vector<double> lon(std::size_t(most) + 1);
  for (std::size_t i = 0; i < lon.size(); ++i) lon[i] = -180.0 + 0.01 * double(i);
  const data::SurfaceGrid grid{lon, nodes(0.0, 2, 1.0), false, {}};
  const auto values = std::make_shared<const std::vector<float>>(lon.size() * 2, 1.0f);
  const Status s = renderer().setField(grid, values);
  REQUIRE_FALSE(s.ok());
  CHECK(s.error().message.find(fmt::format("the grid {}x2 exceeds this GPU's 2D texture limit of {}",
                                           lon.size(), most)) != std::string::npos);
  WARN("the GL's 2D texture limit: " << most);
  // And a step of the wrong size.
  const data::SurfaceGrid small{nodes(0.0, 4, 1.0), nodes(0.0, 4, 1.0), false, {}};
  const Status wrong = renderer().setField(small, std::make_shared<const std::vector<float>>(15, 1.0f));
  REQUIRE_FALSE(wrong.ok());
  CHECK(wrong.error().message.find("a step of 15 values on a 4x4 grid") != std::string::npos);
}

TEST_CASE("a 2D field on a rotated-pole grid is drawn where the CPU rule places it",
          "[scene][field][rotated]") {
  // CORDEX EUR-11's pole: grid (0, 0) at 18° E, 50.75° N; 0.5° cells of the grid's own axes.
  data::SurfaceGrid grid{nodes(-10.0, 41, 0.5), nodes(-8.0, 33, 0.5), false, {}};
  grid.rotation = geo::GridRotation::fromCf(geo::radians(-162.0), geo::radians(39.25)).value();
  std::vector<float> values;
  for (double rlat : grid.latDeg)
    for (double rlon : grid.lonDeg) values.push_back(float(4.0 * rlat + 30.0 * std::sin(geo::radians(9.0 * rlon))));
  auto tf = volume::TransferFunction::preset("viridis", -60.0, 60.0);
  REQUIRE(tf);
  REQUIRE(renderer().setField(grid, std::make_shared<const std::vector<float>>(values)).ok());
  renderer().setFieldColours(tf.value());
  const geo::Camera camera = geo::Camera::fromLookAt(geo::LookAt::fromDegrees(18, 50, 4000).value(),
                                                     320, 240, geo::radians(45.0));
  const io::Image with = render(camera, globe::FieldStyle{1.0, 0.0});
  const io::Image without = render(camera, std::nullopt);
  const PixelCheck c = checkPixels(camera, grid, values, tf.value(), with, without);
  INFO("field " << c.field << " ground " << c.ground << " edge " << c.edge);
  CHECK(c.field > 10000);
  CHECK(c.ground > 10000);  // the rest of the globe in view: no field there
  // The first test's tolerance (2 levels), plus the float turn in the shader: ~1e-7 rad, 1e-5
  // of a cell, nothing a colour shows.
  CHECK(c.worstField <= 2);
  CHECK(c.worstGround <= 1);
  REQUIRE(gl::debugErrorCount() == 0);
}
