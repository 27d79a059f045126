#pragma once
/** @file
 * Passes 2 and 3: the bounding mesh rasterised into entry and exit position textures
 * (back faces culled → entries, front faces culled → exits), then the ray march.
 */
#include <future>
#include <map>
#include <optional>

#include "atmoglobe/core/result.hpp"
#include "atmoglobe/geo/camera.hpp"
#include "atmoglobe/gl/context.hpp"
#include "atmoglobe/gl/objects.hpp"
#include "atmoglobe/gl/shader.hpp"
#include "atmoglobe/gl/state.hpp"
#include "atmoglobe/gl/timer.hpp"
#include "atmoglobe/frame/camera_block.hpp"
#include "atmoglobe/frame/gbuffer.hpp"
#include "atmoglobe/frame/translucent_layers.hpp"
#include "atmoglobe/volume/bounding_mesh.hpp"
#include "atmoglobe/volume/cartesian.hpp"
#include "atmoglobe/volume/preintegration.hpp"
#include "atmoglobe/volume/ray_cast_settings.hpp"
#include "atmoglobe/volume/section.hpp"
#include "atmoglobe/volume/slice.hpp"
#include "atmoglobe/volume/transfer_function.hpp"
#include "atmoglobe/volume/volume_texture.hpp"

namespace atmo::volume {

/** @brief True when the camera is inside the volume drawn at R + h·@p exaggeration (rays then
 * start at it). */
bool cameraInside(const geo::Camera& camera, const VolumePlacement& placement,
                  double exaggeration);

/** @brief The normal the ray cast's statistics() hold in w (octahedral, 12 bits a side). */
glm::dvec3 unpackIsoNormal(float packed);

class RayCaster {
 public:
  /** @brief The largest reduction render() takes: the march on 1/8 of the width and height. */
  static constexpr int kMaxReduction = kReductionLimits.max;
  static Result<RayCaster> create(const gl::ShaderLibrary& shaders);
  /** @brief Where the volume sits (extent, range, grid, axes); the lookup textures follow when it
   * changes. The bounding meshes are built in render() at the frame's k. */
  void setPlacement(const VolumePlacement& placement);
  /**
   * @brief Uploads the transfer function table and its pre-integrated segments. Building the
   * segments takes ~75 ms on 2 cores: with @p wait false (an edit in the viewer) they are built
   * on a worker, one build at a time and the latest request last, and until they land the march
   * integrates without them (the `--no-preintegration` picture) instead of stalling the frame.
   */
  void setTransferFunction(const TransferFunction& tf, bool wait = true);
  /** @brief False while the last transfer function's segments are still being built. */
  bool preintegrationReady() const { return !preintStale_; }

