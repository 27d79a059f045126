#pragma once
// Widgets of the viewer's panel that are more than a line of ImGui: the transfer-function
// editor (opacity curve over the variable's histogram), the colour bar, file names.
#include <array>
#include <optional>
#include <string>
#include <vector>

#include "atmoglobe/volume/isosurface.hpp"
#include <memory>

#include "atmoglobe/volume/section.hpp"
#include "atmoglobe/volume/slice.hpp"
#include "atmoglobe/volume/prepared_volume.hpp"
#include "atmoglobe/volume/transfer_function.hpp"

namespace atmo::app {

/** Counts of valid values in bins over [lo, hi]. */
struct Histogram {
  std::vector<double> counts;
  double lo = 0.0, hi = 1.0;
};
Histogram histogramOf(const volume::PreparedVolume& volume, double lo, double hi, int bins = 96);
/** The default range of the step's valid voxels (volume::defaultRange: the 1st–99th
 * percentile, or of where a mostly-zero field is present), never empty. */
std::array<double, 2> defaultRangeOf(const volume::PreparedVolume& volume);

struct TransferEditorState {
  bool logHistogram = true;
  float curveTop = 0.25f;  ///< opacity at the top of the curve canvas
  int dragging = -1;
  std::string path = "transfer.json";
  std::string message;
};

/**
 * The editor: colormap presets, value range (typed), the opacity curve with draggable points
 * over the histogram (drag to move, double-click to add, right-click to remove), save/load.
 * @return true when the function changed (the picture should follow).
 */
bool drawTransferEditor(volume::TransferFunction& tf, const Histogram& histogram,
                        TransferEditorState& state, const volume::PreparedVolume* current);

/** Which surface the iso editor's histogram click sets. */
struct IsoEditorState {
  int selected = 0;
};

/**
 * The isosurface editor: up to volume::kMaxIsoSurfaces surfaces, each a value (typed, or
 * clicked on the histogram strip, where every surface is marked), a colour and an opacity;
 * add, remove, and whether the volume is drawn too.
 * @return true when the surfaces changed.
 */
bool drawIsoEditor(volume::IsoSettings& iso, const Histogram& histogram,
                   const volume::TransferFunction& tf, IsoEditorState& state);

/**
 * The slice editor: on/off, its height within [@p bottom, @p top] metres (above sea level, or
 * above @p ground, lowest at @p groundLowest, when the data has one and "Above ground" is
 * ticked), its colours (a preset),
 * range (typed, or the current step's 1-99 %), opacity. @p valid: the default range.
 * @return true when the slice changed.
 */
bool drawSliceEditor(std::optional<volume::Slice>& slice, double bottom, double top,
                     std::array<double, 2> valid, const volume::PreparedVolume* current,
                     std::shared_ptr<const std::vector<float>> ground, double groundLowest);

/** What the section editor keeps between frames. */
struct SectionEditorState {
  bool picking = false;  ///< clicks on the globe add points
  /** @brief Points the frame loop picked (clicks on the globe), added on the next draw. */
  std::vector<volume::SectionPoint> pending;
  std::string command;  ///< the export's --points for the current path
};

/**
 * The section editor: picking on/off, the points (remove the last, clear), the colours (as the
 * slice's), the export's --points to copy. Points picked since the last frame are added here
 * (not closer than 1 km to the last one, not antipodal to it, at most kMaxSectionPoints).
 * @return true when the section changed. The curtain is drawn once it has two points.
 */
bool drawSectionEditor(std::optional<volume::Section>& section, SectionEditorState& state,
                       std::array<double, 2> valid, const volume::PreparedVolume* current);

/** A colour bar with the range and units, bottom right of the viewport, @p lift pixels up. */
void drawColorBar(const volume::TransferFunction& tf, const std::string& variable,
                  const std::string& units, float viewportWidth, float viewportHeight,
                  float lift = 0.0f);

/** "PREFIX-YYYYmmdd-HHMMSS.EXT" in the current folder, with -2, -3 … so nothing is overwritten. */
std::string uniqueFileName(const std::string& prefix, const std::string& extension);

}  // namespace atmo::app
