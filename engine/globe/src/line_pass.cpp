#include "atmoglobe/globe/line_pass.hpp"

#include <algorithm>
#include <cmath>
#include <cstddef>

#include "atmoglobe/geo/earth.hpp"
#include "atmoglobe/globe/sphere_pass.hpp"

namespace atmo::globe {

LineSet LineSet::build(std::vector<LineVertex> segments) {
  LineSet s;
  s.count_ = int(segments.size());
  if (segments.empty()) return s;
  s.cells_ = LineCells::group(segments);
  s.vertices_ = gl::Buffer::create(segments.size() * sizeof(LineVertex), segments.data());
  s.vao_ = gl::VertexArray::create();
  s.vao_.setVertexBuffer(0, s.vertices_, sizeof(LineVertex));
  s.vao_.setFloatAttribute(0, 0, 3, offsetof(LineVertex, up));
  s.vao_.setFloatAttribute(1, 0, 1, offsetof(LineVertex, height));
  return s;
}

void LineLevels::add(double toleranceMeters, LineSet set) {
  tolerances_.push_back(toleranceMeters);
  sets_.push_back(std::move(set));
}

double LineLevels::maxHeightMeters() const {
  double h = 0.0;
  for (const LineSet& s : sets_) h = std::max(h, s.cells().maxHeightMeters());
  return h;
}

Result<LinePass> LinePass::create(const gl::ShaderLibrary& shaders) {
  auto program = shaders.graphicsWithGeometry("overlay_lines.vert", "overlay_lines.geom",
                                              "overlay_lines.frag");
  if (!program) return program.error();
  LinePass pass;
  pass.program_ = std::move(program.value());
  return pass;
}

int LinePass::draw(gl::Device& device, const frame::CameraBlock& cameraBlock,
                   const geo::Camera& camera, const ViewCuller& culler, const LineLevels& lines,
                   double exaggeration, const LineStyle& style, double biasPx) {
  if (lines.empty()) return 0;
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
  const glm::dvec3 eye = camera.positionMeters();
  const double pixelsPerRadian =
      0.5 * double(camera.heightPx()) / std::tan(0.5 * camera.verticalFovRadians());
  int drawn = 0;
  for (std::size_t level = 0; level < lines.size(); ++level) {
    const LineSet& set = lines.level(level);
    if (set.empty()) continue;
    const auto ranges = set.cells().visibleRanges(culler, exaggeration, [&](int cell) {
      return lineLevelOf(lines.tolerances(), cell, eye, pixelsPerRadian) == level;
    });
    std::vector<int> firsts, counts;
    for (const auto& [first, count] : ranges) {
      firsts.push_back(first);
      counts.push_back(count);
      drawn += count / 2;
    }
    set.vao_.multiDraw(gl::Primitive::Lines, firsts, counts);
  }
  return drawn;
}

}  // namespace atmo::globe
