// Occupancy measures and the prefix-weight decomposition of eq. t.
#include <rapidcheck/catch.h>

#include "checks.hpp"
#include "generators.hpp"

using namespace ilgap;
using namespace ilgap::prop;

namespace {

constexpr double kExact = 1e-12;

// The occupancy polytope's constraints (eq. altobj's LP, tv_matching.hpp):
// d ≥ 0, Σ_a d_0(s,a) = ρ(s), Σ_a d_{t+1}(s',a) = Σ_{s,a} P_t(s'|s,a) d_t(s,a).
double polytope_violation(const TabularMDP& mdp, const Occupancy& d) {
  double worst = 0.0;
  for (int t = 0; t < mdp.horizon(); ++t) worst = std::max(worst, -d.at(t).minCoeff());
  worst = std::max(worst, (d.state_marginal(0) - mdp.initial()).cwiseAbs().maxCoeff());
  for (int t = 0; t + 1 < mdp.horizon(); ++t)
    worst = std::max(
        worst,
        (d.state_marginal(t + 1) - propagate(mdp.transitions(t), d.at(t))).cwiseAbs().maxCoeff());
  return worst;
}

}  // namespace

// Appendix "Notation": d_t^π is a distribution over S x A at every t.
TEST_CASE("occupancy: each d_t of a policy is a distribution", "[property][occupancy]") {
  rc::prop("d_t >= 0 and sum_{s,a} d_t(s,a) = 1 for every t", [] {
    const TabularMDP mdp = build_mdp(*tabular_spec());
    const Policy policy = *stochastic_policy(mdp.horizon(), mdp.states(), mdp.actions());
    const Occupancy d = occupancy(mdp, policy);
    for (int t = 0; t < mdp.horizon(); ++t) {
      RC_ASSERT(d.at(t).minCoeff() >= 0.0);
      ILGAP_RC_NEAR(d.at(t).sum(), 1.0, kExact);
    }
  });
}

// eq. altobj solved over the occupancy polytope (Remark 1, docs/conventions.md, "MM"):
// every point of the polytope is the occupancy of the policy read off it,
// π_t(a|s) = d_t(s,a)/d_t(s). Points are generated as convex combinations of
// two policies' occupancies (the polytope is convex, and a mixture is in
// general not the occupancy of either policy).
TEST_CASE(
    "occupancy: every point of the occupancy polytope is the occupancy of its read-off policy",
    "[property][occupancy]") {
  rc::prop("occupancy(read_off(d)) = d for d = lambda d^pi1 + (1 - lambda) d^pi2", [] {
    const TabularMDP mdp = build_mdp(*tabular_spec());
    const int H = mdp.horizon(), S = mdp.states(), A = mdp.actions();
    const Policy first = *stochastic_policy(H, S, A);
    const Policy second = *stochastic_policy(H, S, A);
    const double lambda = *unit_interval();
    Occupancy point(H, S, A);
    const Occupancy d1 = occupancy(mdp, first), d2 = occupancy(mdp, second);
    for (int t = 0; t < H; ++t) point.at(t) = lambda * d1.at(t) + (1.0 - lambda) * d2.at(t);
    ILGAP_RC_LE(polytope_violation(mdp, point), 0.0, kExact);
    const Occupancy reproduced = occupancy(mdp, read_off_policy(point));
    ILGAP_RC_LE(max_difference(reproduced, point), 0.0, kExact);
  });
}

// The same with a single policy: reading the policy off its own occupancy and
// re-evaluating gives the same occupancy and the same value J.
TEST_CASE("occupancy: a policy's occupancy is reproduced by the policy read off it",
          "[property][occupancy]") {
  rc::prop("occupancy(read_off(d^pi)) = d^pi and J agrees", [] {
    const TabularMDP mdp = build_mdp(*tabular_spec());
    const Policy policy = *stochastic_policy(mdp.horizon(), mdp.states(), mdp.actions());
    const Occupancy d = occupancy(mdp, policy);
    const Occupancy reproduced = occupancy(mdp, read_off_policy(d));
    ILGAP_RC_LE(max_difference(reproduced, d), 0.0, kExact);
    ILGAP_RC_NEAR(expected_reward(mdp, reproduced), value(mdp, policy), 1e-11);
  });
}

