#pragma once
// Rate sweeps of the linear-expert setting over N, d and H (docs/linear.md):
// presets in benches/sweeps/linear-*.json, one row per trial in trials.csv,
// and summary.json / summary.md with exponents fitted in N, H and d beside the
// theory's (BC d·H²/N; RE's moment-estimation error and gap at most
// H^{3/2}·d^{5/4}/N) and the measured weak-margin μ beside 2·c_max·√d.

#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "ilgap/linear_estimators.hpp"
#include "ilgap/linear_instances.hpp"

namespace ilgap {

struct LinearSweepGrid {
  std::vector<int> dimensions, horizons, n;
};

struct LinearSweepConfig {
  std::string name, description;
  std::uint64_t seed = 0;
  int trials = 0;
  LinearInstanceParameters instance;  // dimension and horizon come from the grid
  LinearEstimatorOptions options;
  double margin_floor = 0.01;  // eta_min of the measured weak-margin μ
  std::vector<LinearSweepGrid> grids;
  nlohmann::json document;
};

// Parses a configuration (InputError naming the field).
LinearSweepConfig parse_linear_sweep_config(const nlohmann::json& document,
                                            const std::string& source);

// One trial's row of trials.csv.
struct LinearTrialRow {
  int dimension = 0, horizon = 0, n = 0, trial = 0;
  std::uint64_t seed = 0;
  LinearOutcome outcome;
  double weak_margin_mu = 0;  // measured μ of RE's θ̂_0 (BC on D1, step 0)
  double seconds = 0;
};

// Runs every (grid, d, H, N, trial) in order, writing trials.csv, summary.json
// and summary.md into `out_dir` (created; files written atomically). `log`
// receives one line per cell. Returns the rows.
std::vector<LinearTrialRow> run_linear_sweep(const LinearSweepConfig& config,
                                             const std::filesystem::path& out_dir,
                                             std::ostream* log);

std::string linear_trials_csv(const std::vector<LinearTrialRow>& rows);
nlohmann::json summarise_linear_sweep(const LinearSweepConfig& config,
                                      const std::vector<LinearTrialRow>& rows);
std::string linear_summary_markdown(const nlohmann::json& summary);

}  // namespace ilgap
