#include "ilgap/trial_bounds.hpp"

namespace ilgap {

double behaviour_cloning_reduction_bound(const TabularMDP& mdp, const ExpertReference& expert,
                                         const Policy& policy) {
  double expected_disagreement = 0.0;
  for (int t = 0; t < mdp.horizon(); ++t) {
    const Eigen::VectorXd marginal = expert.occupancy.state_marginal(t);
    for (int s = 0; s < mdp.states(); ++s) {
      if (marginal(s) == 0.0) continue;
      // π^E_t(·|s) is a point mass, so TV = 1 − π_t(π^E_t(s) | s).
      expected_disagreement += marginal(s) * (1.0 - policy(t, s, mdp.expert_action(t, s)));
    }
  }
  return mdp.horizon() * expected_disagreement;
}

double trial_gap_bound(const TabularMDP& mdp, const ExpertReference& expert, const Estimate& e) {
  // BC has no target (nor has `select` when it keeps BC): its reduction bound.
  if (!e.estimation_error) return behaviour_cloning_reduction_bound(mdp, expert, e.policy);
  return 2.0 * *e.estimation_error;
}

}  // namespace ilgap
