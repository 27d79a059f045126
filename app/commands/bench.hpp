#pragma once
// atmoglobe bench's options, shared by its two halves: commands/bench.cpp (the suites drawn
// headless) and commands/bench_interactive.cpp (the viewer's window measured).
#include <string>
#include <vector>

#include "atmoglobe/core/result.hpp"
#include "cli/volume_options.hpp"

namespace atmo::app {

struct BenchCommand {
  std::string data;
  std::string out;
  bool quick = false;
  std::string size = "320x240";
  std::vector<std::string> only;  // configuration labels; empty: the protocol's
  std::vector<std::string> workloads;  // workload names; empty: every one of the suite's
  std::vector<double> distancesKm;  // empty: the protocol's (or --quick's)
  std::vector<double> exaggerations;  // empty: each suite's own
  std::string suite = "all";          // fig13, explore, stability, iso, all or interactive
  std::string rawFolder;              // --raw: the interactive suite's raw folder (default: made)
  std::string netcdfFile;             // --netcdf: the interactive suite's NetCDF file (default: made)
  int frames = 0;                     // 0: the protocol's (10; --quick 3)
  std::vector<std::string> scaleData;  // --scale-data: the scale suite's grids
  std::vector<std::string> scaleDrawings{"levels", "bricks"};  // --scale-drawings
  bool timeGiven = false;              // --time was given (the scale suite's default is step 0)
  VolumeOptionsText volume;
};

/** @brief bench --suite interactive (commands/bench_interactive.cpp). */
Status runInteractiveBench(const BenchCommand& command);

}  // namespace atmo::app
