#pragma once
/** @file
 * The spherical volume texture: one step of one variable uploaded in lon/lat/alt index order,
 * not reprojected, as an RG texture (value, validity); the next step beside it for blending in
 * time; and the jump table of empty-space skipping.
 */
#include "atmoglobe/gl/objects.hpp"
#include "atmoglobe/volume/isosurface.hpp"
#include "atmoglobe/volume/prepared_volume.hpp"
#include "atmoglobe/volume/transfer_function.hpp"

namespace atmo::volume {

class VolumeTexture {
 public:
  /**
   * @brief Uploads the step(s) in @p format (RG32F, RG16F, or RG8 normalised over both steps'
   * valid range); the next step goes in a second texture beside the first.
   */
  void upload(const VolumeSteps& steps, TextureFormat format, bool wrapLongitude);
  /**
   * @brief Rebuilds the skip flags (both steps): a brick may show something where its values
   * meet the transfer function's visible range (unless @p iso hides the volume) or where its
   * range holds one of @p iso's values (a brick whose range excludes them all is skipped).
   */
  void updateSkipping(const VolumeSteps& steps, const TransferFunction& tf,
                      const IsoSettings& iso = {});

  const gl::Texture& values() const { return values_; }
  /** @brief The next step's texture; the current one when not blending. */
  const gl::Texture& nextValues() const { return hasNext_ ? next_ : values_; }
  /** @brief Weight of the next step. */
  double fraction() const { return fraction_; }
  /**
   * @brief Per brick column and layer: the nearest layer at or below, and at or above, that
   * may hold something visible (RG16UI; 0xFFFF: none). See nearestVisibleLayers().
   */
  const gl::Texture& nearestVisible() const { return nearestVisible_; }
  /** @brief The grid points around everything the transfer function shows (visibleBox()). */
  const IndexBox& visibleBox() const { return visibleBox_; }
  TextureFormat format() const { return format_; }
  /** @brief The range R8 is normalised over (value = min + stored · (max − min)). */
  double normalizedMin() const { return normMin_; }
  double normalizedMax() const { return normMax_; }
  bool empty() const { return values_.name() == 0; }

 private:
  gl::Texture values_, next_, nearestVisible_;
  IndexBox visibleBox_;
  bool hasNext_ = false;
  double fraction_ = 0.0;
  TextureFormat format_ = TextureFormat::R32F;
  double normMin_ = 0.0, normMax_ = 1.0;
};

}  // namespace atmo::volume
