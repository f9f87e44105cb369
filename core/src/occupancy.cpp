#include "ilgap/occupancy.hpp"

namespace ilgap {

Policy Policy::deterministic(int horizon, int states, int actions,
                             const std::vector<std::vector<int>>& choice) {
  Policy policy(horizon, states, actions);
  for (int t = 0; t < horizon; ++t)
    for (int s = 0; s < states; ++s)
      policy(t, s, choice[static_cast<std::size_t>(t)][static_cast<std::size_t>(s)]) = 1.0;
  return policy;
}

Policy expert_policy(const TabularMDP& mdp) {
  Policy policy(mdp.horizon(), mdp.states(), mdp.actions());
  for (int t = 0; t < mdp.horizon(); ++t)
    for (int s = 0; s < mdp.states(); ++s) policy(t, s, mdp.expert_action(t, s)) = 1.0;
  return policy;
}

Eigen::VectorXd propagate(const TransitionKernel& kernel, const Eigen::MatrixXd& state_action) {
  Eigen::VectorXd next = Eigen::VectorXd::Zero(state_action.rows());
  for (Eigen::Index s = 0; s < state_action.rows(); ++s)
    for (Eigen::Index a = 0; a < state_action.cols(); ++a) {
      const double mass = state_action(s, a);
      if (mass == 0.0) continue;
      for (const auto& succ : kernel.successors(static_cast<int>(s), static_cast<int>(a)))
        next(succ.state) += mass * succ.probability;
    }
  return next;
}

Occupancy occupancy(const TabularMDP& mdp, const Policy& policy) {
  Occupancy d(mdp.horizon(), mdp.states(), mdp.actions());
  Eigen::VectorXd state = mdp.initial();
  for (int t = 0; t < mdp.horizon(); ++t) {
    d.at(t) = policy.at(t).array().colwise() * state.array();
    if (t + 1 < mdp.horizon()) state = propagate(mdp.transitions(t), d.at(t));
  }
  return d;
}

double expected_reward(const TabularMDP& mdp, const Occupancy& d) {
  double total = 0.0;
  for (int t = 0; t < mdp.horizon(); ++t) total += d.at(t).cwiseProduct(mdp.reward(t)).sum();
  return total;
}

double value(const TabularMDP& mdp, const Policy& policy) {
  return expected_reward(mdp, occupancy(mdp, policy));
}

double total_variation(const Eigen::MatrixXd& p, const Eigen::MatrixXd& q) {
  return 0.5 * (p - q).cwiseAbs().sum();
}

double summed_total_variation(const Occupancy& p, const Occupancy& q) {
  double total = 0.0;
  for (int t = 0; t < p.horizon(); ++t) total += total_variation(p.at(t), q.at(t));
  return total;
}

OptimalPlan backward_induction(const TabularMDP& mdp, const std::vector<Eigen::MatrixXd>& reward) {
  const int S = mdp.states(), A = mdp.actions();
  OptimalPlan plan{Policy(mdp.horizon(), S, A), 0.0};
  Eigen::VectorXd future = Eigen::VectorXd::Zero(S);  // V_{t+1}
  for (int t = mdp.horizon() - 1; t >= 0; --t) {
    Eigen::MatrixXd q = reward[static_cast<std::size_t>(t)];
    if (t + 1 < mdp.horizon())
      for (int s = 0; s < S; ++s)
        for (int a = 0; a < A; ++a)
          for (const auto& succ : mdp.transitions(t).successors(s, a))
            q(s, a) += succ.probability * future(succ.state);
    for (int s = 0; s < S; ++s) {
      Eigen::Index best = 0;
      future(s) = q.row(s).maxCoeff(&best);  // first maximiser: the smallest action
      plan.policy(t, s, static_cast<int>(best)) = 1.0;
    }
  }
  plan.value = mdp.initial().dot(future);
  return plan;
}

}  // namespace ilgap
