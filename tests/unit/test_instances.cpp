// The paper's tabular instances (instances/): structure, exact expert values
// in closed form, parameter validation and seeding. See docs/instances.md.

#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <map>
#include <string>
#include <tuple>
#include <vector>

#include "../support/run.hpp"
#include "ilgap/claims.hpp"
#include "ilgap/csv.hpp"
#include "ilgap/errors.hpp"
#include "ilgap/instances.hpp"
#include "ilgap/mdp.hpp"
#include "ilgap/occupancy.hpp"

namespace {

using ilgap::InstanceParameters;
using ilgap::InstanceSpec;
using ilgap::TabularMDP;

InstanceParameters params(int n, int horizon, int states = 0, int actions = 0,
                          std::uint64_t seed = 0) {
  InstanceParameters p;
  p.n = n;
  p.horizon = horizon;
  p.states = states;
  p.actions = actions;
  p.seed = seed;
  return p;
}

// P_t(next | s, a) read from the built kernel (0 when not listed).
double probability(const TabularMDP& mdp, int t, int s, int a, int next) {
  double total = 0.0;
  for (const auto& succ : mdp.transitions(t).successors(s, a))
    if (succ.state == next) total += succ.probability;
  return total;
}

double row_sum(const TabularMDP& mdp, int t, int s, int a) {
  double total = 0.0;
  for (const auto& succ : mdp.transitions(t).successors(s, a)) total += succ.probability;
  return total;
}

double expert_value(const TabularMDP& mdp) { return ilgap::value(mdp, ilgap::expert_policy(mdp)); }

// The InputError message thrown by `build`, or "" if nothing was thrown.
template <class Build>
std::string input_error(Build build) {
  try {
    (void)build();
  } catch (const ilgap::InputError& error) {
    return error.what();
  }
  return "";
}

bool same_spec(const InstanceSpec& x, const InstanceSpec& y) {
  if (x.name != y.name || x.horizon != y.horizon || x.states != y.states ||
      x.actions != y.actions || x.initial != y.initial || x.expert != y.expert ||
      x.parameters != y.parameters || x.transitions.size() != y.transitions.size() ||
      x.rewards.size() != y.rewards.size())
    return false;
  for (std::size_t t = 0; t < x.transitions.size(); ++t) {
    if (x.transitions[t].size() != y.transitions[t].size()) return false;
    for (std::size_t k = 0; k < x.transitions[t].size(); ++k) {
      const auto &e = x.transitions[t][k], &f = y.transitions[t][k];
      if (e.state != f.state || e.action != f.action || e.next_state != f.next_state ||
          e.probability != f.probability)
        return false;
    }
  }
  for (std::size_t t = 0; t < x.rewards.size(); ++t) {
    if (x.rewards[t].size() != y.rewards[t].size()) return false;
    for (std::size_t k = 0; k < x.rewards[t].size(); ++k) {
      const auto &e = x.rewards[t][k], &f = y.rewards[t][k];
      if (e.state != f.state || e.action != f.action || e.reward != f.reward) return false;
    }
  }
  return true;
}

}  // namespace

TEST_CASE("every instance passes build_mdp over a range of parameters", "[instances]") {
  for (const int n : {1, 2, 7, 100, 12345})
    for (const int horizon : {4, 5, 20}) {
      CHECK_NOTHROW(ilgap::build_mdp(ilgap::mm_lower_bound(params(n, horizon))));
      CHECK_NOTHROW(ilgap::build_mdp(ilgap::mm_lower_bound(params(n, horizon, 2, 2))));
    }
  for (const int states : {2, 3, 6, 12})
    for (const int actions : {2, 3, 5})
      for (const int n : {std::max(1, states - 2), 100})
        for (const int horizon : {1, 2, 7})
          for (const std::uint64_t seed : {0ULL, 1ULL, 42ULL}) {
            INFO("S=" << states << " A=" << actions << " N=" << n << " H=" << horizon
                      << " seed=" << seed);
            const auto p = params(n, horizon, states, actions, seed);
            CHECK_NOTHROW(ilgap::build_mdp(ilgap::bc_lower_bound(p)));
            CHECK_NOTHROW(ilgap::build_mdp(ilgap::fig3(p)));
            if (horizon >= 4)
              CHECK_NOTHROW(ilgap::build_mdp(ilgap::mixture(params(n, horizon, states, 2, seed))));
          }
  for (const int horizon : {1, 2, 9})
    CHECK_NOTHROW(ilgap::build_mdp(ilgap::fig2(params(5, horizon))));
  for (const int states : {1, 2, 4, 9})
    for (const int actions : {1, 3})
      for (const int horizon : {1, 2, 6})
        for (const int successors : {0, 1, states})
          for (const std::uint64_t seed : {0ULL, 7ULL}) {
            INFO("S=" << states << " A=" << actions << " H=" << horizon
                      << " successors=" << successors << " seed=" << seed);
            CHECK_NOTHROW(ilgap::build_mdp(
                ilgap::random_instance(params(1, horizon, states, actions, seed), successors)));
          }
  for (const auto& name : ilgap::instance_names()) {
    INFO(name);
    const auto spec = ilgap::make_instance(name, params(100, 10));
    CHECK(spec.name == name);
    CHECK_NOTHROW(ilgap::build_mdp(spec));
  }
}

