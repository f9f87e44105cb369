#pragma once
// Policies, occupancy measures d_t(s,a), values and backward induction, all
// computed exactly by forward or backward passes over the MDP.

#include <vector>

#include <Eigen/Dense>

#include "ilgap/mdp.hpp"

namespace ilgap {

// H matrices of shape S x A, one per step.
class StepMatrices {
 public:
  StepMatrices() = default;
  StepMatrices(int horizon, int states, int actions)
      : steps_(static_cast<std::size_t>(horizon), Eigen::MatrixXd::Zero(states, actions)) {}
  int horizon() const { return static_cast<int>(steps_.size()); }
  int states() const { return steps_.empty() ? 0 : static_cast<int>(steps_[0].rows()); }
  int actions() const { return steps_.empty() ? 0 : static_cast<int>(steps_[0].cols()); }
  Eigen::MatrixXd& at(int t) { return steps_[static_cast<std::size_t>(t)]; }
  const Eigen::MatrixXd& at(int t) const { return steps_[static_cast<std::size_t>(t)]; }
  double operator()(int t, int s, int a) const { return at(t)(s, a); }
  double& operator()(int t, int s, int a) { return at(t)(s, a); }
  bool operator==(const StepMatrices&) const = default;

 private:
  std::vector<Eigen::MatrixXd> steps_;
};

// A non-stationary stochastic policy: at(t)(s, a) = π_t(a | s), rows sum to 1.
class Policy : public StepMatrices {
 public:
  using StepMatrices::StepMatrices;
  // The deterministic policy playing actions[t][s].
  static Policy deterministic(int horizon, int states, int actions,
                              const std::vector<std::vector<int>>& choice);
  // π_t(a|s) = 1/A everywhere.
  static Policy uniform(int horizon, int states, int actions);
};

// A (possibly sub-normalised) state-action measure per step: at(t)(s, a).
// Occupancies of policies sum to 1 at every t; targets may not.
class Occupancy : public StepMatrices {
 public:
  using StepMatrices::StepMatrices;
  // d_t(s) = Σ_a d_t(s, a).
  Eigen::VectorXd state_marginal(int t) const { return at(t).rowwise().sum(); }
};

// π^E as a Policy.
Policy expert_policy(const TabularMDP& mdp);

// Exact forward pass: d_0(s,a) = ρ(s) π_0(a|s),
// d_{t+1}(s',a') = Σ_{s,a} d_t(s,a) P_t(s'|s,a) π_{t+1}(a'|s').
Occupancy occupancy(const TabularMDP& mdp, const Policy& policy);

// Pushes a state measure one step forward under (P_t, π_t): Σ_{s,a} q(s,a) P_t(·|s,a).
Eigen::VectorXd propagate(const TransitionKernel& kernel, const Eigen::MatrixXd& state_action);

// J = Σ_t Σ_{s,a} d_t(s,a) r_t(s,a) under the instance's reward.
double expected_reward(const TabularMDP& mdp, const Occupancy& d);
double value(const TabularMDP& mdp, const Policy& policy);

// TV(p, q) = ½ ‖p − q‖₁ over one step's state-action table.
double total_variation(const Eigen::MatrixXd& p, const Eigen::MatrixXd& q);
// Σ_t TV(p_t, q_t), the convention (docs/conventions.md) for moment-matching objectives.
double summed_total_variation(const Occupancy& p, const Occupancy& q);

// Optimal policy and value for an arbitrary reward r_t(s,a) (H matrices S x A),
// by backward induction; ties go to the smallest action.
struct OptimalPlan {
  Policy policy;
  double value = 0.0;
};
OptimalPlan backward_induction(const TabularMDP& mdp, const std::vector<Eigen::MatrixXd>& reward);

}  // namespace ilgap
