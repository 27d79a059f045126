// Isosurfaces (issue 20) against the CPU double-precision reference and against analytic fields
// whose surfaces are known exactly. Each field is sampled at the grid's nodes; the GPU's first
// hit per pixel (the ray caster's statistics, z and w) is compared with
//   - the reference's first hit on the same trilinear field (root by bisection in double): the
//     distance between the two along the surface normal, in cells;
//   - the analytic surface, where trilinear interpolation reproduces the field exactly (fields
//     linear in lon/lat, or in height on a stretched vertical axis): |f(x) − v| / |∇f| in cells;
//   - the analytic normal of the surface as drawn at the exaggeration k (the field's gradient
//     through the lon/lat/height metric of R + h·k).
// Tolerances are the issue's: hit position within 0.01 cell, normals within 2°, the picture
// RMSE ≤ 1.0 (8-bit) over the whole image with no pixel off by more than 8 outside silhouettes.
#include <algorithm>
#include <catch2/catch.hpp>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <functional>
#include <string>
#include <vector>

#include "atmoglobe/geo/earth.hpp"
#include "atmoglobe/gl/debug.hpp"
#include "atmoglobe/io/image.hpp"
#include "atmoglobe/reference/reference_renderer.hpp"
#include "atmoglobe/data/isabel.hpp"
#include "atmoglobe/scene/renderer.hpp"
#include "headless.hpp"
#include "scene_renderer.hpp"

using namespace atmo;