TEST_CASE("mm-lower-bound has the structure of Fig. mm-lowerbound", "[instances]") {
  for (const int n : {1, 4, 100, 10007})
    for (const int horizon : {4, 11}) {
      INFO("N=" << n << " H=" << horizon);
      const auto spec = ilgap::mm_lower_bound(params(n, horizon));
      // Non-stationary kernel (P_0 differs), per-step rewards, shared expert.
      CHECK(spec.transitions.size() == static_cast<std::size_t>(horizon - 1));
      CHECK(spec.rewards.size() == static_cast<std::size_t>(horizon));
      CHECK(spec.expert.size() == 1);
      CHECK(spec.parameters.at("n") == n);
      CHECK(spec.parameters.at("horizon") == horizon);
      const auto mdp = ilgap::build_mdp(spec);
      REQUIRE(mdp.states() == 2);
      REQUIRE(mdp.actions() == 2);
      const double root = std::sqrt(static_cast<double>(n));
      CHECK(mdp.initial()(0) == Approx(1.0 - 1.0 / root).margin(1e-15));
      CHECK(mdp.initial()(1) == Approx(1.0 / root).margin(1e-15));
      // t = 0: (0,0), (0,1), (1,0) go to Unif{0,1}; (1,1) stays at 1.
      for (const auto& [s, a] : std::vector<std::pair<int, int>>{{0, 0}, {0, 1}, {1, 0}}) {
        CHECK(probability(mdp, 0, s, a, 0) == 0.5);
        CHECK(probability(mdp, 0, s, a, 1) == 0.5);
      }
      CHECK(probability(mdp, 0, 1, 1, 1) == 1.0);
      CHECK(mdp.transitions(0).successors(1, 1).size() == 1);
      // t ≥ 1: absorbing under every action.
      for (int t = 1; t + 1 < horizon; ++t)
        for (int s = 0; s < 2; ++s)
          for (int a = 0; a < 2; ++a) CHECK(probability(mdp, t, s, a, s) == 1.0);
      // eq. reward: 0 at t = 0; 1 at state 0 (any action) from t = 1.
      CHECK(mdp.reward(0).isZero());
      for (int t = 1; t < horizon; ++t) {
        CHECK(mdp.reward(t)(0, 0) == 1.0);
        CHECK(mdp.reward(t)(0, 1) == 1.0);
        CHECK(mdp.reward(t)(1, 0) == 0.0);
        CHECK(mdp.reward(t)(1, 1) == 0.0);
      }
      for (int t = 0; t < horizon; ++t)
        for (int s = 0; s < 2; ++s) CHECK(mdp.expert_action(t, s) == 0);
    }
}

TEST_CASE("mm-lower-bound: expert value (H-1)/2 and the deviation's gap (H-1)/(2 sqrt N)",
          "[instances]") {
  for (const int n : {1, 9, 100, 2500})
    for (const int horizon : {4, 5, 20, 101}) {
      INFO("N=" << n << " H=" << horizon);
      const auto mdp = ilgap::build_mdp(ilgap::mm_lower_bound(params(n, horizon)));
      const double expert = expert_value(mdp);
      CHECK(expert == Approx((horizon - 1) / 2.0).margin(1e-12));
      // π^MM under events E1–E3 (Lemma 9): the expert except action 1 at state 1, t = 0.
      std::vector<std::vector<int>> choice(static_cast<std::size_t>(horizon), {0, 0});
      choice[0][1] = 1;
      const double deviating =
          ilgap::value(mdp, ilgap::Policy::deterministic(horizon, 2, 2, choice));
      CHECK(expert - deviating ==
            Approx((horizon - 1) / (2.0 * std::sqrt(static_cast<double>(n)))).margin(1e-12));
    }
}

