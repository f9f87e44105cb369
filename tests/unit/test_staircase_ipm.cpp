// The staircase interior-point solver on instances larger than the property
// tests draw, and its refusals.
#include <catch2/catch.hpp>

#include "ilgap/dataset.hpp"
#include "ilgap/errors.hpp"
#include "ilgap/estimators.hpp"
#include "ilgap/instances.hpp"
#include "ilgap/rng.hpp"
#include "ilgap/staircase_ipm.hpp"
#include "ilgap/tv_matching.hpp"

using namespace ilgap;

namespace {

struct Problem {
  TabularMDP mdp;
  Occupancy target;
  Policy fallback;
};

Problem random_problem(int horizon, int states, int n, std::uint64_t seed) {
  TabularMDP mdp = build_mdp(
      random_instance({.horizon = horizon, .states = states, .actions = 4, .seed = seed}, 5));
  Rng rng(seed + 1);
  const Dataset data = sample_dataset(mdp, n, rng);
  Occupancy target = empirical_occupancy(mdp, data);
  Policy fallback = behavioural_cloning(mdp, data, {});
  return {std::move(mdp), std::move(target), std::move(fallback)};
}

}  // namespace

TEST_CASE("the staircase IPM reaches CLP's optimum on random instances", "[staircase][lp]") {
  for (const auto& [horizon, states, seed] :
       {std::tuple{40, 12, 1}, std::tuple{25, 30, 2}, std::tuple{80, 6, 3}}) {
    const Problem p = random_problem(horizon, states, 30, static_cast<std::uint64_t>(seed));
    const auto exact = TvMatchingLp(p.mdp, LpAlgorithm::barrier, TvMatchingForm::capped_split)
                           .solve(p.target, p.fallback);
    const StaircaseIpmSolution ipm = solve_tv_matching_staircase(p.mdp, p.target, p.fallback);
    INFO("H " << horizon << ", S " << states);
    const double tolerance = 3 * kCertificateTolerance * exact.objective;
    CHECK(ipm.solution.objective == Approx(exact.objective).margin(tolerance));
    CHECK(ipm.lower_bound <= exact.objective + tolerance);
    CHECK(ipm.lower_bound >= exact.objective - tolerance);
    CHECK(ipm.relative_gap <= kCertificateTolerance);
    // An interior-point method needs tens of iterations, not thousands.
    CHECK(ipm.solution.lp_iterations < 60);
    // Gondzio's correctors change the path, not the certified answer.
    const StaircaseIpmSolution corrected =
        solve_tv_matching_staircase(p.mdp, p.target, p.fallback, {.correctors = 2});
    CHECK(corrected.solution.objective == Approx(exact.objective).margin(tolerance));
    CHECK(corrected.relative_gap <= kCertificateTolerance);
  }
}

TEST_CASE("the staircase IPM certifies targets with entries near underflow", "[staircase]") {
  // Replay targets at long horizons have such entries; the certified bounds
  // are for the target as given.
  Problem p = random_problem(40, 12, 30, 6);
  for (int t = 0; t < 40; ++t)
    for (int s = 0; s < 12; ++s)
      for (int a = 0; a < 4; ++a)
        if (p.target(t, s, a) == 0.0) p.target(t, s, a) = (t + s + a) % 2 ? 1e-200 : 3e-17;
  const auto exact = TvMatchingLp(p.mdp, LpAlgorithm::barrier, TvMatchingForm::capped_split)
                         .solve(p.target, p.fallback);
  const StaircaseIpmSolution ipm = solve_tv_matching_staircase(p.mdp, p.target, p.fallback);
  const double tolerance = 3 * kCertificateTolerance * exact.objective;
  CHECK(ipm.solution.objective == Approx(exact.objective).margin(tolerance));
  CHECK(ipm.lower_bound <= exact.objective + tolerance);
  CHECK(ipm.relative_gap <= kCertificateTolerance);
}

