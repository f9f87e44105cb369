#include "trial.hpp"

#include <array>
#include <cstdio>
#include <cstdlib>
#include <optional>
#include <tuple>

#include <fmt/format.h>

#include "ilgap/errors.hpp"

#include "ilgap/rates.hpp"
#include "ilgap/solve.hpp"
#include "ilgap/sweep.hpp"
#include "ilgap/trial_bounds.hpp"

namespace ilgap {

namespace detail {
namespace {

// Test seam for the failure path (tests/unit/test_sweep.cpp): with
// ILGAP_TEST_SOLVER_FAULT="H:N:trial" set, the LP estimators of that trial
// (of every instance) raise the SolverError a failed solve would. The
// paper's instances never make CLP fail, so this is the only way to reach the
// path end to end. Unset (always, outside tests) it costs one getenv per process.
std::optional<std::tuple<int, int, int>> injected_fault() {
  static const auto fault = []() -> std::optional<std::tuple<int, int, int>> {
    const char* text = std::getenv("ILGAP_TEST_SOLVER_FAULT");
    int horizon = 0, n = 0, trial = 0;
    if (text == nullptr || std::sscanf(text, "%d:%d:%d", &horizon, &n, &trial) != 3)
      return std::nullopt;
    return std::tuple{horizon, n, trial};
  }();
  return fault;
}

}  // namespace

CellContext make_cell_context(const SweepConfig& config, const SweepCell& cell) {
  TabularMDP mdp =
      build_mdp(grid_instance(config.grids[static_cast<std::size_t>(cell.grid)], cell.parameters));
  ExpertReference expert = expert_reference(mdp);
  std::string key = stream_key(mdp);
  const LpSolverKind solver = cell_lp_solver(config, mdp);
  return {cell, std::move(mdp), std::move(expert), std::move(key), solver};
}

std::uint64_t trial_stream_seed(const SweepConfig& config, const CellContext& context, int trial) {
  return trial_seed(config.seed, context.key, context.cell.parameters.n, context.mdp.horizon(),
                    trial);
}

Dataset trial_dataset(const CellContext& context, std::uint64_t seed) {
  Rng rng(seed);
  return sample_dataset(context.mdp, context.cell.parameters.n, rng);
}

TrialOutput run_trial(const SweepConfig& config, const CellContext& context, int trial) {
  const auto& mdp = context.mdp;
  const int n = context.cell.parameters.n, horizon = mdp.horizon();
  const std::uint64_t seed = trial_stream_seed(config, context, trial);
  const Dataset data = trial_dataset(context, seed);
  EstimatorOptions options = config.options;
  // Finite-N_rep rollouts get their own stream, derived from the trial's.
  const std::array<std::uint64_t, 1> replay_word{config.options.replay_seed};
  options.replay_seed = mix_seed(seed, replay_word);
  // So do the learned oracles' ensembles (a second word keeps the two apart).
  const std::array<std::uint64_t, 2> oracle_words{config.options.oracle.seed, 1};
  options.oracle.seed = mix_seed(seed, oracle_words);
  // A fresh LP per trial: the solution must not depend on which trials a
  // thread solved before (warm starts could pick another optimal vertex).
  std::optional<TvMatchingLp> lp;
  if (context.lp_solver == LpSolverKind::clp) lp.emplace(mdp);
  const TvMatchingSolver solve = tv_matching_solver(mdp, context.lp_solver, lp ? &*lp : nullptr);
  TrialOutput output;
  const auto fault = injected_fault();
  const bool inject = fault && *fault == std::tuple{horizon, n, trial};
  for (const auto algorithm : config.estimators) {
    Estimate e;
    try {
      if (inject && algorithm != Algorithm::bc)
        throw SolverError("injected solver fault (ILGAP_TEST_SOLVER_FAULT)");
      e = estimate(algorithm, mdp, context.expert, data, options, solve);
    } catch (const SolverError& error) {
      // The sweep goes on without this trial; the failure names it.
      return {{},
              {},
              TrialFailure{algorithm,
                           fmt::format("{}, H = {}, N = {}, trial {}, {}: {}", context.key, horizon,
                                       n, trial, to_string(algorithm), error.what())}};
    }
    const Rate rate = estimator_rate(algorithm);
    output.rows.push_back({mdp.name(), mdp.states(), mdp.actions(), horizon, n, trial, algorithm,
                           e.gap, e.worst_case_gap, e.estimation_error, e.objective,
                           e.certificate_residual, rate_value(rate, mdp.states(), horizon, n),
                           trial_gap_bound(mdp, context.expert, e)});
    output.lp_seconds.push_back(e.lp_seconds.value_or(0.0));
  }
  return output;
}

}  // namespace detail
}  // namespace ilgap
