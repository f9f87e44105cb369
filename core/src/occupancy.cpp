#include "ilgap/occupancy.hpp"

#include <cstdint>

namespace ilgap {

Policy Policy::deterministic(int horizon, int states, int actions,
                             const std::vector<std::vector<int>>& choice) {
  Policy policy(horizon, states, actions);
  for (int t = 0; t < horizon; ++t)
    for (int s = 0; s < states; ++s)
      policy(t, s, choice[static_cast<std::size_t>(t)][static_cast<std::size_t>(s)]) = 1.0;
  return policy;
}

Policy Policy::uniform(int horizon, int states, int actions) {
  Policy policy(horizon, states, actions);
  for (int t = 0; t < horizon; ++t) policy.at(t).setConstant(1.0 / actions);
  return policy;
}

Policy expert_policy(const TabularMDP& mdp) {
  Policy policy(mdp.horizon(), mdp.states(), mdp.actions());
  for (int t = 0; t < mdp.horizon(); ++t)
    for (int s = 0; s < mdp.states(); ++s) policy(t, s, mdp.expert_action(t, s)) = 1.0;
  return policy;
}

namespace {

// next += Σ_{s,a} mass(s, a) · P(·|s,a), skipping rows of zero mass. The rows
// are walked in storage order, (s, a) = (0, 0), (0, 1), ..., each row's
// successors in storage order: the order of the floating-point sums that every
// recorded result was computed in. One contiguous pass over the CSR arrays,
// each row's end read once and reused as the next row's start.
//
// A kernel larger than the caches is read from memory faster than the
// hardware prefetcher alone brings it: as a row starts, the lines up to
// kPrefetchBytes beyond its end are requested, non-temporally, so that they
// displace little of d_{t+1}. Prefetches change no result.
constexpr std::uintptr_t kPrefetchBytes = 4096, kCacheLine = 64;

template <class Mass>
void push_forward(const TransitionKernel& kernel, int states, int actions, Mass&& mass,
                  double* next) {
  const Successor* entries = kernel.entries().data();
  const std::size_t* row_end = kernel.row_offsets().data() + 1;
  const Successor* succ = entries;
  // The next line to request; each line of the entries is requested once.
  std::uintptr_t ahead = reinterpret_cast<std::uintptr_t>(entries) + kPrefetchBytes;
  for (int s = 0; s < states; ++s)
    for (int a = 0; a < actions; ++a, ++row_end) {
      const double m = mass(s, a);
      const Successor* end = entries + *row_end;
      for (const auto stop = reinterpret_cast<std::uintptr_t>(end) + kPrefetchBytes; ahead < stop;
           ahead += kCacheLine)
        __builtin_prefetch(reinterpret_cast<const void*>(ahead), 0, 0);
      if (m != 0.0)
#pragma GCC unroll 2
        for (; succ != end; ++succ) next[succ->state] += m * succ->probability;
      succ = end;
    }
}

}  // namespace

Eigen::VectorXd propagate(const TransitionKernel& kernel, const Eigen::MatrixXd& state_action) {
  Eigen::VectorXd next = Eigen::VectorXd::Zero(state_action.rows());
  push_forward(
      kernel, static_cast<int>(state_action.rows()), static_cast<int>(state_action.cols()),
      [&](int s, int a) { return state_action(s, a); }, next.data());
  return next;
}

// d_t(s,a) = π_t(a|s) d_t(s) is written and pushed through P_t in the same
// pass, while it is in a register; the state vectors are reused across steps.
Occupancy occupancy(const TabularMDP& mdp, const Policy& policy) {
  const int H = mdp.horizon(), S = mdp.states(), A = mdp.actions();
  Occupancy d(H, S, A);
  Eigen::VectorXd state = mdp.initial(), next(S);
  for (int t = 0; t + 1 < H; ++t) {
    Eigen::MatrixXd& step = d.at(t);
    const Eigen::MatrixXd& pi = policy.at(t);
    next.setZero();
    push_forward(
        mdp.transitions(t), S, A, [&](int s, int a) { return step(s, a) = pi(s, a) * state(s); },
        next.data());
    state.swap(next);
  }
  d.at(H - 1) = policy.at(H - 1).array().colwise() * state.array();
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
