#pragma once
// Splitting a sweep's trials into K shards that finish close together: a
// deterministic, cost-balanced partition that every process computes alike
// (ranks of one MPI job, tasks of a job array, a later `ilgap merge`).

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "ilgap/sweep_config.hpp"

namespace ilgap {

// Shard `index` of `count` (0-based), written "index/count".
struct Shard {
  int index = 0, count = 1;
  bool operator==(const Shard&) const = default;
};

// Parses "i/K" with 0 <= i < K; throws InputError naming `option` otherwise.
Shard parse_shard(const std::string& text, const std::string& option);
std::string to_string(const Shard& shard);
// "shard-i-of-K": the directory of a shard inside a sweep run across ranks.
std::string shard_directory_name(const Shard& shard);

// Predicted cost of one trial of a cell, in integer units of about a
// nanosecond of one core (integers, so that every machine computes the same
// partition). It counts what run_trial does: sampling and counting N·H steps
// per estimator, one occupancy-polytope LP of S·A·H variables per MM or RE
// (CLP's time a + b·x + c·x² in its x variables), and the exact forward
// passes (S²·A·H) of evaluation, bounds and the replay target.
std::uint64_t predicted_trial_cost(const SweepConfig& config, int states, int actions, int horizon,
                                   int n);

struct SweepPartition {
  std::vector<int> owner;           // shard of each task, in canonical order
  std::vector<std::uint64_t> load;  // predicted cost of each shard
  // max(load) / mean(load) − 1: 0 when the shards are predicted to finish together.
  double predicted_imbalance() const;
};

// The one partition rule of every sharded run (tabular, linear and walker
// sweeps), over tasks in canonical order with their predicted costs:
// longest-processing-time-first, tasks by decreasing predicted cost (ties in
// canonical order) each go to the shard with the least load so far (ties:
// the lowest index). The cheap trials come last and fill the gaps, so the
// predicted loads end within about one cheap trial of each other; and since a
// cell's trials cost the same, they alternate between shards, so each cell is
// split nearly evenly, which keeps the measured balance close to the
// predicted one even where the cost model is off.
SweepPartition partition_tasks(const std::vector<std::uint64_t>& cost, int shards);
// The canonical indices of the tasks `shard` owns, in canonical order.
std::vector<std::size_t> shard_task_indices(const SweepPartition& partition, const Shard& shard);

// A tabular sweep's tasks (cell, trial), each at its cell's predicted_trial_cost.
SweepPartition partition_sweep(const SweepConfig& config, int shards);

}  // namespace ilgap
