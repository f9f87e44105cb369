// Theorem tvlb's instance (Fig. mm-lowerbound): Lemma 8, Lemma 9 and the gap
// lemma after it. Paper s_1, s_2, a_1, a_2 and t = 1, 2 are our 0, 1, 0, 1 and
// t = 0, 1; the paper's p = π_1(a_1 | s_2) is our π_0(0 | 1).
#include <rapidcheck/catch.h>

#include "checks.hpp"
#include "generators.hpp"

using namespace ilgap;
using namespace ilgap::prop;

namespace {

constexpr double kExact = 1e-12;

// TV(d_t^π(·,·), d_t^D(·,·)) and TV(d_1^π(·), d_1^D(·)).
double state_action_tv(const Occupancy& pi, const Occupancy& data, int t) {
  return total_variation(pi.at(t), data.at(t));
}
double state_tv(const Occupancy& pi, const Occupancy& data, int t) {
  return total_variation(pi.state_marginal(t), data.state_marginal(t));
}

// eq. minimizer: (i) + (ii) as a function of p, with δ' = d_1^D(s_2), δ of E3.
double minimizer_objective(double p, double n, int horizon, double delta_prime, double delta) {
  const double root = std::sqrt(n);
  return std::abs(p / root - delta_prime) + (1.0 - p) / root +
         (horizon - 1) * (std::abs(p / (2 * root) + delta - 1.0 / (2 * root)) +
                          std::abs(1.0 / (2 * root) - delta - p / (2 * root)));
}

// A policy that plays the expert's action 0 at t = 0 and, for t ≥ 1, at each
// state either the expert's action or a random stochastic row.
Policy expert_or_random_after_zero(int horizon) {
  Policy policy = pick_policy(horizon, 2, 2);
  policy.at(0) << 1.0, 0.0, 1.0, 0.0;
  for (int t = 1; t < horizon; ++t)
    for (int s = 0; s < 2; ++s)
      if (*rc::gen::arbitrary<bool>()) policy.at(t).row(s) << 1.0, 0.0;
  return policy;
}

}  // namespace

// Lemma 8, eq. 1231200: for every t ≥ 1 (the paper's t ≥ 2), any policy π and any
// expert dataset of mm-lower-bound, TV(d_t^π(·,·), d_t^D(·,·)) ≥ TV(d_1^π(·), d_1^D(·)).
TEST_CASE("Lemma 8: TV(d_t^pi, d_t^D) >= TV(d_1^pi(.), d_1^D(.)) on mm-lower-bound for t >= 1",
          "[property][lower-bound][lemma8]") {
  rc::prop("random policies, sampled data", [] {
    const PaperInstance instance = *mm_lower_bound_instance();
    const TabularMDP mdp = build_mdp(instance.spec);
    const Policy policy = *stochastic_policy(mdp.horizon(), 2, 2);
    const int n = *rc::gen::inRange(1, 401);
    const auto seed = *rc::gen::arbitrary<std::uint64_t>();
    RC_LOG() << "N = " << n << ", seed = " << seed << "\n";
    const Occupancy data = empirical_occupancy(mdp, sample_expert_data(mdp, n, seed));
    const Occupancy pi = occupancy(mdp, policy);
    for (int t = 1; t < mdp.horizon(); ++t)
      ILGAP_RC_LE(state_tv(pi, data, 1), state_action_tv(pi, data, t), kExact);
  });
}