TEST_CASE("bc-lower-bound has the structure of Theorem bclb", "[instances]") {
  for (const int states : {2, 3, 6, 10})
    for (const int actions : {2, 4})
      for (const int n : {std::max(1, states - 2), 50})
        for (const std::uint64_t seed : {0ULL, 3ULL}) {
          const int horizon = 6;
          INFO("S=" << states << " A=" << actions << " N=" << n << " seed=" << seed);
          const auto spec = ilgap::bc_lower_bound(params(n, horizon, states, actions, seed));
          CHECK(spec.transitions.size() == static_cast<std::size_t>(horizon - 1));
          CHECK(spec.rewards.size() == static_cast<std::size_t>(horizon));
          CHECK(spec.expert.size() == static_cast<std::size_t>(horizon));
          const auto mdp = ilgap::build_mdp(spec);
          const int bad = states - 1;
          // ρ(s) = 1/(N+1) for s ≤ S−3, ρ(S−2) = 1 − (S−2)/(N+1), ρ(bad) = 0.
          for (int s = 0; s + 2 < states; ++s)
            CHECK(mdp.initial()(s) == Approx(1.0 / (n + 1)).margin(1e-15));
          CHECK(mdp.initial()(states - 2) ==
                Approx(1.0 - (states - 2.0) / (n + 1.0)).margin(1e-15));
          CHECK(mdp.initial()(bad) == 0.0);
          for (int t = 0; t < horizon; ++t) {
            for (int a = 0; a < actions; ++a) {
              CHECK(mdp.reward(t)(bad, a) == 0.0);
              if (t + 1 < horizon) CHECK(probability(mdp, t, bad, a, bad) == 1.0);
            }
            CHECK(mdp.expert_action(t, bad) == 0);
            for (int s = 0; s < bad; ++s) {
              int rewarding = 0, good_action = -1;
              for (int a = 0; a < actions; ++a) {
                const double r = mdp.reward(t)(s, a);
                CHECK((r == 0.0 || r == 1.0));
                if (r == 1.0) {
                  ++rewarding;
                  good_action = a;
                }
              }
              REQUIRE(rewarding == 1);
              CHECK(mdp.expert_action(t, s) == good_action);
              if (t + 1 == horizon) continue;
              for (int a = 0; a < actions; ++a) {
                CHECK(row_sum(mdp, t, s, a) == Approx(1.0).margin(1e-12));
                if (a == good_action) {
                  for (int next = 0; next < states; ++next)
                    CHECK(probability(mdp, t, s, a, next) == mdp.initial()(next));
                } else {
                  CHECK(probability(mdp, t, s, a, bad) == 1.0);
                }
              }
            }
          }
        }
}

TEST_CASE("bc-lower-bound: expert value H, uniform play survives each step w.p. 1/A",
          "[instances]") {
  for (const int actions : {2, 3})
    for (const int horizon : {1, 2, 8, 30}) {
      INFO("A=" << actions << " H=" << horizon);
      const auto mdp = ilgap::build_mdp(ilgap::bc_lower_bound(params(20, horizon, 6, actions, 5)));
      CHECK(expert_value(mdp) == Approx(horizon).margin(1e-12));
      // Uniform play: reward 1/A at step t while still good, P(good at t) = A^{-t},
      // so J = Σ_{t<H} A^{-(t+1)} = (1 − A^{-H}) / (A − 1).
      const double closed = (1.0 - std::pow(actions, -horizon)) / (actions - 1.0);
      CHECK(ilgap::value(mdp, ilgap::Policy::uniform(mdp.horizon(), mdp.states(), mdp.actions())) ==
            Approx(closed).margin(1e-12));
    }
}

