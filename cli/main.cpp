// ilgap: git-style command line. Exit codes (docs/errors.md): 0 success, 2 bad
// input or usage, 3 solver failure, 4 I/O or system failure, 5 out of memory,
// 70 internal error. Every exception, on any thread, ends in exit_for_exception.
#include <cstdlib>
#include <exception>
#include <filesystem>
#include <iostream>
#include <new>
#include <stdexcept>
#include <string>
#include <system_error>
#include <thread>

#include <fmt/format.h>

#include "commands.hpp"
#include "ilgap/errors.hpp"
#include "ilgap/stop_signal.hpp"

namespace {

// "solve" (or "walker train-expert") for the deepest subcommand the parser
// reached, so that a usage error names the command whose --help explains it.
std::string subcommand_path(const CLI::App& app) {
  std::string path;
  for (const CLI::App* at = &app; !at->get_subcommands().empty();) {
    at = at->get_subcommands().front();
    path += (path.empty() ? "" : " ") + at->get_name();
  }
  return path;
}

// CLI11 reports an unknown first word as "A subcommand is required"; name it instead.
void reject_unknown_command(CLI::App& app, int argc, char** argv) {
  if (argc < 2 || argv[1][0] == '-') return;
  std::string known;
  for (const CLI::App* command : app.get_subcommands([](CLI::App*) { return true; })) {
    if (command->get_name() == argv[1]) return;
    known += (known.empty() ? "" : ", ") + command->get_name();
  }
  throw ilgap::InputError(
      fmt::format("unknown command '{}' (known: {}; see 'ilgap --help')", argv[1], known));
}

// Exit codes of docs/errors.md, one per kind of failure.
constexpr int kExitInput = 2, kExitSolver = 3, kExitSystem = 4, kExitMemory = 5,
              kExitInternal = 70;  // sysexits' EX_SOFTWARE

// Prints one line for the exception being handled and returns its exit code.
// Messages are flattened to one line: scripts read the first line of stderr.
int exit_for_exception(std::exception_ptr failure) {
  const auto report = [](const char* kind, const std::string& message, int code) {
    std::string line = message;
    for (char& c : line)
      if (c == '\n' || c == '\r') c = ' ';
    std::cerr << "ilgap: " << kind << line << '\n';
    return code;
  };
  try {
    std::rethrow_exception(failure);
  } catch (const ilgap::InputError& e) {
    return report("error: ", e.what(), kExitInput);
  } catch (const ilgap::SolverError& e) {
    return report("solver error: ", e.what(), kExitSolver);
  } catch (const ilgap::IoError& e) {
    return report("I/O error: ", e.what(), kExitSystem);
  } catch (const ilgap::Interrupted& e) {
    return report("interrupted: ", e.what(), 128 + e.signal);  // as the shell reports a signal
  } catch (const std::filesystem::filesystem_error& e) {
    // libstdc++'s what() names the operation, the paths and the errno text.
    return report("I/O error: ", e.what(), kExitSystem);
  } catch (const std::ios_base::failure& e) {
    return report("I/O error: ", e.what(), kExitSystem);
  } catch (const std::system_error& e) {
    // The system refused a resource: a thread, a lock, a clock.
    return report("system error: ", e.what(), kExitSystem);
  } catch (const std::bad_alloc&) {
    return report("out of memory", " (a table or buffer could not be allocated)", kExitMemory);
  } catch (const std::exception& e) {
    return report("internal error: ", e.what(), kExitInternal);
  } catch (...) {
    return report("internal error: ", "an exception of unknown type", kExitInternal);
  }
}

// Reached when an exception escapes a thread or a noexcept function, or a
// joinable thread is destroyed: still one line and a documented code.
[[noreturn]] void terminate_with_exit_code() {
  if (const auto failure = std::current_exception()) std::_Exit(exit_for_exception(failure));
  std::cerr << "ilgap: internal error: std::terminate without an exception\n";
  std::_Exit(kExitInternal);
}

// Test seam, never set outside tests: ILGAP_TEST_FAULT raises the failures no
// input provokes (docs/errors.md, "Exit codes").
void raise_test_fault() {
  const char* fault = std::getenv("ILGAP_TEST_FAULT");
  if (fault == nullptr) return;
  const std::string kind = fault;
  if (kind == "internal") throw std::logic_error("ILGAP_TEST_FAULT=internal");
  if (kind == "unknown") throw kind.size();
  if (kind == "thread")
    std::thread([] {
      throw ilgap::IoError("ILGAP_TEST_FAULT=thread: raised on a worker thread");
    }).join();
}

// Parses the command line and runs the chosen command's callback.
int run(int argc, char** argv) {
  raise_test_fault();
  CLI::App app{"ilgap " ILGAP_VERSION
               " - exact checks of imitation-learning rates (BC, TV moment matching, replay "
               "estimation) on tabular MDPs",
               "ilgap"};
  app.set_version_flag("--version", ILGAP_VERSION);
  app.require_subcommand(1);
  ilgap::cli::add_instance_command(app);
  ilgap::cli::add_sample_command(app);
  ilgap::cli::add_solve_command(app);
  ilgap::cli::add_bounds_command(app);
  ilgap::cli::add_sweep_command(app);
  ilgap::cli::add_merge_command(app);
  ilgap::cli::add_walker_command(app);
  ilgap::cli::add_plot_command(app);
  ilgap::cli::add_search_command(app);
  ilgap::cli::add_linear_command(app);
  try {
    reject_unknown_command(app, argc, argv);
    app.parse(argc, argv);
  } catch (const CLI::Success& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    // One line, like every other input error (CLI11's own exit() prints two).
    const std::string command = subcommand_path(app);
    std::cerr << "ilgap: error: " << (command.empty() ? "" : command + ": ") << e.what()
              << " (see 'ilgap " << (command.empty() ? "" : command + " ") << "--help')\n";
    return kExitInput;
  }
  // Output lost to a full disk or a closed pipe is a failure, not a success.
  std::cout.flush();
  if (!std::cout) throw ilgap::IoError("standard output: write failed");
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  std::set_terminate(terminate_with_exit_code);
  try {
    return run(argc, argv);
  } catch (...) {
    return exit_for_exception(std::current_exception());
  }
}
