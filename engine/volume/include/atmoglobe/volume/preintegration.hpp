#pragma once
/** @file
 * Pre-integrated transfer functions (Engel, Kraus and Ertl 2001): the colour and opacity of a
 * whole ray segment, for a value that runs linearly from a front value to a back value along
 * it, integrated once on the CPU into a 2D table. A march that reads it at a coarse step loses
 * only what the linear assumption loses, not what a point sample of the transfer function
 * misses between two samples.
 *
 * The table is for segments `segmentVoxels` voxel lengths long (the ray caster uses one: a
 * vertical step through one layer); a segment of another length scales it by the power law,
 * exact for the opacity and for the colour of a constant value. The integral is the emission-absorption model the reference
 * renderer converges to: extinction τ(x) = −ln(1 − α(x)) per voxel length, emission c(x)·τ(x).
 */
#include <vector>

#include <glm/vec3.hpp>
#include <glm/vec4.hpp>

#include "atmoglobe/volume/transfer_function.hpp"

namespace atmo::volume {

struct PreintegrationTable {
  /** @brief Entries per axis: the transfer function's table size. */
  int size = 0;
  /** @brief The segment length the table is for, in voxel lengths. */
  double segmentVoxels = 0.0;
  /**
   * @brief size × size premultiplied linear RGB and opacity; entry (front i, back j) at
   * [j · size + i], for values at the texel centres x = (i + ½) / size, as a linearly
   * filtered 2D texture reads it.
   */
  std::vector<glm::vec4> entries;
};

/**
 * @brief Integrates @p tf over every pair of front and back values for a segment
 * @p segmentVoxels voxel lengths long (> 0). Each pair is split into sub-steps no wider than
 * one table texel in value, so the piecewise-linear table is followed exactly to second order.
 */
PreintegrationTable preintegrate(const TransferFunction& tf, double segmentVoxels);

/** @brief One table entry at fractional values (front, back) in [0, 1], bilinear like the GPU. */
glm::dvec4 lookup(const PreintegrationTable& table, double front, double back);

}  // namespace atmo::volume
