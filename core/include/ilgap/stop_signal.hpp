#pragma once
// Graceful stop on SIGINT and SIGTERM for long runs (docs/errors.md,
// "Interrupting a sweep"): the handler only records the signal; the run polls
// stop_signal() at its safe points (a sweep between trials), stops there and
// throws Interrupted, which the CLI turns into exit code 128 + signal.

#include <atomic>
#include <csignal>
#include <stdexcept>
#include <string>

namespace ilgap {

// A run that stopped at a safe point because SIGINT or SIGTERM arrived; what
// it wrote so far is complete. The CLI exits with 128 + signal, as a shell
// reports a process the signal ended.
struct Interrupted : std::runtime_error {
  Interrupted(int signal_number, const std::string& message)
      : std::runtime_error(message), signal(signal_number) {}
  int signal;
};

namespace detail {
inline std::atomic<int> stop_signal{0};
static_assert(std::atomic<int>::is_always_lock_free, "the signal handler needs a lock-free flag");
inline void record_stop_signal(int signal) { stop_signal.store(signal); }
}  // namespace detail

// The signal that asked the process to stop (SIGINT or SIGTERM), or 0.
inline int stop_signal() { return detail::stop_signal.load(std::memory_order_relaxed); }

// A safe point of a run (the start of a sweep's trial): throws Interrupted if
// SIGINT or SIGTERM arrived. Through run_in_order (ordered_pool.hpp) the trials
// before it are still delivered, so the files end at a trial boundary.
inline void stop_if_signalled() {
  if (const int signal = stop_signal())
    throw Interrupted(signal, std::string(signal == SIGTERM ? "SIGTERM" : "SIGINT") +
                                  ": stopped between trials; the files hold every trial before, "
                                  "and --resume continues");
}

// Routes SIGINT and SIGTERM to the flag above, once each: a second signal of
// the same kind has its default effect and ends the process at once. A signal
// ignored when ilgap started (nohup, a background job) stays ignored.
inline void install_stop_handlers() {
  for (const int signal : {SIGINT, SIGTERM}) {
    struct sigaction previous {};
    sigaction(signal, nullptr, &previous);
    if (previous.sa_handler == SIG_IGN) continue;
    struct sigaction handler {};
    handler.sa_handler = detail::record_stop_signal;
    sigemptyset(&handler.sa_mask);
    handler.sa_flags = SA_RESETHAND | SA_RESTART;
    sigaction(signal, &handler, nullptr);
  }
}

}  // namespace ilgap
