#pragma once
/** @file
 * The spherical volume texture: one step of one variable uploaded in lon/lat/alt index order,
 * not reprojected, as a one-channel texture of its values, with its validity (R16F, 0 missing, 1
 * valid) in a second texture over the step's validity box only (PreparedVolume::validityBox;
 * outside it every voxel is valid, and a step without missing voxels has none); the next step
 * beside it for blending in time; and the jump table of empty-space skipping.
 *
 * Memory: at most kMostStepTextures textures of a step's size are held (the pair shown, one
 * being filled, one retired for reuse); stepBytes() is one. A new step reaches the GPU in slabs
 * of at most kUploadBytesPerPump a frame, so no frame stalls on a whole step's upload.
 */
#include <array>
#include <future>
#include <memory>
#include <optional>
#include <vector>

#include <glm/vec4.hpp>

#include "atmoglobe/gl/objects.hpp"
#include "atmoglobe/volume/isosurface.hpp"
#include "atmoglobe/volume/prepared_volume.hpp"
#include "atmoglobe/volume/transfer_function.hpp"
#include "atmoglobe/volume/volume_sampler.hpp"

namespace atmo::volume {

class VolumeTexture final : public VolumeSampler {
 public:
  /**
   * @brief Uploads the step(s) in @p format (R32F, R16F, or R8 normalised over both steps'
   * valid range) with their validity boxes; the next step goes in a second texture beside the first. A step already
   * resident (the same PreparedVolume, format, wrap and, for R8, normalisation) is kept, not
   * uploaded again: a new blend fraction uploads nothing, and playback moving on by one step
   * uploads only the step it did not hold.
   */
  void upload(const VolumeSteps& steps, TextureFormat format, bool wrapLongitude);
  /** @brief Steps uploaded so far (each a texture made and filled). */
  std::size_t uploads() const { return uploads_; }
  /**
   * @brief Asks for @p steps without blocking the frame: where they are resident they are
   * shown at once (true, as upload() would); otherwise the texels of each missing step are
   * built on a worker, one step at a time, and pump() shows the steps once all are resident
   * (until then the textures show what they showed). The latest request wins; a finished step
   * the latest request does not need is dropped.
   */
  bool stage(const VolumeSteps& steps, TextureFormat format, bool wrapLongitude);
  /**
   * @brief Uploads the next slab (at most kUploadBytesPerPump) of a step being filled, whose
   * texels are the step's own values (R32F and R16F of a step without missing voxels) or what a
   * worker built; shows the request once every step it needs is resident; true when it did.
   * Never waits.
   */
  bool pump();
  /** @brief Bytes uploaded per pump() at most: 32 MiB, a 100 MB step in four frames (the
   * frame cost of one slab was not timed on its own). */
  static constexpr std::size_t kUploadBytesPerPump = std::size_t(32) << 20;
  /** @brief The most textures of a step's size held at once: the pair shown, one being filled
   * and one retired; four only while a request needs two new steps. */
  static constexpr std::size_t kMostStepTextures = 4;
  /** @brief Bytes of one step's textures in @p format: its values, its validity box, and its
   * columns' heights where it has them (R32F, as the values' size). */
  static std::size_t stepBytes(const PreparedVolume& v, TextureFormat format);
  /** @brief Bytes of CPU memory a step's texels take while built for upload (R8; 0 where the
   * step's own values are uploaded: R32F and R16F). */
  static std::size_t stagingBytes(const PreparedVolume& v, TextureFormat format);
  /** @brief Bytes of every texture held now (shown, being filled, spare, retired; and the
   * skipping table). */
  std::size_t bytes() const;
  /** @brief A staged request is not shown yet. */
  bool staging() const { return request_.has_value(); }
  /**
   * @brief Builds @p step's texture ahead, while nothing is staged, so that the request that
   * needs it (playback's next pair) is shown at once. R32F and R16F only (R8 is normalised
   * over the pair it is shown in). Kept while requests do not need it (playback's pairs at
   * other fractions), until another prefetch or a request for a step not resident whose
   * texture it must give (a jump).
   */
  void prefetch(const std::shared_ptr<const PreparedVolume>& step, TextureFormat format,
                bool wrapLongitude);
  /** @brief Makes a texture of the shown steps' size and format to be filled by stage(), so
   * that playback's first new step does not pay for making one (0.9 s for 500×500×100 RG32F on
   * llvmpipe in session 12, against 16 ms to fill it; R32F, half the size, not timed). */
  void reserveSpare();
  /** @brief The steps the textures hold (the last upload or staged request shown). */
  const VolumeSteps& shown() const { return shown_; }
  /**
   * @brief Rebuilds the skip flags (both steps): a brick may show something where its values
   * meet the transfer function's visible range (unless @p iso hides the volume) or where its
   * range holds one of @p iso's values (a brick whose range excludes them all is skipped).
   */
  void updateSkipping(const VolumeSteps& steps, const TransferFunction& tf,
                      const IsoSettings& iso = {});

