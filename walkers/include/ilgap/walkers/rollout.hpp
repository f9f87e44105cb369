#pragma once
// Episodes of a policy in any walker (environment.hpp), alone or as a parallel batch. Each episode
// draws from its own stream (seeded by its own seed), and a batch stores
// episode i at index i, so a batch is bit-identical for any thread count.

#include <Eigen/Core>
#include <cstdint>
#include <functional>
#include <span>
#include <vector>

#include "ilgap/mean.hpp"
#include "ilgap/walkers/environment.hpp"

namespace ilgap::walkers {

// A deterministic policy on continuous observations and actions (the walkers'
// pi: s -> a; the tabular ilgap::Policy is another type). Must be safe to call
// from several threads at once (read-only state).
using ContinuousPolicy = std::function<Eigen::VectorXd(const Eigen::VectorXd&)>;

// One episode. Column t of observations/actions is (s_t, a_t), t = 0..T-1;
// actions are the policy's outputs (before the environment's action noise).
struct Trajectory {
  Eigen::MatrixXd observations;  // obs_dim x T
  Eigen::MatrixXd actions;       // act_dim x T
  Eigen::VectorXd rewards;       // T
  double total_return = 0;
  bool terminated = false;  // failed before max_steps
  int length() const { return static_cast<int>(rewards.size()); }
};

// Seed of episode `index` of a batch with base seed `base`.
std::uint64_t episode_seed(std::uint64_t base, std::uint64_t index);

// Runs one episode in env; record = false keeps only the return and length.
Trajectory rollout(Environment& env, const ContinuousPolicy& policy, std::uint64_t seed,
                   bool record = true);

// Episodes seeds[i] -> result[i], in parallel on `threads` threads
// (ordered_pool.hpp), each with its own Environment from the factory.
std::vector<Trajectory> rollout_batch(const EnvironmentFactory& factory,
                                      const ContinuousPolicy& policy,
                                      std::span<const std::uint64_t> seeds, int threads,
                                      bool record = true);
// n episodes with seeds episode_seed(base, 0..n-1).
std::vector<Trajectory> rollout_batch(const EnvironmentFactory& factory,
                                      const ContinuousPolicy& policy, int n, std::uint64_t base,
                                      int threads, bool record = true);

// Runs body(i, worker) for i in [0, n) on `threads` threads of the ordered
// pool (ordered_pool.hpp); worker in [0, threads) identifies the calling
// thread (for per-thread workspaces). The first failing body in order rethrows.
void parallel_for(int n, int threads, const std::function<void(int, int)>& body);

// The episodes' returns: mean, sample standard deviation and 95% interval
// (mean.hpp's mean_with_ci), range, and the mean episode length; all 0 for no
// episodes.
struct ReturnStats {
  double mean = 0, stddev = 0, min = 0, max = 0, mean_length = 0;
  Interval ci95;
};
ReturnStats return_stats(std::span<const Trajectory> episodes);

}  // namespace ilgap::walkers
