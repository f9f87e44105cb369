// ilgap: git-style command line. Exit codes: 0 success, 2 bad input or usage,
// 3 solver failure, 4 I/O failure.
#include <iostream>
#include <string>

#include <fmt/format.h>

#include "commands.hpp"
#include "ilgap/errors.hpp"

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
  throw ilgap::InputError(fmt::format("unknown command '{}' (known: {}; see 'ilgap --help')",
                                      argv[1], known));
}

}  // namespace

int main(int argc, char** argv) {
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
    return 2;
  } catch (const ilgap::InputError& e) {
    std::cerr << "ilgap: error: " << e.what() << '\n';
    return 2;
  } catch (const ilgap::SolverError& e) {
    std::cerr << "ilgap: solver error: " << e.what() << '\n';
    return 3;
  } catch (const ilgap::IoError& e) {
    std::cerr << "ilgap: I/O error: " << e.what() << '\n';
    return 4;
  }
  return 0;
}
