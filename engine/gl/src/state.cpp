#include "gl_internal.hpp"

#include <algorithm>
#include <cmath>

namespace atmo::gl {

Scissor scissorAround(double x0, double y0, double x1, double y1, int width, int height) {
  const int left = std::clamp(int(std::floor(x0)) - 1, 0, width);
  const int right = std::clamp(int(std::ceil(x1)) + 1, 0, width);
  const int bottom = std::clamp(int(std::floor(y0)) - 1, 0, height);
  const int top = std::clamp(int(std::ceil(y1)) + 1, 0, height);
  if (right <= left || top <= bottom) return {0, 0, 1, 1};
  return {left, bottom, right - left, top - bottom};
}

Scissor unite(const Scissor& a, const Scissor& b) {
  if (!a.on()) return b;
  if (!b.on()) return a;
  const int x0 = std::min(a.x, b.x), y0 = std::min(a.y, b.y);
  const int x1 = std::max(a.x + a.width, b.x + b.width), y1 = std::max(a.y + a.height, b.y + b.height);
  return {x0, y0, x1 - x0, y1 - y0};
}

Scissor widen(const Scissor& s, int px, int width, int height) {
  if (!s.on()) return s;
  const int x0 = std::max(s.x - px, 0), y0 = std::max(s.y - px, 0);
  const int x1 = std::min(s.x + s.width + px, width), y1 = std::min(s.y + s.height + px, height);
  return {x0, y0, x1 - x0, y1 - y0};
}

std::vector<Scissor> outside(const Scissor& whole, const Scissor& inner) {
  const int x0 = std::max(inner.x, whole.x), x1 = std::min(inner.x + inner.width, whole.x + whole.width);
  const int y0 = std::max(inner.y, whole.y), y1 = std::min(inner.y + inner.height, whole.y + whole.height);
  if (x1 <= x0 || y1 <= y0) return {whole};
  std::vector<Scissor> parts = {{whole.x, whole.y, whole.width, y0 - whole.y},
                                {whole.x, y1, whole.width, whole.y + whole.height - y1},
                                {whole.x, y0, x0 - whole.x, y1 - y0},
                                {x1, y0, whole.x + whole.width - x1, y1 - y0}};
  std::erase_if(parts, [](const Scissor& s) { return !s.on(); });
  return parts;
}

void StateCache::initialize() {
  // Reversed-Z: depth in [0, 1] straight from clip z / w, cleared to 0 (infinitely far).
  glClipControl(GL_LOWER_LEFT, GL_ZERO_TO_ONE);
  glEnable(GL_TEXTURE_CUBE_MAP_SEAMLESS);
  glFrontFace(GL_CCW);
  valid_ = false;
}

void StateCache::apply(const PipelineState& s) {
  const bool all = !valid_;
  if (all || s.depthTest != current_.depthTest) {
    if (s.depthTest == DepthTest::Off) {
      glDisable(GL_DEPTH_TEST);
    } else {
      glEnable(GL_DEPTH_TEST);
      glDepthFunc(s.depthTest == DepthTest::Greater        ? GL_GREATER
                  : s.depthTest == DepthTest::GreaterEqual ? GL_GEQUAL
                  : s.depthTest == DepthTest::Less         ? GL_LESS
                                                           : GL_ALWAYS);
    }
  }
  if (all || s.depthWrite != current_.depthWrite) glDepthMask(s.depthWrite ? GL_TRUE : GL_FALSE);
  if (all || s.blend != current_.blend) {
    if (s.blend == Blend::Off) {
      glDisable(GL_BLEND);
    } else {
      glEnable(GL_BLEND);
      glBlendFuncSeparate(GL_ONE, GL_ONE_MINUS_SRC_ALPHA, GL_ONE, GL_ONE_MINUS_SRC_ALPHA);
      glBlendEquation(GL_FUNC_ADD);
      // Overlays blend their colour only: the G-buffer's position and normal targets take
      // the overlay's values as they are.
      if (s.blend == Blend::PremultipliedOverFirst)
        for (GLuint i = 1; i < 8; ++i) glDisablei(GL_BLEND, i);
    }
  }
  if (all || s.cull != current_.cull) {
    if (s.cull == Cull::Off) {
      glDisable(GL_CULL_FACE);
    } else {
      glEnable(GL_CULL_FACE);
      glCullFace(s.cull == Cull::Back ? GL_BACK : GL_FRONT);
    }
  }
  if (all || !(s.scissor == current_.scissor)) {
    if (s.scissor.on()) {
      glEnable(GL_SCISSOR_TEST);
      glScissor(s.scissor.x, s.scissor.y, s.scissor.width, s.scissor.height);
    } else {
      glDisable(GL_SCISSOR_TEST);
    }
  }
  if (all) {
    // Foreign code (ImGui) may leave these on; no pass of ours uses them.
    glDisable(GL_STENCIL_TEST);
    glColorMask(GL_TRUE, GL_TRUE, GL_TRUE, GL_TRUE);
    glClipControl(GL_LOWER_LEFT, GL_ZERO_TO_ONE);
  }
  current_ = s;
  valid_ = true;
}

}  // namespace atmo::gl
