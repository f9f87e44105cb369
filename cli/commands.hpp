#pragma once
// Each subcommand of the `ilgap` CLI registers itself on the app.

#include <CLI/CLI.hpp>

namespace ilgap::cli {

void add_instance_command(CLI::App& app);
void add_sample_command(CLI::App& app);
void add_solve_command(CLI::App& app);
void add_bounds_command(CLI::App& app);
void add_sweep_command(CLI::App& app);
void add_merge_command(CLI::App& app);
void add_walker_command(CLI::App& app);
void add_plot_command(CLI::App& app);
void add_search_command(CLI::App& app);
void add_linear_command(CLI::App& app);

}  // namespace ilgap::cli
