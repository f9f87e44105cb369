#pragma once
// The linear-expert setting (paper, Appendix "Bounds on RE in the linear
// expert setting": Assumption A1, Definitions pilc and linreward).
//
// A finite state space with known transitions, features φ_t(s,a) ∈ R^d with
// ‖φ‖₂ ≤ 1 and a deterministic expert π^E_t(s) = argmax_a ⟨θ*_t, φ_t(s,a)⟩.
// Two kinds of transitions, both the bc-lower-bound shape:
//   redraw     s_{t+1} ~ ρ whatever (s_t, a_t);
//   absorbing  s_{t+1} ~ ρ after the expert's action, else the bad state b,
//              which is absorbing (state index good_states(), features 0);
//              with expert_failure q > 0 the expert's action too leads to b
//              with probability q (and to ρ with 1 − q), so that the
//              demonstrations' alive mass is noisy instead of exactly 1.
// Both kernels are rank one plus an absorbing state, so every forward pass
// here costs O(H·S·A) where a dense TabularMDP kernel would hold S² entries per
// step (10^8 at S = 10^4); linear_to_tabular gives the equivalent TabularMDP
// for small S, on which the tests check these passes against occupancy() and
// replay_term_exact().
//
// Rewards are linear in the reward features ψ_t(s,a) = (φ_t(s,a), 1) at good
// states and ψ(b, ·) = 0: r_t(s,a) = ⟨ω*_t, ψ_t(s,a)⟩ ∈ [0, 1].

#include <map>
#include <string>
#include <vector>

#include <Eigen/Dense>

#include "ilgap/dataset.hpp"
#include "ilgap/estimators.hpp"
#include "ilgap/mdp.hpp"
#include "ilgap/occupancy.hpp"
#include "ilgap/rng.hpp"

namespace ilgap {

enum class LinearDynamics { redraw, absorbing };
std::string to_string(LinearDynamics dynamics);

// The model as its builder states it; build_linear_mdp validates it. Each of
// `features`, `expert_parameters` and `reward_weights` holds one entry used at
// every step or one per step.
struct LinearSpec {
  std::string name;
  int horizon = 0, states = 0, actions = 0, dimension = 0;  // states: good states
  LinearDynamics dynamics = LinearDynamics::redraw;
  double expert_failure = 0.0;                     // absorbing: q in [0, 1)
  Eigen::VectorXd initial;                         // ρ over the good states
  std::vector<Eigen::MatrixXd> features;           // (S·A) x d, row s·A + a
  std::vector<Eigen::VectorXd> expert_parameters;  // θ*_t ∈ R^d
  std::vector<Eigen::VectorXd> reward_weights;     // ω*_t ∈ R^{d+1} over ψ = (φ, 1)
  std::map<std::string, double> parameters;        // provenance: family, seed, ...
};

class LinearMDP {
 public:
  const std::string& name() const { return spec_.name; }
  int horizon() const { return spec_.horizon; }
  int good_states() const { return spec_.states; }
  // All states: the good ones, then b for absorbing dynamics.
  int states() const { return spec_.states + (has_bad_state() ? 1 : 0); }
  int actions() const { return spec_.actions; }
  int dimension() const { return spec_.dimension; }
  LinearDynamics dynamics() const { return spec_.dynamics; }
  bool has_bad_state() const { return spec_.dynamics == LinearDynamics::absorbing; }
  // Pr(s_{t+1} = b | the expert's action) under absorbing dynamics (0: never).
  double expert_failure() const { return spec_.expert_failure; }
  int bad_state() const { return spec_.states; }
  // ρ over all states (0 at b).
  const Eigen::VectorXd& initial() const { return initial_; }
  // φ_t as an (S_good·A) x d matrix, row s·A + a.
  const Eigen::MatrixXd& features(int t) const { return pick(spec_.features, t); }
  // φ_t(s, a) for any state (zero at b).
  Eigen::VectorXd feature(int t, int s, int a) const;
  const Eigen::VectorXd& expert_parameter(int t) const { return pick(spec_.expert_parameters, t); }
  const Eigen::VectorXd& reward_weights(int t) const { return pick(spec_.reward_weights, t); }
  bool shared_expert() const { return spec_.expert_parameters.size() == 1; }
  bool shared_features() const { return spec_.features.size() == 1; }
  int expert_action(int t, int s) const { return pick(experts_, t)[static_cast<std::size_t>(s)]; }
  // r_t as an S x A matrix over all states.
  const Eigen::MatrixXd& reward(int t) const { return pick(rewards_, t); }
  // L = max_{t,s,a} ‖φ_t(s,a)‖₂: f_θ(s,a) = ⟨θ, φ⟩ is L-Lipschitz in θ.
  double lipschitz() const { return lipschitz_; }
  const LinearSpec& spec() const { return spec_; }

