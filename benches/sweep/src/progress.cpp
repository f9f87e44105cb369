#include "ilgap/progress.hpp"

#include <unistd.h>

#include <cstdio>

#include <fmt/format.h>

namespace ilgap {
namespace {

std::string duration_text(double seconds) {
  const auto s = static_cast<long>(seconds + 0.5);
  if (s >= 3600) return fmt::format("{}h{:02}m", s / 3600, (s % 3600) / 60);
  if (s >= 60) return fmt::format("{}m{:02}s", s / 60, s % 60);
  return fmt::format("{}s", s);
}

}  // namespace

Progress::Progress(std::string label, std::size_t total, std::size_t already_done, bool enabled)
    : label_(std::move(label)),
      total_(total),
      start_done_(already_done),
      enabled_(enabled),
      terminal_(isatty(STDERR_FILENO) != 0),
      start_(std::chrono::steady_clock::now()),
      last_print_(start_) {}

void Progress::update(std::size_t done) {
  if (!enabled_) return;
  const auto now = std::chrono::steady_clock::now();
  // A terminal line is redrawn 5 times a second; a log gets a line every 15 s.
  const auto period = terminal_ ? std::chrono::milliseconds(200) : std::chrono::seconds(15);
  if (now - last_print_ < period) return;
  last_print_ = now;
  print(done, false);
}

void Progress::finish(std::size_t done) {
  if (enabled_) print(done, true);
}

void Progress::print(std::size_t done, bool final) {
  const double elapsed =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  const double rate = elapsed > 0 ? static_cast<double>(done - start_done_) / elapsed : 0.0;
  const std::string eta =
      rate > 0 && done < total_ ? duration_text(static_cast<double>(total_ - done) / rate) : "-";
  const auto line =
      fmt::format("{}: {}/{} trials, {:.1f} trials/s, {} {}", label_, done, total_, rate,
                  final ? "elapsed" : "ETA", final ? duration_text(elapsed) : eta);
  if (terminal_)
    std::fprintf(stderr, "\r\033[K%s%s", line.c_str(), final ? "\n" : "");
  else
    std::fprintf(stderr, "%s\n", line.c_str());
  std::fflush(stderr);
}

}  // namespace ilgap
