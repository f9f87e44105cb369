#pragma once
// trials.csv: one row per (cell, trial, estimator), doubles printed with 17
// significant digits so that rows are bit-exact and comparable as text.

#include <filesystem>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "ilgap/estimators.hpp"

namespace ilgap {

inline constexpr const char* kTrialsHeader =
    "instance,states,actions,horizon,n,trial,estimator,gap,worst_case_gap,estimation_error,"
    "objective,certificate_residual,theory_rate,bound";

struct TrialRow {
  std::string instance;
  int states = 0, actions = 0, horizon = 0, n = 0, trial = 0;
  Algorithm estimator = Algorithm::bc;
  double gap = 0, worst_case_gap = 0;
  std::optional<double> estimation_error, objective, certificate_residual;
  double theory_rate = 0, bound = 0;
};

std::string format_trial_row(const TrialRow& row);  // with trailing newline
// One line (csv.hpp's rule); throws InputError naming the file and line.
TrialRow parse_trial_row(std::string_view line, const std::string& source, std::size_t line_number);
// All rows of a complete trials.csv.
std::vector<TrialRow> read_trials(const std::filesystem::path& path);

}  // namespace ilgap
