#include "ilgap/estimators.hpp"

namespace ilgap {

// Tabular BC (paper eq. bc with the 0-1 loss): the most frequent observed action
// at each (s, t) in the data (for a deterministic expert, its action), ties to
// the smallest; at unseen (s, t), the fallback.
Policy behavioural_cloning(const TabularMDP& mdp, const Dataset& data, BcFallback fallback) {
  const int H = mdp.horizon(), S = mdp.states(), A = mdp.actions();
  Occupancy counts(H, S, A);
  for (int i = 0; i < data.size(); ++i)
    for (int t = 0; t < H; ++t) counts(t, data.state(i, t), data.action(i, t)) += 1.0;
  Policy policy(H, S, A);
  for (int t = 0; t < H; ++t)
    for (int s = 0; s < S; ++s) {
      Eigen::Index best = 0;
      if (counts.at(t).row(s).maxCoeff(&best) > 0.0)
        policy(t, s, static_cast<int>(best)) = 1.0;
      else if (fallback.fixed_action >= 0)
        policy(t, s, fallback.fixed_action) = 1.0;
      else
        policy.at(t).row(s).setConstant(1.0 / A);
    }
  return policy;
}

}  // namespace ilgap
