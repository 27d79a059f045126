#include "atmoglobe/core/result.hpp"

#include <algorithm>

namespace atmo {

Error makeError(std::string message) {
  // Errors are one line: a message that spans lines would break the CLI's contract.
  std::replace(message.begin(), message.end(), '\n', ' ');
  return Error{std::move(message)};
}

Error makeUsageError(std::string message) {
  Error e = makeError(std::move(message));
  e.usage = true;
  return e;
}

}  // namespace atmo
