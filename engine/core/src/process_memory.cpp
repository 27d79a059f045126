#include "atmoglobe/core/process_memory.hpp"

#include <unistd.h>

#include <fstream>
#include <limits>
#include <sstream>
#include <string>

namespace atmo {

std::uint64_t residentBytes() {
  std::ifstream in("/proc/self/statm");
  std::uint64_t size = 0, resident = 0;
  if (!(in >> size >> resident)) return 0;
  const long page = ::sysconf(_SC_PAGESIZE);
  return resident * std::uint64_t(page > 0 ? page : 4096);
}

std::uint64_t peakResidentBytes() {
  std::ifstream in("/proc/self/status");
  std::string key;
  while (in >> key) {
    if (key == "VmHWM:") {
      std::uint64_t kb = 0;
      in >> kb;
      return kb * 1024;
    }
    in.ignore(std::numeric_limits<std::streamsize>::max(), '\n');
  }
  return 0;
}

double processSeconds() {
  std::ifstream stat("/proc/self/stat"), uptime("/proc/uptime");
  std::string line;
  double up = 0.0;
  if (!std::getline(stat, line) || !(uptime >> up)) return -1.0;
  // The command name (field 2) may hold spaces: the fields after its closing parenthesis.
  const std::size_t close = line.rfind(')');
  if (close == std::string::npos) return -1.0;
  std::istringstream fields(line.substr(close + 1));
  std::string field;
  for (int i = 3; i <= 22 && fields >> field; ++i)
    if (i == 22) {
      const long ticks = ::sysconf(_SC_CLK_TCK);
      return ticks > 0 ? up - std::stod(field) / double(ticks) : -1.0;
    }
  return -1.0;
}

}  // namespace atmo
