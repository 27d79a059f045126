#include "atmoglobe/globe/terrain_pass.hpp"

#include "atmoglobe/core/shader_interface.hpp"

#include <algorithm>
#include <cmath>
#include <cstddef>

#include "atmoglobe/geo/earth.hpp"
#include "atmoglobe/globe/sphere_pass.hpp"

namespace atmo::globe {

namespace {
constexpr float kAnisotropy = 16.0f;
}  // namespace

Result<TerrainPass> TerrainPass::create(const gl::ShaderLibrary& shaders) {
  auto program = shaders.graphics("globe_terrain.vert", "globe_terrain.frag");
  if (!program) return program.error();
  TerrainPass pass;
  pass.program_ = std::move(program.value());
  const auto& idx = tileIndices();
  pass.indices_ = gl::Buffer::create(idx.size() * sizeof(std::uint32_t), idx.data());
  return pass;
}

void TerrainPass::setImagery(const io::Image& image) {
  const int levels = 1 + int(std::floor(std::log2(double(std::max(image.width, image.height)))));
  imagery_ = gl::Texture::create2D(gl::Format::SRGB8_ALPHA8, image.width, image.height, levels);
  imagery_.uploadRgba8(image.rgba);
  imagery_.generateMipmaps();
  imagery_.setFilter(gl::Filter::LinearMipmapLinear, gl::Filter::Linear);
  imagery_.setWrapS(gl::Wrap::Repeat);
  imageryDegrees_ = 360.0 / image.width;
  // Oblique views look along the surface; isotropic mipmaps would blur them to the coarse level.
  anisotropy_ = imagery_.setAnisotropy(kAnisotropy);
}

void TerrainPass::setImageryTiles(std::shared_ptr<ImageryTiles> tiles) {
  tiles_ = std::move(tiles);
  gpuImagery_.clear();
}

std::vector<const TerrainPass::GpuImagery*> TerrainPass::imageryFor(
    const std::vector<std::shared_ptr<const TileMesh>>& meshes, bool wait,
    TerrainDrawStats& stats) {
  std::vector<const GpuImagery*> out(meshes.size(), nullptr);
  if (!tiles_) return out;
  for (auto it = gpuImagery_.begin(); it != gpuImagery_.end();)
    it = it->second.tile.expired() ? gpuImagery_.erase(it) : std::next(it);
  std::vector<TileKey> wanted;
  std::vector<int> slot(meshes.size(), -1);
  for (std::size_t i = 0; i < meshes.size(); ++i) {
    const auto want = tiles_->want(meshes[i]->key);
    if (!want) continue;
    auto found = std::find(wanted.begin(), wanted.end(), *want);
    slot[i] = int(found - wanted.begin());
    if (found == wanted.end()) wanted.push_back(*want);
  }
  const auto resolved = tiles_->resolve(wanted, wait);
  stats.imageryTilesPending = tiles_->pending();
  for (std::size_t i = 0; i < meshes.size(); ++i) {
    if (slot[i] < 0) continue;
    const auto& tile = resolved[std::size_t(slot[i])];
    if (!tile || tile->image.rgba.empty()) continue;
    auto [it, added] = gpuImagery_.try_emplace(tile->key);
    GpuImagery& g = it->second;
    if (added || g.tile.lock() != tile) {
      g.tile = tile;
      const int levels = 1 + int(std::floor(std::log2(double(kImageryTileImage))));
      g.texture = gl::Texture::create2D(gl::Format::SRGB8_ALPHA8, kImageryTileImage,
                                        kImageryTileImage, levels);
      g.texture.uploadRgba8(tile->image.rgba);
      g.texture.generateMipmaps();
      g.texture.setFilter(gl::Filter::LinearMipmapLinear, gl::Filter::Linear);
      g.texture.setWrap(gl::Wrap::ClampToEdge);
      g.texture.setAnisotropy(anisotropy_);
    }
    out[i] = &g;
    ++stats.imageryTiles;
  }
  return out;
}

void TerrainPass::bindImagery(const GpuImagery* imagery) {
  program_.set("uHasTile", imagery != nullptr ? 1 : 0);
  if (imagery == nullptr) return;
  const auto tile = imagery->tile.lock();
  const TileBounds b = tileBounds(tile->key);
  // vUv: u = (lon + π) / 2π eastward, v = (π/2 − lat) / π southward.
  program_.set("uTileRect", glm::vec4(float((b.west + geo::kPi) / geo::kTwoPi),
                                      float((0.5 * geo::kPi - b.north) / geo::kPi),
                                      float((b.east - b.west) / geo::kTwoPi),
                                      float((b.north - b.south) / geo::kPi)));
  imagery->texture.bind(ATMO_TERRAIN_TILE_IMAGERY);
}

TerrainDrawStats TerrainPass::draw(gl::Device& device, const geo::Camera& camera,
                                   const frame::CameraBlock& cameraBlock, TileCache& cache,
                                   double exaggeration,
                                   const TerrainOptions& options, const TerrainStyle& style,
                                   bool waitForTiles) {
  const double k = style.heights ? exaggeration : 0.0;
  const TileSelection selection = selectTiles(cache.model(), camera, k, options);
  const auto meshes = cache.resolve(selection.tiles, waitForTiles);
  TerrainDrawStats stats;
  stats.tilesWanted = selection.tiles.size();
  stats.tilesDrawn = meshes.size();
  stats.tilesPending = cache.pending();

  // GPU copies follow the cache: a tile it evicted is released here.
  for (auto it = gpu_.begin(); it != gpu_.end();)
    it = it->second.mesh.expired() ? gpu_.erase(it) : std::next(it);

  device.state().apply({gl::DepthTest::Greater, true, gl::Blend::Off, gl::Cull::Off});
  program_.use();
  cameraBlock.bind();
  program_.set("uExaggeration", float(k));
  program_.set("uHasImagery", style.imagery && hasImagery() ? 1 : 0);
  program_.set("uShade", style.shade ? 1 : 0);
  program_.set("uLightDir", glm::vec3(style.lightDirection));
  FieldLayer::bind(program_, style.field, style.fieldStyle);
  if (hasImagery()) {
    const float wanted = style.anisotropic ? kAnisotropy : 1.0f;
    if (wanted != anisotropy_) anisotropy_ = imagery_.setAnisotropy(wanted);
    imagery_.bind(ATMO_TERRAIN_IMAGERY);
  }
  const auto imagery = imageryFor(meshes, waitForTiles, stats);
  for (std::size_t m = 0; m < meshes.size(); ++m) {
    const auto& mesh = meshes[m];
    bindImagery(style.imagery ? imagery[m] : nullptr);
    auto [it, added] = gpu_.try_emplace(mesh->key);
    GpuTile& g = it->second;
    if (added || g.mesh.lock() != mesh) {
      g.mesh = mesh;
      g.vertices = gl::Buffer::create(mesh->vertices.size() * sizeof(TileVertex),
                                      mesh->vertices.data());
      g.vao = gl::VertexArray::create();
      g.vao.setVertexBuffer(0, g.vertices, sizeof(TileVertex));
      g.vao.setFloatAttribute(0, 0, 3, offsetof(TileVertex, offset));
      g.vao.setFloatAttribute(1, 0, 3, offsetof(TileVertex, up));
      g.vao.setFloatAttribute(2, 0, 1, offsetof(TileVertex, height));
      g.vao.setFloatAttribute(3, 0, 1, offsetof(TileVertex, rawHeight));
      g.vao.setFloatAttribute(4, 0, 2, offsetof(TileVertex, uv));
      g.vao.setFloatAttribute(5, 0, 2, offsetof(TileVertex, slope));
      g.vao.setFloatAttribute(6, 0, 1, offsetof(TileVertex, skirt));
      g.vao.setIndexBuffer(indices_);
    }
    stats.deepestLevel = std::max(stats.deepestLevel, mesh->key.level);
    program_.set("uTileRel", glm::vec3(mesh->centre - camera.positionMeters()));
    program_.set("uSkirtDepth", float(mesh->skirtMeters(k)));
    g.vao.drawIndexed(gl::Primitive::Triangles, int(tileIndices().size()));
  }
  return stats;
}

}  // namespace atmo::globe
