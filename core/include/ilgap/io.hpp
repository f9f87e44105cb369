#pragma once
// Instance JSON and dataset CSV in the formats of docs/formats.md, and atomic file writes.

#include <cstdint>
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
// A dataset assembled elsewhere (e.g. from a NumPy array), checked against the
// instance as parse_dataset checks a file's: InputError prefixed by `source`.
Dataset checked_dataset(const TabularMDP& mdp, Dataset data, const std::string& source);
std::string dataset_to_csv(const Dataset& data);
void write_dataset(const Dataset& data, const std::filesystem::path& path);

// Limits on inputs (docs/errors.md, "Hostile inputs"), far beyond any real file.
inline constexpr std::uint64_t kMaxInputBytes = std::uint64_t{16} << 30;  // any input file
inline constexpr std::uint64_t kMaxJsonBytes = std::uint64_t{1} << 30;    // a JSON file
inline constexpr std::size_t kMaxJsonDepth = 256;                         // nested [ and {

// Reads a whole regular file or pipe of at most `max_bytes`; throws InputError
// if it cannot be opened, is a directory, a device or a socket, or is larger
// (IoError if reading it fails).
std::string read_text_file(const std::filesystem::path& path,
                           std::uint64_t max_bytes = kMaxInputBytes);
// JSON text within the limits above; InputError names `source`, the line and
// the column.
nlohmann::json parse_json(const std::string& text, const std::string& source);
nlohmann::json read_json_file(const std::filesystem::path& path);

// Throws InputError if `output` is the file `input` (same device and inode,
// through symbolic links): a command that reads one and writes the other
// checks this before it starts.
void require_distinct_output(const std::filesystem::path& output,
                             const std::filesystem::path& input);
// The one way ilgap writes a file (docs/errors.md, "The atomic write path"):
// into a new temporary beside `path`, fsynced, renamed into place, and the
// directory fsynced, so a crash or a failure leaves the old file or the new
// one, never a partial one, and no temporary. Throws IoError naming `path`.
// Writes only regular files: a directory, device, FIFO or socket (or a link
// to a missing file) is refused with InputError, a read-only file with
// IoError; a symbolic link is written through (its target is replaced); a
// replaced file keeps its mode and, where possible, its owner.
void write_file_atomically(const std::filesystem::path& path, const std::string& content);

}  // namespace ilgap