// Lemma 8's equality case, exactly. The proof's step (ii) is the triangle
// inequality |x − y| ≤ x(1 − p) + |xp − y| with x = d_1^π(s), y = d_1^D(s),
// p = π_t(a*|s); its slack is 2 min(x(1 − p), (y − xp)^+), so
//   TV(d_t^π, d_t^D) − TV(d_1^π(·), d_1^D(·)) = Σ_s min(x_s(1 − p_s), (y_s − x_s p_s)^+).
// Hence equality holds if π_t = π^E_t (the paper's "if"), but NOT only then:
// a state with more learner than data mass (x_s p_s ≥ y_s) tolerates p_s < 1.
// The paper's "only if" is false as stated (see the fixed counter-example
// below); this property checks the exact slack under E1–E3.
TEST_CASE(
    "Lemma 8: under E1-E3 the slack of eq. 1231200 is sum_s min(x_s(1-p_s), (y_s - x_s p_s)^+), "
    "equality if pi_t = pi^E_t",
    "[property][lower-bound][lemma8]") {
  rc::prop("exact slack, and equality for expert rows", [] {
    const LemmaSevenData d = *lemma7_data();
    const TabularMDP mdp = build_mdp(mm_lower_bound({.n = d.n, .horizon = d.horizon}));
    check_dataset_fits(mdp, d.data);
    const Policy policy =
        *rc::gen::oneOf(stochastic_policy(d.horizon, 2, 2),
                        rc::gen::exec([h = d.horizon] { return expert_or_random_after_zero(h); }));
    const Occupancy data = empirical_occupancy(mdp, d.data);
    const Occupancy pi = occupancy(mdp, policy);
    for (int s = 0; s < 2; ++s) RC_ASSERT(data.state_marginal(1)(s) > 0.0);  // E1
    for (int t = 1; t < d.horizon; ++t) {
      double slack = 0.0;
      bool expert_rows = true;
      for (int s = 0; s < 2; ++s) {
        const double x = pi.state_marginal(1)(s), y = data.state_marginal(1)(s);
        const double p = policy(t, s, 0);
        slack += std::min(x * (1.0 - p), std::max(0.0, y - x * p));
        expert_rows = expert_rows && p == 1.0;
      }
      const double difference = state_action_tv(pi, data, t) - state_tv(pi, data, 1);
      RC_LOG() << "t = " << t << "\n";
      ILGAP_RC_NEAR(difference, slack, kExact);
      if (expert_rows) ILGAP_RC_NEAR(difference, 0.0, kExact);
    }
  });
}

// Counter-example to the "only if" of Lemma 8 as printed: N = 100, H = 4, E1–E3
// hold (k = 5, m = 25: d_1^D = (1/4, 3/4)); π plays the expert at t = 0 and at
// t ≥ 1 plays a_1 with probability 1/2 at s_1 (our state 0). Then
// x = (1/2, 1/2), x_0 p_0 = 1/4 = y_0, and both sides of eq. 1231200 equal 1/4.
TEST_CASE("Lemma 8: the 'only if' of the equality case fails as printed (fixed counter-example)",
          "[lower-bound][lemma8]") {
  const TabularMDP mdp = build_mdp(mm_lower_bound({.n = 100, .horizon = 4}));
  const Dataset data = lemma7_dataset(4, 100, 5, 25, 0);
  Policy policy = expert_policy(mdp);
  for (int t = 1; t < 4; ++t) policy.at(t).row(0) << 0.5, 0.5;
  const Occupancy d = empirical_occupancy(mdp, data), pi = occupancy(mdp, policy);
  for (int t = 1; t < 4; ++t) {
    CHECK(state_action_tv(pi, d, t) == Approx(0.25).margin(1e-15));
    CHECK(state_tv(pi, d, 1) == Approx(0.25).margin(1e-15));
  }
  CHECK(policy(1, 0, 0) != 1.0);  // π_t ≠ π^E_t, yet equality
}

