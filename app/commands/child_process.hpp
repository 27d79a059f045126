#pragma once
// A program run as a child of the benchmark (gnuplot for the plots; the viewer and make-isabel
// for the interactive suite): no shell, waited for.
#include <string>
#include <vector>

namespace atmo::app {

/**
 * @brief Runs @p args (argv[0] a path, or a name looked up on $PATH) and waits: its exit status,
 * 128 + the signal that ended it, or −1 when it could not start.
 */
int runChild(std::vector<std::string> args);

}  // namespace atmo::app
