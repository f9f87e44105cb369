#pragma once
// The statistics of walker results: within a seed every estimator sees the
// same demonstrations and random streams, so estimators are compared by
// paired differences over seeds (Student-t intervals, the power of the paired
// t-test), and the paper's three walker claims are judged on them by the rule
// of docs/walkers.md ("Verdicts"). Also the grid's summary.json and summary.md,
// recomputed from trials.csv alone (a resumed or summary-only run summarises
// every trial on disk).

#include <filesystem>
#include <map>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "ilgap/walker_grid.hpp"

namespace ilgap {

// One (env, variant) cell's final returns: estimator -> N -> seed -> return.
struct WalkerCellReturns {
  std::string env, variant;
  double expert_return = 0;  // J(pi^E) in the learner's environment
  std::vector<int> ns;
  std::map<std::string, std::map<int, std::map<int, double>>> returns;
};

// The effect size that matters: 10% of the expert's return.
inline constexpr double kRelevantEffect = 0.1;

// The differences reported, as (minuend, subtrahend): each RE game against MM
// and against BC, and MM against BC (average iterates are not compared).
std::vector<std::pair<std::string, std::string>> walker_comparisons(
    const std::vector<std::string>& estimators);

// Per comparison and N, over the seeds both estimators have: the paired
// difference (mean, sd, se, df, 95% t interval), the minimum detectable
// effect of the two-sided 5% paired t-test at 80% power with these seeds
// (noncentral t), and the seeds needed to detect kRelevantEffect·J(pi^E).
nlohmann::json walker_paired_statistics(const WalkerCellReturns& cell,
                                        const std::vector<std::string>& estimators);

// The paper's three claims (few demonstrations: RE beats MM; action noise: RE
// beats MM; initial-state shift: RE and MM beat BC), each reproduced,
// refuted or undecided, with the comparisons that decide it.
nlohmann::json walker_claim_verdicts(const std::vector<WalkerCellReturns>& cells,
                                     const std::vector<std::string>& estimators);

// summary.md's sections for "paired" (per cell) and "claims" of a summary.
std::string walker_statistics_markdown(const nlohmann::json& summary);

// One experiment's final returns (BC and every game) from its trials.
WalkerCellReturns walker_cell_returns(const WalkerExperiment& experiment,
                                      const std::vector<WalkerTrial>& trials,
                                      double expert_return, const std::string& env,
                                      const std::string& variant);

// The final returns of trials.csv by cell (with J(pi^E) of `experts`, in
// the cells' order). InputError for a malformed file.
std::vector<WalkerCellReturns> read_walker_grid_returns(
    const std::vector<WalkerGridCell>& cells, const std::vector<walkers::ReturnStats>& experts,
    const std::filesystem::path& trials_csv);

// summary.json and summary.md of a grid from DIR/trials.csv: per cell J(pi^E)
// and per estimator and N the final returns' mean, std and 95% CI, the paired
// differences and the claims. `run` is the markdown's closing line.
void write_walker_grid_summary(const std::vector<WalkerGridCell>& cells,
                               const nlohmann::json& config, const std::filesystem::path& dir,
                               int threads, const std::string& run);

// Only the summary of an existing grid directory (same configuration), from
// the trials on disk, running no trial: J(pi^E) is recomputed (it depends on
// the seed only). InputError if DIR has no trials.csv or another configuration.
void summarise_walker_grid(const std::vector<WalkerGridCell>& cells, const nlohmann::json& config,
                           const std::filesystem::path& dir, int threads);

}  // namespace ilgap
