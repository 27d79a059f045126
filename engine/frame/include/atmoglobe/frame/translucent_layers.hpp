#pragma once
/** @file
 * Translucent surfaces in depth order (issue 38): every surface drawn with opacity below 1 (a
 * slice, a curtain, a glTF model's BLEND primitives) is not blended into the G-buffer but
 * peeled into up to kMaxLayers layers, nearest first (depth peeling: pass k keeps, per pixel,
 * the nearest fragment farther than the one pass k − 1 kept and nearer than the opaque
 * surfaces; under a translucent globe, nearer than nothing). Each layer holds the surface's
 * premultiplied colour and its distance from the camera, so that the ray caster composites it
 * with the volume exactly where its ray crosses it, and the present pass where no volume is.
 * A pixel crossed by more surfaces than the layers keeps the nearest ones: the rest are not
 * drawn there (docs/RENDERING.md, "Translucent surfaces in depth order").
 */
#include "atmoglobe/core/result.hpp"
#include "atmoglobe/gl/objects.hpp"
#include "atmoglobe/gl/state.hpp"

namespace atmo::frame {

class TranslucentLayers {
 public:
  /** @brief The most layers a pixel keeps (the ray caster's loop is bounded by it). */
  static constexpr int kMaxLayers = 8;
  /** @brief What `--translucent-layers` takes when not given (as VTK's depth peeling). */
  static constexpr int kDefaultLayers = 4;

  /** @brief (Re)allocates for @p layers layers of @p width × @p height; no-op when the same. */
  Status resize(int width, int height, int layers);
  /**
   * @brief The pixels the next peel passes draw: the whole layers (@p reduction 1), or, while
   * the camera moves and the march runs at reduction r, its ⌈w/r⌉ × ⌈h/r⌉ pixels in the
   * layers' lower left, one layer pixel for each ray (the peel passes then draw with the
   * march's camera block). The textures keep their size: moving and still frames alternate.
   */
  void setReduction(int reduction);
  int reduction() const { return reduction_; }
  int drawnWidth() const { return (width_ + reduction_ - 1) / reduction_; }
  int drawnHeight() const { return (height_ + reduction_ - 1) / reduction_; }
  /**
   * @brief Binds peel pass @p k for drawing (its drawn pixels) and clears its layer (colour,
   * distance: 0, none) and depth (0: far); binds the G-buffer's @p opaquePositions (null: no
   * surface cuts the layers, a translucent globe's case) and the previous pass's depth for the
   * peel shaders (ATMO_PEEL_OPAQUE, ATMO_PEEL_PREVIOUS).
   */
  void beginPeel(gl::StateCache& state, int k, const gl::Texture* opaquePositions);
  /** @brief Binds the layers' colours and distances for sampling at @p colorUnit and @p distanceUnit. */
  void bind(unsigned colorUnit, unsigned distanceUnit) const;

  int layers() const { return layers_; }
  const gl::Texture& colors() const { return colors_; }
  const gl::Texture& distances() const { return distances_; }

 private:
  int width_ = 0, height_ = 0, layers_ = 0, reduction_ = 1;
  gl::Texture colors_, distances_;
  gl::Texture depth_[2];  // ping-pong: pass k writes depth_[k % 2] and reads the other
  gl::Texture noSurface_;  // RGBA8 zeros (w = 0: no surface), made when first asked for
  gl::Framebuffer framebuffers_[kMaxLayers];
};

}  // namespace atmo::frame
