#pragma once
// Running a sweep: every (grid, H, N, trial) of a configuration, every
// estimator on the same sampled dataset, rows written to DIR/trials.csv in
// canonical order so that the file is identical for any thread count and any
// interruption followed by --resume.

#include <filesystem>
#include <optional>

#include "ilgap/sweep_config.hpp"
#include "ilgap/sweep_partition.hpp"

namespace ilgap {

struct SweepRunOptions {
  std::filesystem::path out;
  int threads = 1;
  bool resume = false;
  bool progress = true;  // on stderr
  // Set: run only this shard's trials (docs/sweeps.md, "Shards"); DIR then
  // holds a shard (sweep.json naming it, shard.json) and no summaries.
  std::optional<Shard> shard;
};

struct SweepReport {
  std::size_t trials = 0;          // in the configuration (or the shard)
  std::size_t trials_resumed = 0;  // found complete in an existing trials.csv
  double seconds = 0.0;            // wall time of this run
  double busy_seconds = 0.0;       // time spent in trials, summed over the threads
  double cpu_seconds = 0.0;        // CPU time of those threads in trials (load-independent)
};

// Runs (or resumes) the sweep, then writes summary.json and summary.md (a
// shard writes shard.json instead).
// Throws InputError if DIR holds a different sweep, or trials.csv exists and
// `resume` is false.
SweepReport run_sweep(const SweepConfig& config, const SweepRunOptions& options);

}  // namespace ilgap
