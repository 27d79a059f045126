#pragma once
// Running the atmoglobe executable from a test: its exit code, stdout and stderr, in a scratch
// folder of this test process. ATMOGLOBE_EXE is the built executable (tests/CMakeLists.txt).
#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <optional>
#include <sstream>
#include <string>

namespace atmo::test {

struct Run {
  int code = -1;
  std::string out, err;
};

inline std::filesystem::path scratch() {
  static const std::filesystem::path p = [] {
    auto d = std::filesystem::temp_directory_path() / ("atmo_cli_" + std::to_string(::getpid()));
    std::filesystem::create_directories(d);
    return d;
  }();
  return p;
}

inline std::string slurp(const std::filesystem::path& p) {
  std::ifstream in(p);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

// Runs the executable through the shell with @p env prefixed (e.g. "env -u DISPLAY"); a
// signal (a crash) gives code -1.
inline Run run(const std::string& args, const std::string& env = "") {
  const auto out = scratch() / "stdout.txt", err = scratch() / "stderr.txt";
  const std::string cmd = env + " '" ATMOGLOBE_EXE "' " + args + " >'" + out.string() + "' 2>'" +
                          err.string() + "' </dev/null";
  const int status = std::system(cmd.c_str());
  Run r;
  r.code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  r.out = slurp(out);
  r.err = slurp(err);
  return r;
}

/** @brief The covered errors `render --compare` prints ("over the N pixels the volume covers
 * (S %): rmse R p99 P max M"): the share of the picture in percent and the errors. */
struct Covered {
  double share = 0.0, rmse = -1.0, p99 = -1.0, max = -1.0;
};
/** @brief The covered errors in @p out; empty where it has none. */
inline std::optional<Covered> coveredOf(const std::string& out) {
  const auto at = out.find("the volume covers");
  if (at == std::string::npos) return std::nullopt;
  const auto from = out.find("rmse", at);
  Covered c;
  if (from == std::string::npos ||
      std::sscanf(out.c_str() + at, "the volume covers (%lf", &c.share) != 1 ||
      std::sscanf(out.c_str() + from, "rmse %lf p99 %lf max %lf", &c.rmse, &c.p99, &c.max) != 3)
    return std::nullopt;
  return c;
}

inline int lineCount(const std::string& s) {
  int n = 0;
  for (char c : s) n += c == '\n';
  return n;
}

}  // namespace atmo::test
