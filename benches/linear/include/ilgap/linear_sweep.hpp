#pragma once
// Rate sweeps of the linear-expert setting over N, d and H (docs/linear.md):
// presets in benches/sweeps/linear/*.json, one row per trial in trials.csv,
// and summary.json / summary.md with exponents fitted in N, H and d beside the
// theory's (BC d·H²/N; RE's moment-estimation error and gap at most
// H^{3/2}·d^{5/4}/N) and the measured weak-margin μ beside 2·c_max·√d.
// They run on the tabular sweeps' machinery (results_directory.hpp,
// append_file.hpp, ordered_pool.hpp, sweep_partition.hpp, sweep_merge.hpp):
// threads, trials appended in canonical order and fsynced every second,
// --resume, shards and their merge.

#include <cstdint>
#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

#include <nlohmann/json.hpp>

#include "ilgap/json_fields.hpp"
#include "ilgap/linear_estimators.hpp"
#include "ilgap/linear_instances.hpp"
#include "ilgap/sweep.hpp"
#include "ilgap/sweep_merge.hpp"

namespace ilgap {

struct LinearSweepGrid {
  std::vector<int> dimensions, horizons, n;
};

struct LinearSweepConfig : SweepHeader {
  LinearInstanceParameters instance;  // dimension and horizon come from the grid
  LinearEstimatorOptions options;
  double margin_floor = 0.01;  // eta_min of the measured weak-margin μ
  std::vector<LinearSweepGrid> grids;
  nlohmann::json document;
};

// The margin oracle's "epsilon": a rule's name (epsilon_rule_named; "bound" when
// absent) or {"rule": ..., "value" (for "fixed"), "delta", "c_min" (for "bound")}.
MarginOracleOptions parse_margin_oracle(const nlohmann::json& value, const JsonLocation& where);

// Parses a configuration (InputError naming the field).
LinearSweepConfig parse_linear_sweep_config(const nlohmann::json& document,
                                            const std::string& source);

// One trial's row of trials.csv (its wall time goes to timings.csv, so that
// trials.csv is the same bits for any thread count and after a resume).
struct LinearTrialRow {
  int dimension = 0, horizon = 0, n = 0, trial = 0;
  std::uint64_t seed = 0;
  LinearOutcome outcome;      // without bc_d1, which the row does not keep
  double weak_margin_mu = 0;  // measured μ of RE's θ̂_0 (BC on D1, step 0)
};

// The header of trials.csv; a row as written (17 significant digits, with
// trailing newline) and parsed back exactly (InputError naming file and line).
const std::string& linear_trials_header();
std::string format_linear_trial_row(const LinearTrialRow& row);
LinearTrialRow parse_linear_trial_row(std::string_view line, const std::string& source,
                                      std::size_t line_number);
std::vector<LinearTrialRow> read_linear_trials(const std::filesystem::path& path);

// Runs (or, with options.resume, continues) every (grid, d, H, N, trial) in
// canonical order on options.threads workers: trials.csv and timings.csv in
// options.out, then summary.json and summary.md from the rows read back.
// With options.shard, only that shard's trials, then shard.json instead of
// the summaries (docs/sweeps.md, "Shards"). InputError if options.out holds
// another configuration or shard, or trials.csv without resume.
SweepReport run_linear_sweep(const LinearSweepConfig& config, const SweepRunOptions& options);

// `ilgap merge` of linear shards: checks them as merge_shards does, then
// writes trials.csv (byte-identical to one process's), timings.csv (the
// shards' times, in canonical order) and the summaries.
MergeReport merge_linear_shards(const std::vector<std::filesystem::path>& shard_dirs,
                                const std::filesystem::path& out);

nlohmann::json summarise_linear_sweep(const LinearSweepConfig& config,
                                      const std::vector<LinearTrialRow>& rows);
std::string linear_summary_markdown(const nlohmann::json& summary);

}  // namespace ilgap
