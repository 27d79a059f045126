#pragma once
// The one place an error becomes a line and an exit code. Every command returns a Status; main
// reports it (docs/RELIABILITY.md): "atmoglobe <command>: error: <message>" on stderr, exit 1
// for a failure, 2 for a bad value the user gave (Error::usage).
#include <string>

#include "atmoglobe/core/result.hpp"

namespace atmo::app {

inline constexpr int kExitOk = 0;
inline constexpr int kExitFailure = 1;
inline constexpr int kExitUsage = 2;

/** @brief 2 for an error about a value the user gave, 1 for any other. */
inline int exitCodeOf(const Error& e) { return e.usage ? kExitUsage : kExitFailure; }

/** @brief @p e as a bad value the user gave (exit 2), e.g. an option's check failing. */
inline Error asUsage(Error e) {
  e.usage = true;
  return e;
}

/** @brief @p e as a failure of data or of the system (exit 1), whatever its origin said. */
inline Error asFailure(Error e) {
  e.usage = false;
  return e;
}

/** @brief Prints "atmoglobe <command>: error: <message>" as one line on stderr. */
void printError(const std::string& command, const std::string& message);

/** @brief The exit code of @p status, its error printed as one line naming @p command. */
int report(const std::string& command, const Status& status);

}  // namespace atmo::app
