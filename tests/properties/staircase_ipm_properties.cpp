// The staircase interior-point solver (staircase_ipm.hpp) against the exact
// LP: its certified bounds bracket CLP's optimum, and its lower bound is a
// lower bound for every policy (weak duality, without any LP).
#include <rapidcheck/catch.h>

#include "checks.hpp"
#include "generators.hpp"
#include "ilgap/instances.hpp"
#include "ilgap/staircase_ipm.hpp"
#include "ilgap/tv_matching.hpp"

using namespace ilgap;
using namespace ilgap::prop;

namespace {

// Both solvers certify to a relative kCertificateTolerance, so their
// objectives agree to about twice that.
constexpr double kBoth = 3 * kCertificateTolerance;

// An empirical occupancy, or a table of [0, 1] entries that need not sum to 1
// at any step (an RE-style target).
Occupancy pick_target(const TabularMDP& mdp) {
  if (*rc::gen::arbitrary<bool>()) return empirical_occupancy(mdp, (*expert_data(mdp, 1, 40)).data);
  const StepFunction f = *step_function(mdp.horizon(), mdp.states(), mdp.actions());
  Occupancy target(mdp.horizon(), mdp.states(), mdp.actions());
  for (int t = 0; t < mdp.horizon(); ++t) target.at(t) = f.at(t) / (mdp.states() * mdp.actions());
  return target;
}

// The corner cases of tabular_spec (S = A = 1, absorbing rows) or a seeded
// random instance of up to 50 states, sparse or dense.
TabularMDP pick_instance() {
  if (*rc::gen::arbitrary<bool>()) return build_mdp(*tabular_spec());
  const int states = *rc::gen::inRange(1, 51);
  const InstanceParameters p{.horizon = *rc::gen::inRange(1, 7),
                             .states = states,
                             .actions = *rc::gen::inRange(1, 4),
                             .seed = *rc::gen::inRange<std::uint64_t>(0, 1000)};
  return build_mdp(random_instance(p, *rc::gen::inRange(0, std::min(states, 6) + 1)));
}

}  // namespace

TEST_CASE("the staircase IPM's certified bounds bracket the exact LP optimum",
          "[property][mm][lp][staircase]") {
  rc::prop("lower bound <= LP optimum <= objective, objective - lower bound <= 1e-9", [] {
    const TabularMDP mdp = build_mdp(*tabular_spec());
    const Occupancy target = pick_target(mdp);
    const Policy fallback = Policy::uniform(mdp.horizon(), mdp.states(), mdp.actions());
    const auto exact = TvMatchingLp(mdp).solve(target, fallback);
    const StaircaseIpmSolution ipm = solve_tv_matching_staircase(mdp, target, fallback);
    const double scale = std::max(1.0, exact.objective);
    ILGAP_RC_LE(ipm.lower_bound, exact.objective, kBoth * scale);
    ILGAP_RC_LE(exact.objective, ipm.solution.objective, kBoth * scale);
    ILGAP_RC_LE(ipm.relative_gap, kCertificateTolerance, 0.0);
    // The reported objective is the extracted policy's, re-evaluated.
    ILGAP_RC_NEAR(ipm.solution.objective,
                  summed_total_variation(occupancy(mdp, ipm.solution.policy), target), 1e-12);
  });
}

TEST_CASE("the sparse normal equations certify the dense blocks' bounds and bracket CLP's optimum",
          "[property][mm][lp][staircase]") {
  rc::prop("sparse: lower bound <= LP optimum <= objective, both bounds = the dense path's", [] {
    const TabularMDP mdp = pick_instance();
    const Occupancy target = pick_target(mdp);
    const Policy fallback = Policy::uniform(mdp.horizon(), mdp.states(), mdp.actions());
    const auto exact = TvMatchingLp(mdp).solve(target, fallback);
    const auto ordering = *rc::gen::element(SparseOrdering::amd, SparseOrdering::metis,
                                            SparseOrdering::nested_dissection);
    const auto factorisation =
        *rc::gen::element(SparseFactorisation::supernodal, SparseFactorisation::simplicial);
    const StaircaseIpmSolution sparse =
        solve_tv_matching_staircase(mdp, target, fallback,
                                    {.normal_equations = NormalEquations::sparse,
                                     .ordering = ordering,
                                     .factorisation = factorisation});
    const StaircaseIpmSolution dense = solve_tv_matching_staircase(mdp, target, fallback);
    const double scale = std::max(1.0, exact.objective);
    ILGAP_RC_LE(sparse.lower_bound, exact.objective, kBoth * scale);
    ILGAP_RC_LE(exact.objective, sparse.solution.objective, kBoth * scale);
    ILGAP_RC_LE(sparse.relative_gap, kCertificateTolerance, 0.0);
    ILGAP_RC_NEAR(sparse.solution.objective, dense.solution.objective, kBoth * scale);
    ILGAP_RC_NEAR(sparse.lower_bound, dense.lower_bound, kBoth * scale);
    ILGAP_RC_NEAR(sparse.solution.objective,
                  summed_total_variation(occupancy(mdp, sparse.solution.policy), target), 1e-12);
  });
}

TEST_CASE("the staircase IPM's lower bound is below every policy's objective",
          "[property][staircase]") {
  rc::prop("lower bound <= sum_t TV(d^pi_t, target_t) for random policies", [] {
    const TabularMDP mdp = build_mdp(*tabular_spec());
    const Occupancy target = pick_target(mdp);
    const StaircaseIpmSolution ipm = solve_tv_matching_staircase(
        mdp, target, Policy::uniform(mdp.horizon(), mdp.states(), mdp.actions()));
    for (int k = 0; k < 3; ++k) {
      const Policy pi = *stochastic_policy(mdp.horizon(), mdp.states(), mdp.actions());
      ILGAP_RC_LE(ipm.lower_bound, summed_total_variation(occupancy(mdp, pi), target), 1e-12);
    }
  });
}
