#pragma once
/** @file
 * One frame: which passes run, in which order, into which target. Pass 1 fills the G-buffer with
 * the globe; the present pass resolves it over the sky into an sRGB RGBA8 image with the screen-
 * space marks. Later passes (entry/exit, ray cast) slot in between.
 */
#include <cstdint>
#include <filesystem>
#include <functional>
#include <limits>
#include <map>
#include <memory>
#include <optional>
#include <vector>

#include "atmoglobe/core/result.hpp"
#include "atmoglobe/geo/camera.hpp"
#include "atmoglobe/gl/context.hpp"
#include "atmoglobe/gl/shader.hpp"
#include "atmoglobe/gl/timer.hpp"
#include "atmoglobe/frame/camera_block.hpp"
#include "atmoglobe/frame/gbuffer.hpp"
#include "atmoglobe/frame/translucent_layers.hpp"
#include "atmoglobe/globe/field_layer.hpp"
#include "atmoglobe/globe/label_pass.hpp"
#include "atmoglobe/globe/line_pass.hpp"
#include "atmoglobe/globe/model_pass.hpp"
#include "atmoglobe/globe/sphere_pass.hpp"
#include "atmoglobe/globe/terrain_pass.hpp"
#include "atmoglobe/globe/tile_cache.hpp"
#include "atmoglobe/io/image.hpp"
#include "atmoglobe/scene/layers.hpp"
#include "atmoglobe/volume/brick_pool.hpp"
#include "atmoglobe/volume/prepared_volume.hpp"
#include "atmoglobe/volume/ray_caster.hpp"
#include "atmoglobe/volume/transfer_function.hpp"
#include "atmoglobe/volume/volume_texture.hpp"

namespace atmo::scene {

/** @brief What a frame shows besides the camera. */
struct FrameSettings {
  Layers layers = Layers::defaults();
  /**
   * @brief Vertical exaggeration k shared by every layer (R + h·k): its one home. Every pass gets
   * it from here as an argument; nothing else stores it.
   */
  double exaggeration = 1.0;
  /** @brief Where the volume sits (extent, altitudes, grid, axes). */
  volume::VolumePlacement placement;
  volume::RayCastSettings rayCast;
  /**
   * @brief The volume ray cast on 1/r of the frame's width and height (1..RayCaster::
   * kMaxReduction) and upsampled against the full-resolution G-buffer, so that the globe,
   * overlays and labels stay sharp: the viewer's frames while the camera moves.
   */
  int volumeReduction = 1;
  /** @brief The imagery filtered anisotropically; off (moving frames): trilinear, 39 → 23 ms
   * of terrain along the bundled path at 640×360 on llvmpipe. */
  bool anisotropicImagery = true;
  /** @brief Terrain tile selection (screen-space error, tile limit). */
  globe::TerrainOptions terrain;
  /** @brief Build every selected tile before drawing (pictures); a window draws what is ready. */
  bool waitForTiles = true;
  /**
   * @brief Opacity of the globe (terrain, imagery, sphere): below 1 the ground is translucent
   * and data below it (ocean depths, subsurface) shows through.
   */
  double globeOpacity = 1.0;
  /** @brief Set: the volume set by setVolume is this Cartesian box (bench's baseline). */
  std::optional<volume::CartesianBox> cartesian;
  /** @brief Unit direction towards the sun, scene axes; empty: a light above the camera. */
  std::optional<glm::dvec3> sunDirection;
  /** @brief A horizontal slice of the volume set by setVolume, drawn in pass 1 (with or
   * without the volume layer). */
  std::optional<volume::Slice> slice;
  /** @brief A vertical section of that volume, a curtain: opaque in pass 1, or translucent. */
  std::optional<volume::Section> section;
  /**
   * @brief How many translucent surfaces (a slice or curtain with opacity below 1, a BLEND
   * model) a pixel composites with the volume in depth order,
   * 1..frame::TranslucentLayers::kMaxLayers; past that, the nearest ones (docs/RENDERING.md, "Translucent surfaces in depth order").
   */
  int translucentLayers = frame::TranslucentLayers::kDefaultLayers;
  /** @brief The 2D field set by setField, drawn over the terrain or the sphere (not on the
   * comparison scene's); empty: none. */
  std::optional<globe::FieldStyle> field;

