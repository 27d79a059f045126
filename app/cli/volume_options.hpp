#pragma once
// The volume's command-line options (render, view, bench) and their one parse into the engine's
// typed request (volume/volume_source.hpp): each value is checked here, once, at the edge.
#include <CLI/CLI.hpp>
#include <cmath>
#include <string>

#include "atmoglobe/core/result.hpp"
#include "atmoglobe/data/dataset.hpp"
#include "atmoglobe/volume/volume_source.hpp"

namespace atmo::app {

/** The volume options as typed. */
struct VolumeOptionsText {
  std::string variable;  // empty: data::defaultVariable
  double time = 0.0;
  std::string date;          // --time as a date of the data's time axis; empty: time above
  std::string transfer;      // preset or FILE.json; empty: by variable
  std::string transferJson;  // a transfer function inline (from a state file); wins over transfer
  std::string range;         // "MIN,MAX"; empty: volume::defaultRange of the step
  std::string method = "adaptive";
  int samples = 128;
  double step = 0.5;
  std::string format = "r32f";
  std::string extent;  // "W,S,E,N"; empty: the dataset's own
  std::string grid;    // synthetic grid
  bool resample = false;  // --resample (addResampleOption)
  bool noSkipping = false;
  bool noPreintegration = false;
  bool noEarlyStop = false;
  bool polarGap = false;
  std::string iso;        // --iso "V[:COLOR[:OPACITY]],..."
  bool isoGiven = false;  // --iso was given (so '' is an error, not "none")
  bool isoOnly = false;   // --iso-only
  double slice = std::nan("");  // --slice HEIGHT_M; NaN: none
  double slicePressure = std::nan("");  // --slice-pressure HPA; NaN: none
  double sliceAgl = std::nan("");       // --slice-agl HEIGHT_M above ground; NaN: none
  std::string sliceTf;          // --slice-tf
  std::string sliceRange;       // --slice-range MIN,MAX
  double sliceOpacity = 1.0;    // --slice-opacity
  std::string section;          // --section "LON,LAT;LON,LAT;..."; empty: none
  std::string sectionTf;        // --section-tf
  std::string sectionRange;     // --section-range MIN,MAX
  double sectionOpacity = 1.0;  // --section-opacity
  std::string field;            // --field VAR: a 2D field over the ground
  std::string fieldTf;          // --field-tf
  std::string fieldRange;       // --field-range MIN,MAX
  double fieldOpacity = std::nan("");  // --field-opacity; NaN: not given (1)
  std::string level = "auto";   // --level auto|N
  double pixelError = 1.0;      // --pixel-error PX
  std::string brickRule = "detail";  // --brick-rule pixels|detail
};

void addVolumeOptions(CLI::App& command, VolumeOptionsText& text);
/** Whether --tf names a JSON file (else a preset). */
inline bool isTransferFile(const std::string& tf) { return tf.size() > 5 && tf.ends_with(".json"); }
/** Checks every value (errors name the option; exit 2) and gives the typed request. */
Result<volume::VolumeRequest> parseVolumeOptions(const VolumeOptionsText& text);
/** The options a command names a section's path and colours by. */
struct SectionOptionNames {
  std::string points = "--section", tf = "--section-tf", range = "--section-range";
};
/** A section's path ("LON,LAT;..."), colours (a preset or FILE.json) and range ("MIN,MAX"),
 * checked; errors name the options @p names gives. */
Result<volume::SectionRequest> parseSectionRequest(const std::string& points, const std::string& tf,
                                                   const std::string& range,
                                                   const SectionOptionNames& names = {});
/** An empty variable (no --var) made the data's default (data::defaultVariable), said where
 * it is not QCLOUD. */
void resolveVariable(volume::VolumeRequest& request, const data::Dataset& dataset);
/** @brief --time given as a date: volume::resolveDate, the step found said in the log. */
Status resolveTime(volume::VolumeRequest& request, const data::Dataset& dataset);
/** Opens @p data (its warnings logged) and loads @p request from it (its variable resolved):
 * the volume a headless command samples (probe, section). Errors name the file, variable or
 * value. */
Result<volume::LoadedVolume> openAndLoad(const std::string& data, const data::OpenOptions& open,
                                         volume::VolumeRequest request);
/** openAndLoad's halves, for a command that loads several variables of one opening (probe) or
 * samples the data itself (trace): DATA opened, its warnings logged; @p request loaded from an
 * open dataset, its variable and time resolved. */
Result<std::shared_ptr<const data::Dataset>> openLogged(const std::string& data,
                                                       const data::OpenOptions& open);
Result<volume::LoadedVolume> loadFrom(std::shared_ptr<const data::Dataset> dataset,
                                      volume::VolumeRequest request);
/** The open options of DATA (the synthetic grid), from --grid. */
Result<data::OpenOptions> parseOpenOptions(const std::string& gridText, bool resample = false);

}  // namespace atmo::app
