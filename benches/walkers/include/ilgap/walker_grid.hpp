#pragma once
// A resumable grid of walker experiments (the paper's Figures res and
// moreres): cells of (environment, variant), each a WalkerExperiment with its
// own N values and seeds, run as one list of (cell, seed, N) trials on the
// sweep machinery (results_directory.hpp, append_file.hpp, ordered_pool.hpp):
// one row per trial appended in task
// order, so the files are identical for any thread count and for any
// interruption followed by --resume.
//
// DIR/sweep.json    the configuration (a resumed run must hold the same)
// DIR/trials.csv    env,variant, then walker_trials_header's columns
// DIR/curves.csv    env,variant, then the games' learning curves per round
// DIR/timings.csv   env,variant,n,seed,seconds,cpu_seconds per trial
// DIR/prefix.csv    env,variant, then walker_prefix_header's columns per trial:
//                   the oracles' prefix weights on the BC rollouts (kept on
//                   --resume like timings.csv, by keep_rows: a file started
//                   by a resumed run of an older binary holds the trials
//                   from that run on)
// DIR/summary.json  per cell: J(pi^E) and, per estimator and N, the final
//                   returns' mean, std and 95% CI, the paired differences and
//                   the claims' verdicts (walker_statistics.hpp); summary.md
//                   the same as tables
//
// A shard (WalkerGridOptions::shard) holds its own trials' rows in the same
// files, shard.json instead of the summaries; merge_walker_grid joins them
// (prefix.csv where every shard has it).

#include <cstddef>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "ilgap/sweep_merge.hpp"
#include "ilgap/walker_experiment.hpp"

namespace ilgap {

struct WalkerGridCell {
  std::string env, variant;
  WalkerExperiment experiment;  // every cell has a game, or none has
};

struct WalkerGridOptions {
  std::filesystem::path out;
  bool resume = false;
  int threads = 1;
  bool progress = true;
  // Set: run only this shard's trials (docs/sweeps.md, "Shards"); DIR then
  // holds a shard (sweep.json naming it and `setup`, what rebuilds the
  // cells for `ilgap merge`; shard.json) and no summaries.
  std::optional<Shard> shard;
  nlohmann::json setup;
};

struct WalkerGridReport {
  std::size_t trials = 0, resumed = 0;  // all, and those found complete on disk
  double seconds = 0;                   // this run's wall time
  double cpu_seconds = 0;               // CPU time in this run's trials
};

// The columns naming a cell, first in each of the grid's files.
inline constexpr const char* kWalkerGridColumns = "env,variant";
// The header of a grid's curves.csv: kWalkerGridColumns, then kWalkerCurvesHeader.
std::string walker_grid_curves_header();
// The header of a grid's prefix.csv: kWalkerGridColumns, then walker_prefix_header().
std::string walker_grid_prefix_header();

// The estimators of summary.json, in order: "bc", then each game's name
// (from scratch, each followed by "<name>_avg", its average iterate).
std::vector<std::string> walker_grid_estimators(const WalkerExperiment& experiment);

// `config` is stamped into sweep.json and summary.json. InputError for an
// existing directory without `resume`, another configuration, or a row that
// does not belong at its position.
WalkerGridReport run_walker_grid(const std::vector<WalkerGridCell>& cells,
                                 const nlohmann::json& config, const WalkerGridOptions& options);

// `ilgap merge` of a grid's shards, whose cells and configuration the caller
// rebuilt from their setup: checks them as merge_shards does (InputError
// naming a missing, repeated or incomplete shard and its first missing
// trial), then writes trials.csv and curves.csv byte-identical to one
// process's, timings.csv (the shards' times, in canonical order), and the
// summaries as run_walker_grid does (on `threads` threads).
MergeReport merge_walker_grid(const std::vector<WalkerGridCell>& cells,
                              const nlohmann::json& config,
                              const std::vector<std::filesystem::path>& shard_dirs,
                              const std::filesystem::path& out, int threads);

}  // namespace ilgap
