#include "trial.hpp"

#include <array>

#include "ilgap/rates.hpp"
#include "ilgap/sweep.hpp"
#include "ilgap/trial_bounds.hpp"

namespace ilgap {

std::string sweep_instance_key(const TabularMDP& mdp) {
  return mdp.name() + "/S=" + std::to_string(mdp.states()) + "/A=" + std::to_string(mdp.actions());
}

namespace detail {
namespace {

Rate theory_rate_of(Algorithm algorithm) {
  switch (algorithm) {
    case Algorithm::bc: return Rate::bc;
    case Algorithm::mm: return Rate::mm;
    case Algorithm::re: return Rate::re;
  }
  return Rate::bc;
}

}  // namespace

CellContext make_cell_context(const SweepConfig& config, const SweepCell& cell) {
  TabularMDP mdp = build_mdp(make_instance(config.grids[static_cast<std::size_t>(cell.grid)].instance,
                                           cell.parameters));
  ExpertReference expert = expert_reference(mdp);
  std::string key = sweep_instance_key(mdp);
  return {cell, std::move(mdp), std::move(expert), std::move(key)};
}

TrialOutput run_trial(const SweepConfig& config, const CellContext& context, int trial) {
  const auto& mdp = context.mdp;
  const int n = context.cell.parameters.n, horizon = mdp.horizon();
  const std::uint64_t seed = trial_seed(config.seed, context.key, n, horizon, trial);
  Rng rng(seed);
  const Dataset data = sample_dataset(mdp, n, rng);
  EstimatorOptions options = config.options;
  // Finite-N_rep rollouts get their own stream, derived from the trial's.
  const std::array<std::uint64_t, 1> replay_word{config.options.replay_seed};
  options.replay_seed = mix_seed(seed, replay_word);
  // A fresh LP per trial: the solution must not depend on which trials a
  // thread solved before (warm starts could pick another optimal vertex).
  TvMatchingLp lp(mdp);
  TrialOutput output;
  for (const auto algorithm : config.estimators) {
    const Estimate e = estimate(algorithm, mdp, context.expert, data, options, lp);
    const Rate rate = theory_rate_of(algorithm);
    output.rows.push_back({mdp.name(), mdp.states(), mdp.actions(), horizon, n, trial, algorithm,
                           e.gap, e.worst_case_gap, e.estimation_error, e.objective,
                           e.certificate_residual,
                           rate_value(rate, mdp.states(), horizon, n),
                           trial_gap_bound(mdp, context.expert, e)});
    output.lp_seconds.push_back(e.lp_seconds.value_or(0.0));
  }
  return output;
}

}  // namespace detail
}  // namespace ilgap