  /**
   * @brief Entry, exit and march passes into output(), timed as "entry_exit" and "raycast", with
   * the volume drawn at R + h·@p exaggeration (the frame's k; the meshes are rebuilt when it
   * changes, the texture never is). With @p reduction r > 1 the passes run on ⌈w/r⌉ × ⌈h/r⌉
   * pixels over the camera's frustum, each ray stopped by the G-buffer pixel holding its
   * centre; the present pass upsamples output() against the G-buffer (scene_present.frag).
   * With @p layers each ray composites the translucent surfaces peeled into them where it
   * crosses them (at the G-buffer pixel holding its centre, as its surface), in depth order
   * with the volume, on every pixel of the footprint, with volume or not.
   */
  Status render(gl::Device& device, gl::PassTimer& timer, const geo::Camera& camera,
                const frame::CameraBlock& cameraBlock, const frame::GBuffer& gbuffer,
                const VolumeSampler& texture, const RayCastSettings& settings,
                double exaggeration, int reduction = 1,
                const frame::TranslucentLayers* layers = nullptr);
  /**
   * @brief Draws @p slice at R + H·@p exaggeration into the bound G-buffer (colour and
   * position, depth tested and written; @p peel < 0: call it in pass 1, after the globe), or
   * as peel pass @p peel ≥ 0 into the bound layer of frame::TranslucentLayers (its colour,
   * opacity included, and distance). Needs the placement.
   */
  Status renderSlice(gl::Device& device, const geo::Camera& camera,
                     const frame::CameraBlock& cameraBlock, const VolumeSampler& texture,
                     const Slice& slice, double exaggeration, int peel = -1);
  /**
   * @brief Draws @p section's curtain from the bottom to the top of the data at R + h·@p
   * exaggeration, into the bound G-buffer or as peel pass @p peel, as renderSlice().
   */
  Status renderCurtain(gl::Device& device, const geo::Camera& camera,
                       const frame::CameraBlock& cameraBlock, const VolumeSampler& texture,
                       const Section& section, double exaggeration, int peel = -1);
  /**
   * @brief The Cartesian-resampling baseline: @p texture holds the box's voxels; the march is
   * timed as "raycast" (there is no entry/exit pass: the box is intersected analytically).
   */
  Status renderCartesian(gl::Device& device, gl::PassTimer& timer, const geo::Camera& camera,
                         const frame::CameraBlock& cameraBlock, const frame::GBuffer& gbuffer,
                         const VolumeTexture& texture, const CartesianBox& box,
                         const RayCastSettings& settings);
  /** @brief Premultiplied RGBA of the volume, the camera's viewport size divided by the last
   * render's reduction (rounded up). */
  const gl::Texture& output() const { return color_; }
  /** @brief The pixels the last render may have written (GL window coordinates); output() and
   * statistics() are zero elsewhere. */
  const gl::Scissor& footprint() const { return lastFootprint_; }
  /** @brief The same pixels in the camera's viewport (equal to footprint() at reduction 1). */
  const gl::Scissor& frameFootprint() const { return frameFootprint_; }
  /** @brief Size of output() and the other targets. */
  int width() const { return width_; }
  int height() const { return height_; }
  /**
   * @brief Reversed-Z depth (Depth32F) of the ray's entry into and exit from the bounding mesh
   * in the last frame: entry 0 and exit 1 where the mesh does not cover the pixel. A point at
   * depth z lies uNear / z along the view axis (common_camera.glsl).
   */
  const gl::Texture& entry() const { return entry_; }
  const gl::Texture& exit() const { return exit_; }
  /** @brief Per pixel (RGBA32F): x = samples taken, y = 1 where the translucent globe was
   * composited into the ray, z = the first isosurface hit's distance from the camera in metres
   * (0: none), w = its unit normal (facing the camera) as unpackIsoNormal() reads it. */
  const gl::Texture& statistics() const { return stats_; }
  /** @brief The whole volume's bounding mesh. */
  const BoundingMesh& mesh() const { return full_.mesh; }
  /** @brief The mesh the last render's entry and exit came from: the whole volume's, or, for
   * the adaptive march with empty-space skipping, the one around what can show anything. */
  const BoundingMesh& drawnMesh() const { return drawnVisible_ ? visible_.mesh : full_.mesh; }

