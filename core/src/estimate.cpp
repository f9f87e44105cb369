#include <algorithm>
#include <cmath>

#include <fmt/format.h>

#include "ilgap/errors.hpp"
#include "ilgap/estimators.hpp"

namespace ilgap {
namespace {

Occupancy sum(Occupancy a, const Occupancy& b) {
  for (int t = 0; t < a.horizon(); ++t) a.at(t) += b.at(t);
  return a;
}

}  // namespace

std::string to_string(Algorithm algorithm) {
  switch (algorithm) {
    case Algorithm::bc:
      return "bc";
    case Algorithm::mm:
      return "mm";
    case Algorithm::re:
      return "re";
  }
  return "?";
}

Algorithm parse_algorithm(const std::string& name) {
  for (const auto a : {Algorithm::bc, Algorithm::mm, Algorithm::re})
    if (to_string(a) == name) return a;
  throw InputError(fmt::format("unknown algorithm '{}' (known: bc, mm, re)", name));
}

int split_size(int n, double split) {
  if (n < 2)
    throw InputError(fmt::format("RE needs at least 2 trajectories to split, got N = {}", n));
  if (!(split > 0.0 && split < 1.0))
    throw InputError(fmt::format("split: {} is not in (0, 1)", split));
  return std::clamp(static_cast<int>(std::floor(split * n)), 1, n - 1);
}

ReplayEstimate replay_estimate(const TabularMDP& mdp, const Dataset& data,
                               const EstimatorOptions& options) {
  const int n1 = split_size(data.size(), options.split);
  const Dataset d1 = data.slice(0, n1);
  ReplayEstimate re{n1, tabular_membership(mdp, d1), behavioural_cloning(mdp, d1, options.fallback),
                    Occupancy{}};
  Occupancy replayed = [&] {
    if (options.replay_rollouts == 0) return replay_term_exact(mdp, re.bc, re.membership);
    Rng rng(options.replay_seed);
    return replay_term_sampled(mdp, re.bc, re.membership, options.replay_rollouts, rng);
  }();
  const Dataset second =
      options.second_term == SecondTerm::all ? data : data.slice(n1, data.size());
  re.target = sum(std::move(replayed), empirical_residual_term(mdp, re.membership, second));
  return re;
}

ExpertReference expert_reference(const TabularMDP& mdp) {
  ExpertReference reference{occupancy(mdp, expert_policy(mdp)), 0.0};
  reference.value = expected_reward(mdp, reference.occupancy);
  return reference;
}

Estimate estimate(Algorithm algorithm, const TabularMDP& mdp, const ExpertReference& expert,
                  const Dataset& data, const EstimatorOptions& options, TvMatchingLp& lp) {
  return estimate(algorithm, mdp, expert, data, options,
                  [&lp](const Occupancy& target, const Policy& fallback) {
                    return lp.solve(target, fallback);
                  });
}

Estimate estimate(Algorithm algorithm, const TabularMDP& mdp, const ExpertReference& expert,
                  const Dataset& data, const EstimatorOptions& options,
                  const TvMatchingSolver& solve) {
  Estimate result;
  result.algorithm = algorithm;
  if (algorithm == Algorithm::bc) {
    result.policy = behavioural_cloning(mdp, data, options.fallback);
    result.occupancy = occupancy(mdp, result.policy);
  } else {
    Policy fallback;
    Occupancy target;
    if (algorithm == Algorithm::mm) {
      fallback = behavioural_cloning(mdp, data, options.fallback);
      target = empirical_occupancy(mdp, data);
    } else {
      ReplayEstimate re = replay_estimate(mdp, data, options);
      fallback = std::move(re.bc);
      target = std::move(re.target);
    }
    TvMatchingSolution solution = solve(target, fallback);
    result.policy = std::move(solution.policy);
    result.occupancy = std::move(solution.occupancy);
    result.objective = solution.objective;
    result.lp_seconds = solution.lp_seconds;
    result.certificate_residual = solution.certificate_residual;
    result.estimation_error = summed_total_variation(expert.occupancy, target);
    result.target = std::move(target);
  }
  result.gap = expert.value - expected_reward(mdp, result.occupancy);
  result.worst_case_gap = summed_total_variation(expert.occupancy, result.occupancy);
  return result;
}

}  // namespace ilgap
