#include "commands/progress.hpp"

#include <spdlog/spdlog.h>
#include <unistd.h>

#include <cstdio>
#include <memory>

namespace atmo::app {

std::function<void(std::size_t, std::size_t)> progressBar(std::string command, std::size_t units,
                                                          std::string name, std::string verb) {
  const bool show = spdlog::default_logger()->should_log(spdlog::level::info);
  const bool tty = ::isatty(STDERR_FILENO) != 0;
  auto shown = std::make_shared<std::size_t>(SIZE_MAX);  // the last whole units printed
  return [=](std::size_t done, std::size_t total) {
    if (!show || total == 0) return;
    const std::size_t whole = done * units / total;
    if (!tty && whole == *shown) return;
    *shown = whole;
    const int width = 30;
    const int filled = int(double(width) * double(done) / double(total));
    std::fprintf(stderr, "%s%s [%s%s] %zu/%zu %s %s%s", tty ? "\r" : "", command.c_str(),
                 std::string(std::size_t(filled), '#').c_str(),
                 std::string(std::size_t(width - filled), '.').c_str(), whole, units, name.c_str(), verb.c_str(),
                 tty && done < total ? "" : "\n");
  };
}

}  // namespace atmo::app
