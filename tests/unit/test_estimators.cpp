// Closed forms from the paper for the tabular estimators and the LP layer.
#include <cmath>

#include <catch2/catch.hpp>

#include "ilgap/errors.hpp"
#include "ilgap/estimators.hpp"
#include "ilgap/instances.hpp"

using namespace ilgap;

namespace {

// A dataset of mm-lower-bound with chosen state counts: `at0[i]`, `at1[i]` are
// trajectory i's states at t = 0 and t = 1 (absorbing afterwards, action 0).
Dataset mm_dataset(int horizon, const std::vector<int>& at0, const std::vector<int>& at1) {
  std::vector<int> states, actions;
  for (std::size_t i = 0; i < at0.size(); ++i)
    for (int t = 0; t < horizon; ++t) {
      states.push_back(t == 0 ? at0[i] : at1[i]);
      actions.push_back(0);
    }
  return Dataset(horizon, states, actions);
}

// N = 100 trajectories satisfying E1-E3 of Lemma 7: state 1 seen `k` ≤ √N times at
// t = 0, and at t = 1 the empirical distribution is (½ − δ, ½ + δ) with δ ≥ 2/√N.
Dataset lemma7_dataset(int horizon, int n, int k, int at1_state0) {
  std::vector<int> at0(static_cast<std::size_t>(n), 0), at1(static_cast<std::size_t>(n), 1);
  for (int i = 0; i < k; ++i) at0[static_cast<std::size_t>(i)] = 1;
  // Spread the t = 1 visits of state 0 so that both t = 0 states reach it.
  for (int i = 0; i < at1_state0; ++i)
    at1[static_cast<std::size_t>(n - 1 - i * (n / at1_state0))] = 0;
  return mm_dataset(horizon, at0, at1);
}

struct Solved {
  TabularMDP mdp;
  ExpertReference expert;
  Estimate result;
};

Solved solve(const InstanceSpec& spec, const Dataset& data, Algorithm algorithm,
             EstimatorOptions options = {}) {
  TabularMDP mdp = build_mdp(spec);
  ExpertReference expert = expert_reference(mdp);
  TvMatchingLp lp(mdp);
  Estimate result = estimate(algorithm, mdp, expert, data, options, lp);
  return {std::move(mdp), std::move(expert), std::move(result)};
}

}  // namespace

TEST_CASE("occupancy measures sum to one at every step", "[occupancy]") {
  for (std::uint64_t seed = 0; seed < 20; ++seed) {
    const TabularMDP mdp = build_mdp(
        random_instance({.n = 10, .horizon = 7, .states = 5, .actions = 3, .seed = seed}, 2));
    Rng rng(seed);
    Policy policy(mdp.horizon(), mdp.states(), mdp.actions());
    for (int t = 0; t < mdp.horizon(); ++t) {
      for (int s = 0; s < mdp.states(); ++s)
        for (int a = 0; a < mdp.actions(); ++a) policy(t, s, a) = uniform01(rng) + 1e-3;
      policy.at(t).array().colwise() /= policy.at(t).rowwise().sum().array();
    }
    const Occupancy d = occupancy(mdp, policy);
    for (int t = 0; t < mdp.horizon(); ++t) REQUIRE(d.at(t).sum() == Approx(1.0).margin(1e-12));
  }
}

TEST_CASE("backward induction is optimal on bc-lower-bound", "[occupancy]") {
  const TabularMDP mdp = build_mdp(bc_lower_bound({.n = 50, .horizon = 9, .seed = 3}));
  std::vector<Eigen::MatrixXd> reward;
  for (int t = 0; t < mdp.horizon(); ++t) reward.push_back(mdp.reward(t));
  const OptimalPlan plan = backward_induction(mdp, reward);
  // Every step can earn 1 by playing the good action, and nothing earns more.
  CHECK(plan.value == Approx(mdp.horizon()).epsilon(1e-12));
  CHECK(value(mdp, plan.policy) == Approx(plan.value).epsilon(1e-12));
  const Policy uniform_bc = behavioural_cloning(mdp, Dataset(mdp.horizon(), {}, {}), {});
  CHECK(value(mdp, uniform_bc) < plan.value - 0.5);
}

TEST_CASE("MM deviates at state 1 under E1-E3 and loses exactly (H-1)/(2 sqrt N)", "[mm][lemma9]") {
  const int n = 100;
  for (const int horizon : {4, 8, 20}) {
    // k = 5 ≤ √N visits of state 1 at t = 0; 25 of 100 at state 0 at t = 1 (δ = 0.25 ≥ 0.2).
    const Dataset data = lemma7_dataset(horizon, n, 5, 25);
    const auto solved = solve(mm_lower_bound({.n = n, .horizon = horizon}), data, Algorithm::mm);
    const Policy& pi = solved.result.policy;
    INFO("H = " << horizon);
    // Lemma 9: p = π_0(a_1 | s_2) = 0, i.e. our action 1 at state 1 with probability 1.
    CHECK(pi(0, 1, 1) == Approx(1.0).margin(1e-9));
    // Lemma 8: from t = 1 on, MM matches the data's state marginals (its
    // policy there need not be unique, see docs/properties.md).
    const Eigen::VectorXd deviated = solved.result.occupancy.state_marginal(horizon - 1);
    CHECK(deviated(1) == Approx(0.5 + 0.5 / std::sqrt(n)).epsilon(1e-12));
    CHECK(solved.result.gap == Approx((horizon - 1) / (2.0 * std::sqrt(n))).epsilon(1e-9));
    CHECK(*solved.result.certificate_residual <= kCertificateTolerance);
  }
}