TEST_CASE("bc-lower-bound seeds: same seed same spec, different seed different good actions",
          "[instances]") {
  const auto p = params(100, 20, 6, 2, 11);
  auto q = p;
  q.seed = 12;
  const auto a = ilgap::bc_lower_bound(p), b = ilgap::bc_lower_bound(p);
  const auto c = ilgap::bc_lower_bound(q);
  CHECK(same_spec(a, b));
  // 5 good states x 20 steps = 100 fair draws: the chance that two seeds give
  // identical good actions is 2^-100, negligible.
  CHECK(a.expert != c.expert);
  CHECK_FALSE(same_spec(a, c));
  // Both actions occur as good actions (all-equal has probability 2^-99).
  bool saw[2] = {false, false};
  for (int t = 0; t < 20; ++t)
    for (int s = 0; s < 5; ++s)
      saw[a.expert[static_cast<std::size_t>(t)][static_cast<std::size_t>(s)]] = true;
  CHECK((saw[0] && saw[1]));
}

TEST_CASE("mixture is the fair coin of Remark bothbad", "[instances]") {
  for (const int states : {0, 3, 6})
    for (const int horizon : {4, 9})
      for (const int n : {4, 64}) {
        INFO("S_bc=" << states << " H=" << horizon << " N=" << n);
        const auto p = params(n, horizon, states, 0, 21);
        const auto spec = ilgap::mixture(p);
        const auto mm = ilgap::build_mdp(ilgap::mm_lower_bound(params(n, horizon)));
        const auto bc = ilgap::build_mdp(ilgap::bc_lower_bound(params(n, horizon, states, 2, 21)));
        const auto mdp = ilgap::build_mdp(spec);
        const int bc_states = states == 0 ? 6 : states;
        REQUIRE(mdp.states() == 2 + bc_states);
        REQUIRE(mdp.actions() == 2);
        CHECK(mdp.initial().sum() == Approx(1.0).margin(1e-12));
        CHECK(mdp.initial().head(2).sum() == Approx(0.5).margin(1e-12));
        CHECK(mdp.initial().tail(bc_states).sum() == Approx(0.5).margin(1e-12));
        for (int s = 0; s < 2; ++s) CHECK(mdp.initial()(s) == 0.5 * mm.initial()(s));
        for (int s = 0; s < bc_states; ++s) CHECK(mdp.initial()(2 + s) == 0.5 * bc.initial()(s));
        for (int t = 0; t < horizon; ++t) {
          for (int s = 0; s < 2; ++s) CHECK(mdp.expert_action(t, s) == mm.expert_action(t, s));
          for (int s = 0; s < bc_states; ++s) {
            CHECK(mdp.expert_action(t, 2 + s) == bc.expert_action(t, s));
            for (int a = 0; a < 2; ++a) CHECK(mdp.reward(t)(2 + s, a) == bc.reward(t)(s, a));
          }
          if (t + 1 == horizon) continue;
          // No mass crosses between the parts.
          for (int s = 0; s < mdp.states(); ++s)
            for (int a = 0; a < 2; ++a)
              for (const auto& succ : mdp.transitions(t).successors(s, a))
                CHECK((succ.state < 2) == (s < 2));
        }
        // J = ½ (H−1)/2 + ½ H.
        CHECK(expert_value(mdp) == Approx(0.5 * (horizon - 1) / 2.0 + 0.5 * horizon).margin(1e-12));
        CHECK(spec.parameters.at("states") == bc_states);
        CHECK(spec.parameters.at("weight") == 0.5);
      }
}