 private:
  Status resize(int width, int height);
  /** @brief The ray-cast program for a set of variant flags, compiled on first use. */
  Result<gl::Program*> raycastProgram(unsigned variant);
  void uploadPreintegration(const PreintegrationTable& table);
  /** @brief Uploads a finished worker build; starts the pending request, if any. */
  void collectPreintegration();
  gl::ShaderLibrary shaders_{""};
  gl::Program bounds_, cartesian_;
  // Slices and curtains (volume_slice.frag), by variant flags (TIME_BLEND, NON_UNIFORM, CURTAIN).
  std::map<unsigned, gl::Program> surface_;
  // @p kind: 0 (a slice's sphere), kCurtain or kAboveGround (ray_caster.cpp's variants).
  Result<gl::Program*> surfaceProgram(const VolumeSampler& texture, unsigned kind);
  // A surface's colours on the GPU, uploaded when its table changes.
  struct SurfaceColours {
    gl::Texture texture;
    std::vector<glm::vec4> table;  // what texture holds
    void bind(const TransferFunction& tf, unsigned unit);
  };
  SurfaceColours sliceColours_, sectionColours_;
  // What slices and curtains share: the program in use, the frame's VolumeBlock, the volume's
  // textures and lookups, the value range of @p tf.
  void bindSurface(gl::Program& program, const geo::Camera& camera,
                   const frame::CameraBlock& cameraBlock, const VolumeSampler& texture,
                   const TransferFunction& tf, double exaggeration);
  struct CurtainBuffers {
    std::vector<SectionPoint> points;  // what mesh was built for
    CurtainMesh mesh;
    gl::Buffer vertices;
    gl::VertexArray vao;
  };
  CurtainBuffers curtain_;
  struct GroundBuffers {
    GroundMesh mesh;
    gl::Buffer vertices, indices;
    gl::VertexArray vao;
    gl::Texture heights;  // the ground, R32F, one texel per column
    std::shared_ptr<const std::vector<float>> source;  // what heights and mesh were built from
  };
  GroundBuffers ground_;
  std::map<unsigned, gl::Program> raycast_;  // by variant flags
  VolumePlacement placement_;
  // A lattice's largest map scale times its projection's radius (geo::Lattice::
  // planePerMetreRange at ρ = 1), found once per placement for the march's skipping reach.
  double latticeScaleMost_ = 1.0;
  bool hasPlacement_ = false;
  // A bounding mesh on the GPU.
  struct MeshBuffers {
    BoundingMesh mesh;
    gl::Buffer vertices, indices;
    gl::VertexArray vao;
    static MeshBuffers upload(BoundingMesh mesh);
  };
  // Entry and exit depths from @p drawn, and the march targets cleared; returns the footprint.
  gl::Scissor drawEntryExit(gl::Device& device, const geo::Camera& camera,
                            const frame::CameraBlock& cameraBlock, const MeshBuffers& drawn);
  // The march's per-frame values (VolumeBlock) uploaded and bound.
  void uploadVolumeBlock(const geo::Camera& camera, const VolumeSampler& texture,
                         const RayCastSettings& settings, double exaggeration);
  void bindMarchTextures(const frame::GBuffer& gbuffer, const VolumeSampler& texture,
                         bool preintegrated) const;
  // The whole volume's mesh at @p exaggeration, rebuilt only when k or the placement changed.
  void buildMeshes(double exaggeration);
  // Whether entry and exit are drawn from visible_ for these settings (built if need be).
  bool boundVisible(const VolumeSampler& texture, const RayCastSettings& settings);
  MeshBuffers full_;     // the whole volume's; the march's frame is at its origin
  MeshBuffers visible_;  // around visibleBox_
  IndexBox visibleBox_;  // what visible_ was built for (empty: not built)
  bool drawnVisible_ = false;  // the last render drew visible_
  gl::Buffer volumeBlock_;  // VolumeBlock (volume_block.hpp)
  frame::CameraBlock reducedCameraBlock_;  // the frame's camera on the reduced targets
  gl::Scissor frameFootprint_;  // lastFootprint_ in the camera's viewport
  gl::Texture transfer_;
  gl::Texture preint_;  // the transfer function's pre-integrated segments
  bool preintStale_ = false;  // preint_ is not tf_'s
  std::future<PreintegrationTable> building_;  // a worker build in flight
  std::optional<TransferFunction> pendingTf_;  // the latest request made while it ran
  gl::Texture levelHeights_, lonFaces_, latFaces_;
  gl::Texture axisLookup_[3];
  TransferFunction tf_;
  int width_ = 0, height_ = 0;
  gl::Scissor lastFootprint_;  // the part of the targets the last frame wrote
  gl::Texture entry_, exit_, color_, stats_;
  gl::Framebuffer entryFb_, exitFb_, marchFb_;
};

}  // namespace atmo::volume
