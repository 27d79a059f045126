#include "atmoglobe/frame/camera_block.hpp"

#include <cmath>
#include <cstddef>

#include <glm/geometric.hpp>

#include "atmoglobe/core/shader_interface.hpp"
#include "atmoglobe/geo/earth.hpp"

namespace atmo::frame {

// std140: a vec3 takes 16 bytes unless a float follows it; mat4 is four vec4 columns.
static_assert(offsetof(CameraBlockData, forward) == 64);
static_assert(offsetof(CameraBlockData, nearMeters) == 76);
static_assert(offsetof(CameraBlockData, right) == 80);
static_assert(offsetof(CameraBlockData, up) == 96);
static_assert(offsetof(CameraBlockData, earthCenter) == 112);
static_assert(offsetof(CameraBlockData, viewportPx) == 128);
static_assert(sizeof(CameraBlockData) == 144);

CameraBlockData CameraBlockData::of(const geo::Camera& camera) {
  CameraBlockData d;
  const double tanHalf = std::tan(0.5 * camera.verticalFovRadians());
  d.viewProjection = camera.viewProjectionRelative();
  d.forward = glm::vec3(camera.forward());
  d.nearMeters = float(camera.nearMeters());
  d.right = glm::vec3(camera.right() * (tanHalf * camera.aspect()));
  d.up = glm::vec3(camera.up() * tanHalf);
  // The Earth's centre relative to the camera (float: 0.5 m steps at Earth scale, fine for a
  // direction) and c = |o|² − R² formed in double, where float would cancel catastrophically.
  const glm::dvec3 centre = -camera.positionMeters();
  const double len = glm::length(centre);
  d.earthCenter = glm::vec3(centre);
  d.earthRadiusMeters = float(geo::kEarthRadiusMeters);
  d.earthC = float((len - geo::kEarthRadiusMeters) * (len + geo::kEarthRadiusMeters));
  d.pixelAngle = float(2.0 * tanHalf / camera.heightPx());
  d.viewportPx = glm::vec2(float(camera.widthPx()), float(camera.heightPx()));
  return d;
}

CameraBlockData CameraBlockData::of(const geo::Camera& camera, int widthPx, int heightPx) {
  CameraBlockData d = of(camera);
  d.pixelAngle *= float(camera.heightPx()) / float(heightPx);
  d.viewportPx = glm::vec2(float(widthPx), float(heightPx));
  return d;
}

CameraBlock CameraBlock::create() {
  CameraBlock b;
  b.buffer_ = gl::Buffer::create(sizeof(CameraBlockData), nullptr, true);
  return b;
}

void CameraBlock::update(const geo::Camera& camera) {
  const CameraBlockData d = CameraBlockData::of(camera);
  buffer_.update(0, sizeof(d), &d);
}

void CameraBlock::update(const geo::Camera& camera, int widthPx, int heightPx) {
  const CameraBlockData d = CameraBlockData::of(camera, widthPx, heightPx);
  buffer_.update(0, sizeof(d), &d);
}

void CameraBlock::bind() const { buffer_.bindUniform(ATMO_BLOCK_CAMERA); }

}  // namespace atmo::frame