TEST_CASE("fig2 is Fig. mm_sucks: expert value H/2", "[instances]") {
  for (const int horizon : {1, 2, 3, 17}) {
    INFO("H=" << horizon);
    const auto spec = ilgap::fig2(params(100, horizon));
    CHECK(spec.transitions.size() == (horizon > 1 ? 1u : 0u));
    CHECK(spec.rewards.size() == 1);
    CHECK(spec.expert.size() == 1);
    const auto mdp = ilgap::build_mdp(spec);
    CHECK(mdp.initial()(0) == 0.5);
    CHECK(mdp.initial()(1) == 0.5);
    for (int t = 0; t + 1 < horizon; ++t) {
      for (const auto& [s, a] : std::vector<std::pair<int, int>>{{0, 0}, {0, 1}, {1, 0}})
        for (int next = 0; next < 2; ++next) CHECK(probability(mdp, t, s, a, next) == 0.5);
      CHECK(probability(mdp, t, 1, 1, 1) == 1.0);
    }
    for (int t = 0; t < horizon; ++t) {
      CHECK(mdp.reward(t)(0, 0) == 1.0);
      CHECK(mdp.reward(t)(0, 1) == 1.0);
      CHECK(mdp.reward(t).row(1).isZero());
      CHECK(mdp.expert_action(t, 0) == 0);
      CHECK(mdp.expert_action(t, 1) == 0);
    }
    // The expert keeps d_t = (½, ½): J = H/2.
    CHECK(expert_value(mdp) == Approx(horizon / 2.0).margin(1e-12));
    // The red action at state 1 always: d_{t+1}(0) = d_t(0)/2, d_t(0) = 2^{-(t+1)},
    // J = 1 − 2^{-H}.
    std::vector<std::vector<int>> red(static_cast<std::size_t>(horizon), {0, 1});
    CHECK(ilgap::value(mdp, ilgap::Policy::deterministic(horizon, 2, 2, red)) ==
          Approx(1.0 - std::pow(2.0, -horizon)).margin(1e-12));
  }
}

TEST_CASE("fig3 is Fig. bc_sucks: expert value H", "[instances]") {
  for (const int states : {2, 6, 11})
    for (const int actions : {2, 3})
      for (const int horizon : {1, 5}) {
        INFO("S=" << states << " A=" << actions << " H=" << horizon);
        const auto spec = ilgap::fig3(params(0, horizon, states, actions));
        CHECK(spec.rewards.size() == 1);
        CHECK(spec.expert.size() == 1);
        const auto mdp = ilgap::build_mdp(spec);
        const int bad = states - 1;
        for (int s = 0; s < bad; ++s) CHECK(mdp.initial()(s) == Approx(1.0 / bad).margin(1e-15));
        CHECK(mdp.initial()(bad) == 0.0);
        for (int t = 0; t + 1 < horizon; ++t) {
          for (int s = 0; s < bad; ++s) {
            for (int next = 0; next < bad; ++next)
              CHECK(probability(mdp, t, s, 0, next) == Approx(1.0 / bad).margin(1e-15));
            CHECK(probability(mdp, t, s, 0, bad) == 0.0);
            for (int a = 1; a < actions; ++a) CHECK(probability(mdp, t, s, a, bad) == 1.0);
          }
          for (int a = 0; a < actions; ++a) CHECK(probability(mdp, t, bad, a, bad) == 1.0);
        }
        for (int t = 0; t < horizon; ++t)
          for (int s = 0; s < states; ++s) {
            CHECK(mdp.expert_action(t, s) == 0);
            for (int a = 0; a < actions; ++a)
              CHECK(mdp.reward(t)(s, a) == ((s < bad && a == 0) ? 1.0 : 0.0));
          }
        CHECK(expert_value(mdp) == Approx(horizon).margin(1e-12));
      }
}

TEST_CASE("random instances: rows sum to 1 within 1e-12, fan-out, seeding", "[instances]") {
  for (const int states : {1, 3, 7})
    for (const int successors : {0, 1, 2})
      for (const std::uint64_t seed : {0ULL, 99ULL}) {
        if (successors > states) continue;
        const int horizon = 5, actions = 3;
        INFO("S=" << states << " successors=" << successors << " seed=" << seed);
        const auto spec =
            ilgap::random_instance(params(1, horizon, states, actions, seed), successors);
        const int fan_out = successors == 0 ? states : successors;
        REQUIRE(spec.transitions.size() == static_cast<std::size_t>(horizon - 1));
        REQUIRE(spec.rewards.size() == static_cast<std::size_t>(horizon));
        REQUIRE(spec.expert.size() == static_cast<std::size_t>(horizon));
        double initial = 0.0;
        for (const double q : spec.initial) initial += q;
        CHECK(std::abs(initial - 1.0) <= 1e-12);
        const auto mdp = ilgap::build_mdp(spec);
        for (int t = 0; t + 1 < horizon; ++t)
          for (int s = 0; s < states; ++s)
            for (int a = 0; a < actions; ++a) {
              const auto row = mdp.transitions(t).successors(s, a);
              CHECK(static_cast<int>(row.size()) == fan_out);
              std::vector<bool> seen(static_cast<std::size_t>(states), false);
              for (const auto& succ : row) {
                CHECK_FALSE(seen[static_cast<std::size_t>(succ.state)]);
                seen[static_cast<std::size_t>(succ.state)] = true;
                CHECK(succ.probability > 0.0);
              }
              CHECK(std::abs(row_sum(mdp, t, s, a) - 1.0) <= 1e-12);
            }
        for (int t = 0; t < horizon; ++t) {
          CHECK(mdp.reward(t).minCoeff() >= 0.0);
          CHECK(mdp.reward(t).maxCoeff() < 1.0);
        }
        CHECK(same_spec(
            spec, ilgap::random_instance(params(1, horizon, states, actions, seed), successors)));
        CHECK_FALSE(same_spec(
            spec,
            ilgap::random_instance(params(1, horizon, states, actions, seed + 1), successors)));
      }
  // Non-stationary: with 4 states, dense rows, the kernels of two steps differ
  // (they coincide with probability 0).
  const auto spec = ilgap::random_instance(params(1, 3, 4, 2, 5));
  REQUIRE(spec.transitions.size() == 2);
  CHECK(spec.transitions[0][0].probability != spec.transitions[1][0].probability);
}

