#include "ilgap/walkers/rollout.hpp"

#include <algorithm>
#include <array>
#include <atomic>
#include <cmath>
#include <exception>
#include <memory>
#include <mutex>
#include <thread>

#include "ilgap/walkers/streams.hpp"

namespace ilgap::walkers {

std::uint64_t episode_seed(std::uint64_t base, std::uint64_t index) {
  return stream_seed(base, Stream::episode, index);
}

Trajectory rollout(Environment& env, const ContinuousPolicy& policy, std::uint64_t seed, bool record) {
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
  threads = std::max(1, std::min(threads, n));
  if (threads == 1) {
    for (int i = 0; i < n; ++i) body(i, 0);
    return;
  }
  std::atomic<int> next{0};
  std::exception_ptr failure;
  std::mutex failure_mutex;
  std::vector<std::thread> pool;
  pool.reserve(static_cast<std::size_t>(threads));
  for (int worker = 0; worker < threads; ++worker) {
    pool.emplace_back([&, worker] {
      try {
        for (int i = next++; i < n; i = next++) body(i, worker);
      } catch (...) {
        const std::lock_guard lock(failure_mutex);
        if (!failure) failure = std::current_exception();
        next = n;
      }
    });
  }
  for (auto& thread : pool) thread.join();
  if (failure) std::rethrow_exception(failure);
}

std::vector<Trajectory> rollout_batch(const EnvironmentFactory& factory, const ContinuousPolicy& policy,
                                      std::span<const std::uint64_t> seeds, int threads,
                                      bool record) {
  const int n = static_cast<int>(seeds.size());
  std::vector<Trajectory> out(seeds.size());
  threads = std::max(1, std::min(threads, n));
  std::vector<std::unique_ptr<Environment>> envs;
  for (int w = 0; w < threads; ++w) envs.push_back(factory.make());
  parallel_for(n, threads, [&](int i, int worker) {
    out[static_cast<std::size_t>(i)] =
        rollout(*envs[static_cast<std::size_t>(worker)], policy, seeds[static_cast<std::size_t>(i)],
                record);
  });
  return out;
}

std::vector<Trajectory> rollout_batch(const EnvironmentFactory& factory, const ContinuousPolicy& policy,
                                      int n, std::uint64_t base, int threads, bool record) {
  std::vector<std::uint64_t> seeds(static_cast<std::size_t>(n));
  for (int i = 0; i < n; ++i)
    seeds[static_cast<std::size_t>(i)] = episode_seed(base, static_cast<std::uint64_t>(i));
  return rollout_batch(factory, policy, seeds, threads, record);
}

ReturnStats return_stats(std::span<const Trajectory> episodes) {
  ReturnStats s;
  if (episodes.empty()) return s;
  s.min = HUGE_VAL;
  s.max = -HUGE_VAL;
  for (const auto& e : episodes) {
    s.mean += e.total_return;
    s.mean_length += e.length();
    s.min = std::min(s.min, e.total_return);
    s.max = std::max(s.max, e.total_return);
  }
  const auto n = static_cast<double>(episodes.size());
  s.mean /= n;
  s.mean_length /= n;
  double squares = 0;
  for (const auto& e : episodes) squares += (e.total_return - s.mean) * (e.total_return - s.mean);
  s.stddev = episodes.size() > 1 ? std::sqrt(squares / (n - 1)) : 0.0;
  return s;
}

}  // namespace ilgap::walkers