// The forward pass sums in one fixed order, that of the recorded sweep
// results: d_{t+1}(s') accumulates d_t(s,a) P_t(s'|s,a) over s, then a, then
// the kernel's successor order, skipping zero mass. The fused pass must equal
// that definition bit for bit, not just to a tolerance.
TEST_CASE("occupancy: the fused pass equals the step-by-step definition bit for bit",
          "[property][occupancy]") {
  rc::prop("occupancy(mdp, pi) == the forward recursion in (s, a, successor) order", [] {
    const TabularMDP mdp = build_mdp(*tabular_spec());
    const int H = mdp.horizon(), S = mdp.states(), A = mdp.actions();
    const Policy policy = *stochastic_policy(H, S, A);
    Occupancy expected(H, S, A);
    Eigen::VectorXd state = mdp.initial();
    for (int t = 0; t < H; ++t) {
      for (int s = 0; s < S; ++s)
        for (int a = 0; a < A; ++a) expected(t, s, a) = policy(t, s, a) * state(s);
      if (t + 1 == H) break;
      state.setZero();
      for (int s = 0; s < S; ++s)
        for (int a = 0; a < A; ++a)
          if (expected(t, s, a) != 0.0)
            for (const auto& succ : mdp.transitions(t).successors(s, a))
              state(succ.state) += expected(t, s, a) * succ.probability;
    }
    RC_ASSERT(occupancy(mdp, policy) == expected);
  });
}

// J(π) = E_π[Σ_t r_t(s_t, a_t)] (Section 2): the forward pass agrees with the
// expectation over enumerated trajectories.
TEST_CASE("occupancy: the forward pass equals trajectory enumeration", "[property][occupancy]") {
  rc::prop("d_t(s,a) = sum over trajectories of Pr(tau) 1{(s_t,a_t) = (s,a)}", [] {
    const TabularMDP mdp =
        build_mdp(*tabular_spec({.max_states = 3, .max_actions = 3, .max_horizon = 5}));
    const Policy policy = *stochastic_policy(mdp.horizon(), mdp.states(), mdp.actions());
    Occupancy enumerated(mdp.horizon(), mdp.states(), mdp.actions());
    double total_reward = 0.0;
    enumerate_trajectories(mdp, policy, [&](const Trajectory& tau) {
      for (int t = 0; t < mdp.horizon(); ++t) {
        const int s = tau.states[static_cast<std::size_t>(t)];
        const int a = tau.actions[static_cast<std::size_t>(t)];
        enumerated(t, s, a) += tau.probability;
        total_reward += tau.probability * mdp.reward(t)(s, a);
      }
    });
    ILGAP_RC_LE(max_difference(enumerated, occupancy(mdp, policy)), 0.0, kExact);
    ILGAP_RC_NEAR(total_reward, value(mdp, policy), 1e-11);
  });
}

// eq. t: E_E[g(s_t,a_t)] = E_E[g(s_t,a_t) P(s_1..t)] + E_E[g(s_t,a_t)(1 − P(s_1..t))]
// with inclusive prefix weights P_t = Π_{t' ≤ t} M(s_{t'}, t'). The identity
// itself is arithmetic; the property checks that the P-weighted part (i)
// computed by the forward pass (replay_term_exact with the expert) equals its
// value over enumerated expert trajectories, and that (ii) = E_E[g] − (i).
TEST_CASE("eq. t: the prefix-weighted part by forward pass equals trajectory enumeration",
          "[property][occupancy][re]") {
  rc::prop("E_E[g P_t] (forward) = E_E[g P_t] (enumerated), and (i) + (ii) = E_E[g]", [] {
    const TabularMDP mdp = build_mdp(*tabular_spec());
    const int H = mdp.horizon(), S = mdp.states(), A = mdp.actions();
    const Membership m = *soft_membership(H, S);
    const StepFunction g = *step_function(H, S, A, true);
    const Policy expert = expert_policy(mdp);

    std::vector<double> part_i(static_cast<std::size_t>(H), 0.0),
        part_ii(static_cast<std::size_t>(H), 0.0), whole(static_cast<std::size_t>(H), 0.0);
    enumerate_trajectories(mdp, expert, [&](const Trajectory& tau) {
      double prefix = 1.0;
      for (int t = 0; t < H; ++t) {
        const auto k = static_cast<std::size_t>(t);
        prefix *= m.at(t, tau.states[k]);
        const double value_g = g.at(t)(tau.states[k], tau.actions[k]);
        part_i[k] += tau.probability * value_g * prefix;
        part_ii[k] += tau.probability * value_g * (1.0 - prefix);
        whole[k] += tau.probability * value_g;
      }
    });
    const Occupancy weighted = replay_term_exact(mdp, expert, m);
    const Occupancy d = occupancy(mdp, expert);
    for (int t = 0; t < H; ++t) {
      const auto k = static_cast<std::size_t>(t);
      const double forward_i = g.at(t).cwiseProduct(weighted.at(t)).sum();
      const double forward_whole = g.at(t).cwiseProduct(d.at(t)).sum();
      RC_LOG() << "t = " << t << "\n";
      ILGAP_RC_NEAR(forward_i, part_i[k], 1e-11);
      ILGAP_RC_NEAR(forward_whole - forward_i, part_ii[k], 1e-11);
      ILGAP_RC_NEAR(part_i[k] + part_ii[k], whole[k], 1e-11);
    }
  });
}

