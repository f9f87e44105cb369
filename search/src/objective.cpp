// The search objective: an estimator's Monte Carlo mean gap over common random
// numbers, divided by its rate.

#include <algorithm>
#include <cmath>
#include <exception>
#include <thread>

#include "ilgap/fit.hpp"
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

  // Trial k's gap lands in gaps[k] whichever worker ran it; sums run in trial order.
  std::vector<double> gaps(static_cast<std::size_t>(problem.trials));
  std::vector<std::exception_ptr> errors(static_cast<std::size_t>(problem.trials));
  auto run = [&](int first, int stride) {
    for (int k = first; k < problem.trials; k += stride) {
      try {
        Rng rng(trial_seed(problem.seed, key, problem.n, problem.horizon, k));
        const Dataset data = sample_dataset(mdp, problem.n, rng);
        // A fresh LP per trial, as in sweeps: a warm start could return another optimal vertex.
        TvMatchingLp lp(mdp);
        gaps[static_cast<std::size_t>(k)] =
            estimate(problem.estimator, mdp, expert, data, options, lp).gap;
      } catch (...) {
        errors[static_cast<std::size_t>(k)] = std::current_exception();
      }
    }
  };
  const int workers = std::clamp(problem.threads, 1, problem.trials);
  std::vector<std::thread> pool;
  for (int w = 1; w < workers; ++w) pool.emplace_back(run, w, workers);
  run(0, workers);
  for (auto& thread : pool) thread.join();
  for (const auto& error : errors)
    if (error) std::rethrow_exception(error);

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