  /**
   * @brief The comparison scene: `--layers volume` alone draws the volume over a plain opaque
   * sphere of one colour under a black sky, which the CPU reference draws too.
   */
  bool comparisonScene() const {
    return layers.has(Layer::Volume) && !layers.has(Layer::Globe) && !layers.has(Layer::Terrain) &&
           !layers.has(Layer::Imagery);
  }  /** @brief Every setting equal (the viewer redraws only when something changed). */
  bool operator==(const FrameSettings&) const = default;
};

/**
 * @brief GPU bytes per pixel of a frame's targets: the G-buffer (colour RGBA16F 8, position
 * RGBA32F 16, depth 4), the ray caster's (entry and exit depth 4 + 4, colour RGBA16F 8,
 * statistics RGBA32F 16) and the output (RGBA8 4). Renderer::gpuBytes counts them with it.
 */
inline constexpr std::uint64_t kFrameGpuBytesPerPixel = 8 + 16 + 4 + 4 + 4 + 8 + 16 + 4;
/** @brief Host bytes per pixel of a picture read back: the image (RGBA8), a second one for
 * the comparison without the volume, and the PNG encoder's rows. */
inline constexpr std::uint64_t kFrameHostBytesPerPixel = 4 + 4 + 4;

/** @brief The sky colour (linear RGB) where nothing is drawn. */
inline constexpr float kSkyLinear[3] = {0.002f, 0.003f, 0.008f};
/** @brief The comparison scene's sphere colour (linear RGB); its sky is black. */
inline constexpr float kComparisonSphereLinear[3] = {0.05f, 0.05f, 0.05f};

/** @brief The vector overlays a scene draws, in drawing order. */
/** @brief Overlay line sets. Wind: the wind's barbs or arrows (flow/barbs.hpp), drawn where set
 * (no layer of their own: they are there when asked for). */
enum class Overlay { Coastlines, Borders, Graticule, Track, User, Path, Rivers, Wind };

/** @brief One resolution of an overlay: its lines and how far at most they stray from the
 * true ones (0: exact, or the only level). */
struct OverlayLevel {
  using CellReader = std::function<Result<std::vector<globe::Polyline>>(int cell)>;
  OverlayLevel() = default;
  OverlayLevel(double tolerance, std::vector<globe::Polyline> l, CellReader reader = {})
      : toleranceMeters(tolerance), lines(std::move(l)), cells(std::move(reader)) {}
  double toleranceMeters = 0.0;
  std::vector<globe::Polyline> lines;
  /** @brief Set: the level is streamed, its lines near a LineCells cell read by this when a
   * frame first draws that cell from it (GSHHG's high and full resolutions); `lines` unused. */
  CellReader cells;
};

/** @brief A labelled point of an overlay (track hours, GeoJSON points and names). */
struct OverlayMark {
  double longitudeDeg = 0.0, latitudeDeg = 0.0;
  double altitudeMeters = globe::kOnTerrain;  ///< kOnTerrain: on the drawn terrain
  std::string text;
  bool dot = true;
  int priority = 0;
};

/** @brief Ray statistics of a frame's volume pass. */
struct VolumeSampleStats {
  std::size_t coveredPixels = 0;  ///< pixels whose ray took at least one sample
  double meanSamples = 0.0;       ///< mean samples per covered pixel
  double maxSamples = 0.0;        ///< the most samples any one ray took
};

/** @brief Runs the frame's passes on one GL device. */
class Renderer {
 public:
  static Result<std::unique_ptr<Renderer>> create(gl::Device& device,
                                                  const gl::ShaderLibrary& shaders);
  /** @brief Draws a frame of the camera's viewport size into the output target. */
  Status render(const geo::Camera& camera, const FrameSettings& settings);
  /** @brief The last frame as an image (waits for the GPU). */
  io::Image readOutput() const;
  /** @brief Copies the last frame into the window's default framebuffer, scaled to the window
   * size when given (a reduced-resolution frame while the camera moves). */
  void presentToDefault(int windowWidth = 0, int windowHeight = 0) const;
  /** @brief Bytes of GPU memory the renderer's textures and buffers hold (an estimate from
   * their sizes and formats). */
  std::size_t gpuBytes() const;
  /** @brief Bytes of the volume's textures alone (VolumeTexture::bytes): with a software GL,
   * CPU memory the viewer's budget counts (volume/memory_plan.hpp). */
  std::size_t volumeTextureBytes() const { return volume_ ? volumeTexture_.bytes() : 0; }
  /** @brief GPU time per pass of the newest finished frame; @p wait blocks for the last one. */
  const std::vector<gl::PassTime>& passTimes(bool wait);