TEST_CASE("invalid parameters give InputError naming the parameter and value", "[instances]") {
  using ilgap::make_instance;
  CHECK_THAT(input_error([] { return ilgap::mm_lower_bound(params(100, 3)); }),
             Catch::Contains("horizon = 3"));
  CHECK_THAT(input_error([] { return ilgap::mm_lower_bound(params(100, 10, 3)); }),
             Catch::Contains("states = 3"));
  CHECK_THAT(input_error([] { return ilgap::mm_lower_bound(params(100, 10, 0, 5)); }),
             Catch::Contains("actions = 5"));
  CHECK_THAT(input_error([] { return ilgap::mm_lower_bound(params(0, 10)); }),
             Catch::Contains("n = 0"));
  // ρ(S−2) = 1 − 4/4 = 0 for S = 6, N = 3.
  const auto bad_n = input_error([] { return ilgap::bc_lower_bound(params(3, 10, 6)); });
  CHECK_THAT(bad_n, Catch::Contains("n = 3"));
  CHECK_THAT(bad_n, Catch::Contains("states = 6"));
  CHECK(input_error([] { return ilgap::bc_lower_bound(params(4, 10, 6)); }).empty());
  CHECK_THAT(input_error([] { return ilgap::bc_lower_bound(params(10, 10, 1)); }),
             Catch::Contains("states = 1"));
  CHECK_THAT(input_error([] { return ilgap::bc_lower_bound(params(10, 10, 4, -1)); }),
             Catch::Contains("actions = -1"));
  CHECK_THAT(input_error([] { return ilgap::mixture(params(10, 10, 4, 3)); }),
             Catch::Contains("actions = 3"));
  CHECK_THAT(input_error([] { return ilgap::mixture(params(10, 2)); }),
             Catch::Contains("horizon = 2"));
  CHECK_THAT(input_error([] { return ilgap::fig2(params(10, 5, 3)); }),
             Catch::Contains("states = 3"));
  CHECK_THAT(input_error([] { return ilgap::fig3(params(10, 0)); }),
             Catch::Contains("horizon = 0"));
  CHECK_THAT(input_error([] { return ilgap::random_instance(params(1, 5, 4), 5); }),
             Catch::Contains("successors = 5"));
  CHECK_THAT(input_error([] { return make_instance("mm-lower-bound", params(100, 3)); }),
             Catch::Contains("horizon = 3"));
  const auto unknown = input_error([] { return make_instance("nope", params(100, 10)); });
  CHECK_THAT(unknown, Catch::Contains("nope"));
  for (const auto& name : ilgap::instance_names()) CHECK_THAT(unknown, Catch::Contains(name));
}

