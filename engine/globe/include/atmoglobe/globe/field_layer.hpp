#pragma once
/** @file
 * A 2D field draped over the globe, under the volume: the terrain and sphere passes colour the
 * ground with it (shaders/common_field.glsl), by the sampling rule of
 * engine/data/include/atmoglobe/data/surface_grid.hpp. The field's values go to the GPU as
 * they are (value × valid, valid: the hardware's bilinear filter and mipmaps then average over
 * the valid nodes only), its colours as a table, so that colours follow the interpolated value
 * (post-classification, as the volume's) and a change of colours or range uploads 1 KB.
 */
#include <span>
#include <vector>

#include <glm/vec4.hpp>

#include "atmoglobe/core/result.hpp"
#include "atmoglobe/data/surface_grid.hpp"
#include "atmoglobe/gl/objects.hpp"
#include "atmoglobe/gl/shader.hpp"

namespace atmo::globe {

/** @brief How the layer looks this frame. */
struct FieldStyle {
  /** @brief Over the ground's colour: 1 hides the ground, 0 shows only the ground. */
  double opacity = 1.0;
  /** @brief The time between the two steps set (0: the first, 1: the second). */
  double blend = 0.0;
  bool operator==(const FieldStyle&) const = default;
};

class FieldLayer {
 public:
  /**
   * @brief The grid and its steps (nx·ny values each, x fastest, NaN missing): @p next is the
   * step after @p step, blended by FieldStyle::blend (empty: @p step alone). An error names
   * the grid where it exceeds @p maxTextureSize points an axis (the GL's 2D limit) or a step
   * has the wrong size.
   */
  Status set(const data::SurfaceGrid& grid, std::span<const float> step,
             std::span<const float> next, int maxTextureSize);
  /** @brief The colour table (linear RGB; its alpha is not used) over [@p min, @p max]:
   * values outside take the end colours. */
  void setColours(const std::vector<glm::vec4>& table, double min, double max);
  bool empty() const { return !values_[0].name(); }
  /** @brief Drops the layer. */
  void clear();
  /** @brief GPU bytes of the layer's textures. */
  std::size_t bytes() const;
  /**
   * @brief Sets @p program's field uniforms (common_field.glsl) and binds the layer's
   * textures; @p layer null (or empty) or @p style null: no field (uField = 0).
   */
  static void bind(gl::Program& program, const FieldLayer* layer, const FieldStyle* style);

 private:
  data::SurfaceGrid grid_;
  gl::Texture values_[2], lonTable_, latTable_, colours_;
  double min_ = 0.0, max_ = 1.0;
  std::size_t bytes_ = 0;
};

}  // namespace atmo::globe
