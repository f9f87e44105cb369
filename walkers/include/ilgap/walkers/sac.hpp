#pragma once
// Soft actor-critic (Haarnoja et al. 2018; the paper's RL player, table
// sacparams) on any EnvironmentFactory: a squashed Gaussian actor
// a = tanh(mu(s) + sigma(s) eps), twin critics with Polyak-averaged target
// networks, the temperature alpha tuned to the target entropy -act_dim, and
// a replay buffer. Every `train_freq` environment steps it takes
// `gradient_steps` updates (the update-to-data ratio is their quotient) on
// minibatches drawn with replacement. Defaults: the paper's gamma 0.98,
// tau 0.02, 64 / 64, 256 x 2 ReLU, learning rate 7.3e-4 decayed linearly to
// 0; the rest as Stable Baselines 3's defaults, which the paper's released
// learner keeps (batch 256, 100 uniform random steps before learning, a
// buffer of 10^6, alpha from 1). docs/walkers.md lists the deviations. Training is sequential
// except for the two critics, which may run on two threads; results do not depend on `threads`.

#include <cstdint>
#include <functional>
#include <memory>
#include <vector>

#include "ilgap/nn/mlp.hpp"
#include "ilgap/walkers/environment.hpp"
#include "ilgap/walkers/rollout.hpp"

namespace ilgap::walkers {

struct SacConfig {
  int width = 256, depth = 2;
  double gamma = 0.98, tau = 0.02;
  int train_freq = 64, gradient_steps = 64;
  int batch = 256;
  double learning_rate = 7.3e-4;
  bool linear_schedule = true;      // learning rate x (1 - progress)
  bool optimistic = false;          // OAdam for actor, critics and temperature
  long long total_steps = 100000;   // the learning-rate schedule's length and the buffer's bound
  long long learning_starts = 100;  // uniform random actions before the first update
  long long buffer_size = 1000000;
  double initial_alpha = 1.0;
  long long eval_every = 10000;  // environment steps between evaluations (0: none)
  int eval_episodes = 5;
  int threads = 1;
  std::uint64_t seed = 0;
};

struct SacPoint {
  long long env_steps = 0, updates = 0;
  double eval_return = 0;  // mean return of the deterministic policy tanh(mu(s))
  double alpha = 0;
  double seconds = 0;
};

struct SacResult {
  nn::Mlp<float> actor;  // outputs (mu, log sigma), 2 act_dim
  std::vector<SacPoint> curve;
  long long env_steps = 0, updates = 0;
  // CPU seconds of the calling thread stepping (with the actor's forward pass)
  // and updating (with threads = 2, the second critic's thread is not counted).
  double env_seconds = 0, update_seconds = 0;
  // The deterministic policy tanh(mu(s)).
  ContinuousPolicy policy() const;
};

// A learner whose whole state (networks, optimisers, temperature, replay
// buffer, random streams, step count) persists from one call of learn to the
// next: the moment game's policy player trains one on a reward that changes
// round after round (game.hpp). The buffer keeps each transition's reward as
// it was when the step was taken, as the released learner's does.
class SacLearner {
 public:
  SacLearner(int obs_dim, int act_dim, const SacConfig& config);
  ~SacLearner();
  SacLearner(SacLearner&&) noexcept;
  SacLearner& operator=(SacLearner&&) noexcept;

  // `steps` more environment steps on env, from a fresh episode; the first
  // config.learning_starts steps of the learner's life are uniform random.
  // on_point (may be empty) is called after each evaluation (config.eval_every).
  void learn(const EnvironmentFactory& env, long long steps,
             const std::function<void(const SacPoint&)>& on_point = {});

  const nn::Mlp<float>& actor() const;
  ContinuousPolicy policy() const;  // the deterministic policy tanh(mu(s))
  long long env_steps() const;
  long long updates() const;
  double env_seconds() const;  // as SacResult's
  double update_seconds() const;

 private:
  struct State;
  std::unique_ptr<State> state_;
};

// The deterministic policy tanh(mu(s)) of an actor with outputs (mu, log sigma).
ContinuousPolicy deterministic_policy(const nn::Mlp<float>& actor);

// A learner trained for config.total_steps steps; on_point as learn's.
SacResult train_sac(const EnvironmentFactory& env, const SacConfig& config,
                    const std::function<void(const SacPoint&)>& on_point = {});

}  // namespace ilgap::walkers
