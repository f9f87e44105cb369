#include "ilgap/walkers/rollout.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <memory>

#include "ilgap/mean.hpp"
#include "ilgap/ordered_pool.hpp"

#include "ilgap/walkers/streams.hpp"

namespace ilgap::walkers {

std::uint64_t episode_seed(std::uint64_t base, std::uint64_t index) {
  return stream_seed(base, Stream::episode, index);
}

Trajectory rollout(Environment& env, const ContinuousPolicy& policy, std::uint64_t seed,
                   bool record) {
  Rng rng(seed);
  std::vector<double> observations, actions, rewards;
  Trajectory out;
  Eigen::VectorXd obs = env.reset(rng);
  const auto obs_dim = obs.size();
  Eigen::Index act_dim = 0;
  int length = 0;
  while (true) {
    const Eigen::VectorXd action = policy(obs);
    act_dim = action.size();
    if (record) {
      observations.insert(observations.end(), obs.data(), obs.data() + obs.size());
      actions.insert(actions.end(), action.data(), action.data() + action.size());
    }
    const StepResult step = env.step(action, rng);
    ++length;
    out.total_return += step.reward;
    if (record) rewards.push_back(step.reward);
    if (step.terminated || step.truncated) {
      out.terminated = step.terminated;
      break;
    }
    obs = env.observation();
  }
  if (record) {
    out.observations = Eigen::Map<const Eigen::MatrixXd>(observations.data(), obs_dim, length);
    out.actions = Eigen::Map<const Eigen::MatrixXd>(actions.data(), act_dim, length);
    out.rewards = Eigen::Map<const Eigen::VectorXd>(rewards.data(), length);
  } else {
    out.rewards = Eigen::VectorXd::Zero(length);
  }
  return out;
}

void parallel_for(int n, int threads, const std::function<void(int, int)>& body) {
  // Nothing to deliver: each body writes its own slot.
  run_in_order(
      0, static_cast<std::size_t>(std::max(n, 0)), threads,
      [&](std::size_t i, int worker) {
        body(static_cast<int>(i), worker);
        return true;
      },
      [](std::size_t, bool) {});
}

std::vector<Trajectory> rollout_batch(const EnvironmentFactory& factory,
                                      const ContinuousPolicy& policy,
                                      std::span<const std::uint64_t> seeds, int threads,
                                      bool record) {
  std::vector<Trajectory> out(seeds.size());
  // One environment per worker of the pool (it uses at most this many).
  const auto workers = std::clamp<std::size_t>(static_cast<std::size_t>(std::max(threads, 1)), 1,
                                               std::max<std::size_t>(seeds.size(), 1));
  std::vector<std::unique_ptr<Environment>> envs;
  for (std::size_t w = 0; w < workers; ++w) envs.push_back(factory.make());
  run_in_order(
      0, seeds.size(), threads,
      [&](std::size_t i, int worker) {
        return rollout(*envs[static_cast<std::size_t>(worker)], policy, seeds[i], record);
      },
      [&](std::size_t i, Trajectory& episode) { out[i] = std::move(episode); });
  return out;
}

std::vector<Trajectory> rollout_batch(const EnvironmentFactory& factory,
                                      const ContinuousPolicy& policy, int n, std::uint64_t base,
                                      int threads, bool record) {
  std::vector<std::uint64_t> seeds(static_cast<std::size_t>(n));
  for (int i = 0; i < n; ++i)
    seeds[static_cast<std::size_t>(i)] = episode_seed(base, static_cast<std::uint64_t>(i));
  return rollout_batch(factory, policy, seeds, threads, record);
}

ReturnStats return_stats(std::span<const Trajectory> episodes) {
  ReturnStats s;
  if (episodes.empty()) return s;
  std::vector<double> returns;
  s.min = HUGE_VAL;
  s.max = -HUGE_VAL;
  for (const auto& e : episodes) {
    returns.push_back(e.total_return);
    s.mean_length += e.length();
    s.min = std::min(s.min, e.total_return);
    s.max = std::max(s.max, e.total_return);
  }
  s.mean_length /= static_cast<double>(episodes.size());
  const MeanEstimate estimate = mean_with_ci(returns);
  s.mean = estimate.mean;
  s.stddev = estimate.sd;
  s.ci95 = estimate.ci;
  return s;
}

}  // namespace ilgap::walkers