TEST_CASE("every instruction set's kernels reach the same certified optimum", "[staircase]") {
  const Problem p = random_problem(30, 16, 20, 5);
  const auto exact = TvMatchingLp(p.mdp, LpAlgorithm::barrier, TvMatchingForm::capped_split)
                         .solve(p.target, p.fallback);
  const double tolerance = 3 * kCertificateTolerance * exact.objective;
  int ran = 0;
  for (const std::string isa : {"baseline", "avx2", "avx512"}) {
    StaircaseIpmSolution ipm;
    try {
      ipm = solve_tv_matching_staircase(p.mdp, p.target, p.fallback, {.kernels = isa});
    } catch (const InputError& e) {  // this CPU lacks the instruction set
      CHECK_THAT(e.what(), Catch::Contains(isa));
      CHECK(isa != "baseline");
      continue;
    }
    INFO(isa);
    CHECK(ipm.kernels == isa);
    CHECK(ipm.solution.objective == Approx(exact.objective).margin(tolerance));
    CHECK(ipm.relative_gap <= kCertificateTolerance);
    ++ran;
  }
  CHECK(ran >= 1);
  CHECK_THROWS_WITH(solve_tv_matching_staircase(p.mdp, p.target, p.fallback, {.kernels = "sse9"}),
                    Catch::Contains("unknown kernels 'sse9'"));
}

TEST_CASE("the staircase IPM refuses malformed targets and reports a failed certificate",
          "[staircase][errors]") {
  const Problem p = random_problem(6, 5, 10, 4);
  CHECK_THROWS_WITH(solve_tv_matching_staircase(p.mdp, Occupancy(5, 5, 4), p.fallback),
                    Catch::Contains("target is 5 x 5 x 4, the instance is 6 x 5 x 4"));
  Occupancy negative = p.target;
  negative(2, 1, 3) = -0.25;
  CHECK_THROWS_WITH(solve_tv_matching_staircase(p.mdp, negative, p.fallback),
                    Catch::Contains("target(t=2, s=1, a=3) = -0.25"));
  Occupancy nan = p.target;
  nan(0, 0, 0) = std::nan("");
  CHECK_THROWS_AS(solve_tv_matching_staircase(p.mdp, nan, p.fallback), InputError);
  // Two iterations cannot close the gap from the uniform start.
  CHECK_THROWS_AS(solve_tv_matching_staircase(p.mdp, p.target, p.fallback, {.max_iterations = 2}),
                  SolverError);
}

TEST_CASE("the sparse normal equations reach the dense blocks' certified optimum",
          "[staircase][sparse]") {
  const Problem p = random_problem(30, 16, 20, 5);
  const StaircaseIpmSolution dense = solve_tv_matching_staircase(p.mdp, p.target, p.fallback);
  const double tolerance = 3 * kCertificateTolerance * dense.solution.objective;
  for (const auto ordering :
       {SparseOrdering::amd, SparseOrdering::metis, SparseOrdering::nested_dissection})
    for (const auto factorisation :
         {SparseFactorisation::supernodal, SparseFactorisation::simplicial}) {
      const StaircaseIpmSolution sparse =
          solve_tv_matching_staircase(p.mdp, p.target, p.fallback,
                                      {.normal_equations = NormalEquations::sparse,
                                       .ordering = ordering,
                                       .factorisation = factorisation});
      INFO("ordering " << static_cast<int>(ordering) << ", factorisation "
                       << static_cast<int>(factorisation));
      CHECK(sparse.solution.objective == Approx(dense.solution.objective).margin(tolerance));
      CHECK(sparse.lower_bound == Approx(dense.lower_bound).margin(tolerance));
      CHECK(sparse.relative_gap <= kCertificateTolerance);
      // Random transitions fill the factor in: at least the S x S blocks
      // after the first step, at most the dense blocks' storage plus the
      // fill that a general ordering adds.
      CHECK(sparse.factor_nonzeros > 0.5 * dense.factor_nonzeros);
      CHECK(sparse.kernels.empty());
    }
  CHECK_THROWS_AS(solve_tv_matching_staircase(
                      p.mdp, p.target, p.fallback,
                      {.max_iterations = 2, .normal_equations = NormalEquations::sparse}),
                  SolverError);
}

TEST_CASE("a singular sparse factorisation is shifted and the answer still certified",
          "[staircase][sparse]") {
  // One state, one action: the flow rows force d_t = 1, and where τ_t = 1
  // the capped split's x_t → 0 and u_t → τ_t, so A Θ Aᵀ loses definiteness
  // in floating point (the case the property tests found for the dense
  // blocks). The shifted factorisation must end in CLP's optimum, certified.
  InstanceSpec spec;
  spec.name = "one-state";
  spec.horizon = 20;
  spec.states = spec.actions = 1;
  spec.initial = {1.0};
  spec.transitions.push_back({{0, 0, 0, 1.0}});
  spec.rewards.push_back({{0, 0, 1.0}});
  spec.expert.push_back({0});
  const TabularMDP mdp = build_mdp(spec);
  Occupancy target(20, 1, 1);
  for (int t = 0; t < 20; ++t) target(t, 0, 0) = t % 3 ? 1.0 : 0.0;
  const Policy fallback = Policy::uniform(20, 1, 1);
  const auto exact = TvMatchingLp(mdp).solve(target, fallback);
  const StaircaseIpmSolution sparse = solve_tv_matching_staircase(
      mdp, target, fallback, {.normal_equations = NormalEquations::sparse});
  CHECK(sparse.regularised_blocks >= 1);
  CHECK(sparse.solution.objective == Approx(exact.objective).margin(3 * kCertificateTolerance));
  CHECK(sparse.relative_gap <= kCertificateTolerance);
}

