#pragma once
// A progress bar on stderr for long work: the files make-isabel, make-global and cache write,
// the bricks render reads, the lines trace integrates.
#include <cstddef>
#include <functional>
#include <string>

namespace atmo::app {

/**
 * The callback a long job reports (done, total) work to, shown as @p units whole things of
 * @p name @p verb ("written", "read") (the work divided among them: a step's slabs count as parts of it). Shown at
 * the default log level, not under --log-level warn; on a terminal one line redrawn, otherwise
 * a line each time a whole unit is done.
 */
std::function<void(std::size_t, std::size_t)> progressBar(std::string command, std::size_t units,
                                                          std::string name,
                                                          std::string verb = "written");

}  // namespace atmo::app
