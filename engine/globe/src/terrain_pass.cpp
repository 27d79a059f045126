#include "atmoglobe/globe/terrain_pass.hpp"

#include "atmoglobe/core/shader_interface.hpp"

#include <algorithm>
#include <cmath>
#include <cstddef>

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
  // Oblique views look along the surface; isotropic mipmaps would blur them to the coarse level.
  anisotropy_ = imagery_.setAnisotropy(kAnisotropy);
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
  for (const auto& mesh : meshes) {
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
