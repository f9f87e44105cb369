#pragma once
// Assertions with values in the failure message, and exact reference
// computations (trajectory enumeration, policy read-off) shared by the
// property files.

#include <cmath>
#include <functional>
#include <vector>

#include <fmt/format.h>
#include <rapidcheck.h>

#include "ilgap/mdp.hpp"
#include "ilgap/occupancy.hpp"

// lhs ≤ rhs + tolerance, reporting both sides to 17 digits.
#define ILGAP_RC_LE(lhs, rhs, tolerance)                                                          \
  do {                                                                                            \
    const double ilgap_lhs_ = (lhs), ilgap_rhs_ = (rhs), ilgap_tol_ = (tolerance);                \
    if (!(ilgap_lhs_ <= ilgap_rhs_ + ilgap_tol_))                                                 \
      RC_FAIL(fmt::format("{} = {:.17g} exceeds {} = {:.17g} (tolerance {:g})", #lhs, ilgap_lhs_, \
                          #rhs, ilgap_rhs_, ilgap_tol_));                                         \
  } while (false)

// |lhs − rhs| ≤ tolerance.
#define ILGAP_RC_NEAR(lhs, rhs, tolerance)                                                 \
  do {                                                                                     \
    const double ilgap_lhs_ = (lhs), ilgap_rhs_ = (rhs), ilgap_tol_ = (tolerance);         \
    if (!(std::abs(ilgap_lhs_ - ilgap_rhs_) <= ilgap_tol_))                                \
      RC_FAIL(fmt::format("{} = {:.17g} differs from {} = {:.17g} by {:.3g} > {:g}", #lhs, \
                          ilgap_lhs_, #rhs, ilgap_rhs_, std::abs(ilgap_lhs_ - ilgap_rhs_), \
                          ilgap_tol_));                                                    \
  } while (false)

namespace ilgap::prop {

// max_{t,s,a} |p_t(s,a) − q_t(s,a)|.
inline double max_difference(const StepMatrices& p, const StepMatrices& q) {
  double worst = 0.0;
  for (int t = 0; t < p.horizon(); ++t)
    worst = std::max(worst, (p.at(t) - q.at(t)).cwiseAbs().maxCoeff());
  return worst;
}

// π_t(a|s) = d_t(s,a) / d_t(s) where d_t(s) > 0, uniform elsewhere.
inline Policy read_off_policy(const StepMatrices& d) {
  Policy policy(d.horizon(), d.states(), d.actions());
  for (int t = 0; t < d.horizon(); ++t)
    for (int s = 0; s < d.states(); ++s) {
      const double mass = d.at(t).row(s).sum();
      for (int a = 0; a < d.actions(); ++a)
        policy(t, s, a) = mass > 0.0 ? d(t, s, a) / mass : 1.0 / d.actions();
    }
  return policy;
}

// Expert's TV(π^E_t(·|s), π_t(·|s)) = 1 − π_t(π^E_t(s) | s).
inline double expert_tv(const TabularMDP& mdp, const Policy& policy, int t, int s) {
  return 1.0 - policy(t, s, mdp.expert_action(t, s));
}

// One trajectory (s_0, a_0, …, s_{H−1}, a_{H−1}) with its probability under a policy.
struct Trajectory {
  std::vector<int> states, actions;
  double probability = 0.0;
};

// Visits every trajectory of positive probability under `policy` (depth-first).
// The count is at most (S·A)^H; callers keep S, A, H small.
inline void enumerate_trajectories(const TabularMDP& mdp, const Policy& policy,
                                   const std::function<void(const Trajectory&)>& visit) {
  const int H = mdp.horizon();
  Trajectory path;
  path.states.resize(static_cast<std::size_t>(H));
  path.actions.resize(static_cast<std::size_t>(H));
  std::function<void(int, int, double)> step = [&](int t, int s, double probability) {
    for (int a = 0; a < mdp.actions(); ++a) {
      const double pa = probability * policy(t, s, a);
      if (pa <= 0.0) continue;
      path.states[static_cast<std::size_t>(t)] = s;
      path.actions[static_cast<std::size_t>(t)] = a;
      if (t + 1 == H) {
        path.probability = pa;
        visit(path);
      } else {
        for (const auto& succ : mdp.transitions(t).successors(s, a))
          step(t + 1, succ.state, pa * succ.probability);
      }
    }
  };
  for (int s = 0; s < mdp.states(); ++s)
    if (mdp.initial()(s) > 0.0) step(0, s, mdp.initial()(s));
}

}  // namespace ilgap::prop
