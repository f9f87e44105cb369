#pragma once
// The output directory of a resumable run (tabular, linear and walker sweeps)
// and its sweep.json stamp: a resumed run must hold the same configuration.
// Its append-only files are append_file.hpp's; the pool that fills them in
// task order is ordered_pool.hpp's.

#include <filesystem>
#include <optional>

#include <nlohmann/json.hpp>

#include "ilgap/sweep_partition.hpp"

namespace ilgap {

// Creates `dir`; InputError if it cannot, or if DIR/trials.csv exists and
// `resume` is false (a finished or interrupted sweep is never overwritten).
void open_sweep_directory(const std::filesystem::path& dir, bool resume);

// sweep.json: the version, the configuration document and, for a shard, which one.
nlohmann::json sweep_stamp(const nlohmann::json& config_document,
                           const std::optional<Shard>& shard);
// Reads DIR/sweep.json; throws InputError if it is missing or malformed.
nlohmann::json read_stamp(const std::filesystem::path& dir);
// The shard a stamp names (none for a whole sweep); InputError if malformed.
std::optional<Shard> stamp_shard(const nlohmann::json& stamp, const std::filesystem::path& dir);
// Writes the stamp into a new directory, or checks that an existing one holds
// the same configuration (and the same shard); InputError otherwise.
void stamp_or_check(const std::filesystem::path& dir, const nlohmann::json& config_document,
                    const std::optional<Shard>& shard);

}  // namespace ilgap
