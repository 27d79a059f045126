#pragma once
/** @file
 * What a command leaves when it is interrupted (Ctrl-C, SIGTERM from a batch system, a closed
 * terminal): nothing half-written. Writers register their temporary files (and a child such as
 * ffmpeg) while they exist; on SIGINT, SIGTERM or SIGHUP the handler kills the children (with
 * SIGKILL, and waits for them: ffmpeg would finish its file on SIGTERM), removes the files, and
 * lets the signal end the process as it would have (the same exit status). The handler only
 * calls async-signal-safe functions (kill, waitpid, unlink, signal, raise).
 */
#include <sys/types.h>

#include <string>

namespace atmo::io {

/** @brief Installs the handler for SIGINT, SIGTERM and SIGHUP (once; main calls it). */
void installInterruptCleanup();

/**
 * @brief While an object lives, @p path is removed (and @p child, if > 0, killed first) when
 * the process is interrupted. Paths longer than 4 KB, or beyond 32 at once, are not guarded.
 */
class InterruptGuard {
 public:
  explicit InterruptGuard(const std::string& path, pid_t child = -1);
  ~InterruptGuard();
  InterruptGuard(const InterruptGuard&) = delete;
  InterruptGuard& operator=(const InterruptGuard&) = delete;
  /** @brief The child ended (it was waited for): it is no longer signalled. */
  void forgetChild();

 private:
  int slot_ = -1;
};

}  // namespace atmo::io
