#include "gl_internal.hpp"

namespace atmo::gl {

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
