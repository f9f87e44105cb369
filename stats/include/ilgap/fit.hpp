#pragma once
// Exponent fitting: log E[metric] = c + α log N + β log H (+ γ log d) by least
// squares over grid cells, with percentile bootstrap confidence intervals that
// resample trials within each cell.

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "ilgap/mean.hpp"

namespace ilgap {

struct CellSamples {
  double n = 0, horizon = 0;
  std::vector<double> values;  // one per trial
  double dimension = 0;        // feature dimension d; 0: the cell has none
};

struct ExponentFit {
  double alpha = 0;            // exponent of N
  std::optional<double> beta;  // exponent of H; absent if the cells share one H
  double constant = 0;         // e^c
  Interval alpha_ci;
  std::optional<Interval> beta_ci;
  std::optional<double> gamma;  // exponent of d; absent unless two distinct d are given
  std::optional<Interval> gamma_ci;
  int cells_used = 0;  // cells with a positive mean
  int bootstrap_replicates = 0;
};

// A fit, or why the cells allow none. Too few usable cells is an ordinary
// outcome (a metric that is 0 in most cells), not an error.
struct FitOutcome {
  std::optional<ExponentFit> fit;
  std::string no_fit_reason;  // empty when `fit` holds a value
};

// Needs at least two distinct N (and two distinct H to fit β, two distinct
// positive d to fit γ). Cells whose mean is not positive cannot be logged and
// are left out (cells_used says how many remain); with too few left, or with
// collinear regressors, the outcome holds no fit and the reason. Throws
// std::invalid_argument for a level outside (0, 1) or a negative replicate count.
FitOutcome fit_exponents(const std::vector<CellSamples>& cells, int bootstrap_replicates,
                         std::uint64_t seed, double level = 0.95);

}  // namespace ilgap
