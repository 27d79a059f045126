#pragma once
/** @file
 * The frame's camera as one uniform block (CameraBlock in shaders/common_camera.glsl), filled
 * once per frame and bound by every pass that draws with it: the globe's sphere, terrain, lines
 * and labels, the bounding mesh and both ray casters. Positions are camera-relative floats; the
 * one Earth-scale difference a shader needs, |c|² − R², is formed here in double.
 */
#include <glm/mat4x4.hpp>
#include <glm/vec2.hpp>
#include <glm/vec3.hpp>

#include "atmoglobe/geo/camera.hpp"
#include "atmoglobe/gl/objects.hpp"

namespace atmo::frame {

/** @brief CameraBlock's std140 layout, member for member (offsets checked in camera_block.cpp). */
struct CameraBlockData {
  glm::mat4 viewProjection{1.0f};  ///< camera-relative scene → clip
  glm::vec3 forward{0.0f};         ///< unit view direction
  float nearMeters = 0.0f;         ///< reversed-Z depth = near / view-axis distance
  glm::vec3 right{0.0f};           ///< right · tan(fovY/2) · aspect
  float earthRadiusMeters = 0.0f;
  glm::vec3 up{0.0f};              ///< up · tan(fovY/2)
  float earthC = 0.0f;             ///< (|c| − R)(|c| + R), metres², c the Earth's centre
  glm::vec3 earthCenter{0.0f};     ///< the Earth's centre minus the camera, metres
  float pixelAngle = 0.0f;         ///< radians per pixel (vertical)
  glm::vec2 viewportPx{0.0f};
  glm::vec2 padding{0.0f};

  static CameraBlockData of(const geo::Camera& camera);
  /** @brief The camera's frustum drawn into a viewport of @p widthPx × @p heightPx (a pass at
   * reduced resolution: the same rays, fewer of them; pixelAngle per pass pixel). */
  static CameraBlockData of(const geo::Camera& camera, int widthPx, int heightPx);
};

/** @brief The uniform buffer holding the frame's CameraBlockData. */
class CameraBlock {
 public:
  static CameraBlock create();
  /** @brief Uploads @p camera's values (call once per frame, before the passes). */
  void update(const geo::Camera& camera);
  /** @brief Uploads @p camera's frustum for a pass of another viewport size (CameraBlockData). */
  void update(const geo::Camera& camera, int widthPx, int heightPx);
  /** @brief Binds the block at ATMO_BLOCK_CAMERA (each pass does, before it draws). */
  void bind() const;

 private:
  gl::Buffer buffer_;
};

}  // namespace atmo::frame
