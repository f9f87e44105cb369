// The search objective: an estimator's Monte Carlo mean gap over common random
// numbers, divided by its rate.

#include <cmath>

#include "ilgap/mean.hpp"
#include "ilgap/ordered_pool.hpp"
#include "ilgap/rates.hpp"
#include "ilgap/rng.hpp"
#include "ilgap/search.hpp"
#include "ilgap/sweep.hpp"

namespace ilgap {

PointValue evaluate_point(const SearchProblem& problem, std::span<const double> theta) {
  const TabularMDP mdp =
      build_mdp(build_family_instance(problem.family, theta, problem.n, problem.horizon));
  const ExpertReference expert = expert_reference(mdp);
  const std::string key = stream_key(mdp);
  const EstimatorOptions options;

  // Trial k's gap is delivered k-th whichever worker ran it; sums run in trial order.
  std::vector<double> gaps;
  run_in_order(
      0, static_cast<std::size_t>(problem.trials), problem.threads,
      [&](std::size_t k) {
        Rng rng(trial_seed(problem.seed, key, problem.n, problem.horizon, static_cast<int>(k)));
        const Dataset data = sample_dataset(mdp, problem.n, rng);
        // A fresh LP per trial, as in sweeps: a warm start could return another optimal vertex.
        TvMatchingLp lp(mdp);
        return estimate(problem.estimator, mdp, expert, data, options, lp).gap;
      },
      [&](std::size_t, double gap) { gaps.push_back(gap); });

  const MeanEstimate gap = mean_with_ci(gaps);
  const double rate =
      rate_value(estimator_rate(problem.estimator), mdp.states(), problem.horizon, problem.n);
  PointValue value;
  value.theta.assign(theta.begin(), theta.end());
  value.mean_gap = gap.mean;
  value.normalised_gap = gap.mean / rate;
  value.standard_error = gap.sd / std::sqrt(static_cast<double>(problem.trials)) / rate;
  return value;
}

}  // namespace ilgap
