// re-lower-bound (docs/re-lower-bound.md): structure, closed-form values, and
// the mechanism of the derivation on hand-made datasets: the sign of D2's
// error on the sinks decides whether replay estimation's learner deviates.

#include <catch2/catch.hpp>

#include <cmath>
#include <vector>

#include "ilgap/errors.hpp"
#include "ilgap/estimators.hpp"
#include "ilgap/instances.hpp"
#include "ilgap/occupancy.hpp"
#include "ilgap/rng.hpp"

namespace {

using Catch::Matchers::Contains;

constexpr int kCommon = 0, kRare = 1, kGood = 2, kBad = 3;

ilgap::InstanceParameters params(int n, int horizon, int states = 0, int actions = 0) {
  ilgap::InstanceParameters p;
  p.n = n;
  p.horizon = horizon;
  p.states = states;
  p.actions = actions;
  return p;
}

double probability(const ilgap::TabularMDP& mdp, int s, int a, int next) {
  double total = 0.0;
  for (const auto& succ : mdp.transitions(0).successors(s, a))
    if (succ.state == next) total += succ.probability;
  return total;
}

// J(π^E) = Σ_t ½(1 − (1 − p)^t) = ½(H − (1 − (1 − p)^H)/p): the sinks hold
// 1 − (1 − p)^t at step t, half of it in the good one.
double expert_value(double p, int horizon) {
  return 0.5 * (horizon - (1.0 - std::pow(1.0 - p, horizon)) / p);
}

// The dataset of the mechanism tests (N = 4, H = 6): D1 = trajectories 0, 1
// stay at the common state, so the rare state is unseen at every t; in D2,
// trajectory 2 visits the rare state at t = 1 and then sits in `sink`;
// trajectory 3 stays common.
ilgap::Dataset leaver_dataset(int sink) {
  const int horizon = 6;
  std::vector<int> states, actions;
  for (int i = 0; i < 4; ++i)
    for (int t = 0; t < horizon; ++t) {
      states.push_back(i == 2 && t == 1 ? kRare : i == 2 && t > 1 ? sink : kCommon);
      actions.push_back(0);
    }
  return ilgap::Dataset(horizon, states, actions);
}

}  // namespace

TEST_CASE("re-lower-bound has the structure of docs/re-lower-bound.md", "[instances]") {
  for (const int n : {1, 10, 1000})
    for (const int horizon : {3, 8}) {
      INFO("N=" << n << " H=" << horizon);
      const auto spec = ilgap::re_lower_bound(params(n, horizon));
      CHECK(spec.transitions.size() == 1);  // stationary
      const auto mdp = ilgap::build_mdp(spec);
      const double p = 2.0 / (n + 2.0);
      CHECK(mdp.initial()(kRare) == p);
      CHECK(mdp.initial()(kCommon) == Approx(1.0 - p).margin(1e-15));
      for (int a = 0; a < 2; ++a) {
        CHECK(probability(mdp, kCommon, a, kRare) == p);
        CHECK(probability(mdp, kGood, a, kGood) == 1.0);
        CHECK(probability(mdp, kBad, a, kBad) == 1.0);
      }
      CHECK(probability(mdp, kRare, 0, kGood) == 0.5);
      CHECK(probability(mdp, kRare, 0, kBad) == 0.5);
      CHECK(probability(mdp, kRare, 1, kBad) == 1.0);
      for (int t = 0; t < horizon; ++t)
        for (int s = 0; s < 4; ++s) {
          CHECK(mdp.expert_action(t, s) == 0);
          CHECK(mdp.reward(t)(s, 0) == (s == kGood ? 1.0 : 0.0));
          CHECK(mdp.reward(t)(s, 1) == (s == kGood ? 1.0 : 0.0));
        }
      // Absolute margin: the closed form cancels (1 − (1 − p)^H)/p for small p.
      CHECK(ilgap::value(mdp, ilgap::expert_policy(mdp)) ==
            Approx(expert_value(p, horizon)).margin(1e-12));
      // Action 1 at the rare state at step t alone moves ½·p(1 − p)^t from the
      // good sink to the bad one for the H − 1 − t steps that follow.
      for (int t = 0; t < horizon; ++t) {
        auto deviating = ilgap::expert_policy(mdp);
        deviating.at(t)(kRare, 0) = 0.0;
        deviating.at(t)(kRare, 1) = 1.0;
        CHECK(ilgap::value(mdp, ilgap::expert_policy(mdp)) - ilgap::value(mdp, deviating) ==
              Approx(0.5 * p * std::pow(1.0 - p, t) * (horizon - 1 - t)).margin(1e-12));
      }
    }
  // k = S − 3 rare states of mass 2/(N + 2k) each.
  const auto wide = ilgap::build_mdp(ilgap::re_lower_bound(params(20, 5, 6)));
  for (int r = 1; r <= 3; ++r) CHECK(wide.initial()(r) == Approx(2.0 / 26.0).epsilon(1e-15));
  CHECK(probability(wide, 3, 1, 5) == 1.0);
}

