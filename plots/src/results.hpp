#pragma once
// A sweep's result directory read once, completely, before any figure is
// drawn: trials.csv (read_trials), summary.json and sweep.json, cross-checked.

#include <cstdint>
#include <filesystem>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "ilgap/estimators.hpp"
#include "ilgap/mean.hpp"
#include "ilgap/rates.hpp"
#include "ilgap/trials_file.hpp"

namespace ilgap::plots {

inline constexpr const char* kMetrics[] = {"gap", "worst_case_gap", "estimation_error"};

// One instance family of a sweep (a grid's instance with its S and A).
struct Family {
  std::string instance;
  int states = 0, actions = 0;
  auto operator<=>(const Family&) const = default;
};

using CellKey = std::pair<int, int>;  // (horizon, n)

struct Results {
  std::filesystem::path dir;
  std::string config_name, version;
  std::uint64_t seed = 0;
  int trials_per_cell = 0;
  std::vector<TrialRow> rows;
  nlohmann::json summary;
  std::vector<Family> families;  // in the order of trials.csv

  // "results DIR (sweep `paper`, seed 20221128, 200 trials per cell, ilgap 0.1.0): trials.csv,
  // summary.json"
  std::string provenance() const;
  std::vector<Algorithm> estimators(const Family& family) const;
  // Mean and 95% CI (mean.hpp's mean_with_ci) of a metric per cell; cells where
  // the metric is empty (BC's estimation error) are absent.
  std::map<CellKey, MeanEstimate> cell_means(const Family& family, Algorithm estimator,
                                             const std::string& metric) const;
  // summary.json's fit entry for (family, estimator, metric), if any.
  const nlohmann::json* fit_entry(const Family& family, Algorithm estimator,
                                  const std::string& metric) const;
};

// Throws InputError naming the file: missing or malformed trials.csv or
// summary.json, or a summary that does not describe this trials.csv.
Results load_results(const std::filesystem::path& dir);

// The rate an (estimator, metric) is compared with (the sweep's summary uses
// the same): RE's estimation error → re_estimation, else the estimator's rate.
Rate rate_for(Algorithm estimator, const std::string& metric);

// "mm-lower-bound (S = 2, A = 2)"
std::string family_text(const Family& family);
// "mm-lower-bound-S2"
std::string family_stem(const Family& family);

}  // namespace ilgap::plots