namespace {

constexpr int kWidth = 128, kHeight = 96;
constexpr double kR = geo::kEarthRadiusMeters;

// A field given as a function of (longitude east of the west edge, latitude, height), radians
// and metres, sampled on a grid.
using Analytic = std::function<double(double dLon, double lat, double h)>;

struct IsoCase {
  std::string name;
  geo::GeoExtent extent = geo::GeoExtent::global();
  double bottom = 0.0, top = 20000.0;
  std::size_t nx = 40, ny = 40, nz = 40;
  /** Normalised level positions of a stretched vertical axis (empty: even). */
  std::vector<double> levels;
  Analytic f;
  double value = 0.0;
  /** Trilinear interpolation reproduces f exactly (linear in lon/lat, or in height). */
  bool exact = false;
  double k = 1.0;
  geo::LookAt look;
};

struct Built {
  volume::VolumeSteps steps;
  volume::VolumePlacement placement;
  volume::TransferFunction tf;
};

double levelPosition(const IsoCase& c, std::size_t k) {
  return c.levels.empty() ? double(k) / double(c.nz - 1) : c.levels[k];
}

Built build(const IsoCase& c) {
  data::Field field;
  field.nx = c.nx;
  field.ny = c.ny;
  field.nz = c.nz;
  field.values.resize(c.nx * c.ny * c.nz);
  double lo = 1e300, hi = -1e300;
  for (std::size_t k = 0; k < c.nz; ++k)
    for (std::size_t j = 0; j < c.ny; ++j)
      for (std::size_t i = 0; i < c.nx; ++i) {
        const double dLon = c.extent.widthRadians() * double(i) / double(c.nx - 1);
        const double lat =
            c.extent.southRadians() + c.extent.heightRadians() * double(j) / double(c.ny - 1);
        const double h = c.bottom + levelPosition(c, k) * (c.top - c.bottom);
        const double v = c.f(dLon, lat, h);
        field.values[i + c.nx * (j + c.ny * k)] = float(v);
        lo = std::min(lo, v);
        hi = std::max(hi, v);
      }
  Built b;
  auto prepared = volume::PreparedVolume::prepare(std::move(field), c.name);
  REQUIRE(prepared.ok());
  b.steps = {std::make_shared<const volume::PreparedVolume>(std::move(prepared.value())), nullptr,
             0.0};
  b.placement.extent = c.extent;
  b.placement.bottomMeters = c.bottom;
  b.placement.topMeters = c.top;
  b.placement.nx = c.nx;
  b.placement.ny = c.ny;
  b.placement.nz = c.nz;
  if (!c.levels.empty()) b.placement.axes[2] = volume::AxisMap(c.levels, false);
  // Any transfer function: the surfaces are drawn alone (its range only places values).
  b.tf = volume::TransferFunction::preset("viridis", lo, hi).value();
  return b;
}

using test::renderer;

volume::IsoSettings isoOf(const IsoCase& c) {
  volume::IsoSettings iso;
  iso.surfaces.push_back({c.value, glm::dvec3(0.8, 0.5, 0.2), 1.0});
  iso.showVolume = false;
  return iso;
}

struct GpuHits {
  io::Image image;
  std::vector<double> distance;  // per pixel, rows from the top; 0: no hit
  std::vector<glm::dvec3> normal;
};

GpuHits renderGpu(const IsoCase& c, const Built& b, const geo::Camera& camera, double step,
                  const volume::IsoSettings& iso) {
  scene::Renderer& r = renderer();
  r.setVolume(b.steps, volume::TextureFormat::R32F, c.extent.isGlobal());
  r.setTransferFunction(b.tf);
  scene::FrameSettings frame;
  frame.layers = scene::Layers::parse("volume").value();
  frame.exaggeration = c.k;
  frame.placement = b.placement;
  frame.rayCast.stepVoxels = step;
  frame.rayCast.iso = iso;
  REQUIRE(r.render(camera, frame).ok());
  GpuHits g;
  g.image = r.readOutput();
  const std::vector<float> stats = r.rayCaster().statistics().readRgbaFloat();
  const std::size_t n = std::size_t(kWidth) * kHeight;
  g.distance.assign(n, 0.0);
  g.normal.assign(n, glm::dvec3(0.0));
  for (int row = 0; row < kHeight; ++row)
    for (int x = 0; x < kWidth; ++x) {
      const std::size_t at = 4 * (std::size_t(row) * kWidth + std::size_t(x));
      const std::size_t px = std::size_t(kHeight - 1 - row) * kWidth + std::size_t(x);  // GL rows
      g.distance[px] = double(stats[at + 2]);
      if (stats[at + 2] > 0.0f) g.normal[px] = volume::unpackIsoNormal(stats[at + 3]);
    }
  return g;
}

reference::ReferenceScene referenceScene(const Built& b, const volume::IsoSettings& iso) {
  reference::ReferenceScene scene;
  scene.placement = b.placement;
  scene.steps = b.steps;
  scene.transfer = &b.tf;
  scene.iso = iso;
  scene.sphereLinear = glm::dvec3(scene::kComparisonSphereLinear[0]);
  return scene;
}

// The grid's metric at a drawn point: the local frame and each axis' cell size in metres.
struct Metric {
  glm::dvec3 east, north, up;
  glm::dvec3 cellMetres;
  double dLon, lat, h, rho;
};

Metric metricAt(const IsoCase& c, const volume::VolumePlacement& p, const glm::dvec3& x) {
  Metric m;
  const geo::Cartographic g = geo::toCartographic(x, c.k);
  m.dLon = p.extent.longitudeOffsetRadians(g.longitudeRadians);
  m.lat = g.latitudeRadians;
  m.h = g.heightMeters;
  m.rho = glm::length(x);
  const geo::LocalFrame f = geo::localFrame(g.longitudeRadians, g.latitudeRadians);
  m.east = f.east;
  m.north = f.north;
  m.up = f.up;
  const double s = std::clamp((m.h - p.bottomMeters) / (p.topMeters - p.bottomMeters), 0.0, 1.0);
  const double zCell = p.axes[2].empty() ? 1.0 / double(p.nz - 1) : p.axes[2].cellSize(s);
  m.cellMetres = {p.extent.widthRadians() / double(p.nx - 1) * m.rho * std::cos(m.lat),
                  p.extent.heightRadians() / double(p.ny - 1) * m.rho,
                  zCell * (p.topMeters - p.bottomMeters) * c.k};
  return m;
}

// The analytic field's gradient per radian and metre (central differences in double).
glm::dvec3 analyticGradient(const IsoCase& c, double dLon, double lat, double h) {
  const double ea = 1e-7, eh = 1e-3;
  return {(c.f(dLon + ea, lat, h) - c.f(dLon - ea, lat, h)) / (2 * ea),
          (c.f(dLon, lat + ea, h) - c.f(dLon, lat - ea, h)) / (2 * ea),
          (c.f(dLon, lat, h + eh) - c.f(dLon, lat, h - eh)) / (2 * eh)};
}

// The drawn surface's unit normal at a point (R + h·k: height derivatives shrink by k).
glm::dvec3 analyticNormal(const IsoCase& c, const Metric& m) {
  const glm::dvec3 g = analyticGradient(c, m.dLon, m.lat, m.h);
  const glm::dvec3 n = g.x / (m.rho * std::cos(m.lat)) * m.east + g.y / m.rho * m.north +
                       g.z / c.k * m.up;
  return glm::normalize(n);
}

double angleDegrees(const glm::dvec3& a, const glm::dvec3& b) {
  return geo::degrees(std::acos(std::clamp(std::abs(glm::dot(a, b)), 0.0, 1.0)));
}

// How far apart two hits on one ray are along the surface's normal n, in cells along n.
double normalDistanceCells(double dt, const glm::dvec3& d, const glm::dvec3& n, const Metric& m) {
  const glm::dvec3 nCells(glm::dot(n, m.east) / m.cellMetres.x, glm::dot(n, m.north) / m.cellMetres.y,
                          glm::dot(n, m.up) / m.cellMetres.z);
  return std::abs(dt * glm::dot(n, d)) * glm::length(nCells);
}

struct Measured {
  int bothHit = 0, onlyOne = 0;
  double worstPosition = 0.0;    // GPU vs reference, cells along the normal
  double worstAnalytic = 0.0;    // GPU vs the analytic surface (exact cases), cells
  double worstTrilinear = 0.0;   // GPU vs the reference's trilinear field's surface, cells
  double worstNormal = 0.0;      // GPU vs analytic, degrees
  double worstRefNormal = 0.0;   // reference vs analytic, degrees
  reference::ImageError error;
};

Measured measure(const IsoCase& c) {
  const Built b = build(c);
  const volume::IsoSettings iso = isoOf(c);
  const geo::Camera camera = geo::Camera::fromLookAt(c.look, kWidth, kHeight, geo::radians(45.0), c.k);
  const GpuHits gpu = renderGpu(c, b, camera, 0.5, iso);
  const reference::ReferenceScene scene = referenceScene(b, iso);
  const io::Image ref = reference::render(camera, scene, c.k);
  const std::vector<reference::IsoHit> refHits = reference::firstIsoHits(camera, scene, c.k);
  const reference::Probe probe(scene);
  if (const char* dir = std::getenv("ATMOGLOBE_DEBUG_IMAGES")) {
    std::string n = c.name;
    for (char& ch : n)
      if (!std::isalnum(static_cast<unsigned char>(ch))) ch = '_';
    (void)io::writePng(std::string(dir) + "/iso_" + n + "_gpu.png", gpu.image);
    (void)io::writePng(std::string(dir) + "/iso_" + n + "_ref.png", ref);
  }
  Measured out;
  // Over the pixels the surfaces cover in the reference (a horizon pixel where the rasterised
  // globe and the reference's exact sphere differ is not the surfaces' error).
  const io::Image background = reference::renderBackground(camera, scene);
  out.error = reference::compare(gpu.image, ref, &background).value();
  for (int y = 0; y < kHeight; ++y)
    for (int x = 0; x < kWidth; ++x) {
      const std::size_t px = std::size_t(y) * kWidth + std::size_t(x);
      const reference::IsoHit& rh = refHits[px];
      const bool g = gpu.distance[px] > 0.0, r = rh.distance > 0.0;
      if (g != r) ++out.onlyOne;
      if (!(g && r)) continue;
      ++out.bothHit;
      const glm::dvec3 d = camera.rayDirection(x + 0.5, y + 0.5);
      const glm::dvec3 hit = camera.positionMeters() + gpu.distance[px] * d;
      const Metric m = metricAt(c, b.placement, hit);
      const glm::dvec3 exact = analyticNormal(c, m);
      const double position = normalDistanceCells(gpu.distance[px] - rh.distance, d, rh.normal, m);
      out.worstPosition = std::max(out.worstPosition, position);
      out.worstNormal = std::max(out.worstNormal, angleDegrees(gpu.normal[px], exact));
      const Metric mr = metricAt(c, b.placement, camera.positionMeters() + rh.distance * d);
      out.worstRefNormal = std::max(out.worstRefNormal, angleDegrees(rh.normal, analyticNormal(c, mr)));
      {
        // The reference's trilinear value at the GPU's hit: |f − v| over the field's gradient
        // in cells (the analytic gradient's, close to the trilinear one's) is the distance
        // from the GPU's point to the surface the reference draws.
        const reference::ProbeValue pv = probe.at(m.dLon + b.placement.extent.westRadians(), m.lat, m.h);
        const glm::dvec3 grad = analyticGradient(c, m.dLon, m.lat, m.h);
        const glm::dvec3 perCell(grad.x * b.placement.extent.widthRadians() / double(c.nx - 1),
                                 grad.y * b.placement.extent.heightRadians() / double(c.ny - 1),
                                 grad.z * m.cellMetres.z / c.k);
        const double tri = pv.status == reference::ProbeValue::Status::Value
                               ? std::abs(pv.value - c.value) / glm::length(perCell)
                               : 1.0;
        out.worstTrilinear = std::max(out.worstTrilinear, tri);
      }
      if (c.exact) {
        // |f − v| over the gradient's size in cells: the distance to the surface in cells.
        const glm::dvec3 grad = analyticGradient(c, m.dLon, m.lat, m.h);
        const glm::dvec3 perCell(grad.x * b.placement.extent.widthRadians() / double(c.nx - 1),
                                 grad.y * b.placement.extent.heightRadians() / double(c.ny - 1),
                                 grad.z * m.cellMetres.z / c.k);
        out.worstAnalytic = std::max(
            out.worstAnalytic, std::abs(c.f(m.dLon, m.lat, m.h) - c.value) / glm::length(perCell));
      }
    }
  return out;
}

// The three analytic fields, each where it is hard: a spherical shell 15 km round a point at
// 20 km (true distance, so at k = 25 it is drawn as a tall ellipsoid), a wall tilted in lon/lat
// across the antimeridian, a level surface on a stretched vertical axis near the north pole.
std::vector<IsoCase> cases(double k) {
  std::vector<IsoCase> out;
  const std::string at = " at k = " + std::to_string(int(k));
  {
    // A sphere as drawn at k (R + h·k), 15 km·k in radius round a point at 20 km: true at
    // k = 1, and at k = 25 the same sphere on the screen over a grid 25 times wider.
    IsoCase c;
    c.name = "spherical shell" + at;
    const double half = 0.3 * k;  // degrees of latitude either side of 45°N
    c.extent = geo::GeoExtent::fromDegrees(10.0 - half * std::sqrt(2.0), 45.0 - half,
                                           10.0 + half * std::sqrt(2.0), 45.0 + half)
                   .value();
    c.top = 40000.0;
    const geo::GeoExtent e = c.extent;
    const glm::dvec3 centre = geo::toCartesian({geo::radians(10.0), geo::radians(45.0), 20000.0}, k);
    c.f = [e, centre, k](double dLon, double lat, double h) {
      return glm::length(geo::toCartesian({e.westRadians() + dLon, lat, h}, k) - centre);
    };
    c.value = 15000.0 * k;
    c.k = k;
    c.look = geo::LookAt::fromDegrees(10.0, 45.0, 110.0 * k, 30.0, -35.0).value();
    out.push_back(c);
  }
  {
    IsoCase c;
    c.name = "tilted wall across the antimeridian" + at;
    c.extent = geo::GeoExtent::fromDegrees(175.0, 38.0, -175.0, 42.0).value();
    c.f = [](double dLon, double lat, double) { return geo::degrees(dLon) + 2.0 * geo::degrees(lat); };
    c.value = 5.0 + 2.0 * 40.0;  // through (180°, 40°N)
    c.exact = true;
    c.k = k;
    c.look = k > 1.0 ? geo::LookAt::fromDegrees(180.0, 40.0, 2500.0, 20.0, -40.0).value()
                     : geo::LookAt::fromDegrees(180.0, 40.0, 300.0, 20.0, -12.0).value();
    out.push_back(c);
  }
  {
    IsoCase c;
    c.name = "level on a stretched axis near the pole" + at;
    c.extent = geo::GeoExtent::fromDegrees(0.0, 80.0, 60.0, 89.5).value();
    c.nz = 30;
    for (std::size_t i = 0; i < c.nz; ++i) c.levels.push_back(std::pow(double(i) / double(c.nz - 1), 2.0));
    c.f = [](double, double, double h) { return h; };
    c.value = 7300.0;
    c.exact = true;
    c.k = k;
    c.look = geo::LookAt::fromDegrees(30.0, 84.0, k > 1.0 ? 2600.0 : 1800.0, 0.0, -40.0).value();
    out.push_back(c);
  }
  return out;
}

}  // namespace

