#pragma once
/** @file
 * What the ray caster, slices and curtains sample: a whole-grid volume texture
 * (volume/volume_texture.hpp) or the pool of a bricked, multi-resolution volume
 * (volume/brick_pool.hpp). Both bind the same units and give the same skipping table over the
 * file's grid; a paged one adds its page table (the PAGED shaders).
 */
#include <array>

#include <glm/vec4.hpp>

#include "atmoglobe/gl/objects.hpp"
#include "atmoglobe/volume/prepared_volume.hpp"

namespace atmo::volume {

struct VolumeBlockData;

class VolumeSampler {
 public:
  virtual ~VolumeSampler() = default;
  /** @brief Binds what the shaders sample (ATMO_RAYCAST_VOLUME … and the page tables). */
  virtual void bind() const = 0;
  /** @brief The skipping table (RG16UI, nearestVisibleLayers) over the file's grid. */
  virtual const gl::Texture& nearestVisible() const = 0;
  /** @brief The grid points around everything the transfer function shows. */
  virtual const IndexBox& visibleBox() const = 0;
  virtual TextureFormat format() const = 0;
  virtual double normalizedMin() const = 0;
  virtual double normalizedMax() const = 0;
  /** @brief Weight of the next step (0: one step). */
  virtual double fraction() const = 0;
  virtual bool empty() const = 0;
  /** @brief The validity box of step @p which as VolumeTexture::validityBox gives it (w 0:
   * none, every voxel valid or the validity is elsewhere). */
  virtual std::array<glm::vec4, 2> validityBox(int which) const = 0;
  /** @brief A paged volume: the shaders are built with PAGED. */
  virtual bool paged() const { return false; }
  /** @brief Fills the paging members of the ray caster's block (paged volumes). */
  virtual void fillPaging(VolumeBlockData& block) const { (void)block; }
};

}  // namespace atmo::volume
