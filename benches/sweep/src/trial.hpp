#pragma once
// One trial of a sweep: sample the dataset, run every estimator on it.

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
  std::string key;  // sweep_instance_key(mdp)
};

CellContext make_cell_context(const SweepConfig& config, const SweepCell& cell);

struct TrialOutput {
  std::vector<TrialRow> rows;        // one per estimator, in configuration order
  std::vector<double> lp_seconds;    // 0 for BC
};

TrialOutput run_trial(const SweepConfig& config, const CellContext& context, int trial);

}  // namespace ilgap::detail
