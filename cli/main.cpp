// ilgap: git-style command line. Exit codes: 0 success, 2 bad input or usage,
// 3 solver failure.
#include <iostream>

#include "commands.hpp"
#include "ilgap/errors.hpp"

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
  ilgap::cli::add_walker_command(app);
  ilgap::cli::add_plot_command(app);
  try {
    app.parse(argc, argv);
  } catch (const CLI::Success& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    app.exit(e);
    return 2;
  } catch (const ilgap::InputError& e) {
    std::cerr << "ilgap: error: " << e.what() << '\n';
    return 2;
  } catch (const ilgap::SolverError& e) {
    std::cerr << "ilgap: solver error: " << e.what() << '\n';
    return 3;
  }
  return 0;
}