// Lemma 9: under E2 ∩ E3 (δ' ≤ 1/√N, δ ≥ 2/√N) and H ≥ 4, p = 0 is the unique
// minimiser of eq. minimizer on [0, 1]: on a grid of 1001 points p = 0 is
// strictly below every other point. δ', δ are drawn freely in their ranges.
TEST_CASE("Lemma 9: p = 0 is the unique minimiser of eq. minimizer under E2, E3 and H >= 4",
          "[property][lower-bound][lemma9]") {
  rc::prop("grid search", [] {
    const int n = *rc::gen::inRange(16, 10001);
    const int horizon = *rc::gen::inRange(4, 101);
    const double root = std::sqrt(static_cast<double>(n));
    const double delta_prime = (1.0 / root) * *unit_interval();
    const double delta = 2.0 / root + (0.5 - 2.0 / root) * *unit_interval();
    RC_LOG() << "delta' = " << delta_prime << ", delta = " << delta << "\n";
    const double at_zero = minimizer_objective(0.0, n, horizon, delta_prime, delta);
    for (int i = 1; i <= 1000; ++i) {
      const double p = i / 1000.0;
      const double value = minimizer_objective(p, n, horizon, delta_prime, delta);
      if (!(value > at_zero))
        RC_FAIL(fmt::format("F({}) = {:.17g} is not above F(0) = {:.17g}", p, value, at_zero));
    }
  });
  // H ≥ 4 is needed: at H = 3 the slope of (i) + (ii) is 0 on [0, δ'√N], so the
  // minimiser is not unique whenever δ' > 0.
  rc::prop("H = 3: F is flat on [0, delta' sqrt N]", [] {
    const int n = *rc::gen::inRange(16, 10001);
    const double root = std::sqrt(static_cast<double>(n));
    const double delta_prime = (1.0 / root) * *unit_interval();
    const double delta = 2.0 / root + (0.5 - 2.0 / root) * *unit_interval();
    const double at_zero = minimizer_objective(0.0, n, 3, delta_prime, delta);
    const double p = delta_prime * root * *unit_interval();
    ILGAP_RC_NEAR(minimizer_objective(p, n, 3, delta_prime, delta), at_zero, 1e-12);
  });
}

// Lemma 9 by the LP: on E1–E3 data, MM's π_0(a_2 | s_2) = 1 (our π_0(1 | 1)),
// and the MM objective is ½ (F(0) + |1/√N − δ'|) (eq. minimizer at p = 0, plus
// state s_1's p-independent term at t = 1, in the Σ_t TV convention).
TEST_CASE("Lemma 9 by the LP: MM plays a_2 at s_2 at t = 1 under E1-E3",
          "[property][lower-bound][lemma9][lp]") {
  rc::prop("pi^MM_0(1|1) = 1 and the objective equals eq. minimizer at p = 0", [] {
    const LemmaSevenData d = *lemma7_data();
    const TabularMDP mdp = build_mdp(mm_lower_bound({.n = d.n, .horizon = d.horizon}));
    const ExpertReference expert = expert_reference(mdp);
    TvMatchingLp lp(mdp);
    const Estimate mm = estimate(Algorithm::mm, mdp, expert, d.data, {}, lp);
    ILGAP_RC_NEAR(mm.policy(0, 1, 1), 1.0, 1e-9);
    const double root = std::sqrt(static_cast<double>(d.n));
    const double expected =
        0.5 * (minimizer_objective(0.0, d.n, d.horizon, d.delta_prime(), d.delta()) +
               std::abs(1.0 / root - d.delta_prime()));
    ILGAP_RC_NEAR(*mm.objective, expected, 1e-9);
  });
}

// The gap lemma after Lemma 9: under E1–E3, J(π^E) − J(π^MM) = (H − 1)/(2√N)
// exactly. (The paper prints H/(2√N), but eq. reward pays nothing at t = 1, so
// H − 1 steps carry the reward; tests/unit agrees.)
TEST_CASE("gap lemma after Lemma 9: under E1-E3 the MM gap is exactly (H - 1)/(2 sqrt N)",
          "[property][lower-bound][lemma9]") {
  rc::prop("exact gap", [] {
    const LemmaSevenData d = *lemma7_data();
    const TabularMDP mdp = build_mdp(mm_lower_bound({.n = d.n, .horizon = d.horizon}));
    const ExpertReference expert = expert_reference(mdp);
    TvMatchingLp lp(mdp);
    const Estimate mm = estimate(Algorithm::mm, mdp, expert, d.data, {}, lp);
    ILGAP_RC_NEAR(mm.gap, (d.horizon - 1) / (2.0 * std::sqrt(static_cast<double>(d.n))), 1e-9);
  });
}
