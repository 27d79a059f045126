#pragma once
/** @file
 * Pass 1's terrain: the tiles a view selects, drawn into the bound G-buffer with imagery draped
 * over them (or a hypsometric ramp), lit from the heightfield's normals.
 */
#include <map>
#include <memory>

#include "atmoglobe/core/result.hpp"
#include "atmoglobe/frame/camera_block.hpp"
#include "atmoglobe/geo/camera.hpp"
#include "atmoglobe/gl/context.hpp"
#include "atmoglobe/gl/objects.hpp"
#include "atmoglobe/gl/shader.hpp"
#include "atmoglobe/globe/field_layer.hpp"
#include "atmoglobe/globe/imagery_tiles.hpp"
#include "atmoglobe/globe/tile_cache.hpp"
#include "atmoglobe/io/image.hpp"

namespace atmo::globe {

/** @brief How the terrain looks this frame. */
struct TerrainStyle {
  /** @brief Draw heights (the terrain layer); off gives a smooth sphere with the imagery. */
  bool heights = true;
  /** @brief Drape the imagery when one is loaded; off (or none) uses the hypsometric ramp. */
  bool imagery = true;
  /** @brief Unit direction towards the light, scene axes. */
  glm::dvec3 lightDirection{1.0, 0.0, 0.0};
  bool shade = true;
  /** @brief The imagery filtered anisotropically (16×); off: trilinear, what a moving frame
   * draws (on llvmpipe anisotropic filtering is most of the imagery's cost). */
  bool anisotropic = true;
  /** @brief A 2D field over the ground (null: none), drawn as @p fieldStyle says. */
  const FieldLayer* field = nullptr;
  FieldStyle fieldStyle;
};

/** @brief What the last draw did. */
struct TerrainDrawStats {
  std::size_t tilesWanted = 0;  ///< selected by screen-space error
  std::size_t tilesDrawn = 0;   ///< drawn (ancestors stand in for tiles not built yet)
  std::size_t tilesPending = 0;
  int deepestLevel = 0;
  std::size_t imageryTiles = 0;         ///< tiles drawn with their own imagery
  std::size_t imageryTilesPending = 0;  ///< imagery tiles queued or being read
};

class TerrainPass {
 public:
  static Result<TerrainPass> create(const gl::ShaderLibrary& shaders);
  /** @brief Uploads the imagery (equirectangular, −180…180, north row first) with mipmaps. */
  void setImagery(const io::Image& image);
  bool hasImagery() const { return bool(imagery_.name()); }
  /** @brief Pixel size of the global imagery, degrees (0 when none). */
  double imageryDegrees() const { return imageryDegrees_; }
  /** @brief Imagery tiles drawn over the global imagery where they have data (null: none). */
  void setImageryTiles(std::shared_ptr<ImageryTiles> tiles);
  const ImageryTiles* imageryTiles() const { return tiles_.get(); }
  /**
   * @brief Draws into the bound, cleared G-buffer. @p waitForTiles builds every selected tile
   * first (headless pictures); otherwise missing tiles are drawn as built ancestors.
   */
  TerrainDrawStats draw(gl::Device& device, const geo::Camera& camera,
                        const frame::CameraBlock& cameraBlock, TileCache& cache,
                        double exaggeration, const TerrainOptions& options,
                        const TerrainStyle& style, bool waitForTiles);

 private:
  struct GpuTile {
    std::weak_ptr<const TileMesh> mesh;
    gl::Buffer vertices;
    gl::VertexArray vao;
  };
  gl::Program program_;
  gl::Buffer indices_;
  gl::Texture imagery_;
  float anisotropy_ = 1.0f;  // imagery_'s anisotropy now
  struct GpuImagery {
    std::weak_ptr<const ImageryTile> tile;
    gl::Texture texture;
  };
  // The imagery tile each mesh draws (null: the global imagery alone), uploaded as needed.
  std::vector<const GpuImagery*> imageryFor(const std::vector<std::shared_ptr<const TileMesh>>& meshes,
                                            bool wait, TerrainDrawStats& stats);
  void bindImagery(const GpuImagery* imagery);

  std::map<TileKey, GpuTile> gpu_;
  double imageryDegrees_ = 0.0;
  std::shared_ptr<ImageryTiles> tiles_;
  std::map<TileKey, GpuImagery> gpuImagery_;
};

}  // namespace atmo::globe
