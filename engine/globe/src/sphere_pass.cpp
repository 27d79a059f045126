#include "atmoglobe/globe/sphere_pass.hpp"

#include <cmath>
#include <glm/geometric.hpp>

namespace atmo::globe {

void setCameraUniforms(gl::Program& program, const geo::Camera& camera) {
  const double tanHalf = std::tan(0.5 * camera.verticalFovRadians());
  program.set("uCamForward", glm::vec3(camera.forward()));
  program.set("uCamRight", glm::vec3(camera.right() * (tanHalf * camera.aspect())));
  program.set("uCamUp", glm::vec3(camera.up() * tanHalf));
  program.set("uViewport", glm::vec2(float(camera.widthPx()), float(camera.heightPx())));
  program.set("uNear", float(camera.nearMeters()));
  program.set("uViewProjection", camera.viewProjectionRelative());
  // The Earth's centre relative to the camera (float: 0.5 m steps at Earth scale, fine for a
  // direction) and c = |o|² − R² formed in double, where float would cancel catastrophically.
  const glm::dvec3 centre = -camera.positionMeters();
  const double len = glm::length(centre);
  program.set("uEarthCenter", glm::vec3(centre));
  program.set("uEarthRadius", float(geo::kEarthRadiusMeters));
  program.set("uEarthC", float((len - geo::kEarthRadiusMeters) * (len + geo::kEarthRadiusMeters)));
}

Result<SpherePass> SpherePass::create(const gl::ShaderLibrary& shaders) {
  auto program = shaders.graphics("scene_fullscreen.vert", "globe_sphere.frag");
  if (!program) return program.error();
  SpherePass pass;
  pass.program_ = std::move(program.value());
  return pass;
}

void SpherePass::draw(gl::Device& device, const geo::Camera& camera, const SphereStyle& style) {
  device.state().apply({gl::DepthTest::Greater, true, gl::Blend::Off, gl::Cull::Off});
  program_.use();
  setCameraUniforms(program_, camera);
  program_.set("uFlat", style.flat ? 1 : 0);
  program_.set("uFlatColor", style.flatColorLinear);
  program_.set("uLightDir", glm::vec3(style.lightDirection));
  device.drawFullscreenTriangle();
}

}  // namespace atmo::globe
