#include <algorithm>
#include <array>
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
    case Algorithm::select:
      return "select";
    case Algorithm::re_exp:
    case Algorithm::re_rnd:
    case Algorithm::re_var:
    case Algorithm::re_max:
      return "re-" + std::string(learned_oracle_name(*learned_oracle_of(algorithm)));
  }
  return "?";
}

Algorithm parse_algorithm(const std::string& name) {
  constexpr std::array kAll{Algorithm::bc,     Algorithm::mm,     Algorithm::re,
                            Algorithm::re_exp, Algorithm::re_rnd, Algorithm::re_var,
                            Algorithm::re_max, Algorithm::select};
  for (const auto a : kAll)
    if (to_string(a) == name) return a;
  throw InputError(fmt::format(
      "unknown algorithm '{}' (known: bc, mm, re, re-exp, re-rnd, re-var, re-max, select)", name));
}

bool is_replay(Algorithm algorithm) {
  return algorithm == Algorithm::re || learned_oracle_of(algorithm).has_value();
}

std::optional<LearnedOracle> learned_oracle_of(Algorithm algorithm) {
  switch (algorithm) {
    case Algorithm::re_exp:
      return LearnedOracle::exp;
    case Algorithm::re_rnd:
      return LearnedOracle::rnd;
    case Algorithm::re_var:
      return LearnedOracle::var;
    case Algorithm::re_max:
      return LearnedOracle::max;
    default:
      return std::nullopt;
  }
}

int split_size(int n, double split) {
  if (n < 2)
    throw InputError(fmt::format("RE needs at least 2 trajectories to split, got N = {}", n));
  if (!(split > 0.0 && split < 1.0))
    throw InputError(fmt::format("split: {} is not in (0, 1)", split));
  return std::clamp(static_cast<int>(std::floor(split * n)), 1, n - 1);
}

namespace {

// The released code's target: α = M per (t, s) with no prefix, the replayed
// BC occupancy weighted by α and D2's by 1 − α, both divided by
// Z = (1/H) Σ_t Σ_s [d^rep_t(s) α + d^D2_t(s) (1 − α)] (the mean over every
// replayed and every D2 state, as the code pools its samples over t).
Occupancy self_normalised_target(const Occupancy& replayed, const Occupancy& d2,
                                 const Membership& alpha) {
  Occupancy target = replayed;
  double z = 0.0;
  for (int t = 0; t < target.horizon(); ++t) {
    for (int s = 0; s < alpha.states(); ++s) {
      target.at(t).row(s) =
          alpha.at(t, s) * replayed.at(t).row(s) + (1.0 - alpha.at(t, s)) * d2.at(t).row(s);
    }
    z += target.at(t).sum();
  }
  z /= target.horizon();
  if (!(z > 0.0)) throw SolverError("the code target's normaliser is 0: no mass to match");
  for (int t = 0; t < target.horizon(); ++t) target.at(t) /= z;
  return target;
}

}  // namespace

ReplayEstimate replay_estimate(const TabularMDP& mdp, const Dataset& data,
                               const EstimatorOptions& options,
                               std::optional<LearnedOracle> learned) {
  const bool code = options.target == ReplayTarget::code;
  const int n1 = code ? std::min(2, data.size()) : split_size(data.size(), options.split);
  const Dataset d1 = data.slice(0, n1);
  Policy bc = behavioural_cloning(mdp, d1, options.fallback);
  std::optional<SoftOracle> soft;
  if (learned) {
    Eigen::MatrixXd distances = learned_oracle_distances(*learned, mdp, d1, bc, options.oracle);
    const OracleParams params = calibrate_tabular_oracle(distances, options.oracle.beta_fraction);
    soft = SoftOracle{std::move(distances), params, options.oracle.rule};
  }
  ReplayEstimate re{n1, soft ? soft->per_step() : tabular_membership(mdp, d1), std::move(bc),
                    Occupancy{}};
  // Only the running average needs the soft oracle itself; every other rule
  // is a product of the per-step memberships.
  const bool averaged = soft && soft->rule == PrefixRule::running_average && !code;
  // N_rep BC rollouts, on the replay stream.
  const int n_rep = options.replay_rollouts;
  const auto rollouts = [&] {
    Rng rng(options.replay_seed);
    return sample_rollouts(mdp, re.bc, n_rep, rng);
  };
  const Dataset second =
      code || options.second_term == SecondTerm::all ? data : data.slice(n1, data.size());
  if (code) {
    const Occupancy replayed =
        n_rep > 0 ? empirical_occupancy(mdp, rollouts()) : occupancy(mdp, re.bc);
    re.target = self_normalised_target(replayed, empirical_occupancy(mdp, second), re.membership);
    return re;
  }
  Occupancy replayed = [&] {
    if (averaged)
      return n_rep > 0 ? soft_weighted_visits(mdp, *soft, rollouts(), false)
                       : soft_replay_term_exact(mdp, re.bc, *soft);
    if (n_rep == 0) return replay_term_exact(mdp, re.bc, re.membership);
    Rng rng(options.replay_seed);
    return replay_term_sampled(mdp, re.bc, re.membership, n_rep, rng);
  }();
  const Occupancy residual = averaged ? soft_weighted_visits(mdp, *soft, second, true)
                                      : empirical_residual_term(mdp, re.membership, second);
  re.target = sum(std::move(replayed), residual);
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
  if (algorithm == Algorithm::select) {
    // Remark bothbad's learner: fit BC and MM on D1, keep the one whose exact
    // occupancy is nearer D2's empirical one (Σ_t TV; ties to BC), refit on D.
    const int n1 = split_size(data.size(), options.split);
    const Occupancy held_out = empirical_occupancy(mdp, data.slice(n1, data.size()));
    const Dataset d1 = data.slice(0, n1);
    const auto held_out_distance = [&](Algorithm candidate) {
      return summed_total_variation(held_out,
                                    estimate(candidate, mdp, expert, d1, options, solve).occupancy);
    };
    const bool mm = held_out_distance(Algorithm::mm) < held_out_distance(Algorithm::bc);
    Estimate chosen =
        estimate(mm ? Algorithm::mm : Algorithm::bc, mdp, expert, data, options, solve);
    chosen.algorithm = Algorithm::select;
    return chosen;
  }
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
      ReplayEstimate re = replay_estimate(mdp, data, options, learned_oracle_of(algorithm));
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