TEST_CASE(
    "the rule of --lp-solver auto: CLP when small, sparse for local, dense for random transitions",
    "[staircase][sparse]") {
  CHECK(choose_lp_solver(random_problem(5, 5, 10, 1).mdp) == LpSolverKind::clp);
  CHECK(choose_lp_solver(random_problem(40, 40, 10, 1).mdp) ==
        LpSolverKind::staircase_dense_blocks);
  // A chain: action 0 stays, action 1 moves to s + 1 (the last state stays).
  InstanceSpec spec;
  spec.name = "chain";
  spec.horizon = 30;
  spec.states = 300;
  spec.actions = 2;
  spec.initial.assign(300, 0.0);
  spec.initial[0] = 1.0;
  auto& list = spec.transitions.emplace_back();
  for (int s = 0; s < 300; ++s) {
    list.push_back({s, 0, s, 1.0});
    list.push_back({s, 1, std::min(s + 1, 299), 1.0});
  }
  spec.rewards.push_back({{299, 0, 1.0}});
  spec.expert.push_back(std::vector<int>(300, 1));
  const TabularMDP chain = build_mdp(spec);
  REQUIRE(choose_lp_solver(chain) == LpSolverKind::staircase_sparse);
  Rng rng(4);
  const Dataset data = sample_dataset(chain, 20, rng);
  const Occupancy target = empirical_occupancy(chain, data);
  const Policy fallback = behavioural_cloning(chain, data, {});
  const StaircaseIpmSolution sparse = solve_tv_matching_staircase(
      chain, target, fallback, {.normal_equations = NormalEquations::sparse});
  const StaircaseIpmSolution dense = solve_tv_matching_staircase(chain, target, fallback);
  CHECK(sparse.relative_gap <= kCertificateTolerance);
  CHECK(sparse.solution.objective ==
        Approx(dense.solution.objective).margin(3 * kCertificateTolerance * 30));
  // Local transitions leave the blocks nearly empty.
  CHECK(sparse.factor_nonzeros < 0.05 * dense.factor_nonzeros);
}

TEST_CASE("the staircase IPM stops at a certified optimum when unreached rows' duals drift",
          "[staircase]") {
  // The RE target of s-rates' trial 105 at bc-lower-bound, S = 64, H = 16,
  // N = 2048 (the sweep's seed and stream). State 63 carries no initial
  // mass, so the dual y of its t = 0 row is bounded on one side only and
  // drifts to −7·10⁷; an absolute dual residual then stays at its rounding,
  // 1.5e-8, above the 1e-9 that starts the certificate, and the iteration
  // ran on past the optimum into breakdown (relative gap 6.5e-4 after 200
  // iterations). The optimum is reached by iteration 18.
  const TabularMDP mdp = build_mdp(make_instance(
      "bc-lower-bound", {.n = 2048, .horizon = 16, .states = 64, .actions = 2, .seed = 20261217}));
  Rng rng(trial_seed(20261217, stream_key(mdp), 2048, 16, 105));
  const Dataset data = sample_dataset(mdp, 2048, rng);
  const ExpertReference expert = expert_reference(mdp);
  for (const auto normal : {NormalEquations::dense_blocks, NormalEquations::sparse}) {
    INFO("sparse " << (normal == NormalEquations::sparse));
    StaircaseIpmSolution ipm;
    const auto solve = [&](const Occupancy& target, const Policy& fallback) {
      ipm = solve_tv_matching_staircase(mdp, target, fallback, {.normal_equations = normal});
      return ipm.solution;
    };
    TvMatchingLp lp(mdp);
    const Estimate exact = estimate(Algorithm::re, mdp, expert, data, {}, lp);
    const Estimate e = estimate(Algorithm::re, mdp, expert, data, {}, solve);
    CHECK(ipm.relative_gap <= kCertificateTolerance);
    CHECK(ipm.solution.lp_iterations < 30);
    CHECK(*e.objective == Approx(*exact.objective).margin(3 * kCertificateTolerance));
  }
}