 private:
  friend LinearMDP build_linear_mdp(LinearSpec spec);
  LinearMDP() = default;
  template <class T>
  static const T& pick(const std::vector<T>& v, int t) {
    return v.size() == 1 ? v[0] : v[static_cast<std::size_t>(t)];
  }

  LinearSpec spec_;
  Eigen::VectorXd initial_;
  std::vector<std::vector<int>> experts_;  // 1 or H lists of S actions
  std::vector<Eigen::MatrixXd> rewards_;   // 1 or H, S x A
  double lipschitz_ = 0.0;
};

// Validates and builds: sizes, ρ a distribution (1e-9), finite features with
// ‖φ‖₂ ≤ 1 + 1e-12, ‖θ*_t‖₂ = 1 (1e-9), rewards in [0, 1], expert_failure
// in [0, 1) and 0 unless absorbing. Throws InputError
// naming the field, step and entry.
LinearMDP build_linear_mdp(LinearSpec spec);

// ⟨θ, φ_t(s, a)⟩ for every action, and the argmax (ties: smallest action).
int linear_argmax(const LinearMDP& mdp, int t, int s, const Eigen::VectorXd& theta);
// The margin of θ at (t, s): f_θ(s, a^θ) − max_{a ≠ a^θ} f_θ(s, a) (0 at b).
double linear_margin(const LinearMDP& mdp, int t, int s, const Eigen::VectorXd& theta);

// π^θ (Definition pilc): the deterministic policy of the classifiers θ_t
// (one per step, or one for all steps).
Policy classifier_policy(const LinearMDP& mdp, const std::vector<Eigen::VectorXd>& thetas);
Policy linear_expert_policy(const LinearMDP& mdp);

// Exact forward pass with per-state weights: q_0 = ρ; term_t = π_t ⊙ (w_t · q_t);
// q_{t+1} = P_t pushed forward from term_t. With w ≡ 1 this is the occupancy of
// π; with w = M it is the replay term E_{π}[1{(s_t,a_t)=(s,a)} P_t] (the
// N_rep = ∞ line of Algorithm 1, as replay_term_exact on a TabularMDP).
Occupancy linear_occupancy(const LinearMDP& mdp, const Policy& policy);
Occupancy linear_replay_term(const LinearMDP& mdp, const Policy& policy, const Membership& m);

double linear_expected_reward(const LinearMDP& mdp, const Occupancy& d);

// Moments of a state-action measure in the reward features: column t is
// Σ_{s,a} d_t(s,a) ψ_t(s,a) ∈ R^{d+1}.
Eigen::MatrixXd reward_feature_moments(const LinearMDP& mdp, const Occupancy& d);
// Σ_t ‖m_t − m'_t‖₁: the IPM of the class {⟨ω, ψ_t⟩ : ‖ω‖∞ ≤ 1} summed over steps.
double linear_ipm(const Eigen::MatrixXd& moments, const Eigen::MatrixXd& other);
// Σ_t ‖m_t − m'_t‖₂: the IPM of Definition linreward's class ‖ω‖₂ ≤ 1.
double linear_ipm_l2(const Eigen::MatrixXd& moments, const Eigen::MatrixXd& other);

// N expert trajectories (s_0 ~ ρ, a_t = π^E_t(s_t), s_{t+1} ~ P_t; at b the
// recorded action is 0). With expert_failure = 0 no failure draw is made, so
// such datasets are the ones drawn before the parameter existed.
Dataset sample_linear_dataset(const LinearMDP& mdp, int n, Rng& rng);

// The same MDP as a TabularMDP spec (dense kernels), for cross-checks on small
// instances. Throws InputError beyond 10^7 transition entries.
InstanceSpec linear_to_tabular(const LinearMDP& mdp);

}  // namespace ilgap
