#pragma once
/** @file
 * GL state has one owner (docs/ARCHITECTURE.md, convention 4): each pass states the fixed-function state it
 * needs as a PipelineState and applies it through the StateCache, which changes only what differs.
 * Nothing assumes what the previous pass left behind. Code outside the engine that touches GL
 * (ImGui's backend) must be followed by invalidate().
 */
#include <vector>

namespace atmo::gl {

/** @brief Depth test; reversed-Z, so "nearer" is Greater. */
enum class DepthTest { Off, Greater, GreaterEqual, Less, Always };
/** @brief Blending of the fragment colour onto the target. */
enum class Blend {
  Off,
  PremultipliedOver,       ///< every colour target
  PremultipliedOverFirst,  ///< colour target 0 only; the others are overwritten
};
/** @brief Face culling. Front faces are counter-clockwise. */
enum class Cull { Off, Back, Front };

/** @brief A pixel rectangle fragments are limited to (GL window coordinates); empty: off. */
struct Scissor {
  int x = 0, y = 0, width = 0, height = 0;
  bool on() const { return width > 0 && height > 0; }
  bool operator==(const Scissor&) const = default;
};

/**
 * @brief The rectangle holding pixel bounds [x0, x1] × [y0, y1] (GL window coordinates, y up)
 * of something rasterised, one pixel wider for rounding, clamped to a width × height image;
 * one pixel (next to no work) when the bounds miss the image.
 */
Scissor scissorAround(double x0, double y0, double x1, double y1, int width, int height);
/** @brief The smallest rectangle holding both (an empty one holds nothing). */
Scissor unite(const Scissor& a, const Scissor& b);
/** @brief @p s grown by @p px on every side, clamped to a width × height image. */
Scissor widen(const Scissor& s, int px, int width, int height);
/** @brief The parts of @p whole outside @p inner: at most four rectangles. */
std::vector<Scissor> outside(const Scissor& whole, const Scissor& inner);

/** @brief The fixed-function state one pass needs. */
struct PipelineState {
  DepthTest depthTest = DepthTest::Off;
  bool depthWrite = false;
  Blend blend = Blend::Off;
  Cull cull = Cull::Off;
  Scissor scissor{};
};

/** @brief Tracks the context's current fixed-function state and applies PipelineStates. */
class StateCache {
 public:
  /** @brief Sets the state that never changes (reversed-Z clip control, seamless cubemaps). */
  void initialize();
  /** @brief Makes the context's state equal to @p state, issuing only the needed GL calls. */
  void apply(const PipelineState& state);
  /** @brief Forgets what is known, so the next apply() sets everything (after foreign GL code). */
  void invalidate() { valid_ = false; }

 private:
  PipelineState current_;
  bool valid_ = false;
};

}  // namespace atmo::gl
