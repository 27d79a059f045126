#pragma once
// Volume options shared by render and view: which variable and step, how it looks and is marched.
#include <CLI/CLI.hpp>
#include <memory>
#include <optional>
#include <string>

#include "atmoglobe/core/result.hpp"
#include "atmoglobe/data/dataset.hpp"
#include "atmoglobe/volume/bounding_mesh.hpp"
#include "atmoglobe/volume/prepared_volume.hpp"
#include "atmoglobe/volume/ray_caster.hpp"
#include "atmoglobe/volume/transfer_function.hpp"

namespace atmo::app {

struct VolumeOptionsText {
  std::string variable = "QCLOUD";
  double time = 0.0;
  std::string transfer;  // empty: by variable
  std::string transferJson;  // a transfer function inline (from a state file); wins over transfer
  std::string range;     // "MIN,MAX"; empty: the step's valid range
  std::string method = "adaptive";
  int samples = 128;
  double step = 0.5;
  std::string format = "r32f";
  std::string extent;  // "W,S,E,N"; empty: the dataset's own
  std::string grid;    // synthetic grid
  bool noSkipping = false;
  bool noPreintegration = false;
  bool noEarlyStop = false;
};

void addVolumeOptions(CLI::App& command, VolumeOptionsText& text);

/** One step ready to draw, with everything both renderers need to agree on. */
struct LoadedVolume {
  volume::VolumeSteps steps;
  volume::TransferFunction transfer;
  volume::VolumePlacement placement;  // exaggeration filled in by the frame
  volume::TextureFormat format = volume::TextureFormat::R32F;
  volume::RayCastSettings rayCast;
  std::string variable, units, timeLabel;
  double quantizationError = 0.0;
};

/** The transfer-function preset a variable gets by default. */
std::string defaultTransfer(const std::string& variable);
/** Checks the option values that need no data (exit 2 on failure). */
Status validateVolumeOptions(const VolumeOptionsText& text);
/** The open options DATA needs (the synthetic grid). */
Result<data::OpenOptions> dataOpenOptions(const VolumeOptionsText& text);
/** Where @p volume of @p dataset sits (extent, altitudes, non-uniform axes, grid size). */
volume::VolumePlacement placementFor(const data::Dataset& dataset, const std::string& extentText,
                                     const volume::PreparedVolume& volume);
/** Reads and prepares the step (exit 1 on failure). */
Result<LoadedVolume> loadVolume(const data::Dataset& dataset, const VolumeOptionsText& text);

}  // namespace atmo::app
