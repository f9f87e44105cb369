// The theorems' bounds at confidence δ (confidence_bounds.hpp); every
// expectation under the expert is exact (forward passes), none is sampled.
#include "ilgap/confidence_bounds.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include <fmt/format.h>

#include "ilgap/errors.hpp"
#include "ilgap/theory.hpp"

namespace ilgap {

ConfidenceBounds confidence_bounds(const TabularMDP& mdp, const Dataset& data,
                                   const EstimatorOptions& options, double delta) {
  if (!(delta > 0.0 && delta < 1.0))
    throw InputError(fmt::format("delta: {} is not in (0, 1)", delta));
  const double S = mdp.states(), H = mdp.horizon(), N = data.size();
  ConfidenceBounds b;
  b.delta = delta;
  b.behaviour_cloning = std::min(H, S * H * H * std::log(S * H / delta) / N);
  b.folklore = H * std::sqrt((S - 1.0) / N) + H * std::sqrt(2.0 * std::log(1.0 / delta) / N);

  const ReplayEstimate re = replay_estimate(mdp, data, options);
  const TheoremMainParameters parameters{data.size(), options.replay_rollouts, S, delta / 3.0};
  b.theorem_main = theorem_main_terms(mdp, re.membership, re.bc, parameters).total();
  b.re_tabular = re_tabular_bound(S, H, N, delta / 3.0);

  if (options.replay_rollouts > 0 || options.second_term != SecondTerm::d2) {
    b.re_bernstein = std::numeric_limits<double>::quiet_NaN();
    return b;
  }
  const double n2 = N - re.d1_size;
  const double log_factor = std::log(2.0 * S * H / delta);
  const Occupancy replay = replay_term_exact(mdp, re.bc, re.membership);
  double total = 2.0 * lemma_b1_bound(mdp, re.membership, re.bc);
  for (int t = 0; t < mdp.horizon(); ++t) {
    // c_t = 1 − E_E[P_t]: with N_rep = ∞ the replay term's mass at t is E_E[P_t].
    const double off_support = std::max(0.0, 1.0 - replay.state_marginal(t).sum());
    total += std::sqrt(2.0 * S * log_factor * off_support / n2) + 2.0 * S * log_factor / (3.0 * n2);
  }
  b.re_bernstein = total;
  return b;
}

}  // namespace ilgap
