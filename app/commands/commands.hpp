#pragma once
// The subcommands. Each returns the process exit code: 0 success, 1 failure, 2 bad usage.
#include <string>

#include "cli/options.hpp"

namespace atmo::app {

inline constexpr int kExitOk = 0;
inline constexpr int kExitFailure = 1;
inline constexpr int kExitUsage = 2;

/** Prints "atmoglobe <command>: <message>" as one line on stderr. */
void printError(const std::string& command, const std::string& message);
/** 2 for an error about a value the user gave, 1 for any other. */
inline int exitCodeOf(const Error& e) { return e.usage ? kExitUsage : kExitFailure; }

struct RenderCommand {
  ViewOptionsText view;
  std::string outPath;
  std::string renderer = "gpu";
  std::string comparePath;
  double referenceStep = 0.125;
};
int runRender(const RenderCommand& command);

struct ViewCommand {
  ViewOptionsText view;
  int frames = 0;  // 0: run until the window closes
  std::string screenshotPath;
  std::string saveStatePath;  // written when the window closes
  bool play = false;          // start playing
  double playSpeed = 2.0;     // --play-speed: steps per second
  std::string pathFile;       // --path: a camera path loaded into the Path section
  bool playPath = false;      // --play-path: play it from the start
  double memoryBudgetGb = 0;  // --memory-budget; 0: volume::defaultViewerBudget()
};
int runView(const ViewCommand& command);

struct InfoCommand {
  std::string data;
  std::string variable;
  std::string grid;
  bool json = false;
};
int runInfo(const InfoCommand& command);

struct ProbeCommand {
  std::string data;
  std::string variable = "QCLOUD";
  double time = 0.0;
  std::vector<std::string> at;  // "LON,LAT,ALT_M" each
  std::string points;           // a CSV file of them
  std::string grid;
  bool json = false;
};
int runProbe(const ProbeCommand& command);

struct RecordCommand {
  std::string path;  // the camera path file
  ViewOptionsText view;
  bool sizeGiven = false;  // --size was given (else the path's film size)
  std::string out;         // the frames' folder
  double fps = 0.0;        // 0: the path's
  std::string frames;      // "A:B"
  std::string shard;       // "K/N"
  std::string cameras;     // FILE.csv
  std::string encode;      // a folder of frames to join into --out FILE.mp4
  int crf = 20;            // the MP4's quality (x264 CRF)
  int supersample = 1;     // render S×S larger, filter down
};
int runRecord(const RecordCommand& command);

struct SectionCommand {
  std::string data;
  std::string variable = "QCLOUD";
  double time = 0.0;
  std::string points;            // "LON,LAT;LON,LAT;..."
  std::vector<std::string> out;  // .png, .csv, .nc: one of each at most
  std::string size = "960x480";
  std::string tf;     // the picture's colours (default viridis)
  std::string range;  // MIN,MAX
  std::string grid;
};
int runSection(const SectionCommand& command);

struct MakeIsabelCommand {
  std::string out;
  std::string format = "raw";
  std::string steps;
  std::string vars;
  bool varsGiven = false;  // --vars was given (empty is then an error, not "all")
  std::string grid;
};
int runMakeIsabel(const MakeIsabelCommand& command);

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
  VolumeOptionsText volume;
};
int runBench(const BenchCommand& command);
/** @brief bench --suite interactive (app/commands/bench_interactive.cpp). */
int runInteractiveBench(const BenchCommand& command);

}  // namespace atmo::app