TEST_CASE("make_instance dispatches to the builders", "[instances]") {
  const auto p = params(30, 8, 5, 2, 4);
  CHECK(same_spec(ilgap::make_instance("bc-lower-bound", p), ilgap::bc_lower_bound(p)));
  CHECK(same_spec(ilgap::make_instance("fig3", p), ilgap::fig3(p)));
  CHECK(same_spec(ilgap::make_instance("random", p), ilgap::random_instance(p)));
  CHECK(same_spec(ilgap::make_instance("mixture", p), ilgap::mixture(p)));
  const auto q = params(30, 8);
  CHECK(same_spec(ilgap::make_instance("mm-lower-bound", q), ilgap::mm_lower_bound(q)));
  CHECK(same_spec(ilgap::make_instance("fig2", q), ilgap::fig2(q)));
  CHECK(same_spec(ilgap::make_instance("re-lower-bound", q), ilgap::re_lower_bound(q)));
  CHECK(ilgap::instance_names() == std::vector<std::string>{"mm-lower-bound", "bc-lower-bound",
                                                            "re-lower-bound", "mixture", "fig2",
                                                            "fig3", "random"});
}

TEST_CASE("every claim names a known instance, and the most specific claim wins") {
  using namespace ilgap;
  for (const InstanceClaim& claim : instance_claims())
    if (!claim.instance.empty())
      CHECK(std::find(instance_names().begin(), instance_names().end(), claim.instance) !=
            instance_names().end());
  const auto bc = claim_for("bc-lower-bound", Algorithm::bc, ClaimMetric::gap);
  REQUIRE(bc);
  CHECK(bc->kind == ClaimKind::exponents);
  CHECK(bc->statement == "Theorem bclb");
  // re-lower-bound's own claim precedes the RE upper bound that holds everywhere.
  CHECK(claim_for("re-lower-bound", Algorithm::re, ClaimMetric::gap)->kind == ClaimKind::exponents);
  CHECK(claim_for("mm-lower-bound", Algorithm::re, ClaimMetric::gap)->kind ==
        ClaimKind::upper_bound);
  CHECK_FALSE(claim_for("mm-lower-bound", Algorithm::bc, ClaimMetric::gap));
  CHECK_FALSE(claim_for("mixture", Algorithm::mm, ClaimMetric::estimation_error));
}

TEST_CASE("Section 2's vignettes, measured: fig2 fails MM and not BC, fig3 fails BC and not MM",
          "[instances][sweep]") {
  ilgap::test::TempDir dir("section2");
  const auto run = ilgap::test::run_ilgap("sweep section2 --trials 30 -q -j 2 --out " +
                                          ilgap::test::quoted(dir / "out"));
  REQUIRE(run.exit_code == 0);
  const std::string text = ilgap::test::slurp(dir / "out" / "trials.csv");
  const ilgap::CsvTable table = ilgap::parse_csv(text, "trials.csv");
  const auto at = [&](const char* name) { return table.column(name, "trials.csv"); };
  struct Cell {
    double sum = 0, largest = 0;
    int count = 0;
  };
  std::map<std::tuple<std::string, int, int, std::string>, Cell> cells;
  for (const auto& r : table.records) {
    auto& c = cells[{r.fields[at("instance")], std::stoi(r.fields[at("horizon")]),
                     std::stoi(r.fields[at("n")]), r.fields[at("estimator")]}];
    const double gap = std::stod(r.fields[at("gap")]);
    c.sum += gap;
    c.largest = std::max(c.largest, gap);
    ++c.count;
  }
  const auto mean = [&](const char* instance, int H, int n, const char* estimator) {
    const Cell& c = cells.at({instance, H, n, estimator});
    return c.sum / c.count;
  };
  // fig2: with both states in the data BC is the expert in every trial; MM
  // chases the tilted frequencies (measured 0.065 ± 0.005 at H = 16, N = 64
  // over 200 trials; 0.03 is about four standard errors of 30 trials below).
  for (const int n : {16, 64, 256}) CHECK(cells.at({"fig2", 16, n, "bc"}).largest == 0.0);
  CHECK(mean("fig2", 16, 64, "mm") > 0.03);
  CHECK(cells.at({"fig2", 16, 64, "re"}).largest == 0.0);
  // fig3: BC compounds at unseen top-row states (9.1 at H = 16, N = 16), MM
  // steers back (0.11); a factor 10 leaves room for any 30-trial draw.
  CHECK(mean("fig3", 16, 16, "bc") > 10.0 * mean("fig3", 16, 16, "mm"));
  CHECK(mean("fig3", 16, 16, "bc") > 10.0 * mean("fig3", 16, 16, "re"));
}
