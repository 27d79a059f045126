#include "commands/encoder.hpp"

#include <fcntl.h>
#include <fmt/format.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <csignal>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <vector>

namespace atmo::app {

namespace {

namespace fs = std::filesystem;

std::string tempNext(const std::string& out) {
  const fs::path p(out);
  const fs::path folder = p.has_parent_path() ? p.parent_path() : fs::path(".");
  return (folder / fmt::format(".{}.tmp.{}.mp4", p.filename().string(), ::getpid())).string();
}

// The first line ffmpeg wrote to its log (its error), or a fallback.
std::string firstLine(const std::string& log) {
  std::ifstream in(log);
  std::string line;
  std::getline(in, line);
  return line.empty() ? "ffmpeg failed" : line;
}

bool haveFfmpeg() {
  for (const char* dir : {"/usr/bin/ffmpeg", "/usr/local/bin/ffmpeg"})
    if (::access(dir, X_OK) == 0) return true;
  return false;
}

// Runs ffmpeg with @p args, stdin from @p stdinFd (or /dev/null), stderr to @p log.
Result<pid_t> spawn(const std::vector<std::string>& args, int stdinFd, const std::string& log) {
  std::vector<char*> argv;
  for (const auto& a : args) argv.push_back(const_cast<char*>(a.c_str()));
  argv.push_back(nullptr);
  const pid_t pid = ::fork();
  if (pid < 0) return makeError(fmt::format("ffmpeg: cannot start: {}", std::strerror(errno)));
  if (pid == 0) {
    const int in = stdinFd >= 0 ? stdinFd : ::open("/dev/null", O_RDONLY);
    const int err = ::open(log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    const int out = ::open("/dev/null", O_WRONLY);
    ::dup2(in, 0);
    ::dup2(out, 1);
    if (err >= 0) ::dup2(err, 2);
    ::execv("/usr/bin/ffmpeg", argv.data());
    ::_exit(127);
  }
  return pid;
}

Status waitFor(pid_t pid, const std::string& log, const std::string& tmp, const std::string& out) {
  int status = 0;
  while (::waitpid(pid, &status, 0) < 0 && errno == EINTR) {
  }
  std::error_code ec;
  if (!WIFEXITED(status) || WEXITSTATUS(status) != 0) {
    const std::string why = firstLine(log);
    fs::remove(tmp, ec);
    fs::remove(log, ec);
    return makeError(fmt::format("{}: {}", out, why));
  }
  fs::remove(log, ec);
  fs::rename(tmp, out, ec);
  if (ec) {
    fs::remove(tmp, ec);
    return makeError(fmt::format("{}: cannot rename into place: {}", out, ec.message()));
  }
  return Ok{};
}

std::vector<std::string> outputArgs(int crf, const std::string& tmp) {
  return {"-c:v", "libx264", "-pix_fmt", "yuv420p", "-crf", std::to_string(crf),
          "-movflags", "+faststart", "-f", "mp4", tmp};
}

}  // namespace

Result<Mp4Encoder> Mp4Encoder::start(const std::string& outPath, int width, int height,
                                     double fps, int crf) {
  if (!haveFfmpeg()) return makeError("ffmpeg not found: install the Debian package ffmpeg");
  if (width % 2 != 0 || height % 2 != 0)
    return makeUsageError(fmt::format("--size {}x{}: expected even sides for an MP4 (yuv420p)", width, height));
  std::signal(SIGPIPE, SIG_IGN);  // a dead encoder is an error to report, not a signal to die of
  Mp4Encoder e;
  e.out_ = outPath;
  e.tmp_ = tempNext(outPath);
  e.log_ = e.tmp_ + ".log";
  e.width_ = width;
  e.height_ = height;
  int fds[2];
  // Close-on-exec: ffmpeg must not hold the write end itself, or it never sees the stream end.
  if (::pipe2(fds, O_CLOEXEC) != 0)
    return makeError(fmt::format("ffmpeg: no pipe: {}", std::strerror(errno)));
  std::vector<std::string> args = {"ffmpeg", "-loglevel", "error", "-y", "-f", "rawvideo",
                                   "-pix_fmt", "rgba", "-s", fmt::format("{}x{}", width, height),
                                   "-framerate", fmt::format("{}", fps), "-i", "pipe:0", "-r",
                                   fmt::format("{}", fps)};
  for (auto& a : outputArgs(crf, e.tmp_)) args.push_back(a);
  auto pid = spawn(args, fds[0], e.log_);
  ::close(fds[0]);
  if (!pid) {
    ::close(fds[1]);
    return pid.error();
  }
  e.pid_ = pid.value();
  e.pipe_ = fds[1];
  e.tmpGuard_ = std::make_unique<io::InterruptGuard>(e.tmp_, e.pid_);
  e.logGuard_ = std::make_unique<io::InterruptGuard>(e.log_);
  return e;
}

Mp4Encoder::Mp4Encoder(Mp4Encoder&& o) noexcept
    : out_(std::move(o.out_)), tmp_(std::move(o.tmp_)), log_(std::move(o.log_)), width_(o.width_),
      height_(o.height_), pipe_(o.pipe_), pid_(o.pid_), tmpGuard_(std::move(o.tmpGuard_)),
      logGuard_(std::move(o.logGuard_)) {
  o.pipe_ = -1;
  o.pid_ = -1;
}

Mp4Encoder::~Mp4Encoder() {
  // Abandoned (a failure before finish): stop ffmpeg and leave nothing.
  if (pipe_ >= 0) ::close(pipe_);
  if (pid_ > 0) {
    ::kill(pid_, SIGTERM);
    int status = 0;
    ::waitpid(pid_, &status, 0);
    std::error_code ec;
    fs::remove(tmp_, ec);
    fs::remove(log_, ec);
  }
}

Status Mp4Encoder::write(const io::Image& frame) {
  if (frame.width != width_ || frame.height != height_)
    return makeError(fmt::format("{}: a frame of {}x{} in a film of {}x{}", out_, frame.width,
                                 frame.height, width_, height_));
  const auto* p = frame.rgba.data();
  std::size_t left = frame.rgba.size();
  while (left > 0) {
    const ssize_t n = ::write(pipe_, p, left);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) return makeError(fmt::format("{}: the encoder stopped: {}", out_, firstLine(log_)));
    p += n;
    left -= std::size_t(n);
  }
  return Ok{};
}

Status Mp4Encoder::finish() {
  ::close(pipe_);
  pipe_ = -1;
  const pid_t pid = pid_;
  pid_ = -1;
  const Status s = waitFor(pid, log_, tmp_, out_);
  tmpGuard_.reset();
  logGuard_.reset();
  return s;
}

Status encodeFolder(const std::string& folder, std::size_t count, double fps, int crf,
                    const std::string& outPath) {
  if (!haveFfmpeg()) return makeError("ffmpeg not found: install the Debian package ffmpeg");
  if (count == 0) return makeError(fmt::format("--encode {}: no frame_000000.png in it", folder));
  const std::string tmp = tempNext(outPath), log = tmp + ".log";
  std::vector<std::string> args = {"ffmpeg", "-loglevel", "error", "-y", "-framerate",
                                   fmt::format("{}", fps), "-start_number", "0", "-i",
                                   (fs::path(folder) / "frame_%06d.png").string(), "-frames:v",
                                   std::to_string(count), "-r", fmt::format("{}", fps)};
  for (auto& a : outputArgs(crf, tmp)) args.push_back(a);
  auto pid = spawn(args, -1, log);
  if (!pid) return pid.error();
  const io::InterruptGuard tmpGuard(tmp, pid.value()), logGuard(log);
  return waitFor(pid.value(), log, tmp, outPath);
}

}  // namespace atmo::app
