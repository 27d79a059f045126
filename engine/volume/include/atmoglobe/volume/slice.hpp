#pragma once
/** @file
 * A horizontal slice of the volume: the variable at a constant height above sea level, drawn
 * at R + H·k into the G-buffer (volume::RayCaster::renderSlice) with its own transfer function,
 * so terrain, overlays and the volume merge with it by depth. Plain data, no GL: the command
 * line, the panel and the CPU reference share it. docs/RENDERING.md, "Slices".
 */
#include <optional>

#include "atmoglobe/core/parse.hpp"
#include "atmoglobe/volume/transfer_function.hpp"

namespace atmo::volume {

/** @brief The opacity a slice may have. */
inline constexpr Limits<double> kSliceOpacityLimits{0.05, 1.0};

struct Slice {
  double heightMeters = 5000.0;  ///< above sea level, not exaggerated
  double opacity = 1.0;          ///< below 1: over the globe drawn before it
  TransferFunction transfer;     ///< its colours and value range (opacity unused)
  /** @brief Set where the slice was asked for at a pressure level (hPa; for its label). */
  std::optional<double> pressureHpa;
};

}  // namespace atmo::volume
