#include "atmoglobe/volume/ray_caster.hpp"

#include <fmt/format.h>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <glm/geometric.hpp>
#include <glm/mat3x3.hpp>

#include "atmoglobe/core/shader_interface.hpp"
#include "volume_block.hpp"

namespace atmo::volume {

namespace {
// Lookup texels per non-uniform axis: the piecewise-linear index map is exact at each texel
// and off by at most 1/4096 of a kink's slope change in between.
constexpr int kLookupSize = 4096;
}  // namespace

bool cameraInside(const geo::Camera& camera, const VolumePlacement& p, double exaggeration) {
  const geo::Cartographic c = geo::toCartographic(camera.positionMeters(), exaggeration);
  return c.heightMeters >= p.bottomMeters && c.heightMeters <= p.topMeters && onGrid(p, c);
}

namespace {
// The lattice's members of the volume block (common_volume.glsl's LATTICE).
void fillLattice(const geo::Lattice& l, double scaleMost, VolumeBlockData& b) {
  const geo::MapProjection& m = l.projection;
  const bool polar = m.kind() == geo::MapProjection::Kind::PolarStereographic;
  b.latticeCone = glm::vec4(float(m.cone()), float(m.coneScale()), float(m.hemisphere()),
                            polar ? 1.0f : 0.0f);
  b.latticePlane = glm::vec4(float(l.x0), float(l.y0), float(1.0 / (l.x1 - l.x0)),
                             float(1.0 / (l.y1 - l.y0)));
  b.latticeTurn = glm::vec4(float(std::cos(m.standardLongitude())),
                            float(std::sin(m.standardLongitude())),
                            float(1.0 / scaleMost), 0.0f);
}
}  // namespace

glm::dvec3 unpackIsoNormal(float packed) {
  const double code = double(packed);
  const double qx = std::floor(code / 4096.0), qy = code - 4096.0 * qx;
  glm::dvec2 p(qx / 4095.0 * 2.0 - 1.0, qy / 4095.0 * 2.0 - 1.0);
  glm::dvec3 n(p.x, p.y, 1.0 - std::abs(p.x) - std::abs(p.y));
  if (n.z < 0.0)
    n = glm::dvec3((1.0 - std::abs(p.y)) * (p.x >= 0.0 ? 1.0 : -1.0),
                   (1.0 - std::abs(p.x)) * (p.y >= 0.0 ? 1.0 : -1.0), n.z);
  return glm::normalize(n);
}

// The pixels the bounding mesh can cover: the bounding box of its projected vertices (a
// triangle in front of the camera projects inside its vertices' hull), one pixel wider for
// rasterisation's rounding. The whole image when a vertex lies behind the camera.
gl::Scissor meshFootprint(const BoundingMesh& mesh, const geo::Camera& camera) {
  const int w = camera.widthPx(), h = camera.heightPx();
  double x0 = 1e300, y0 = 1e300, x1 = -1e300, y1 = -1e300;
  for (const glm::vec3& v : mesh.positions) {
    const glm::dvec3 px = camera.projectToPixel(mesh.originMeters + glm::dvec3(v));
    if (px.z < 0.0) return {0, 0, w, h};
    x0 = std::min(x0, px.x);
    x1 = std::max(x1, px.x);
    y0 = std::min(y0, px.y);
    y1 = std::max(y1, px.y);
  }
  return gl::scissorAround(x0, h - y1, x1, h - y0, w, h);  // GL's y runs bottom to top
}

// The ray-cast program's variants (volume_raycast.frag's #defines), as flags.
enum Variant : unsigned {
  kPaper = 1u << 0,
  kSkipping = 1u << 1,
  kPreintegrated = 1u << 2,
  kTimeBlend = 1u << 3,
  kTranslucent = 1u << 4,
  kNonUniform = 1u << 5,
  kNoFaces = 1u << 6,
  kIso = 1u << 7,
  kCurtain = 1u << 8,      // the surface pass's CURTAIN (volume_slice.frag)
  kAboveGround = 1u << 9,  // and its ABOVE_GROUND
  kPaged = 1u << 10,       // a bricked volume through its page table (volume/bricks.hpp)
  kLattice = 1u << 11,     // columns on a cone's lattice (VolumePlacement::lattice)
  kColumns = 1u << 12,     // levels in their columns (VolumePlacement::columns)
  kLayers = 1u << 13,      // translucent surfaces' layers on the ray (frame::TranslucentLayers)
  kPeel = 1u << 14,        // the surface pass's PEEL: a peel pass of those layers
};

// The #defines of a set of variant flags.
std::vector<std::string> definesOf(unsigned variant) {
  std::vector<std::string> defines;
  const std::pair<Variant, const char*> names[] = {
      {kPaper, "PAPER"},           {kSkipping, "SKIPPING"},       {kPreintegrated, "PREINTEGRATED"},
      {kTimeBlend, "TIME_BLEND"},  {kTranslucent, "TRANSLUCENT"}, {kNonUniform, "NON_UNIFORM"},
      {kNoFaces, "NO_FACES"},      {kIso, "ISO"},                 {kPaged, "PAGED"},
      {kLattice, "LATTICE"},       {kColumns, "COLUMNS"},         {kLayers, "LAYERS"},
      {kPeel, "PEEL"}};
  for (const auto& [flag, name] : names)
    if (variant & flag) defines.push_back(name);
  return defines;
}

// The variants every program sampling the volume takes from its grid and texture: the time
// blend, paging, non-uniform axes, a lattice, column levels.
unsigned gridVariant(const VolumePlacement& p, const VolumeSampler& texture) {
  const bool anyNonUniform = !p.axes[0].empty() || !p.axes[1].empty() || !p.axes[2].empty();
  return (texture.fraction() > 0.0 ? kTimeBlend : 0u) | (texture.paged() ? kPaged : 0u) |
         (anyNonUniform ? kNonUniform : 0u) | (p.lattice ? kLattice : 0u) |
         (p.columns ? kColumns : 0u);
}

// A transfer function's table as RGBA texels; @p opaque: every alpha 1 (colours only).
std::vector<float> tableTexels(const TransferFunction& tf, bool opaque) {
  std::vector<float> texels;
  texels.reserve(TransferFunction::kEntries * 4);
  for (const auto& e : tf.table()) texels.insert(texels.end(), {e.x, e.y, e.z, opaque ? 1.0f : e.w});
  return texels;
}

Result<gl::Program*> RayCaster::raycastProgram(unsigned variant) {
  if (auto it = raycast_.find(variant); it != raycast_.end()) return &it->second;
  auto program =
      shaders_.graphics("scene_fullscreen.vert", "volume_raycast.frag", definesOf(variant));
  if (!program) return program.error();
  return &raycast_.emplace(variant, std::move(program.value())).first->second;
}

Result<RayCaster> RayCaster::create(const gl::ShaderLibrary& shaders) {
  RayCaster r;
  r.shaders_ = shaders;
  auto bounds = shaders.graphics("volume_bounds.vert", "volume_bounds.frag");
  if (!bounds) return bounds.error();
  // The default variant now, so that a broken shader fails here and not at the first frame.
  if (auto raycast = r.raycastProgram(kSkipping | kPreintegrated); !raycast) return raycast.error();
  auto cartesian = shaders.graphics("scene_fullscreen.vert", "volume_cartesian.frag");
  if (!cartesian) return cartesian.error();
  r.cartesian_ = std::move(cartesian.value());
  r.bounds_ = std::move(bounds.value());
  r.volumeBlock_ = gl::Buffer::create(sizeof(VolumeBlockData), nullptr, true);
  r.reducedCameraBlock_ = frame::CameraBlock::create();
  r.transfer_ = gl::Texture::create1D(gl::Format::RGBA32F, TransferFunction::kEntries);
  r.preint_ = gl::Texture::create2D(gl::Format::RGBA32F, TransferFunction::kEntries,
                                    TransferFunction::kEntries);
  r.preint_.setFilter(gl::Filter::Linear, gl::Filter::Linear);
  r.preint_.setWrap(gl::Wrap::ClampToEdge);
  return r;
}

namespace {

// A mesh's positions (and triangles, when indexed) on the GPU, attribute 0 = the position.
gl::VertexArray uploadMesh(const std::vector<glm::vec3>& positions,
                           const std::vector<std::uint32_t>* indices, gl::Buffer& vertexBuffer,
                           gl::Buffer& indexBuffer) {
  vertexBuffer = gl::Buffer::create(positions.size() * sizeof(glm::vec3), positions.data());
  gl::VertexArray vao = gl::VertexArray::create();
  vao.setVertexBuffer(0, vertexBuffer, sizeof(glm::vec3));
  vao.setFloatAttribute(0, 0, 3, 0);
  if (indices != nullptr) {
    indexBuffer = gl::Buffer::create(indices->size() * sizeof(std::uint32_t), indices->data());
    vao.setIndexBuffer(indexBuffer);
  }
  return vao;
}

// Where step s's validity box must be read, in grid index: on the box's side of each face that
// is not the grid's edge (beyond such a face every voxel is valid, PreparedVolume::validityBox;
// at the grid's edge the box's texture clamps as the values' does), and how an index maps into
// the box's texture. Both ray casters read it (common_validity.glsl).
struct ValidityWindow {
  glm::vec4 lo, hi;      // lo.w = 1 where there is a box (0: every voxel valid)
  glm::vec4 origin, scale;
};

ValidityWindow validityWindow(const VolumeSampler& texture, int s, glm::vec3 grid) {
  const auto [boxOrigin, boxSize] = texture.validityBox(s);
  constexpr float kFar = 1e30f;
  const glm::vec3 o(boxOrigin), n(boxSize);
  ValidityWindow w;
  w.lo = glm::vec4(o.x > 0.0f ? o.x : -kFar, o.y > 0.0f ? o.y : -kFar, o.z > 0.0f ? o.z : -kFar,
                   boxOrigin.w);
  w.hi = glm::vec4(o.x + n.x < grid.x ? o.x + n.x - 1.0f : kFar,
                   o.y + n.y < grid.y ? o.y + n.y - 1.0f : kFar,
                   o.z + n.z < grid.z ? o.z + n.z - 1.0f : kFar, 0.0f);
  w.origin = glm::vec4(o, 0.0f);
  w.scale = glm::vec4(1.0f / n, 0.0f);
  return w;
}

}  // namespace

RayCaster::MeshBuffers RayCaster::MeshBuffers::upload(BoundingMesh mesh) {
  MeshBuffers b;
  b.mesh = std::move(mesh);
  b.vao = uploadMesh(b.mesh.positions, &b.mesh.indices, b.vertices, b.indices);
  return b;
}

void RayCaster::buildMeshes(double exaggeration) {
  if (!full_.mesh.positions.empty() && full_.mesh.exaggeration == exaggeration) return;
  full_ = MeshBuffers::upload(BoundingMesh::build(placement_, exaggeration));
  visibleBox_ = {};  // rebuilt at this k on next use
  drawnVisible_ = false;
}

bool RayCaster::boundVisible(const VolumeSampler& texture, const RayCastSettings& settings) {
  // With empty-space skipping the adaptive march needs rays only through what can show
  // anything: a mesh around it covers fewer pixels and starts rays nearer the data. The march
  // still clips to the whole volume exactly, in the whole mesh's frame. (The paper's method
  // samples the whole mesh by design.)
  const IndexBox& box = texture.visibleBox();
  const IndexBox whole{0, placement_.nx - 1, 0, placement_.ny - 1, 0, placement_.nz - 1};
  if (settings.method != Method::Adaptive || !settings.emptySpaceSkipping ||
      !settings.visibleBounds || box.empty() || box == whole)
    return false;
  if (!(box == visibleBox_)) {
    visible_ = MeshBuffers::upload(
        BoundingMesh::build(subPlacement(placement_, box), full_.mesh.exaggeration));
    visibleBox_ = box;
  }
  return true;
}

void RayCaster::setPlacement(const VolumePlacement& p) {
  if (hasPlacement_ && p == placement_) return;
  placement_ = p;
  hasPlacement_ = true;
  latticeScaleMost_ = p.lattice ? p.lattice->planePerMetreRange(1.0).second : 1.0;
  full_ = {};  // the meshes follow at the frame's k (buildMeshes)
  curtain_ = {};  // and the curtain (renderCurtain) and a slice's ground (renderSlice)
  ground_ = {};
  visible_ = {};
  visibleBox_ = {};
  drawnVisible_ = false;
  for (int a = 0; a < 3; ++a) {
    axisLookup_[a] = gl::Texture::create1D(gl::Format::RG32F, p.axes[a].empty() ? 2 : kLookupSize);
    if (p.axes[a].empty()) {
      axisLookup_[a].uploadFloat(std::vector<float>{0.0f, 0.0f, 1.0f, 0.0f}, 2);
      continue;
    }
    std::vector<float> texels(2 * kLookupSize);
    for (int i = 0; i < kLookupSize; ++i) {
      const double x = double(i) / double(kLookupSize - 1);
      texels[std::size_t(2 * i)] = float(p.axes[a].index(x) / p.axes[a].cells());
      texels[std::size_t(2 * i + 1)] = float(p.axes[a].cellSize(x));
    }
    axisLookup_[a].uploadFloat(texels, 2);
  }
  // Grid position i of n along axis a, normalised (0 at the first edge, 1 at the last).
  auto position = [&](int a, std::size_t i, std::size_t n) { return gridPosition(p, a, i, n); };
  // Each level's true altitude, for the march's exact level crossings.
  std::vector<float> heights(p.nz);
  for (std::size_t k = 0; k < p.nz; ++k)
    heights[k] = float(p.bottomMeters + position(2, k, p.nz) * (p.topMeters - p.bottomMeters));
  levelHeights_ = gl::Texture::create1D(gl::Format::R32F, int(p.nz));
  levelHeights_.setFilter(gl::Filter::Nearest, gl::Filter::Nearest);
  levelHeights_.uploadFloat(heights, 1);
  // Each meridian and parallel face as (sin, cos) of its longitude or latitude, for the march's
  // exact face crossings; a wrapping axis has its last face back at the first.
  auto faces = [&](int a, std::size_t n, double start, double span) {
    std::vector<float> sc;
    for (std::size_t i = 0; i < n; ++i) {
      const double angle = start + position(a, i, n) * span;
      sc.push_back(float(std::sin(angle)));
      sc.push_back(float(std::cos(angle)));
    }
    gl::Texture t = gl::Texture::create1D(gl::Format::RG32F, int(n));
    t.setFilter(gl::Filter::Nearest, gl::Filter::Nearest);
    t.uploadFloat(sc, 2);
    return t;
  };
  const bool wrap = p.wraps();
  lonFaces_ = faces(0, wrap ? p.nx + 1 : p.nx, p.extent.westRadians(), p.extent.widthRadians());
  latFaces_ = faces(1, p.ny, p.extent.southRadians(), p.extent.heightRadians());
}

void RayCaster::setTransferFunction(const TransferFunction& tf, bool wait) {
  tf_ = tf;
  transfer_.uploadFloat(tableTexels(tf, false), 4);
  // The pre-integrated segments, for one voxel length (a vertical step through one layer; the
  // march scales it to others).
  if (wait) {
    if (building_.valid()) building_.wait();  // its result is stale now: dropped below
    building_ = {};
    pendingTf_.reset();
    uploadPreintegration(preintegrate(tf, 1.0));
    preintStale_ = false;
    return;
  }
  preintStale_ = true;
  pendingTf_ = tf;
  collectPreintegration();
}

void RayCaster::collectPreintegration() {
  if (building_.valid()) {
    if (building_.wait_for(std::chrono::seconds(0)) != std::future_status::ready) return;
    const PreintegrationTable table = building_.get();
    if (!pendingTf_) {  // nothing newer was asked for: this is tf_'s
      uploadPreintegration(table);
      preintStale_ = false;
    }
  }
  if (pendingTf_) {
    building_ = std::async(std::launch::async,
                           [tf = *pendingTf_] { return preintegrate(tf, 1.0); });
    pendingTf_.reset();
  }
}

void RayCaster::uploadPreintegration(const PreintegrationTable& table) {
  std::vector<float> segments;
  segments.reserve(table.entries.size() * 4);
  for (const auto& e : table.entries) segments.insert(segments.end(), {e.x, e.y, e.z, e.w});
  preint_.uploadFloat(segments, 4);
}

Status RayCaster::resize(int width, int height) {
  if (width == width_ && height == height_) return Ok{};
  // Entry and exit are depth only: the ray's parameter follows from the depth and its direction.
  entry_ = gl::Texture::create2D(gl::Format::Depth32F, width, height);
  exit_ = gl::Texture::create2D(gl::Format::Depth32F, width, height);
  color_ = gl::Texture::create2D(gl::Format::RGBA16F, width, height);
  stats_ = gl::Texture::create2D(gl::Format::RGBA32F, width, height);
  for (gl::Texture* t : {&entry_, &exit_, &color_, &stats_})
    t->setFilter(gl::Filter::Nearest, gl::Filter::Nearest);
  entryFb_ = gl::Framebuffer::create();
  entryFb_.attachDepth(entry_);
  exitFb_ = gl::Framebuffer::create();
  exitFb_.attachDepth(exit_);
  marchFb_ = gl::Framebuffer::create();
  marchFb_.attachColor(0, color_);
  marchFb_.attachColor(1, stats_);
  for (auto* fb : {&entryFb_, &exitFb_})
    if (auto s = fb->finalize(0); !s) return makeError("entry/exit target: " + s.error().message);
  if (auto s = marchFb_.finalize(2); !s) return makeError("ray-cast target: " + s.error().message);
  width_ = width;
  height_ = height;
  lastFootprint_ = {0, 0, width, height};  // new textures: everything is to be cleared
  return Ok{};
}

gl::Scissor RayCaster::drawEntryExit(gl::Device& device, const geo::Camera& camera,
                                     const frame::CameraBlock& cameraBlock, const MeshBuffers& drawn) {
  const int indexCount = int(drawn.mesh.indices.size());
  // Every target is zero outside the mesh's footprint. Only what the last frame's footprint
  // and this one's cover can differ from that, so only that is cleared. At reduced resolution
  // the frame's footprint is scaled to the targets, a pixel wider for the rounding.
  frameFootprint_ = meshFootprint(drawn.mesh, camera);
  gl::Scissor footprint = frameFootprint_;
  if (width_ != camera.widthPx() || height_ != camera.heightPx()) {
    const double sx = double(width_) / camera.widthPx(), sy = double(height_) / camera.heightPx();
    footprint = gl::scissorAround(footprint.x * sx - 1.0, footprint.y * sy - 1.0,
                                  (footprint.x + footprint.width) * sx + 1.0,
                                  (footprint.y + footprint.height) * sy + 1.0, width_, height_);
  }
  const gl::Scissor cleared = gl::unite(footprint, lastFootprint_);
  lastFootprint_ = footprint;
  bounds_.use();
  cameraBlock.bind();
  // The mesh lies in the grid's axes, as @p camera does (inGridAxes); the shader turns it back.
  bounds_.set("uOriginRel", glm::vec3(drawn.mesh.originMeters - camera.positionMeters()));
  bounds_.set("uGridToScene", glm::mat3(glm::transpose(placement_.rotation.toGrid)));
  // Entries: nearest front faces (reversed-Z: greater is nearer).
  device.state().apply({gl::DepthTest::Off, true, gl::Blend::Off, gl::Cull::Off, cleared});
  entryFb_.bind(width_, height_);
  entryFb_.clearDepth(0.0f);
  device.state().apply({gl::DepthTest::Greater, true, gl::Blend::Off, gl::Cull::Back, footprint});
  drawn.vao.drawIndexed(gl::Primitive::Triangles, indexCount);
  // Exits: farthest back faces.
  device.state().apply({gl::DepthTest::Off, true, gl::Blend::Off, gl::Cull::Off, cleared});
  exitFb_.bind(width_, height_);
  exitFb_.clearDepth(1.0f);
  device.state().apply({gl::DepthTest::Less, true, gl::Blend::Off, gl::Cull::Front, footprint});
  drawn.vao.drawIndexed(gl::Primitive::Triangles, indexCount);
  // The march's targets: cleared where last frame or this one may write.
  gl::PipelineState clear;
  clear.scissor = cleared;
  device.state().apply(clear);
  marchFb_.bind(width_, height_);
  marchFb_.clearColor(0, glm::vec4(0.0f));
  marchFb_.clearColor(1, glm::vec4(0.0f));
  return footprint;
}

void RayCaster::uploadVolumeBlock(const geo::Camera& camera, const VolumeSampler& texture,
                                  const RayCastSettings& settings, double k) {
  const VolumePlacement& p = placement_;
  VolumeBlockData b{};
  // The local frame at the mesh origin: rows east, north, up (scene → local).
  const glm::dvec3 origin = full_.mesh.originMeters;
  const geo::Cartographic oc = geo::toCartographic(origin, k);
  const geo::LocalFrame f = geo::localFrame(oc.longitudeRadians, oc.latitudeRadians);
  for (int i = 0; i < 3; ++i)
    b.toLocal[i] = glm::vec4(float(f.east[i]), float(f.north[i]), float(f.up[i]), 0.0f);
  const double r0 = glm::length(origin), R = geo::kEarthRadiusMeters;
  b.originRel = glm::vec3(origin - camera.positionMeters());
  b.originRadius = float(r0);
  b.originC = float((r0 - R) * (r0 + R));
  b.originLift = float(r0 - R);
  // The shells as r0² − radius², in double: the difference of two Earth-sized squares.
  const double rBottom = R + p.bottomMeters * k, rTop = R + p.topMeters * k;
  b.shellC = glm::vec2(float((r0 - rBottom) * (r0 + rBottom)), float((r0 - rTop) * (r0 + rTop)));
  b.radius = float(R);
  // The origin's place on the grid's normalised axes, in double (locate() adds small angles).
  b.originAngles = glm::vec4(
      float(p.extent.longitudeOffsetRadians(oc.longitudeRadians) / p.extent.widthRadians()),
      float((oc.latitudeRadians - p.extent.southRadians()) / p.extent.heightRadians()),
      float(std::sin(oc.latitudeRadians)), float(std::cos(oc.latitudeRadians)));
  b.exaggeration = float(k);
  b.west = float(p.extent.westRadians());
  b.width = float(p.extent.widthRadians());
  b.south = float(p.extent.southRadians());
  b.height = float(p.extent.heightRadians());
  b.bottom = float(p.bottomMeters);
  b.top = float(p.topMeters);
  const bool wrap = p.wraps();
  b.global = wrap ? 1 : 0;
  b.cells = glm::vec3(float(wrap ? p.nx : p.nx - 1), float(p.ny - 1), float(p.nz - 1));
  b.minCell = 1.0f / b.cells;
  for (int a = 0; a < 3; ++a) {
    if (p.axes[a].empty()) continue;
    b.nonUniform[a] = 1;
    b.minCell[a] = float(p.axes[a].minCellSize());
  }
  b.lookupSize = float(kLookupSize);
  b.texSize = glm::vec3(float(p.nx), float(p.ny), float(p.nz));
  b.columnCount = glm::vec2(float(texture.nearestVisible().width()),
                            float(texture.nearestVisible().height()));
  b.inside = cameraInside(camera, p, k) ? 1 : 0;
  b.samples = settings.samples;
  b.stepVoxels = float(settings.stepVoxels);
  b.earlyStop = settings.earlyTermination ? 1 : 0;
  b.tfMin = float(tf_.minValue());
  b.tfMax = float(tf_.maxValue());
  b.normalized = texture.format() == TextureFormat::R8 ? 1 : 0;
  b.normMin = float(texture.normalizedMin());
  b.normRange = float(texture.normalizedMax() - texture.normalizedMin());
  b.timeFraction = float(texture.fraction());
  for (int s = 0; s < 2; ++s) {
    const ValidityWindow w = validityWindow(texture, s, b.texSize);
    b.validityLo[s] = w.lo;
    b.validityHi[s] = w.hi;
    b.validityOrigin[s] = w.origin;
    b.validityScale[s] = w.scale;
  }
  b.surfaceAlpha = float(std::clamp(settings.surfaceAlpha, 0.0, 1.0));
  const auto& surfaces = settings.iso.surfaces;
  b.isoCount = int(std::min<std::size_t>(surfaces.size(), kMaxIsoSurfaces));
  for (int i = 0; i < b.isoCount; ++i) {
    b.iso[i] = glm::vec4(float(surfaces[std::size_t(i)].value), 0.0f, 0.0f, 0.0f);
    b.isoColor[i] = glm::vec4(glm::vec3(surfaces[std::size_t(i)].colorLinear),
                              float(surfaces[std::size_t(i)].opacity));
  }
  b.showVolume = settings.iso.showVolume ? 1 : 0;
  texture.fillPaging(b);
  const glm::mat3 gridFromScene(p.rotation.toGrid);
  for (int i = 0; i < 3; ++i) b.gridFromScene[i] = glm::vec4(gridFromScene[i], 0.0f);
  if (p.lattice) fillLattice(*p.lattice, latticeScaleMost_, b);
  volumeBlock_.update(0, sizeof(b), &b);
  volumeBlock_.bindUniform(ATMO_BLOCK_VOLUME);
}

void RayCaster::bindMarchTextures(const frame::GBuffer& gbuffer, const VolumeSampler& texture,
                                  bool preintegrated) const {
  entry_.bind(ATMO_RAYCAST_ENTRY);
  exit_.bind(ATMO_RAYCAST_EXIT);
  gbuffer.position().bind(ATMO_RAYCAST_SURFACE);
  gbuffer.color().bind(ATMO_RAYCAST_SURFACE_COLOR);
  texture.bind();
  texture.nearestVisible().bind(ATMO_RAYCAST_NEAREST_VISIBLE);
  transfer_.bind(ATMO_RAYCAST_TRANSFER);
  if (preintegrated) preint_.bind(ATMO_RAYCAST_PREINTEGRATED);
  for (unsigned a = 0; a < 3; ++a) axisLookup_[a].bind(ATMO_RAYCAST_AXIS_LOOKUP_X + a);
  levelHeights_.bind(ATMO_RAYCAST_LEVEL_HEIGHTS);
  lonFaces_.bind(ATMO_RAYCAST_LON_FACES);
  latFaces_.bind(ATMO_RAYCAST_LAT_FACES);
}

Status RayCaster::render(gl::Device& device, gl::PassTimer& timer, const geo::Camera& camera,
                         const frame::CameraBlock& cameraBlock, const frame::GBuffer& gbuffer,
                         const VolumeSampler& texture, const RayCastSettings& settings,
                         double exaggeration, int reduction,
                         const frame::TranslucentLayers* layers) {
  if (!hasPlacement_ || texture.empty()) return makeError("ray caster: no volume to draw");
  if (reduction < 1 || reduction > kMaxReduction)
    return makeError(fmt::format("ray caster: reduction {} is outside 1..{}", reduction, kMaxReduction));
  // At reduction r the march runs on ⌈w/r⌉ × ⌈h/r⌉ pixels over the same frustum.
  const int w = camera.widthPx(), h = camera.heightPx();
  if (auto s = resize((w + reduction - 1) / reduction, (h + reduction - 1) / reduction); !s) return s;
  const frame::CameraBlock& block = reduction == 1 ? cameraBlock : reducedCameraBlock_;
  if (reduction > 1) reducedCameraBlock_.update(camera, width_, height_);
  buildMeshes(exaggeration);
  drawnVisible_ = boundVisible(texture, settings);
  // The meshes and the march's frame lie in the grid's axes; so does the camera they meet.
  const geo::Camera grid = inGridAxes(camera, placement_);

  timer.beginPass("entry_exit");
  const gl::Scissor footprint =
      drawEntryExit(device, grid, block, drawnVisible_ ? visible_ : full_);
  timer.endPass();

  collectPreintegration();
  const bool preintegrated =
      settings.method == Method::Adaptive && settings.preintegrated && !preintStale_;
  unsigned variant = gridVariant(placement_, texture) |
                     (settings.surfaceAlpha < 1.0 ? kTranslucent : 0u) | (layers ? kLayers : 0u);
  if (settings.method == Method::Paper)
    variant |= kPaper;
  else
    variant |= (settings.emptySpaceSkipping ? kSkipping : 0u) |
               (preintegrated ? kPreintegrated : 0u) | (settings.faceStops ? 0u : kNoFaces) |
               (settings.iso.empty() ? 0u : kIso);
  auto program = raycastProgram(variant);
  if (!program) return program.error();

  timer.beginPass("raycast");
  // Only the mesh's footprint runs the ray cast.
  gl::PipelineState march;
  march.scissor = footprint;
  device.state().apply(march);
  program.value()->use();
  block.bind();
  uploadVolumeBlock(grid, texture, settings, exaggeration);
  bindMarchTextures(gbuffer, texture, preintegrated);
  if (layers) {
    layers->bind(ATMO_RAYCAST_LAYER_COLOR, ATMO_RAYCAST_LAYER_DISTANCE);
    program.value()->set("uLayerCount", layers->layers());
  }
  device.drawFullscreenTriangle();
  device.state().apply({});
  timer.endPass();
  return Ok{};
}

Result<gl::Program*> RayCaster::surfaceProgram(const VolumeSampler& texture, unsigned kind) {
  const unsigned variant = gridVariant(placement_, texture) | kind;
  if (auto it = surface_.find(variant); it != surface_.end()) return &it->second;
  std::vector<std::string> defines = definesOf(variant & ~(kCurtain | kAboveGround));
  if (kind & kCurtain) defines.push_back("CURTAIN");
  if (kind & kAboveGround) defines.push_back("ABOVE_GROUND");
  const bool mesh = (kind & (kCurtain | kAboveGround)) != 0;
  auto program = shaders_.graphics(mesh ? "volume_surface.vert" : "scene_fullscreen.vert",
                                   "volume_slice.frag", defines);
  if (!program) return program.error();
  return &surface_.emplace(variant, std::move(program.value())).first->second;
}

void RayCaster::SurfaceColours::bind(const TransferFunction& tf, unsigned unit) {
  if (texture.name() == 0) {
    texture = gl::Texture::create1D(gl::Format::RGBA32F, TransferFunction::kEntries);
    table.clear();
  }
  if (tf.table() != table) {  // uploaded when they change, not every frame
    table = tf.table();
    texture.uploadFloat(tableTexels(tf, true), 4);
  }
  texture.bind(unit);
}

void RayCaster::bindSurface(gl::Program& program, const geo::Camera& camera,
                            const frame::CameraBlock& cameraBlock, const VolumeSampler& texture,
                            const TransferFunction& tf, double exaggeration) {
  buildMeshes(exaggeration);  // the march's frame (VolumeBlock) is at the whole mesh's origin
  program.use();
  cameraBlock.bind();
  uploadVolumeBlock(inGridAxes(camera, placement_), texture, RayCastSettings{}, exaggeration);
  program.set("uSliceMin", float(tf.minValue()));
  program.set("uSliceMax", float(tf.maxValue()));
  texture.bind();
  for (unsigned a = 0; a < 3; ++a) axisLookup_[a].bind(ATMO_RAYCAST_AXIS_LOOKUP_X + a);
}

Status RayCaster::renderSlice(gl::Device& device, const geo::Camera& camera,
                              const frame::CameraBlock& cameraBlock, const VolumeSampler& texture,
                              const Slice& slice, double exaggeration, int peel) {
  if (!hasPlacement_ || texture.empty()) return makeError("slice: no volume to sample");
  const bool aboveGround = slice.groundMeters != nullptr;
  if (aboveGround && slice.groundMeters->size() != placement_.nx * placement_.ny)
    return makeError("slice: its ground is not on the volume's grid");
  auto program = surfaceProgram(texture, (aboveGround ? kAboveGround : 0u) | (peel >= 0 ? kPeel : 0u));
  if (!program) return program.error();
  gl::Program& p = *program.value();
  bindSurface(p, camera, cameraBlock, texture, slice.transfer, exaggeration);
  sliceColours_.bind(slice.transfer, ATMO_SLICE_TRANSFER);
  p.set("uSliceOpacity", float(surfaceOpacity(slice.opacity)));
  if (peel >= 0) p.set("uPeelLayer", peel);
  device.state().apply({gl::DepthTest::Greater, true, gl::Blend::Off, gl::Cull::Off, {}});
  if (aboveGround) {
    // The mesh follows the ground, H and k; the ground's texture follows the ground.
    const bool newGround = ground_.source != slice.groundMeters;
    if (newGround) {
      ground_.source = slice.groundMeters;
      ground_.heights = gl::Texture::create2D(gl::Format::R32F, int(placement_.nx), int(placement_.ny));
      ground_.heights.uploadFloat(*ground_.source, 1);
    }
    if (newGround || ground_.mesh.exaggeration != exaggeration ||
        ground_.mesh.heightMeters != slice.heightMeters) {
      ground_.mesh = buildGroundMesh(placement_, *ground_.source, slice.heightMeters, exaggeration);
      ground_.vao = uploadMesh(ground_.mesh.positions, &ground_.mesh.indices, ground_.vertices,
                               ground_.indices);
    }
    ground_.heights.bind(ATMO_SLICE_GROUND);
    // The ground's mesh lies in the grid's axes (buildGroundMesh), turned back by the shader.
    const geo::Camera grid = inGridAxes(camera, placement_);
    p.set("uMeshOriginRel", glm::vec3(ground_.mesh.originMeters - grid.positionMeters()));
    p.set("uMeshToScene", glm::mat3(glm::transpose(placement_.rotation.toGrid)));
    p.set("uSliceHeight", float(slice.heightMeters));
    ground_.vao.drawIndexed(gl::Primitive::Triangles, int(ground_.mesh.indices.size()));
  } else {
    // |c|² − r², r = R + H·k, c the Earth's centre from the camera: in double, it cancels.
    const double c = glm::length(camera.positionMeters());
    const double r = geo::kEarthRadiusMeters + slice.heightMeters * exaggeration;
    p.set("uSliceC", float((c - r) * (c + r)));
    device.drawFullscreenTriangle();
  }
  device.state().apply({});
  return Ok{};
}

Status RayCaster::renderCurtain(gl::Device& device, const geo::Camera& camera,
                                const frame::CameraBlock& cameraBlock,
                                const VolumeSampler& texture, const Section& section,
                                double exaggeration, int peel) {
  if (!hasPlacement_ || texture.empty()) return makeError("section: no volume to sample");
  if (section.points.size() < 2) return makeError("section: expected at least 2 points");
  auto program = surfaceProgram(texture, kCurtain | (peel >= 0 ? kPeel : 0u));
  if (!program) return program.error();
  // The mesh follows the points and k (rebuilt when either changes, a few hundred vertices).
  if (curtain_.points != section.points || curtain_.mesh.exaggeration != exaggeration) {
    curtain_.points = section.points;
    curtain_.mesh = buildCurtainMesh(section.points, placement_, exaggeration);
    gl::Buffer unused;
    curtain_.vao = uploadMesh(curtain_.mesh.positions, nullptr, curtain_.vertices, unused);
  }
  gl::Program& p = *program.value();
  bindSurface(p, camera, cameraBlock, texture, section.transfer, exaggeration);
  sectionColours_.bind(section.transfer, ATMO_SLICE_TRANSFER);
  p.set("uMeshOriginRel", glm::vec3(curtain_.mesh.originMeters - camera.positionMeters()));
  p.set("uMeshToScene", glm::mat3(1.0f));  // the curtain's mesh is the section's, in scene axes
  p.set("uSliceOpacity", float(surfaceOpacity(section.opacity)));
  if (peel >= 0) p.set("uPeelLayer", peel);
  device.state().apply({gl::DepthTest::Greater, true, gl::Blend::Off, gl::Cull::Off, {}});
  curtain_.vao.draw(gl::Primitive::Triangles, 0, int(curtain_.mesh.positions.size()));
  device.state().apply({});
  return Ok{};
}

Status RayCaster::renderCartesian(gl::Device& device, gl::PassTimer& timer,
                                  const geo::Camera& camera, const frame::CameraBlock& cameraBlock,
                                  const frame::GBuffer& gbuffer, const VolumeTexture& texture,
                                  const CartesianBox& box, const RayCastSettings& settings) {
  if (texture.empty()) return makeError("ray caster: no Cartesian volume to draw");
  if (auto s = resize(camera.widthPx(), camera.heightPx()); !s) return s;
  timer.beginPass("raycast");
  lastFootprint_ = {0, 0, width_, height_};  // it writes every pixel of the march targets
  device.state().apply({});
  marchFb_.bind(width_, height_);
  gl::Program& r = cartesian_;
  r.use();
  cameraBlock.bind();
  r.set("uBoxCornerRel", glm::vec3(box.cornerMeters - camera.positionMeters()));
  r.set("uSceneToBox", glm::mat3(glm::transpose(box.axes)));
  r.set("uBoxSize", glm::vec3(box.sizeMeters));
  r.set("uVoxel", glm::vec3(box.voxelMeters));
  r.set("uStepVoxels", float(settings.stepVoxels));
  r.set("uEarlyStop", settings.earlyTermination ? 1 : 0);
  r.set("uTfMin", float(tf_.minValue()));
  r.set("uTfMax", float(tf_.maxValue()));
  const gl::Texture& values = texture.values();
  const glm::vec3 texSize(float(values.width()), float(values.height()), float(values.depth()));
  r.set("uTexSize", texSize);
  // The window in the values' texture coordinates tc = (i + 0.5) / size of grid index i, where
  // the box's coordinate (i − origin + 0.5) · scale is tc · size · scale − origin · scale.
  const ValidityWindow w = validityWindow(texture, 0, texSize);
  const glm::vec3 lo = (glm::vec3(w.lo) + 0.5f) / texSize, hi = (glm::vec3(w.hi) + 0.5f) / texSize;
  r.set("uValidityLo", glm::vec4(lo, w.lo.w));
  r.set("uValidityHi", glm::vec4(hi, 0.0f));
  const glm::vec3 scale(w.scale);
  r.set("uValidityScale", texSize * scale);
  r.set("uValidityOffset", -glm::vec3(w.origin) * scale);
  gbuffer.position().bind(ATMO_RAYCAST_SURFACE);
  texture.bind();
  transfer_.bind(ATMO_RAYCAST_TRANSFER);
  device.drawFullscreenTriangle();
  timer.endPass();
  return Ok{};
}

}  // namespace atmo::volume
