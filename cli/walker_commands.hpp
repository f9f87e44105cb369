#pragma once
// Helpers shared by the `ilgap walker` subcommand files.
#include <CLI/CLI.hpp>
#include <fstream>
#include <iterator>
#include <nlohmann/json.hpp>
#include <string>

namespace ilgap::cli {

// The command line of this process (from /proc/self/cmdline), for stamping results.
inline std::string walker_invocation() {
  std::ifstream in("/proc/self/cmdline", std::ios::binary);
  std::string raw((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  while (!raw.empty() && raw.back() == '\0') raw.pop_back();
  for (char& ch : raw)
    if (ch == '\0') ch = ' ';
  return raw;
}

// Writes JSON atomically (temp file + rename), creating the parent directory.
void walker_write_json(const nlohmann::json& j, const std::string& path);

// Registers the BC / oracle / replay / bench subcommands (walker_replay_command.cpp).
void add_walker_replay_commands(CLI::App& walker);

// Registers `walker experiment` (walker_experiment_command.cpp).
void add_walker_experiment_command(CLI::App& walker);

// Registers `walker compass` and its subcommands (walker_compass_command.cpp).
void add_walker_compass_commands(CLI::App& walker);

}  // namespace ilgap::cli