TEST_CASE("isosurfaces on analytic fields: hits within 0.01 cell, normals within 2 degrees",
          "[volume][reference][iso]") {
  for (double k : {1.0, 25.0})
    for (const IsoCase& c : cases(k)) {
      const Measured m = measure(c);
      INFO(c.name << ": " << m.bothHit << " pixels hit by both, " << m.onlyOne
                  << " by one; position vs reference " << m.worstPosition << " cells, vs analytic "
                  << m.worstAnalytic << " cells; normal " << m.worstNormal << " deg (reference "
                  << m.worstRefNormal << "); covered " << m.error.coveredPixels << " px, rmse "
                  << m.error.rmseCovered << " max " << m.error.maxCovered);
      // The surface covers a good part of the picture (a vacuous pass would hit nothing).
      CHECK(m.bothHit > kWidth * kHeight / 20);
      CHECK(m.worstPosition <= 0.01);
      if (c.exact) CHECK(m.worstAnalytic <= 0.01);
      CHECK(m.worstNormal <= 2.0);
      CHECK(m.worstRefNormal <= 2.0);
      REQUIRE(m.error.enoughCoverage());
      CHECK(m.error.rmseCovered <= 1.0);
      CHECK(m.error.maxCovered <= 8.0);
      WARN(c.name << ": position " << m.worstPosition << " cells (analytic " << m.worstAnalytic
                  << "), normal " << m.worstNormal << " deg, covered rmse " << m.error.rmseCovered
                  << ", max " << m.error.maxCovered << ", pixels hit by only one " << m.onlyOne);
    }
  CHECK(gl::debugErrorCount() == 0);
}

