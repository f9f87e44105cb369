// The approximate TV-matching solver (core/no_regret.hpp) against the exact LP.
#include <catch2/catch.hpp>

#include "ilgap/dataset.hpp"
#include "ilgap/estimators.hpp"
#include "ilgap/instances.hpp"
#include "ilgap/no_regret.hpp"
#include "ilgap/tv_matching.hpp"

using namespace ilgap;

namespace {

struct Case {
  TabularMDP mdp;
  Occupancy target;
  Policy fallback;
};

// A random instance and the empirical occupancy of a few expert trajectories:
// the target lies outside the occupancy polytope, so the optimum is positive.
Case random_case(std::uint64_t seed) {
  TabularMDP mdp =
      build_mdp(random_instance({.horizon = 6, .states = 4, .actions = 3, .seed = seed}));
  Rng rng(seed + 1000);
  const Dataset data = sample_dataset(mdp, 5, rng);
  Occupancy target = empirical_occupancy(mdp, data);
  Policy fallback = behavioural_cloning(mdp, data, {});
  return {std::move(mdp), std::move(target), std::move(fallback)};
}

}  // namespace

TEST_CASE("no-regret bounds bracket the LP optimum and the policy reproduces the upper bound",
          "[no-regret]") {
  for (std::uint64_t seed = 0; seed < 10; ++seed) {
    const Case c = random_case(seed);
    const double optimum = TvMatchingLp(c.mdp).solve(c.target, c.fallback).lp_objective;
    const auto solution =
        solve_tv_matching_no_regret(c.mdp, c.target, c.fallback, {.iterations = 300});
    INFO("seed " << seed << ": lower " << solution.lower_bound << ", LP " << optimum << ", upper "
                 << solution.objective);
    // Weak duality and feasibility: both are exact statements, up to rounding.
    CHECK(solution.lower_bound <= optimum + 1e-9);
    CHECK(solution.objective >= optimum - 1e-9);
    // The policy read off the averaged occupancy has that occupancy, so its
    // re-evaluated objective is the upper bound of the last iteration.
    REQUIRE_FALSE(solution.history.empty());
    CHECK(solution.objective == Approx(solution.history.back().upper).margin(1e-12));
  }
}

TEST_CASE("the no-regret duality gap shrinks with iterations", "[no-regret]") {
  // Hedge's regret is O(√k) over k rounds, so the gap of the averages is
  // O(1/√k): 40× the rounds should cut it to about 1/√40 ≈ 0.16 (seeds 0-4
  // give 0.08-0.12); a quarter leaves room for the constants.
  for (std::uint64_t seed = 0; seed < 5; ++seed) {
    const Case c = random_case(seed);
    const auto run = solve_tv_matching_no_regret(c.mdp, c.target, c.fallback,
                                                 {.iterations = 4000, .report_every = 100});
    REQUIRE(run.history.size() >= 40);
    const auto gap = [](const NoRegretPoint& p) { return p.upper - p.lower; };
    const double early = gap(run.history.front()), late = gap(run.history.back());
    INFO("seed " << seed << ": gap " << early << " at " << run.history.front().iteration << ", "
                 << late << " at " << run.history.back().iteration);
    CHECK(run.history.front().iteration == 100);
    CHECK(late <= 0.25 * early);
    // The bounds are monotone where they should be: the best dual value so far never drops.
    for (std::size_t k = 1; k < run.history.size(); ++k)
      CHECK(run.history[k].lower >= run.history[k - 1].lower);
  }
}

TEST_CASE("no-regret reaches a target inside the polytope", "[no-regret]") {
  // τ = the expert's own occupancy: the optimum is 0 and the lower bound can
  // never exceed it; 2000 rounds bring the upper bound to 0.002 here.
  const TabularMDP mdp =
      build_mdp(random_instance({.horizon = 5, .states = 3, .actions = 2, .seed = 4}));
  const Policy expert = expert_policy(mdp);
  const Occupancy target = occupancy(mdp, expert);
  const auto solution = solve_tv_matching_no_regret(mdp, target, expert, {.iterations = 2000});
  CHECK(solution.lower_bound <= 1e-12);
  CHECK(solution.objective < 0.01);
}