  /**
   * @brief The pool of a bricked volume (volume/brick_pool.hpp) of @p layout's grid in @p
   * format with @p slots bricks: the one held where it matches, else a new one (the old one
   * and what it showed are dropped). Fill it (volume::loadBricks), then showPages().
   */
  Result<volume::BrickPool*> brickPool(const volume::PageLayout& layout,
                                       volume::TextureFormat format, std::size_t slots);
  /**
   * @brief The same with room for at least @p wanted bricks (at most @p most): the one held
   * where it matches, grown to @p wanted where it has fewer slots (BrickPool::grow, its
   * bricks kept), else a new one of @p wanted slots.
   */
  Result<volume::BrickPool*> brickPoolFor(const volume::PageLayout& layout,
                                          volume::TextureFormat format, std::size_t wanted,
                                          std::size_t most);
  /** @brief Draws the pool's bricks chosen by @p current (step @p step; @p next blended by
   * @p fraction where given) from now on, instead of a whole-grid volume. */
  void showPages(const volume::PageChoice& current, std::uint32_t step,
                 const volume::PageChoice* next = nullptr, std::uint32_t nextStep = 0,
                 double fraction = 0.0);
  /** @brief showPages() of @p choice for the steps @p shown (one choice for both). */
  void showPages(const volume::PageChoice& choice, const volume::ShownSteps& shown) {
    showPages(choice, shown.step, shown.blend ? &choice : nullptr, shown.step + 1,
              shown.blend ? shown.fraction : 0.0);
  }
  /** @brief Back to the whole-grid volume (setVolume's); @p release: the pool goes too. */
  void dropPages(bool release = false);
  /** @brief Whether the volume drawn is the pool's. */
  bool paged() const { return paged_; }
  /** @brief Bricks the pages want that are still on their way (the viewer's worker): the
   * frame drawn until none are is not final. */
  void setPagesPending(std::size_t bricks) { pagesPending_ = bricks; }
    /** @brief A volume is set (a whole-grid one or the pool's pages). */
  bool hasVolume() const { return paged_ || volume_.has_value(); }
  /** @brief Uploads the step(s) to draw (k never touches the texture). */
  void setVolume(const volume::VolumeSteps& steps, volume::TextureFormat format,
                 bool wrapLongitude);
  /**
   * @brief The viewer's setVolume: never stalls a frame. Steps already on the GPU (a new blend
   * fraction, the step playback already holds) are shown at once (true); a new step's texels
   * are built on a worker and pumpVolume() shows the steps once uploaded. The grid must be the
   * one shown (a new grid: setVolume).
   */
  bool stageVolume(const volume::VolumeSteps& steps, volume::TextureFormat format,
                   bool wrapLongitude);
  /** @brief Builds a step's texture ahead of the stageVolume that needs it
   * (VolumeTexture::prefetch). */
  void prefetchVolume(const std::shared_ptr<const volume::PreparedVolume>& step,
                      volume::TextureFormat format, bool wrapLongitude) {
    volumeTexture_.prefetch(step, format, wrapLongitude);
  }
  /** @brief A spare texture for stageVolume (VolumeTexture::reserveSpare), made now. */
  void reserveVolumeSpare() { volumeTexture_.reserveSpare(); }
  /** @brief Shows staged steps whose upload finished; true when it did. Call once a frame. */
  bool pumpVolume();
  /** @brief A staged request is not shown yet. */
  bool volumeStaging() const { return volumeTexture_.staging(); }
  /**
   * @brief Uploads the transfer function and rebuilds the empty-space skip flags. With @p wait
   * false the pre-integrated segments follow from a worker (volume::RayCaster).
   */
  void setTransferFunction(const volume::TransferFunction& tf, bool wait = true);
  /**
   * @brief Lines of one overlay, finest first; each frame draws each part of it (a
   * globe::LineSet cell) from the coarsest level whose tolerance stays within
   * globe::LineLevels::kErrorPx on screen at that part's distance. The graticule is built in.
   */
  void setOverlay(Overlay overlay, std::vector<OverlayLevel> levels);
  /** @brief Labelled points of one overlay (drawn with its layer; user marks always). */
  void setMarks(Overlay overlay, std::vector<OverlayMark> marks);
  /** @brief Loads the TrueType font for labels; false when it cannot be read (marks are then
   * drawn without text). */
  bool loadLabelFont(const std::string& path);
  /** @brief Labels placed in the last frame. */
  std::size_t labelsPlaced() const { return labelsPlaced_; }
  /** @brief Terrain to draw as tiles (null: the plain sphere); built tiles are kept. */
  void setTerrain(std::shared_ptr<const globe::TerrainModel> model);
  /** @brief glTF models standing on the globe (globe::ModelPass), drawn into the G-buffer. */
  void setModels(std::vector<globe::PlacedModel> models);
  const std::vector<globe::PlacedModel>& models() const { return models3d_; }
  /** @brief Model triangles the last frame drew. */
  std::size_t modelTrianglesDrawn() const { return modelTriangles_; }
  /** @brief Imagery to drape on the tiles. */
  void setImagery(const io::Image& image);
  /**
   * @brief A georeferenced raster drawn over that imagery as tiles of its own, read as views
   * need them (globe::ImageryTiles); @p isGlobalImagery: setImagery was given its reduced copy,
   * so only tiles finer than that are cut. Null: none.
   */
  void setImageryRaster(std::shared_ptr<const io::Raster> raster, bool isGlobalImagery);
  /**
   * @brief A 2D field's grid and steps to draw over the ground (globe::FieldLayer::set: a step
   * already shown is not uploaded again; the error names the grid where the GL's 2D texture
   * limit refuses it), and its colours.
   */
  Status setField(const data::SurfaceGrid& grid, globe::FieldValues step,
                  globe::FieldValues next = nullptr);
  void setFieldColours(const volume::TransferFunction& tf);
  /** @brief Drops the 2D field. */
  void clearField();
  /** @brief Overlay segments the last frame drew (those in chunks its view kept). */
  int overlaySegmentsDrawn() const { return overlaySegments_; }
  /** @brief Streamed overlay cells (GSHHG's high and full resolutions) the last frame asked
   * for and drew coarser because they were still being read. */
  std::size_t overlayCellsPending() const { return overlayCellsPending_; }
  /** @brief The segments the last frame drew of one overlay, by its level (finest first). */
  std::vector<int> overlayLevelSegments(Overlay overlay) const {
    auto it = overlayLevels_.find(overlay);
    return it == overlayLevels_.end() ? std::vector<int>{} : it->second;
  }
  /** @brief What the last frame's terrain pass drew. */
  const globe::TerrainDrawStats& terrainStats() const { return terrainStats_; }
  /**
   * @brief Counts the changes made to what frames show besides the camera and FrameSettings:
   * volume, transfer function, overlays, marks, terrain, imagery, font. Equal counts, camera
   * and settings draw the same frame (the viewer then reuses the last one).
   */
  std::uint64_t generation() const { return generation_; }
  /**
   * @brief The last frame is what its inputs will keep drawing: every terrain tile, imagery
   * tile and streamed overlay cell it wanted was ready, and the volume's pre-integrated
   * segments were. Otherwise a later frame of the same view shows more.
   */
  bool lastFrameFinal() const;
  /** @brief The reduction the last frame's volume was cast at (1: full resolution). */
  int volumeReduction() const { return volumeDrawn_ ? reduction_ : 1; }
  /** @brief The last frame's pass 1 targets and ray caster (for tests and tools). */
  const frame::GBuffer& gbuffer() const { return gbuffer_; }
  /** @brief The last frame's translucent layers; translucentLayersDrawn() of them (0: none). */
  const frame::TranslucentLayers& translucentLayers() const { return layers_; }
  int translucentLayersDrawn() const { return layersDrawn_; }
  const volume::RayCaster& rayCaster() const { return rayCaster_; }
  /** @brief The rectangle the last frame's present pass ran in (GL window coordinates); the
   * rest of the image was cleared to the sky. */
  const gl::Scissor& presentRect() const { return presentRect_; }
  /** @brief Samples per pixel of the last frame's volume pass (reads back; slow). */
  VolumeSampleStats volumeSampleStats() const;

