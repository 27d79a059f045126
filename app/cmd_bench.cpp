// atmoglobe bench: the paper's performance experiment (its Fig. 13) with the error axis it
// lacks. The protocol, the run and the report live in engine/bench; this command chooses what
// to run, prints progress, and writes the files.
#include <fmt/format.h>
#include <spawn.h>
#include <spdlog/spdlog.h>
#include <sys/wait.h>

#include <chrono>
#include <cstdio>
#include <filesystem>

#include "atmoglobe/bench/report.hpp"
#include "atmoglobe/bench/runner.hpp"
#include "atmoglobe/gl/headless_context.hpp"
#include "atmoglobe/io/atomic_file.hpp"
#include "commands.hpp"

extern char** environ;

namespace atmo::app {

namespace {

// The protocol, with --quick, --only, --distances and --vscales applied.
Result<bench::Protocol> protocolFor(const BenchCommand& cmd, const ViewOptions& options) {
  bench::Protocol p = bench::defaultProtocol(cmd.quick);
  if (!cmd.only.empty()) {
    p.configurations.clear();
    for (const std::string& label : cmd.only) {
      auto c = bench::parseConfiguration(label);
      if (!c) return makeError("--only: " + c.error().message);
      p.configurations.push_back(c.value());
    }
  }
  if (!cmd.distancesKm.empty()) p.distancesKm = cmd.distancesKm;
  if (!cmd.exaggerations.empty()) p.exaggerations = cmd.exaggerations;
  p.widthPx = options.widthPx;
  p.heightPx = options.heightPx;
  p.verticalFovRadians = geo::radians(kFovYDegrees);
  return p;
}

// Runs a program with arguments (no shell) and waits; false when it cannot start or fails.
bool runProgram(std::vector<std::string> args) {
  std::vector<char*> argv;
  for (std::string& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  pid_t pid = 0;
  if (posix_spawnp(&pid, argv[0], nullptr, nullptr, argv.data(), environ) != 0) return false;
  int status = 0;
  return waitpid(pid, &status, 0) == pid && WIFEXITED(status) && WEXITSTATUS(status) == 0;
}

Status writeReport(const std::filesystem::path& out, const bench::Results& results) {
  const auto summaries = bench::summarize(results);
  const std::pair<const char*, std::string> files[] = {
      {"results.csv", bench::resultsCsv(results)},
      {"passes.csv", bench::passesCsv(results)},
      {"pareto.csv", bench::paretoCsv(summaries)},
      {"pareto_front.csv", bench::paretoCsv(summaries, true)},
      {"fps.csv", bench::fpsCsv(results)},
      {"summary.md", bench::summaryMarkdown(results, summaries)},
      {"plots.gp", bench::gnuplotScript(out, results)},
  };
  for (const auto& [name, text] : files)
    if (auto s = io::writeFileAtomic(out / name, text); !s) return s;
  // Plots with gnuplot when it is installed (gnuplot-nox); the numbers do not depend on them.
  if (!runProgram({"gnuplot", (out / "plots.gp").string()}))
    spdlog::warn("bench: gnuplot did not run, plots skipped (install the Debian package gnuplot-nox)");
  return Ok{};
}

}  // namespace

int runBench(const BenchCommand& cmd) {
  ViewOptionsText text;
  text.data = cmd.data;
  text.size = cmd.size;
  text.layers = "volume";
  text.volume = cmd.volume;
  auto options = validate(text);
  if (!options) {
    printError("bench", options.error().message);
    return kExitUsage;
  }
  auto protocol = protocolFor(cmd, *options);
  if (!protocol) {
    printError("bench", protocol.error().message);
    return kExitUsage;
  }
  std::error_code ec;
  std::filesystem::create_directories(cmd.out, ec);
  if (ec || !std::filesystem::is_directory(cmd.out)) {
    printError("bench", fmt::format("--out {}: cannot create folder", cmd.out));
    return kExitFailure;
  }
  // A folder it cannot write to is found now, not after the run.
  const std::filesystem::path probe = std::filesystem::path(cmd.out) / ".atmoglobe-write-test";
  if (auto s = io::writeFileAtomic(probe, std::string_view("")); !s) {
    printError("bench", fmt::format("--out {}: cannot write there ({})", cmd.out, s.error().message));
    return kExitFailure;
  }
  std::filesystem::remove(probe, ec);
  if (auto s = openData(text.globe, *options); !s) {
    printError("bench", s.error().message);
    return exitCodeOf(s.error());
  }
  auto context = gl::HeadlessContext::create(false);
  if (!context) {
    printError("bench", context.error().message);
    return kExitFailure;
  }
  gl::Device& device = context.value()->device();
  auto renderer =
      scene::Renderer::create(device, gl::ShaderLibrary(gl::ShaderLibrary::defaultRoot()));
  if (!renderer) {
    printError("bench", renderer.error().message);
    return kExitFailure;
  }
  const auto start = std::chrono::steady_clock::now();
  auto results = bench::run(device, *renderer.value(), *options->loaded, protocol.value(),
                            [](std::size_t view, std::size_t views, double k, double km) {
                              std::fprintf(stderr, "bench [%zu/%zu] k=%g distance %.0f km\n",
                                           view, views, k, km);
                            });
  if (!results) {
    printError("bench", results.error().message);
    return kExitFailure;
  }
  const std::filesystem::path out(cmd.out);
  if (auto s = writeReport(out, results.value()); !s) {
    printError("bench", s.error().message);
    return kExitFailure;
  }
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  std::printf("%s (%zu measurements in %.0f s)\n", (out / "results.csv").string().c_str(),
              results->rows.size(), seconds);
  return kExitOk;
}

}  // namespace atmo::app
