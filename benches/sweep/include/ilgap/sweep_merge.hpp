#pragma once
// Merging the shards of a run (--shard i/K, or the ranks of an MPI run) into
// the directory one process would have written: the same trials.csv byte for
// byte, the other per-trial files and the summaries. merge_shards is the
// tabular sweeps'; the linear and walker sweeps' merges are built from the
// pieces below, so that every kind checks and reports its shards alike.

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "ilgap/results_directory.hpp"
#include "ilgap/sweep.hpp"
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
  std::string name;  // of the configuration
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

// ---- The pieces of every kind's merge -------------------------------------

// shard.json, which a shard writes once complete instead of summaries: what
// this run of it predicted and measured (times are this run's only; a
// resumed shard's cover the trials it computed).
void write_shard_report(const std::filesystem::path& dir, const Shard& shard,
                        const SweepPartition& partition, const SweepReport& report,
                        std::size_t failed, int threads);

struct ShardDirectory {
  std::filesystem::path dir;
  nlohmann::json stamp;
  Shard shard;
};
using ShardDirectories = std::vector<std::optional<ShardDirectory>>;  // by index

// Reads the stamps of `dirs` and checks that they are shards of one run of
// `kind` (same version, configuration and K, no index twice); by index, none
// for an index that no directory holds. InputError naming the directory otherwise.
ShardDirectories read_shard_directories(const std::vector<std::filesystem::path>& dirs,
                                        const std::string& kind);

// What one shard holds of the tasks the partition gives it.
struct ShardHolding {
  std::size_t tasks = 0;      // the shard's
  std::size_t complete = 0;   // leading tasks found complete in its directory
  std::string first_missing;  // task `complete`, as messages name a trial ("" if none)
};
// InputError, one line, naming every shard no directory holds (with its
// first trial) and every incomplete one (with its first missing trial and
// `command --shard i/K --resume --out DIR`, which completes it).
void require_complete_shards(const ShardDirectories& shards,
                             const std::vector<ShardHolding>& holdings,
                             const std::string& command);

// The merge's output directory, created, locked and stamped as a whole run
// of `config_document`; InputError if it is one of the shards or holds one.
[[nodiscard]] DirectoryLock open_merge_directory(const std::filesystem::path& out,
                                                 const ShardDirectories& shards,
                                                 const nlohmann::json& config_document);

// The report of a merge: the partition's shares and imbalance, the shards'
// shard.json measurements.
MergeReport merge_report(const std::string& name, const ShardDirectories& shards,
                         const SweepPartition& partition);

// The lines after the header of timings.csv, which records the times of the
// last of a directory's `rows` rows (a resume that cannot align it starts it
// over, so it may time fewer): by row, "" for an untimed one.
std::vector<std::string> timing_lines(const std::filesystem::path& path, std::size_t rows);

}  // namespace ilgap
