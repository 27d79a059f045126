#pragma once
/** @file
 * The spherical volume texture: one step of one variable uploaded in lon/lat/alt index order,
 * not reprojected, as an RG texture (value, validity), plus the brick texture of skip flags.
 */
#include "atmoglobe/gl/objects.hpp"
#include "atmoglobe/volume/prepared_volume.hpp"
#include "atmoglobe/volume/transfer_function.hpp"

namespace atmo::volume {

class VolumeTexture {
 public:
  /** @brief Uploads @p volume in @p format (RG32F, RG16F, or RG8 normalised over the valid range).
   */
  void upload(const PreparedVolume& volume, TextureFormat format, bool wrapLongitude);
  /** @brief Rebuilds the skip flags for the transfer function's visible range. */
  void updateSkipping(const PreparedVolume& volume, const TransferFunction& tf);

  const gl::Texture& values() const { return values_; }
  const gl::Texture& bricks() const { return bricks_; }
  TextureFormat format() const { return format_; }
  /** @brief The range R8 is normalised over (value = min + stored · (max − min)). */
  double normalizedMin() const { return normMin_; }
  double normalizedMax() const { return normMax_; }
  bool empty() const { return values_.name() == 0; }

 private:
  gl::Texture values_, bricks_;
  TextureFormat format_ = TextureFormat::R32F;
  double normMin_ = 0.0, normMax_ = 1.0;
};

}  // namespace atmo::volume
