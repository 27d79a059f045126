#pragma once
/** @file GL errors are seen (docs/ARCHITECTURE.md, convention 8): KHR_debug messages go to the log. */
#include <cstdint>

namespace atmo::gl {

/**
 * @brief Installs the KHR_debug callback on the current context. @p synchronous makes messages
 * arrive on the call that caused them (debug builds, --gl-debug), at some cost in speed.
 */
void installDebugOutput(bool synchronous);

/** @brief Number of error-type debug messages seen since start (tests assert it stays 0). */
std::uint64_t debugErrorCount();

}  // namespace atmo::gl