TEST_CASE("an isosurface does not move with the step", "[volume][iso]") {
  // The march stops at every cell face and level, and each crossing is refined on the ray, so
  // the step only decides how many segments a cell is cut into: 0.25 voxel against 2 voxels
  // must place the same surface. Only grazing rays may differ, where a surface enters and
  // leaves one cell within one segment (docs/RENDERING.md, "Isosurfaces").
  for (const IsoCase& c : {cases(1.0)[0], cases(25.0)[0], cases(25.0)[1]}) {
    const Built b = build(c);
    const volume::IsoSettings iso = isoOf(c);
    const geo::Camera camera =
        geo::Camera::fromLookAt(c.look, kWidth, kHeight, geo::radians(45.0), c.k);
    const GpuHits fine = renderGpu(c, b, camera, 0.25, iso);
    const GpuHits coarse = renderGpu(c, b, camera, 2.0, iso);
    int both = 0, onlyOne = 0;
    double worst = 0.0;
    for (int y = 0; y < kHeight; ++y)
      for (int x = 0; x < kWidth; ++x) {
        const std::size_t px = std::size_t(y) * kWidth + std::size_t(x);
        const bool f = fine.distance[px] > 0.0, g = coarse.distance[px] > 0.0;
        if (f != g) ++onlyOne;
        if (!(f && g)) continue;
        ++both;
        const glm::dvec3 d = camera.rayDirection(x + 0.5, y + 0.5);
        const Metric m = metricAt(c, b.placement, camera.positionMeters() + fine.distance[px] * d);
        worst = std::max(worst, normalDistanceCells(fine.distance[px] - coarse.distance[px], d,
                                                    fine.normal[px], m));
      }
    INFO(c.name << ": " << both << " pixels hit at both steps, " << onlyOne
                << " at one; worst distance " << worst << " cells");
    CHECK(both > kWidth * kHeight / 20);
    CHECK(onlyOne <= both / 200);  // silhouettes only: at most 0.5 %
    CHECK(worst <= 0.01);
    const reference::ImageError e = reference::compare(coarse.image, fine.image).value();
    CHECK(e.maxError <= 8.0);
  }
}