 private:
  explicit Renderer(gl::Device& device) : device_(device) {}
  Status resize(int width, int height);
  /** @brief The texture's shown steps become the frame's (skip flags follow). */
  void volumeShown();
  // What pass 1 drew: tiles or the sphere, and how far above the sphere (metres before
  // exaggeration) and beyond it (pixels) anything reaches: outside that there is only sky.
  struct GlobeDrawn {
    bool tiles = false;
    double contentTopMeters = 0.0, contentPx = 0.0;
    Status slice = Ok{};  // the slice and curtain passes' outcome
    glm::dvec3 light{0.0};  // towards the scene's light (models, terrain)
  };
  /** @brief Pass 1: the G-buffer (terrain tiles or the sphere, then the overlays). */
  GlobeDrawn drawGlobe(const geo::Camera& camera, const FrameSettings& settings);
  // Models into the G-buffer, those measured from the ground on the terrain drawn (heights).
  void drawModels(const geo::Camera& camera, const FrameSettings& settings,
                  const glm::dvec3& light, bool heights, GlobeDrawn& drawn);
  /** @brief The translucent surfaces peeled into layers_ (none: layersDrawn_ 0). */
  Status drawTranslucent(const geo::Camera& camera, const FrameSettings& settings,
                         const GlobeDrawn& globe);
  /** @brief The present pass: G-buffer and volume over the sky into the output, then labels. */
  void present(const geo::Camera& camera, const FrameSettings& settings, const GlobeDrawn& globe);

