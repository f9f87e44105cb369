#pragma once
// Exact expected imitation gaps of ilgap's estimators on the lower-bound
// instances (docs/bounds.md, "Exact expected gaps"): E_D[J(π^E) − J(π̂(D))]
// over the data distribution, from the few counts the estimator's output
// depends on and their binomial law, at any N (no sampling).

#include <optional>
#include <string>

#include "ilgap/estimators.hpp"

namespace ilgap {

struct ExpectedGapQuery {
  std::string instance;  // mm-lower-bound | bc-lower-bound | re-lower-bound
  Algorithm estimator = Algorithm::bc;
  int n = 0, horizon = 0;
  int states = 0, actions = 0;  // the instance's resolved S and A (not 0)
  EstimatorOptions options;     // BC's fallback is the one that matters
};

struct ExpectedGap {
  // E[min gap] and E[max gap] over the estimator's optimal set (an LP face).
  // Equal when every optimum has the same gap, so that the gap is a function
  // of the counts; otherwise ilgap's gap (CLP's vertex) lies in between.
  double lower = 0.0, upper = 0.0;
  bool unique = true;
  // Probability of the datasets left out of a truncated sum (0: none); the
  // gap is at most H, so the error is at most H · dropped_mass.
  double dropped_mass = 0.0;
  std::string reduction;  // the counts and their law, in one line
  // Also the Bayes risk of every offline learner under the instance's prior
  // (BC on bc-lower-bound: Theorem bclb's uniform good actions; docs/bounds.md).
  bool bayes_risk = false;
};

// The exact expectation for (instance, estimator), or nullopt where ilgap has
// no reduction: BC, MM on mm-lower-bound; BC, MM (a range) on bc-lower-bound
// (uniform BC fallback); BC on re-lower-bound. Throws InputError for
// parameters the instance would reject (naming the parameter and its value).
std::optional<ExpectedGap> expected_gap(const ExpectedGapQuery& query);

}  // namespace ilgap
