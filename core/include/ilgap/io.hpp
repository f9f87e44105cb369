#pragma once
// Instance JSON and dataset CSV in the formats of docs/formats.md, and atomic file writes.

#include <filesystem>
#include <string>

#include <nlohmann/json_fwd.hpp>

#include "ilgap/dataset.hpp"
#include "ilgap/mdp.hpp"

namespace ilgap {

// Parses the instance format into a spec; `source` names the file in errors.
// Throws InputError naming the field (e.g. "transitions[3][2][3]").
InstanceSpec parse_instance_spec(const nlohmann::json& document, const std::string& source);
nlohmann::json instance_to_json(const TabularMDP& mdp);

// Reads and validates an instance file (errors are prefixed by the path).
TabularMDP read_instance(const std::filesystem::path& path);
void write_instance(const TabularMDP& mdp, const std::filesystem::path& path);

// Dataset CSV: header `trajectory,t,state,action`, one row per (trajectory, t).
// Rows may come in any order; every (trajectory, t) for trajectories 0..N−1 and
// t = 0..H−1 must appear exactly once, and the data must fit the instance.
Dataset parse_dataset(const std::string& text, const TabularMDP& mdp, const std::string& source);
Dataset read_dataset(const std::filesystem::path& path, const TabularMDP& mdp);
std::string dataset_to_csv(const Dataset& data);
void write_dataset(const Dataset& data, const std::filesystem::path& path);

// Reads a whole file; throws InputError if it cannot be opened (IoError if
// reading it fails).
std::string read_text_file(const std::filesystem::path& path);
// The one way ilgap writes a file (docs/errors.md, "The atomic write path"):
// into a new temporary beside `path`, fsynced, renamed into place, and the
// directory fsynced, so a crash or a failure leaves the old file or the new
// one, never a partial one, and no temporary. Throws IoError naming `path`.
void write_file_atomically(const std::filesystem::path& path, const std::string& content);

}  // namespace ilgap