TEST_CASE("re-lower-bound rejects parameters it cannot take", "[instances]") {
  CHECK_THROWS_WITH(ilgap::re_lower_bound(params(10, 2)), Contains("horizon = 2"));
  CHECK_THROWS_WITH(ilgap::re_lower_bound(params(10, 5, 3)), Contains("states = 3"));
  CHECK_THROWS_WITH(ilgap::re_lower_bound(params(10, 5, 4, 3)), Contains("actions = 3"));
  CHECK_THROWS_WITH(ilgap::re_lower_bound(params(0, 5)), Contains("n = 0"));
}

// The derivation's mechanism. The rare state is unseen in D1 at every t, so
// the target there is D2's count, and D2's one leaver is the whole estimate of
// the sinks' mass from t = 2 on. When it sits in the bad sink, the target
// over-counts the bad sink and under-counts the good one: sending rare mass to
// the bad sink with action 1 costs at most its mass at that step and removes
// error at every later step, so the LP's optimum deviates (its objective is
// below the expert policy's, the estimation error) and loses reward. When the
// leaver sits in the good sink, any mass sent to the bad sink only adds error:
// the expert's policy is optimal and the gap is 0. (The amount moved depends
// on the whole target, not only on the sign; docs/re-lower-bound.md.)
TEST_CASE("D2's error on the sinks decides RE's action at the rare state", "[estimators]") {
  const auto mdp = ilgap::build_mdp(ilgap::re_lower_bound(params(4, 6)));
  const auto expert = ilgap::expert_reference(mdp);
  ilgap::TvMatchingLp lp(mdp);
  const auto to_bad =
      ilgap::estimate(ilgap::Algorithm::re, mdp, expert, leaver_dataset(kBad), {}, lp);
  CHECK(*to_bad.objective < *to_bad.estimation_error - 0.05);
  CHECK(to_bad.gap > 0.1);
  const double good_sink = to_bad.occupancy.state_marginal(5)(kGood);
  CHECK(good_sink < expert.occupancy.state_marginal(5)(kGood) - 0.05);
  const auto to_good =
      ilgap::estimate(ilgap::Algorithm::re, mdp, expert, leaver_dataset(kGood), {}, lp);
  CHECK(*to_good.objective == Approx(*to_good.estimation_error).margin(1e-12));
  CHECK(to_good.gap == Approx(0.0).margin(1e-12));
}

// BC plays uniformly at a rare step no trajectory visited (probability
// (1 − p(1 − p)^t)^N), which moves p(1 − p)^t/4 from the good sink to the bad one
// for the H − 1 − t steps left; the losses add, so E[gap_BC] is a finite sum
// (docs/re-lower-bound.md). Checked against 2000 seeded datasets within four
// standard errors of their mean (a false failure has probability < 1e-4).
TEST_CASE("BC's expected gap on re-lower-bound has a closed form", "[estimators]") {
  const int n = 50, horizon = 12, datasets = 2000;
  const auto mdp = ilgap::build_mdp(ilgap::re_lower_bound(params(n, horizon)));
  const auto expert = ilgap::expert_reference(mdp);
  const double p = 2.0 / (n + 2.0);
  double expected = 0.0;
  for (int t = 0; t + 1 < horizon; ++t) {
    const double rare = p * std::pow(1.0 - p, t);
    expected += std::pow(1.0 - rare, n) * rare / 4.0 * (horizon - 1 - t);
  }
  ilgap::Rng rng(20261213);
  ilgap::TvMatchingLp lp(mdp);
  double sum = 0.0, squares = 0.0;
  for (int k = 0; k < datasets; ++k) {
    const auto data = ilgap::sample_dataset(mdp, n, rng);
    const double gap = ilgap::estimate(ilgap::Algorithm::bc, mdp, expert, data, {}, lp).gap;
    sum += gap;
    squares += gap * gap;
  }
  const double mean = sum / datasets;
  const double standard_error = std::sqrt((squares / datasets - mean * mean) / (datasets - 1));
  INFO("mean " << mean << " ± " << standard_error << ", closed form " << expected);
  CHECK(std::abs(mean - expected) < 4.0 * standard_error);
}
