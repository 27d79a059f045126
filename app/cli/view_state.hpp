#pragma once
// View state files: the whole view (dataset, variable, time, camera, exaggeration, layers,
// transfer function, quality) as one JSON object, saved by the viewer and read by
// `view --state` and `render --state` (docs/USER_GUIDE.md documents the format).
#include <CLI/CLI.hpp>
#include <optional>
#include <string>

#include "atmoglobe/core/result.hpp"
#include "atmoglobe/geo/camera.hpp"
#include "cli/options.hpp"

namespace atmo::app {

struct ViewState {
  std::string data = "synthetic:isabel";
  std::string grid;  // synthetic grid, when not the full one
  std::string variable;  // empty: the data's default (data::defaultVariable)
  double time = 0.0;
  geo::LookAt camera;
  double exaggeration = 1.0;
  std::string layers;
  std::string transferJson;  // TransferFunction::toJson()
  std::string method = "adaptive";
  double step = 0.5;
  int samples = 128;
  std::string format = "r32f";
  bool polarGap = false;  // --polar-gap: a global grid not closed to the poles
  std::string iso;        // --iso's text (volume::isoListText); empty: none
  bool isoOnly = false;   // --iso-only
  std::optional<double> sliceHeight;  // --slice; empty: none
  std::optional<double> slicePressure;  // --slice-pressure (hPa), instead of the height
  bool sliceAboveGround = false;        // --slice-agl: the height is above the data's ground
  std::string sliceTf;                // --slice-tf (a preset name)
  std::string sliceRange;             // --slice-range "MIN,MAX"
  double sliceOpacity = 1.0;          // --slice-opacity
  std::string section;                // --section "LON,LAT;..."; empty: none
  std::string sectionTf;              // --section-tf (a preset name)
  std::string sectionRange;           // --section-range "MIN,MAX"
  double sectionOpacity = 1.0;        // --section-opacity
  std::string field;                  // --field: a 2D field over the ground; empty: none
  std::string fieldTf;                // --field-tf (a preset name)
  std::string fieldRange;             // --field-range "MIN,MAX"
  double fieldOpacity = 1.0;          // --field-opacity
  std::vector<std::string> models;    // --model texts (FILE@LON,LAT,ALT_M,HEADING,PITCH,ROLL,SCALE)
  std::string streamlines, trajectories;  // --streamlines / --trajectories seeds; empty: none
  double lineHours = 6.0;                 // --line-hours
  std::string barbs;                      // --barbs' level; empty: none
  std::string barbStyle = "barbs";        // --barb-style
  double barbSpacing = 40.0;              // --barb-spacing
};

/** Writes @p state atomically as JSON. */
Status saveState(const std::string& path, const ViewState& state);
/** Reads a state file; errors name the file and the key. */
Result<ViewState> loadState(const std::string& path);
/**
 * Puts the state's values into the option text of @p command, except where the option was
 * given on the command line (which wins).
 */
void applyState(const ViewState& state, const CLI::App& command, ViewOptionsText& text);
/**
 * When --state names a file, reads it and applies it to @p text (applyState); an unreadable or
 * bad file is the error.
 */
Status applyStateFile(const CLI::App& command, ViewOptionsText& text);

}  // namespace atmo::app
