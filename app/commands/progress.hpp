#pragma once
// A progress bar on stderr for commands that write large files (make-isabel, make-global).
#include <cstddef>
#include <functional>
#include <string>

namespace atmo::app {

/**
 * The callback a writer reports (done, total) work to, shown as @p units whole things of
 * @p name written (the work divided among them: a step's slabs count as parts of it). Shown at
 * the default log level, not under --log-level warn; on a terminal one line redrawn, otherwise
 * a line each time a whole unit is done.
 */
std::function<void(std::size_t, std::size_t)> progressBar(std::string command, std::size_t units,
                                                          std::string name);

}  // namespace atmo::app