// eq. t on the data side: (1/N) Σ_D 1{(s_t,a_t)=(s,a)} P_t plus the residual term
// (1/N) Σ_D 1{(s_t,a_t)=(s,a)} (1 − P_t) (empirical_residual_term) is d^D.
TEST_CASE("eq. t: prefix-weighted and residual empirical terms sum to the empirical occupancy",
          "[property][occupancy][re]") {
  rc::prop("sum_D 1{..} P_t / N + empirical_residual_term = d^D", [] {
    const TabularMDP mdp = build_mdp(*tabular_spec());
    const int H = mdp.horizon(), S = mdp.states(), A = mdp.actions();
    const Membership m = *soft_membership(H, S);
    const ExpertData d = *expert_data(mdp, 1, 30);
    Occupancy weighted(H, S, A);
    for (int i = 0; i < d.data.size(); ++i) {
      const auto p = prefix_weights(m, d.data, i);
      for (int t = 0; t < H; ++t)
        weighted(t, d.data.state(i, t), d.data.action(i, t)) +=
            p[static_cast<std::size_t>(t)] / d.data.size();
    }
    const Occupancy residual = empirical_residual_term(mdp, m, d.data);
    Occupancy total(H, S, A);
    for (int t = 0; t < H; ++t) total.at(t) = weighted.at(t) + residual.at(t);
    ILGAP_RC_LE(max_difference(total, empirical_occupancy(mdp, d.data)), 0.0, kExact);
  });
}

// eq. t's prefix weights are inclusive (docs/conventions.md): P_t = Π_{t' ≤ t} M(s_{t'}, t'),
// so P_0 = M(s_0, 0), not 1. prefix_weights equals the literal product
// (relative 1e-14; the library keeps the product as mantissa · 2^exponent).
TEST_CASE("eq. t: prefix weights are inclusive, P_t = prod_{t' <= t} M(s_t', t')",
          "[property][occupancy][re]") {
  rc::prop("prefix_weights = literal running product", [] {
    const TabularMDP mdp = build_mdp(*tabular_spec());
    const int H = mdp.horizon(), S = mdp.states();
    const Membership m = *soft_membership(H, S);
    const ExpertData d = *expert_data(mdp, 1, 10);
    for (int i = 0; i < d.data.size(); ++i) {
      const auto p = prefix_weights(m, d.data, i);
      RC_ASSERT(p.size() == static_cast<std::size_t>(H));
      double literal = 1.0;
      for (int t = 0; t < H; ++t) {
        literal *= m.at(t, d.data.state(i, t));
        RC_LOG() << "trajectory " << i << ", t = " << t << "\n";
        ILGAP_RC_NEAR(p[static_cast<std::size_t>(t)], literal, 1e-14 * literal);
      }
    }
  });
}

// The shortcuts of prefix_weights (a factor 1 keeps the weight, a zero product
// stays zero) give exactly the bits of the plain product: with factors in
// {0, 1/2, 3/4, 1} and H < 40 every running product stays normal (≥ 2^-78) or
// is 0, where mantissa · 2^exponent rounds exactly like the plain product, so
// the two must be equal, not just close.
TEST_CASE("eq. t: prefix weights of 0/1 and dyadic factors equal the exact product bit for bit",
          "[property][occupancy][re]") {
  rc::prop("prefix_weights == exact running product", [] {
    const int H = *rc::gen::inRange(1, 40);
    const auto factors = *rc::gen::container<std::vector<double>>(
        static_cast<std::size_t>(H), rc::gen::element(0.0, 0.5, 0.75, 1.0, 1.0, 1.0));
    Membership m(H, 1);
    for (int t = 0; t < H; ++t) m.at(t, 0) = factors[static_cast<std::size_t>(t)];
    const Dataset data(H, std::vector<int>(static_cast<std::size_t>(H), 0),
                       std::vector<int>(static_cast<std::size_t>(H), 0));
    const auto p = prefix_weights(m, data, 0);
    double exact = 1.0;
    for (int t = 0; t < H; ++t) {
      exact *= factors[static_cast<std::size_t>(t)];
      RC_ASSERT(p[static_cast<std::size_t>(t)] == exact);
    }
  });
}
