#pragma once
// Helpers shared by the `ilgap walker` subcommand files.
#include <CLI/CLI.hpp>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>

#include "ilgap/data_dir.hpp"
#include "ilgap/errors.hpp"
#include "ilgap/io.hpp"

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

// write_file_atomically after creating the parent directory.
inline void write_walker_output(const std::filesystem::path& path, const std::string& content) {
  if (path.has_parent_path()) {
    std::error_code error;
    std::filesystem::create_directories(path.parent_path(), error);
    if (error) throw IoError(path.parent_path().string() + ": cannot create: " + error.message());
  }
  write_file_atomically(path, content);
}

// The directory of the walker presets (benches/sweeps/walkers, .../compass).
inline std::filesystem::path walker_preset_dir(const std::string& family) {
  return preset_dir() / family;
}

// Registers the eval / demos / replay / bc-returns / bench subcommands (walker_replay_command.cpp).
void add_walker_replay_commands(CLI::App& walker);

// Registers `walker experiment` (walker_experiment_command.cpp).
void add_walker_experiment_command(CLI::App& walker);

// Registers `walker compass` and its subcommands (walker_compass_command.cpp).
void add_walker_compass_commands(CLI::App& walker);

}  // namespace ilgap::cli
