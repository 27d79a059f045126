#pragma once
/** @file
 * Isosurfaces drawn by the adaptive ray caster: up to kMaxIsoSurfaces values of the drawn
 * variable, each with a colour and an opacity, with the volume or alone. The settings are
 * plain data (no GL) so the command line, state files, the panel and the CPU reference share
 * them; docs/RENDERING.md ("Isosurfaces") describes the method and its measured errors.
 */
#include <string>
#include <vector>

#include <glm/vec3.hpp>

#include "atmoglobe/core/result.hpp"
#include "atmoglobe/core/shader_interface.hpp"

namespace atmo::volume {

/** @brief The most iso values one frame draws (the shader's uniform arrays). */
inline constexpr int kMaxIsoSurfaces = 4;
/**
 * @brief Shading of a surface: a headlight (the light at the camera), two-sided, so the light
 * is |n·d| for view direction d, and a surface is colour · (kIsoAmbient + (1 − kIsoAmbient) ·
 * |n·d|). The GPU and the reference read this one value (shaders/common_bindings.glsl).
 */
inline constexpr double kIsoAmbient = ATMO_ISO_AMBIENT_PERCENT / 100.0;

/** @brief One surface f = value. */
struct IsoSurface {
  double value = 0.0;            ///< data units
  glm::dvec3 colorLinear{1.0};   ///< linear RGB
  double opacity = 1.0;          ///< 0 < opacity <= 1, of the surface itself
  bool operator==(const IsoSurface&) const = default;
};

struct IsoSettings {
  std::vector<IsoSurface> surfaces;
  /** @brief Draw the volume (the transfer function) too; false: the surfaces alone. */
  bool showVolume = true;
  bool empty() const { return surfaces.empty(); }
  bool operator==(const IsoSettings&) const = default;
};

/** @brief The colour names --iso knows (besides #RRGGBB). */
const std::vector<std::string>& isoColorNames();

/**
 * @brief --iso's text: "V[:COLOR[:OPACITY]],..." with COLOR a name (isoColorNames()) or
 * #RRGGBB in sRGB, OPACITY in (0, 1]; a surface without a colour takes the next of a fixed
 * palette. At most kMaxIsoSurfaces values, each finite and distinct. Errors name --iso and
 * the part that is wrong.
 */
Result<std::vector<IsoSurface>> parseIsoList(const std::string& text);
/** @brief The surfaces as parseIsoList() reads them back (colours as #RRGGBB). */
std::string isoListText(const std::vector<IsoSurface>& surfaces);

/** @brief The default colour of the @p index-th surface (linear RGB). */
glm::dvec3 isoPaletteColor(int index);

}  // namespace atmo::volume
