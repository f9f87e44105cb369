#pragma once
// Augmented Random Search, V2-t (Mania, Guy and Recht 2018, Algorithm 2):
// a linear policy on observations normalised by running mean/std, updated
// from the top-b of N antithetic random directions; during training the
// per-step healthy bonus is subtracted from the reward ("survival-bonus shift").

#include <cmath>
#include <cstdint>
#include <functional>
#include <optional>
#include <vector>

#include "ilgap/walkers/environment.hpp"
#include "ilgap/walkers/linear_policy.hpp"

namespace ilgap::walkers {

// Running mean / variance of the visited observations (Welford, merged in a
// fixed order): ARS V2's normalisation. A policy player that runs ARS a few
// iterations at a time carries it from one call to the next.
struct ObservationStatistics {
  double count = 0;
  Eigen::VectorXd mean, m2;
  explicit ObservationStatistics(int dim = 0)
      : mean(Eigen::VectorXd::Zero(dim)), m2(Eigen::VectorXd::Zero(dim)) {}
  void add_columns(const Eigen::MatrixXd& x);
  Eigen::VectorXd stddev() const;  // 1 where the variance is (near) zero
};

struct ArsConfig {
  int iterations = 1000;
  int directions = 8;               // N
  int top = 4;                      // b <= N
  double step_size = 0.02;          // alpha
  double noise = 0.03;              // nu
  double shift = 1.0;               // subtracted from each training reward
  int eval_every = 10;              // iterations between evaluations (in the evaluation factory)
  int eval_episodes = 10;           // 0: no evaluation (best stays the initial policy)
  double target_return = HUGE_VAL;  // stop once an evaluation reaches it
  double max_seconds = HUGE_VAL;    // wall-clock budget
  int threads = 1;
  std::uint64_t seed = 0;
  // Warm start (e.g. from BC): the first iterate, normalisation included.
  std::optional<LinearPolicy> initial;
  // V2 (true): normalise by the running statistics of the visited states, which
  // replace the initial normalisation after the first iteration. V1 (false):
  // keep the initial normalisation fixed.
  bool normalise = true;
  // V2 continued: the running statistics start from these (their dimension
  // must be the observations'); none: from no states.
  std::optional<ObservationStatistics> statistics;
};

struct ArsLogEntry {
  int iteration = 0;
  long long env_steps = 0;  // training steps so far (evaluation excluded)
  double seconds = 0;
  double eval_mean = 0, eval_std = 0;
};

struct ArsResult {
  LinearPolicy best;  // the best evaluated policy (with its normalisation)
  LinearPolicy last;  // the last iterate
  double best_return = 0;
  int best_iteration = 0;
  long long best_env_steps = 0;
  int iterations = 0;
  long long env_steps = 0;
  double seconds = 0;
  std::vector<ArsLogEntry> log;
  ObservationStatistics statistics;  // of every training state seen, including config's
};

// Trains in `training`; evaluates (and picks the best policy) in `evaluation`,
// usually the same task without action noise or initial shift.
ArsResult train_ars(const EnvironmentFactory& training, const EnvironmentFactory& evaluation,
                    const ArsConfig& config,
                    const std::function<void(const ArsLogEntry&)>& on_log = {});

}  // namespace ilgap::walkers
