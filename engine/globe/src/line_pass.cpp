#include "atmoglobe/globe/line_pass.hpp"

#include <algorithm>
#include <cmath>
#include <cstddef>

#include "atmoglobe/geo/earth.hpp"
#include "atmoglobe/globe/sphere_pass.hpp"

namespace atmo::globe {

LineSet LineSet::build(const std::vector<LineVertex>& segments) {
  LineSet s;
  s.count_ = int(segments.size());
  if (segments.empty()) return s;
  s.maxHeight_ = double(std::max_element(segments.begin(), segments.end(),
                                         [](const LineVertex& a, const LineVertex& b) {
                                           return a.height < b.height;
                                         })->height);
  s.vertices_ = gl::Buffer::create(segments.size() * sizeof(LineVertex), segments.data());
  s.vao_ = gl::VertexArray::create();
  s.vao_.setVertexBuffer(0, s.vertices_, sizeof(LineVertex));
  s.vao_.setFloatAttribute(0, 0, 3, offsetof(LineVertex, up));
  s.vao_.setFloatAttribute(1, 0, 1, offsetof(LineVertex, height));
  return s;
}

Result<LinePass> LinePass::create(const gl::ShaderLibrary& shaders) {
  auto program = shaders.graphicsWithGeometry("overlay_lines.vert", "overlay_lines.geom",
                                              "overlay_lines.frag");
  if (!program) return program.error();
  LinePass pass;
  pass.program_ = std::move(program.value());
  return pass;
}

void LinePass::draw(gl::Device& device, const frame::CameraBlock& cameraBlock,
                    const LineSet& lines, double exaggeration, const LineStyle& style,
                    double biasPx) {
  if (lines.empty()) return;
  // Depth-tested, not written: crossing lines and their fringes blend instead of cutting
  // each other.
  device.state().apply(
      {gl::DepthTest::GreaterEqual, false, gl::Blend::PremultipliedOverFirst, gl::Cull::Off});
  program_.use();
  cameraBlock.bind();
  program_.set("uExaggeration", float(exaggeration));
  program_.set("uHalfWidthPx", 0.5f * style.widthPx);
  program_.set("uColor", style.colorLinear);
  program_.set("uOpacity", style.opacity);
  program_.set("uBiasPx", float(biasPx));
  lines.vao_.draw(gl::Primitive::Lines, 0, lines.count_);
}

}  // namespace atmo::globe
