#pragma once
// Merging the shards of a sweep (ilgap sweep --shard i/K, or the ranks of an
// MPI run) into the directory one process would have written: the same
// trials.csv byte for byte, failures.csv, timings.csv and the summaries.

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "ilgap/sweep_config.hpp"
#include "ilgap/sweep_partition.hpp"

namespace ilgap {

// What one shard predicted and, from its shard.json, measured.
struct ShardBalance {
  Shard shard;
  std::filesystem::path dir;
  std::size_t trials = 0;
  double predicted_share = 0.0;  // of the sweep's predicted cost
  // Of the run that finished it: wall time, wall and CPU time in trials.
  std::optional<double> seconds, busy_seconds, cpu_seconds;
  std::size_t trials_resumed = 0;  // found done by that run
};

struct MergeReport {
  SweepConfig config;
  std::size_t trials = 0;
  std::vector<ShardBalance> shards;  // by index
  double predicted_imbalance = 0.0;
  // max / mean − 1 of the shards' busy and CPU times (none if a shard.json
  // is missing or the last runs computed nothing).
  std::optional<double> measured_imbalance, measured_cpu_imbalance;
};

// Checks that `shard_dirs` are the K shards of one configuration (same
// version, configuration and K, each index once) and together hold every
// trial exactly once; then writes `out` as a single-process sweep would.
// Throws InputError, before writing anything, naming the shard directory and
// the missing or duplicated trials; SolverError (after writing) if trials
// failed, as run_sweep does.
MergeReport merge_shards(const std::vector<std::filesystem::path>& shard_dirs,
                         const std::filesystem::path& out);

// The balance table: one line per shard, then the predicted and measured imbalance.
std::string format_balance(const MergeReport& report);

}  // namespace ilgap
