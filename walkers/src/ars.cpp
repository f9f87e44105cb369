#include "ilgap/walkers/ars.hpp"

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <memory>
#include <numeric>
#include <random>

#include "ilgap/errors.hpp"
#include "ilgap/walkers/streams.hpp"

namespace ilgap::walkers {

void ObservationStatistics::add_columns(const Eigen::MatrixXd& x) {
  for (Eigen::Index t = 0; t < x.cols(); ++t) {
    count += 1;
    const Eigen::VectorXd delta = x.col(t) - mean;
    mean += delta / count;
    m2 += delta.cwiseProduct(x.col(t) - mean);
  }
}

Eigen::VectorXd ObservationStatistics::stddev() const {
  Eigen::VectorXd s(mean.size());
  for (Eigen::Index i = 0; i < s.size(); ++i) {
    const double var = count > 1 ? m2[i] / count : 0.0;
    s[i] = var > 1e-12 ? std::sqrt(var) : 1.0;
  }
  return s;
}

ArsResult train_ars(const EnvironmentFactory& training, const EnvironmentFactory& evaluation,
                    const ArsConfig& config,
                    const std::function<void(const ArsLogEntry&)>& on_log) {
  if (config.directions < 1 || config.top < 1 || config.top > config.directions)
    throw InputError("ARS needs 1 <= top <= directions");
  const auto start = std::chrono::steady_clock::now();
  const auto elapsed = [&] {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  };
  const int obs_dim = training.obs_dim(), act_dim = training.act_dim();
  const int threads = std::max(1, config.threads);
  std::vector<std::unique_ptr<Environment>> envs;
  for (int w = 0; w < threads; ++w) envs.push_back(training.make());

  LinearPolicy current = config.initial ? *config.initial : LinearPolicy::zeros(obs_dim, act_dim);
  if (current.weights.rows() != act_dim || current.weights.cols() != obs_dim ||
      current.mean.size() != obs_dim || current.stddev.size() != obs_dim)
    throw InputError("ARS: the initial policy's dimensions do not match the environment");
  ObservationStatistics stats = config.statistics.value_or(ObservationStatistics(obs_dim));
  if (stats.mean.size() != obs_dim || stats.m2.size() != obs_dim)
    throw InputError("ARS: the running statistics' dimension does not match the environment");
  ArsResult result;
  result.best = current;
  result.best_return = -HUGE_VAL;

  const int n_dir = config.directions;
  std::vector<Eigen::MatrixXd> deltas(static_cast<std::size_t>(n_dir));
  std::vector<Trajectory> episodes(static_cast<std::size_t>(2 * n_dir));
  for (int iteration = 1; iteration <= config.iterations; ++iteration) {
    const std::uint64_t iteration_seed = stream_seed(config.seed, Stream::ars, iteration);
    Rng rng(iteration_seed);
    std::normal_distribution<double> gauss(0.0, 1.0);
    for (auto& delta : deltas) {
      delta.resize(act_dim, obs_dim);
      for (Eigen::Index i = 0; i < delta.size(); ++i) delta.data()[i] = gauss(rng);
    }
    // Episode 2k uses M + nu delta_k, 2k+1 uses M - nu delta_k; both start
    // from the same reset (common random numbers).
    parallel_for(2 * n_dir, threads, [&](int e, int worker) {
      LinearPolicy perturbed = current;
      const double sign = e % 2 == 0 ? 1.0 : -1.0;
      perturbed.weights += sign * config.noise * deltas[static_cast<std::size_t>(e / 2)];
      const ContinuousPolicy policy = [&perturbed](const Eigen::VectorXd& obs) {
        return perturbed.act(obs);
      };
      episodes[static_cast<std::size_t>(e)] =
          rollout(*envs[static_cast<std::size_t>(worker)], policy,
                  episode_seed(iteration_seed, static_cast<std::uint64_t>(e / 2)), true);
    });
    std::vector<double> plus(static_cast<std::size_t>(n_dir)), minus(plus.size());
    for (int k = 0; k < n_dir; ++k) {
      const auto& ep = episodes[static_cast<std::size_t>(2 * k)];
      const auto& em = episodes[static_cast<std::size_t>(2 * k + 1)];
      plus[static_cast<std::size_t>(k)] = ep.total_return - config.shift * ep.length();
      minus[static_cast<std::size_t>(k)] = em.total_return - config.shift * em.length();
    }
    for (const auto& e : episodes) {
      stats.add_columns(e.observations);
      result.env_steps += e.length();
    }
    std::vector<int> order(static_cast<std::size_t>(n_dir));
    std::iota(order.begin(), order.end(), 0);
    std::stable_sort(order.begin(), order.end(), [&](int a, int b) {
      return std::max(plus[static_cast<std::size_t>(a)], minus[static_cast<std::size_t>(a)]) >
             std::max(plus[static_cast<std::size_t>(b)], minus[static_cast<std::size_t>(b)]);
    });
    double sum = 0, squares = 0;
    for (int i = 0; i < config.top; ++i) {
      const auto k = static_cast<std::size_t>(order[static_cast<std::size_t>(i)]);
      sum += plus[k] + minus[k];
    }
    const double mean = sum / (2.0 * config.top);
    for (int i = 0; i < config.top; ++i) {
      const auto k = static_cast<std::size_t>(order[static_cast<std::size_t>(i)]);
      squares += (plus[k] - mean) * (plus[k] - mean) + (minus[k] - mean) * (minus[k] - mean);
    }
    const double sigma_r = std::sqrt(squares / (2.0 * config.top));
    Eigen::MatrixXd step = Eigen::MatrixXd::Zero(act_dim, obs_dim);
    for (int i = 0; i < config.top; ++i) {
      const auto k = static_cast<std::size_t>(order[static_cast<std::size_t>(i)]);
      step += (plus[k] - minus[k]) * deltas[k];
    }
    if (sigma_r > 1e-12) current.weights += config.step_size / (config.top * sigma_r) * step;
    // V2: the next iteration normalises with the statistics of every state seen so far.
    if (config.normalise) {
      current.mean = stats.mean;
      current.stddev = stats.stddev();
    }
    result.iterations = iteration;

    const bool last = iteration == config.iterations || elapsed() > config.max_seconds;
    if (config.eval_episodes > 0 && (iteration % config.eval_every == 0 || last)) {
      const auto evals =
          rollout_batch(evaluation, current.as_policy(), config.eval_episodes,
                        stream_seed(config.seed, Stream::ars_eval, iteration), threads, false);
      const ReturnStats s = return_stats(evals);
      ArsLogEntry entry{iteration, result.env_steps, elapsed(), s.mean, s.stddev};
      result.log.push_back(entry);
      if (on_log) on_log(entry);
      if (s.mean > result.best_return) {
        result.best_return = s.mean;
        result.best = current;
        result.best_iteration = iteration;
        result.best_env_steps = result.env_steps;
      }
      if (s.mean >= config.target_return) break;
    }
    if (last) break;
  }
  result.last = current;
  result.statistics = std::move(stats);
  result.seconds = elapsed();
  return result;
}

}  // namespace ilgap::walkers
