#include "cli/report.hpp"

#include <cstdio>

namespace atmo::app {

void printError(const std::string& command, const std::string& message) {
  std::fprintf(stderr, "atmoglobe %s: error: %s\n", command.c_str(), message.c_str());
}

int report(const std::string& command, const Status& status) {
  if (status) return kExitOk;
  printError(command, status.error().message);
  return exitCodeOf(status.error());
}

}  // namespace atmo::app