  gl::Device& device_;
  frame::CameraBlock cameraBlock_;
  frame::CameraBlock peelCameraBlock_;  // the peel passes' at the march's reduced resolution
  frame::GBuffer gbuffer_;
  frame::TranslucentLayers layers_;
  int layersDrawn_ = 0;  // the last frame's translucent layers (0: none)
  globe::SpherePass sphere_;
  std::optional<globe::TerrainPass> terrain_;
  bool imageryWarned_ = false;  // the imagery raster's read error was logged
  std::size_t overlayCellsPending_ = 0;  // streamed overlay cells the last frame still awaited
  std::optional<globe::LinePass> lines_;
  std::optional<globe::ModelPass> models_;
  std::vector<globe::PlacedModel> models3d_;
  std::vector<globe::PlacedModel> grounded_;  // this frame's: models3d_ on the terrain drawn
  void groundModels(bool heights);
  std::size_t modelTriangles_ = 0;
  std::optional<globe::LabelPass> labels_;
  std::filesystem::path shaders_;
  std::string fontPath_;  // the font labels_ was baked from
  std::map<Overlay, std::vector<OverlayMark>> marks_;
  std::size_t labelsPlaced_ = 0;
  std::vector<globe::Mark> frameMarks(const geo::Camera& camera, const FrameSettings& settings,
                                      bool tiles) const;
  struct OverlayData {
    std::vector<OverlayLevel> levels;
    std::optional<globe::LineLevels> built;  // every level, made on first use
    const globe::TerrainModel* builtOn = nullptr;       // the terrain their heights came from
  };
  std::map<Overlay, OverlayData> overlays_;
  std::shared_ptr<const globe::TerrainModel> terrainModel_;
  // What the overlays drew reaches: the highest line, metres above the sphere before
  // exaggeration, and how far a line's quad reaches from its centre, pixels (0: none drawn).
  struct OverlayReach {
    double heightMeters = 0.0;
    double px = 0.0;
    int segments = 0;  // drawn (the chunks the view keeps)
  };
  OverlayReach drawOverlays(const geo::Camera& camera, const FrameSettings& settings, bool tiles);
  /** @brief An overlay's levels on the GPU (a streamed one reads its cells as drawn). */
  static void buildOverlay(OverlayData& d, const globe::TerrainModel* terrain);
  std::unique_ptr<globe::TileCache> tiles_;
  globe::TerrainDrawStats terrainStats_;
  int overlaySegments_ = 0;
  std::map<Overlay, std::vector<int>> overlayLevels_;
  globe::FieldLayer field_;
  volume::RayCaster rayCaster_;
  volume::VolumeTexture volumeTexture_;
  std::optional<volume::VolumeSteps> volume_;
  std::unique_ptr<volume::BrickPool> pool_;  // a bricked volume's (brickPool())
  bool paged_ = false;                       // the volume drawn is the pool's (showPages())
  std::size_t pagesPending_ = 0;             // setPagesPending()
  // What the ray caster, slices and curtains sample: the pool where paged, else the texture.
  const volume::VolumeSampler& sampler() const;
  // The skipping table of what is drawn, for the transfer function and surfaces set.
  void updateSkipping();
  std::optional<volume::TransferFunction> tf_;
  volume::IsoSettings skippingIso_;  // the surfaces the skip flags were built for
  bool volumeDrawn_ = false;
  int reduction_ = 1;  // the last frame's volumeReduction
  bool preintegratedDrawn_ = true;  // the last frame's march had its segments (or needed none)
  std::uint64_t generation_ = 0;
  // The present pass's variants, by kPresent* flags (scene_present.frag's #defines).
  std::map<unsigned, gl::Program> present_;
  gl::Texture output_;
  gl::Scissor presentRect_;
  gl::Framebuffer outputFramebuffer_;
  gl::PassTimer timer_;
  int width_ = 0, height_ = 0;
};

}  // namespace atmo::scene
