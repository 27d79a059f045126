#pragma once
// The C++ twin of VolumeBlock (shaders/common_volume.glsl): the ray caster's per-frame values,
// member for member in std140 order. A vec3 followed by a scalar shares one 16-byte slot; the
// mat3 is three vec4 columns. The static_asserts below pin the offsets the shader expects.
#include <cstddef>
#include <cstdint>

#include <glm/vec2.hpp>
#include <glm/vec3.hpp>
#include <glm/vec4.hpp>

namespace atmo::volume {

struct VolumeBlockData {
  glm::vec4 toLocal[3];  // scene axes → local east/north/up at the mesh origin (columns)
  glm::vec3 originRel;
  float originRadius;
  glm::vec3 cells;
  float originC;
  glm::vec3 minCell;
  float radius;
  glm::vec3 texSize;
  float exaggeration;
  glm::ivec3 nonUniform;
  std::int32_t global;
  glm::vec2 shellC;
  glm::vec2 columnCount;
  float west, width, south, height;
  float bottom, top, lookupSize, originLift;
  float stepVoxels, tfMin, tfMax, normMin;
  float normRange, timeFraction, surfaceAlpha;
  std::int32_t inside;
  std::int32_t samples, earlyStop, normalized, padding;
  glm::vec4 iso[4];       // x: the iso value (data units)
  glm::vec4 isoColor[4];  // linear RGB, opacity
  std::int32_t isoCount, showVolume;
  glm::vec2 reserved;      // unused (the shaders find the G-buffer's pixel themselves)
  glm::vec4 originAngles;  // the mesh origin's (u, v) and sin, cos of its latitude
  // Per step (current, next), the validity box (VolumeTexture::validityBox): where it must be
  // read, [lo, hi] in grid index (w of lo: 1 where the step has one), and its texel origin
  // and 1 / size.
  glm::vec4 validityLo[2];
  glm::vec4 validityHi[2];
  glm::vec4 validityOrigin[2];
  glm::vec4 validityScale[2];
  // A paged volume (volume/bricks.hpp, PAGED): per level its spacing in the file's cells (x,
  // y) and its bricks (z, w); each level's first row in the page atlas (level l in component
  // l % 4 of pageRows[l / 4]); 1 / the pool's texels per axis and its slots across (w); the
  // coarsest level (x) and whether the pool has a validity texture (y).
  glm::vec4 pageLevels[16];
  glm::vec4 pageRows[4];
  glm::vec4 poolScale;
  glm::ivec4 paging;
  // Earth-centred (scene) axes → the grid's (VolumePlacement::rotation; columns): the march
  // turns its ray into them, the surfaces their points; the identity for a geographic grid.
  glm::vec4 gridFromScene[3];
  // LATTICE (VolumePlacement::lattice, geo/lattice.hpp): the cone (n, K, hemisphere, 1 for
  // polar stereographic), the plane (x0, y0, 1/(x1 − x0), 1/(y1 − y0)), (cos, sin) of the
  // standard longitude and 1 / (the largest map scale · the projection's radius).
  glm::vec4 latticeCone{0.0f};
  glm::vec4 latticePlane{0.0f};
  glm::vec4 latticeTurn{0.0f};
};

static_assert(offsetof(VolumeBlockData, originRel) == 48);
static_assert(offsetof(VolumeBlockData, cells) == 64);
static_assert(offsetof(VolumeBlockData, texSize) == 96);
static_assert(offsetof(VolumeBlockData, nonUniform) == 112);
static_assert(offsetof(VolumeBlockData, shellC) == 128);
static_assert(offsetof(VolumeBlockData, west) == 144);
static_assert(offsetof(VolumeBlockData, stepVoxels) == 176);
static_assert(offsetof(VolumeBlockData, inside) == 204);
static_assert(offsetof(VolumeBlockData, samples) == 208);
static_assert(offsetof(VolumeBlockData, iso) == 224);
static_assert(offsetof(VolumeBlockData, isoColor) == 288);
static_assert(offsetof(VolumeBlockData, isoCount) == 352);
static_assert(offsetof(VolumeBlockData, reserved) == 360);
static_assert(offsetof(VolumeBlockData, originAngles) == 368);
static_assert(offsetof(VolumeBlockData, validityLo) == 384);
static_assert(offsetof(VolumeBlockData, validityScale) == 480);
static_assert(offsetof(VolumeBlockData, pageLevels) == 512);
static_assert(offsetof(VolumeBlockData, pageRows) == 768);
static_assert(offsetof(VolumeBlockData, poolScale) == 832);
static_assert(offsetof(VolumeBlockData, paging) == 848);
static_assert(offsetof(VolumeBlockData, gridFromScene) == 864);
static_assert(offsetof(VolumeBlockData, latticeCone) == 912);
static_assert(sizeof(VolumeBlockData) == 960);

}  // namespace atmo::volume