  const gl::Texture& values() const { return current_.texture; }
  /** @brief The next step's texture; the current one when not blending. */
  const gl::Texture& nextValues() const { return hasNext_ ? next_.texture : current_.texture; }
  /** @brief Binds the values and validity of both steps to the ray cast's units
   * (ATMO_RAYCAST_VOLUME, _VOLUME_NEXT, _VALIDITY, _VALIDITY_NEXT). */
  void bind() const override;
  /** @brief The validity box of the current (0) or next (1) step as the shaders take it
   * (VolumeBlock's uValidityOrigin and uValiditySize): origin in grid points, w = 1 where the
   * step has one; its size in points. */
  std::array<glm::vec4, 2> validityBox(int which) const override;
  /** @brief Weight of the next step. */
  double fraction() const override { return fraction_; }
  /**
   * @brief Per brick column and layer: the nearest layer at or below, and at or above, that
   * may hold something visible (RG16UI; 0xFFFF: none). See nearestVisibleLayers().
   */
  const gl::Texture& nearestVisible() const override { return nearestVisible_; }
  /** @brief The grid points around everything the transfer function shows (visibleBox()). */
  const IndexBox& visibleBox() const override { return visibleBox_; }
  TextureFormat format() const override { return format_; }
  /** @brief The range R8 is normalised over (value = min + stored · (max − min)). */
  double normalizedMin() const override { return normMin_; }
  double normalizedMax() const override { return normMax_; }
  bool empty() const override { return current_.texture.name() == 0; }

 private:
  // A step on the GPU and what it was made from.
  struct Resident {
    std::shared_ptr<const PreparedVolume> source;
    TextureFormat format = TextureFormat::R32F;
    ValueRange norm;
    bool wrap = false;
    gl::Texture texture;
    gl::Texture validity;  // over source->validityBox(); none where every voxel is valid
    gl::Texture heights;   // the columns' heights (PreparedVolume::heights()); none without
    bool holds(const PreparedVolume* v, TextureFormat f, ValueRange n, bool w) const;
  };
  bool resident(const PreparedVolume* v, TextureFormat f, ValueRange n, bool w) const;
  void apply(const VolumeSteps& steps, TextureFormat format, bool wrapLongitude);
  // The column levels' tables of the steps shown (none without heights).
  void buildLevelTables();
  // Fills @p step's texture: from its values at once where they are the texels, else from
  // texels built on a worker into the last job's buffer (one job at a time).
  void startJob(const std::shared_ptr<const PreparedVolume>& step, TextureFormat format,
                ValueRange norm, bool wrapLongitude);
  // The resident step made from @p v, taken from @p a, @p b or a spare, or uploaded.
  Resident take(const std::shared_ptr<const PreparedVolume>& v, TextureFormat f, ValueRange n,
                bool w, Resident& a, Resident& b);
  Resident current_, next_;
  // A step's texture being uploaded in slabs by pump().
  struct Fill {
    Resident step;
    const float* texels = nullptr;   // the step's values, or buffer's
    std::unique_ptr<float[]> buffer;  // texels a worker built (null: the values themselves)
    int nextLayer = 0;
  };
  // Starts filling @p step's texture from @p texels (owned: @p buffer).
  void beginFill(Resident step, const float* texels, std::unique_ptr<float[]> buffer);
  // A worker's buffer goes back to be filled by the next job.
  void keepStaging(Fill& f);
  // Uploads one slab of the fill; when it is complete the step becomes a spare.
  void continueFill();
  // A retired texture is kept for reuse while fewer than kMostStepTextures are held.
  void retire(gl::Texture texture);
  std::size_t heldTextures() const;
  std::vector<Resident> spare_;  // made by pump() for the request, not shown yet
  std::shared_ptr<const PreparedVolume> prefetched_;  // the last prefetch(), kept till a jump
  std::optional<Fill> fill_;
  std::vector<gl::Texture> pool_;  // no longer shown, kept to be filled again (stage())
  struct Request {
    VolumeSteps steps;
    TextureFormat format;
    bool wrap;
  };
  std::optional<Request> request_;
  std::future<std::unique_ptr<float[]>> job_;  // a step's texels being built
  std::unique_ptr<float[]> staging_;            // the last job's buffer, for the next one
  std::size_t stagingFloats_ = 0;
  Resident jobStep_;                            // what job_ builds (no texture)
  VolumeSteps shown_;
  std::size_t uploads_ = 0;
  gl::Texture nearestVisible_;
  // Column levels (COLUMNS): both steps' level spans, the current step's share → level guess.
  gl::Texture levelSpans_, levelShares_;
  IndexBox visibleBox_;
  bool hasNext_ = false;
  double fraction_ = 0.0;
  TextureFormat format_ = TextureFormat::R32F;
  double normMin_ = 0.0, normMax_ = 1.0;
};

}  // namespace atmo::volume
