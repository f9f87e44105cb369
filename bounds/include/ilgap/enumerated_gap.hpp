#pragma once
// Exact expected gaps by enumeration (docs/bounds.md, "Exact expected gaps by
// enumeration"): where no reduction to a few counts exists (RE and MM on
// re-lower-bound, RE on bc-lower-bound), E_D[gap] is the sum over the
// multisets of expert trajectories with their multinomial probabilities, for
// any small instance. The estimators see a dataset only as such a multiset
// (MM: its empirical occupancy; RE: D1 through its membership and BC policy,
// D2 through its counts), so one estimate per multiset is exact; LP faces of
// optima are reported as the range of the gap over the optimal set.

#include <vector>

#include "ilgap/estimators.hpp"
#include "ilgap/expected_gap.hpp"
#include "ilgap/mdp.hpp"

namespace ilgap {

// One trajectory of the expert's policy with its probability.
struct ExpertTrajectory {
  std::vector<int> states, actions;  // by t
  double probability = 1.0;
};

// Every trajectory of positive probability, most probable first. Throws
// InputError if there are more than `limit`.
std::vector<ExpertTrajectory> expert_trajectories(const TabularMDP& mdp, int limit);

struct EnumerationLimits {
  int trajectories = 4096;        // distinct expert trajectories
  long configurations = 1000000;  // datasets up to order (RE: D1 classes × D2 multisets)
  // Subtrees of the multiset enumeration with less probability than this are
  // left out; their total is reported as ExpectedGap::dropped_mass.
  double prune = 1e-13;
};

// The exact E[gap] (a range where the LP has faces of optima) of `estimator`
// run as `estimate()` runs it with `options` (RE: N_rep = ∞ and the D2 second
// term only), over datasets of n trajectories. Throws InputError when the
// enumeration exceeds `limits`, naming the count.
ExpectedGap enumerated_expected_gap(const TabularMDP& mdp, Algorithm estimator, int n,
                                    const EstimatorOptions& options,
                                    const EnumerationLimits& limits = {});

}  // namespace ilgap
