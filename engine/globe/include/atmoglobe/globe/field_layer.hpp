#pragma once
/** @file
 * A 2D field draped over the globe, under the volume: the terrain and sphere passes colour the
 * ground with it (shaders/common_field.glsl), by the sampling rule of
 * engine/data/include/atmoglobe/data/surface_grid.hpp. The field's values go to the GPU as
 * they are (value × valid, valid: the hardware's bilinear filter and mipmaps then average over
 * the valid nodes only), its colours as a table, so that colours follow the interpolated value
 * (post-classification, as the volume's) and a change of colours or range uploads 1 KB. A step
 * already on the GPU is not uploaded again: playing on, the next step becomes the step.
 */
#include <memory>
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

/** @brief One step of a 2D field: nx·ny values, x fastest, NaN missing. */
using FieldValues = std::shared_ptr<const std::vector<float>>;

class FieldLayer {
 public:
  /**
   * @brief The grid and its steps: @p next is the step after @p step, blended by
   * FieldStyle::blend (null or @p step itself: @p step alone). A step the layer holds already
   * (the same values) keeps its texture. An error names the grid where it exceeds
   * @p maxTextureSize points an axis (the GL's 2D limit) or a step has the wrong size.
   */
  Status set(const data::SurfaceGrid& grid, FieldValues step, FieldValues next,
             int maxTextureSize);
  /** @brief The colour table (linear RGB; its alpha is not used) over [@p min, @p max]:
   * values outside take the end colours. */
  void setColours(const std::vector<glm::vec4>& table, double min, double max);
  bool empty() const { return held_.empty(); }
  /** @brief Drops the layer. */
  void clear();
  /** @brief GPU bytes of the layer's textures. */
  std::size_t bytes() const;
  /**
   * @brief Sets @p program's field uniforms (common_field.glsl) and binds the layer's
   * textures; @p layer null (or empty, or without colours): no field (uField = 0).
   */
  static void bind(gl::Program& program, const FieldLayer* layer, const FieldStyle& style);

 private:
  struct Held {
    FieldValues values;  // kept, so that the same values are the same step
    gl::Texture texture;
  };
  data::SurfaceGrid grid_;
  std::vector<Held> held_;  // the step, and the next where it differs
  gl::Texture lonTable_, latTable_, colours_;
  double min_ = 0.0, max_ = 1.0;
};

}  // namespace atmo::globe