TEST_CASE("MM follows the expert when the data is balanced", "[mm]") {
  // δ = 0 violates E3: the empirical t = 1 distribution is exactly uniform.
  const Dataset data = lemma7_dataset(8, 100, 10, 50);
  const auto solved = solve(mm_lower_bound({.n = 100, .horizon = 8}), data, Algorithm::mm);
  CHECK(solved.result.policy(0, 1, 0) == Approx(1.0).margin(1e-9));
  CHECK(solved.result.gap == Approx(0.0).margin(1e-12));
}

TEST_CASE("RE recovers the expert when D1 visits every state at every step", "[re]") {
  const int n = 100, horizon = 12;
  // D1 = the first 50 trajectories; both states appear at t = 0 and t = 1 in D1.
  const Dataset data = lemma7_dataset(horizon, n, 5, 25);
  const auto solved = solve(mm_lower_bound({.n = n, .horizon = horizon}), data, Algorithm::re);
  CHECK(solved.result.gap == Approx(0.0).margin(1e-12));
  CHECK(solved.result.worst_case_gap == Approx(0.0).margin(1e-9));
  CHECK(*solved.result.estimation_error == Approx(0.0).margin(1e-12));
  // The same data makes MM deviate.
  const auto mm = solve(mm_lower_bound({.n = n, .horizon = horizon}), data, Algorithm::mm);
  CHECK(mm.result.gap > 0.1);
}

TEST_CASE("BC plays the observed action where seen and uniform elsewhere", "[bc]") {
  const TabularMDP mdp = build_mdp(fig3({.horizon = 3, .states = 4, .actions = 3}));
  const Dataset data(3, {0, 1, 2}, {0, 0, 0});
  const Policy uniform = behavioural_cloning(mdp, data, {});
  CHECK(uniform(0, 0, 0) == 1.0);
  CHECK(uniform(1, 1, 0) == 1.0);
  CHECK(uniform(0, 1, 1) == Approx(1.0 / 3));
  const Policy fixed = behavioural_cloning(mdp, data, {.fixed_action = 2});
  CHECK(fixed(0, 1, 2) == 1.0);
  CHECK(fixed(2, 2, 0) == 1.0);
}

TEST_CASE("inclusive prefix weights and the RE split", "[re]") {
  Membership m(3, 2);
  m.at(0, 0) = 1.0;
  m.at(1, 1) = 0.5;
  m.at(2, 0) = 1.0;
  const Dataset data(3, {0, 1, 0, 0, 0, 0}, {0, 0, 0, 0, 0, 0});
  const auto w = prefix_weights(m, data, 0);
  CHECK(w == std::vector<double>{1.0, 0.5, 0.5});
  CHECK(prefix_weights(m, data, 1) == std::vector<double>{1.0, 0.0, 0.0});
  CHECK(split_size(2, 0.5) == 1);
  CHECK(split_size(7, 0.5) == 3);
  CHECK(split_size(10, 0.01) == 1);
  CHECK(split_size(10, 0.99) == 9);
  CHECK_THROWS_AS(split_size(1, 0.5), InputError);
}

TEST_CASE("the finite-N_rep replay term concentrates on the exact one", "[re]") {
  const TabularMDP mdp =
      build_mdp(random_instance({.horizon = 5, .states = 4, .actions = 2, .seed = 11}));
  Rng data_rng(5);
  const Dataset d1 = sample_dataset(mdp, 6, data_rng);
  const Membership m = tabular_membership(mdp, d1);
  const Policy bc = behavioural_cloning(mdp, d1, {});
  const Occupancy exact = replay_term_exact(mdp, bc, m);
  Rng rng(17);
  const int rollouts = 40000;
  const Occupancy sampled = replay_term_sampled(mdp, bc, m, rollouts, rng);
  // Each entry is a mean of K bounded variables with variance ≤ 1/4: five
  // standard errors (0.0125) bound every one of the 40 entries except with
  // probability below 40 · 6e-7.
  for (int t = 0; t < mdp.horizon(); ++t)
    CHECK((sampled.at(t) - exact.at(t)).cwiseAbs().maxCoeff() < 5 * 0.5 / std::sqrt(rollouts));
}

TEST_CASE("the MM LP is certified and beats the expert and random policies", "[lp]") {
  for (std::uint64_t seed = 0; seed < 25; ++seed) {
    const InstanceSpec spec = random_instance(
        {.horizon = 6, .states = 4, .actions = 3, .seed = seed}, static_cast<int>(seed % 3));
    const TabularMDP mdp = build_mdp(spec);
    Rng rng(seed + 100);
    const Dataset data = sample_dataset(mdp, 8, rng);
    const auto solved = solve(spec, data, Algorithm::mm);
    const Occupancy empirical = empirical_occupancy(mdp, data);
    INFO("seed " << seed);
    CHECK(*solved.result.certificate_residual <= kCertificateTolerance);
    CHECK(*solved.result.objective <=
          summed_total_variation(solved.expert.occupancy, empirical) + 1e-9);
    Policy random_policy(mdp.horizon(), mdp.states(), mdp.actions());
    for (int t = 0; t < mdp.horizon(); ++t)
      for (int s = 0; s < mdp.states(); ++s)
        random_policy(t, s, static_cast<int>(uniform01(rng) * mdp.actions())) = 1.0;
    CHECK(*solved.result.objective <=
          summed_total_variation(occupancy(mdp, random_policy), empirical) + 1e-9);
  }
}