TEST_CASE("isosurfaces with the volume: the storm's cloud boundary against the reference",
          "[volume][reference][iso]") {
  // The synthetic storm's cloud water with the cloud transfer function and the 0.1 g/kg
  // surface over it, half opaque, at the oblique view users fly: the volume's segments are cut
  // at each hit and the surface composited between them, as the reference does.
  const auto dataset = data::isabel::openSynthetic({100, 100, 40});
  auto prepared = volume::PreparedVolume::prepare(dataset->readStep("QCLOUD", 24).value(), "QCLOUD");
  REQUIRE(prepared.ok());
  Built b;
  b.steps = {std::make_shared<const volume::PreparedVolume>(std::move(prepared.value())), nullptr, 0.0};
  b.placement.extent = dataset->extent();
  b.placement.bottomMeters = data::isabel::kBottomMeters;
  b.placement.topMeters = data::isabel::kTopMeters;
  b.placement.nx = 100;
  b.placement.ny = 100;
  b.placement.nz = 40;
  b.tf = volume::TransferFunction::preset("cloud", 0.0, b.steps.current->validMax()).value();
  volume::IsoSettings iso;
  iso.surfaces.push_back({1e-4, volume::isoPaletteColor(1), 0.5});
  IsoCase c;
  c.name = "storm";
  c.extent = b.placement.extent;
  c.k = 20.0;
  const geo::Camera camera = geo::Camera::fromLookAt(
      geo::LookAt::fromDegrees(-74.5, 30.5, 1200.0, -20.0, -50.0).value(), kWidth, kHeight,
      geo::radians(45.0), c.k);
  const reference::ReferenceScene scene = referenceScene(b, iso);
  const io::Image ref = reference::render(camera, scene, c.k);
  const io::Image background = reference::renderBackground(camera, scene);
  // The default step, and a long one: a thin gap in the cloud inside one cell is found by the
  // cell's cubic (hiddenCrossing in the shader), not by a short step.
  for (double step : {0.5, 2.0}) {
    const GpuHits gpu = renderGpu(c, b, camera, step, iso);
    const reference::ImageError e = reference::compare(gpu.image, ref, &background).value();
    if (const char* dir = std::getenv("ATMOGLOBE_DEBUG_IMAGES")) {
      (void)io::writePng(std::string(dir) + "/iso_storm_gpu.png", gpu.image);
      (void)io::writePng(std::string(dir) + "/iso_storm_ref.png", ref);
    }
    int hits = 0;
    for (double t : gpu.distance) hits += t > 0.0 ? 1 : 0;
    INFO("step " << step << ": covered " << e.coveredPixels << " px, rmse " << e.rmseCovered
                 << " p99 " << e.p99Covered << " max " << e.maxCovered << "; " << hits
                 << " pixels hit the surface");
    CHECK(hits > kWidth * kHeight / 50);
    REQUIRE(e.enoughCoverage());
    CHECK(e.rmseCovered <= 1.0);
    CHECK(e.maxCovered <= 8.0);
    WARN("storm with its cloud boundary, step " << step << ": covered rmse " << e.rmseCovered
                                                << ", p99 " << e.p99Covered << ", max "
                                                << e.maxCovered);
  }
  CHECK(gl::debugErrorCount() == 0);
}

