#pragma once
// One trial of a sweep: sample the dataset, run every estimator on it.

#include <optional>
#include <string>
#include <vector>

#include "ilgap/estimators.hpp"
#include "ilgap/sweep_config.hpp"
#include "ilgap/trials_file.hpp"

namespace ilgap::detail {

// Everything a cell's trials share, built once and then read-only.
struct CellContext {
  SweepCell cell;
  TabularMDP mdp;
  ExpertReference expert;
  std::string key;  // stream_key(mdp)
  LpSolverKind lp_solver = LpSolverKind::clp;  // cell_lp_solver(config, mdp)
};

CellContext make_cell_context(const SweepConfig& config, const SweepCell& cell);

// The seed of trial k's stream (docs/sweeps.md, "Randomness") and the dataset it samples.
std::uint64_t trial_stream_seed(const SweepConfig& config, const CellContext& context, int trial);
Dataset trial_dataset(const CellContext& context, std::uint64_t seed);

// A trial whose LP failed (non-optimal status or failed certificate): it has
// no rows in trials.csv and one line in failures.csv instead.
struct TrialFailure {
  Algorithm estimator = Algorithm::mm;
  std::string message;  // the SolverError's, prefixed by the trial
};

struct TrialOutput {
  std::vector<TrialRow> rows;           // one per estimator, in configuration order
  std::vector<double> lp_seconds;       // 0 for BC
  std::optional<TrialFailure> failure;  // set: rows and lp_seconds are empty
};

TrialOutput run_trial(const SweepConfig& config, const CellContext& context, int trial);

}  // namespace ilgap::detail
