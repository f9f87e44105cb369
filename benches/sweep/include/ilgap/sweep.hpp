#pragma once
// Running a sweep: every (grid, H, N, trial) of a configuration, every
// estimator on the same sampled dataset, rows written to DIR/trials.csv in
// canonical order so that the file is identical for any thread count and any
// interruption followed by --resume.

#include <filesystem>

#include "ilgap/sweep_config.hpp"

namespace ilgap {

struct SweepRunOptions {
  std::filesystem::path out;
  int threads = 1;
  bool resume = false;
  bool progress = true;  // on stderr
};

struct SweepReport {
  std::size_t trials = 0;           // in the configuration
  std::size_t trials_resumed = 0;   // found complete in an existing trials.csv
  double seconds = 0.0;             // wall time of this run
};

// Runs (or resumes) the sweep, then writes summary.json and summary.md.
// Throws InputError if DIR holds a different sweep, or trials.csv exists and
// `resume` is false.
SweepReport run_sweep(const SweepConfig& config, const SweepRunOptions& options);

// The stream of one trial (DESIGN.md "Randomness"): trial_seed(base seed,
// "<instance>/S=<S>/A=<A>", N, H, trial).
std::string sweep_instance_key(const TabularMDP& mdp);

}  // namespace ilgap