TEST_CASE("the skip flags follow the iso values", "[volume][iso]") {
  // Drawn alone, a surface needs only the bricks whose range holds its value: the box around
  // what can show anything shrinks to them; with the volume it is the transfer function's too.
  IsoCase c = cases(1.0)[0];  // the shell: its value is met only round the centre
  c.nx = c.ny = 96;           // cells of 0.7 km, so bricks (8 cells) are small beside it
  const Built b = build(c);
  (void)test::device();  // the texture needs a context
  volume::VolumeTexture texture;
  texture.upload(b.steps, volume::TextureFormat::R32F, false);
  volume::IsoSettings alone = isoOf(c);
  texture.updateSkipping(b.steps, b.tf, alone);
  const volume::IndexBox shell = texture.visibleBox();
  alone.surfaces[0].value = 1e9;  // met nowhere
  texture.updateSkipping(b.steps, b.tf, alone);
  CHECK(texture.visibleBox().empty());
  volume::IsoSettings withVolume = isoOf(c);
  withVolume.showVolume = true;
  texture.updateSkipping(b.steps, b.tf, withVolume);
  const volume::IndexBox both = texture.visibleBox();
  INFO("shell box x " << shell.x0 << ".." << shell.x1 << ", z " << shell.z0 << ".." << shell.z1);
  // The shell spans 15 km round the centre, ±21 of the 95 cells in x, ±15 of 39 levels,
  // widened to whole bricks and their neighbours.
  CHECK(shell.x0 > 0);
  CHECK(shell.x1 < c.nx - 1);
  CHECK(shell.z1 < c.nz - 1);
  CHECK(both.x0 == 0);
  CHECK(both.x1 == c.nx - 1);
}
