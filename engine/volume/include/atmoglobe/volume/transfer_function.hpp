#pragma once
/** @file
 * The transfer function: value → linear RGB and opacity. Opacity is defined per voxel length:
 * a sample that stands for a ray segment Δ long, where one voxel along the ray is Δvoxel long,
 * gets α′ = 1 − (1 − α)^(Δ/Δvoxel). So a change of step or of exaggeration does not change the
 * look of a column. The GPU and the CPU reference read the same 256-entry table, linearly
 * interpolated.
 */
#include <array>
#include <string>
#include <vector>

#include <glm/vec4.hpp>

#include "atmoglobe/core/result.hpp"

namespace atmo::volume {

class TransferFunction {
 public:
  static constexpr int kEntries = 256;

  /** @brief A named preset over [min, max]: cloud, diverging, viridis, magma, thermal. */
  static Result<TransferFunction> preset(const std::string& name, double minValue, double maxValue);
  /** @brief The preset names. */
  static const std::vector<std::string>& presetNames();
  /**
   * @brief Loads a JSON file: {"range": [min, max], "colormap": NAME | [[x, r, g, b], ...],
   * "opacity": [[x, a], ...]} with x in 0…1 across the range, colours in sRGB 0…1, opacity per
   * voxel length. Missing "range" keeps @p defaultMin/Max.
   */
  static Result<TransferFunction> load(const std::string& path, double defaultMin,
                                       double defaultMax);
  /** @brief The same format from JSON text; errors start with @p where. */
  static Result<TransferFunction> parse(const std::string& jsonText, double defaultMin,
                                        double defaultMax, const std::string& where);
  /** @brief This function in load()'s format (colormap by name when it is a preset's). */
  std::string toJson() const;
  /** @brief Writes toJson() atomically. */
  Status save(const std::string& path) const;

  /** @brief A colour stop: position x in 0…1 across the range and an sRGB colour 0…1. */
  struct ColorStop {
    double x, r, g, b;
    bool operator==(const ColorStop&) const = default;
  };
  /** @brief An opacity stop: position x in 0…1 and opacity per voxel length. */
  struct OpacityStop {
    double x, a;
    bool operator==(const OpacityStop&) const = default;
  };
  /** @brief Builds the table from stops (piecewise linear; stops sorted by x). */
  static TransferFunction fromStops(const std::vector<ColorStop>& colors,
                                    const std::vector<OpacityStop>& opacity, double minValue,
                                    double maxValue);
  /** @brief The colour stops of a named colormap (null when unknown). */
  static const std::vector<ColorStop>* colormap(const std::string& name);

  const std::vector<ColorStop>& colorStops() const { return colors_; }
  const std::vector<OpacityStop>& opacityStops() const { return opacity_; }
  /** @brief The colormap's preset name, or empty for explicit stops. */
  const std::string& colormapName() const { return colormapName_; }
  /** @brief Replaces the opacity stops (sorted by x, α in 0…1) and rebuilds the table. */
  void setOpacity(const std::vector<OpacityStop>& opacity);
  /** @brief Replaces the colours by a named colormap's; false when the name is unknown. */
  bool setColormap(const std::string& name);

  /** @brief Linear RGB and opacity (per voxel length) at a value; outside the range α = 0. */
  glm::dvec4 evaluate(double value) const;
  /** @brief The table: kEntries RGBA (linear RGB, α per voxel length), over [min, max]. */
  const std::vector<glm::vec4>& table() const { return table_; }
  double minValue() const { return min_; }
  double maxValue() const { return max_; }
  void setRange(double minValue, double maxValue);
  /** @brief The sub-range of values with α > 0 (for empty-space skipping), as [lo, hi]. */
  std::array<double, 2> visibleRange() const;

 private:
  void rebuild();

 public:
  /** @brief The same stops, colour map and range (and so the same table). */
  bool operator==(const TransferFunction& o) const {
    return colors_ == o.colors_ && opacity_ == o.opacity_ && colormapName_ == o.colormapName_ &&
           min_ == o.min_ && max_ == o.max_;
  }

 private:
  std::vector<glm::vec4> table_;
  std::vector<ColorStop> colors_;
  std::vector<OpacityStop> opacity_;
  std::string colormapName_;
  double min_ = 0.0, max_ = 1.0;
};

}  // namespace atmo::volume
