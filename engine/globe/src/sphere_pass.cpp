#include "atmoglobe/globe/sphere_pass.hpp"

#include <algorithm>
#include <cmath>
#include <glm/geometric.hpp>

namespace atmo::globe {

namespace {

// The image-plane bounds, as tangents of the view angle, of a circle of radius r centred at
// (a, z) in one plane through the camera (a across, z along the view axis): the two lines from
// the origin tangent to it. False when the origin is inside or a tangent point is not ahead.
bool tangentBounds(double a, double z, double r, double& lo, double& hi) {
  const double d2 = a * a + z * z;
  if (d2 <= r * r) return false;
  const double d = std::sqrt(d2), t = std::sqrt(d2 - r * r);
  const double c = t / d, s = r / d;  // cos and sin of the half-angle the circle subtends
  const double ua = a / d, uz = z / d;
  lo = 1e300;
  hi = -1e300;
  for (const double sign : {-1.0, 1.0}) {
    // The centre's direction turned by ±θ, scaled to the tangent point (distance t).
    const double pa = t * (ua * c - sign * uz * s), pz = t * (sign * ua * s + uz * c);
    if (pz <= 0.0) return false;
    lo = std::min(lo, pa / pz);
    hi = std::max(hi, pa / pz);
  }
  return true;
}

}  // namespace

gl::Scissor sphereFootprint(const geo::Camera& camera, double radiusMeters) {
  const int w = camera.widthPx(), h = camera.heightPx();
  const gl::Scissor whole{0, 0, w, h};
  const glm::dvec3 centre = -camera.positionMeters();
  const double z = glm::dot(centre, camera.forward());
  const double tanY = std::tan(0.5 * camera.verticalFovRadians()), tanX = tanY * camera.aspect();
  double x0, x1, y0, y1;
  if (!tangentBounds(glm::dot(centre, camera.right()), z, radiusMeters, x0, x1) ||
      !tangentBounds(glm::dot(centre, camera.up()), z, radiusMeters, y0, y1))
    return whole;
  // Tangents to GL window pixels (y up, like the camera's up axis).
  auto px = [](double tangent, double tanHalf, int size) {
    return (tangent / tanHalf + 1.0) * 0.5 * double(size);
  };
  return gl::scissorAround(px(x0, tanX, w), px(y0, tanY, h), px(x1, tanX, w), px(y1, tanY, h), w, h);
}

Result<SpherePass> SpherePass::create(const gl::ShaderLibrary& shaders) {
  auto program = shaders.graphics("scene_fullscreen.vert", "globe_sphere.frag", {"DEPTH"});
  if (!program) return program.error();
  auto noDepth = shaders.graphics("scene_fullscreen.vert", "globe_sphere.frag");
  if (!noDepth) return noDepth.error();
  SpherePass pass;
  pass.program_ = std::move(program.value());
  pass.programNoDepth_ = std::move(noDepth.value());
  return pass;
}

void SpherePass::draw(gl::Device& device, const geo::Camera& camera,
                      const frame::CameraBlock& cameraBlock, const SphereStyle& style) {
  // The first draw into the cleared G-buffer: nothing to test against, so the depth test only
  // writes. Pixels the sphere cannot cover do not run the shader.
  const gl::Scissor footprint = sphereFootprint(camera, geo::kEarthRadiusMeters);
  if (style.writeDepth)
    device.state().apply({gl::DepthTest::Always, true, gl::Blend::Off, gl::Cull::Off, footprint});
  else
    device.state().apply({gl::DepthTest::Off, false, gl::Blend::Off, gl::Cull::Off, footprint});
  gl::Program& program = style.writeDepth ? program_ : programNoDepth_;
  program.use();
  cameraBlock.bind();
  program.set("uFlat", style.flat ? 1 : 0);
  program.set("uFlatColor", style.flatColorLinear);
  program.set("uLightDir", glm::vec3(style.lightDirection));
  FieldLayer::bind(program, style.flat ? nullptr : style.field, style.fieldStyle);
  device.drawFullscreenTriangle();
}

}  // namespace atmo::globe
