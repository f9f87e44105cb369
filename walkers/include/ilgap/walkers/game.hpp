#pragma once
// Moment matching (MM) and replay estimation (RE) as policy optimisation
// (Section 5, "Practical algorithm"): the game
//   min_pi max_{|w|<=1} w . (mu_pi - mu^),   mu = E[(1/H) sum_t phi(s_t, a_t)],
// whose inner max is the integral probability metric (IPM) of the paper's
// moment matching over the class {w . phi : |w| <= 1}: the moment distance
// |mu_pi - mu^|_2 (not the staircase interior-point method of core/).
// between the discriminator of discriminator.hpp (optimistic projected
// gradient ascent on the ball) and a policy player that improves a policy of
// BC's class, a = clip(C phi_BC(s)), by ARS (ars.hpp) on the reward
// -w . phi(s, a), started from BC. The target mu^ is a weighted sample of
// (s, a): the demonstrations (empirical_sample: MM) or the replay estimate
// (replay_estimate: RE). Generic over the environment interface. Every
// random stream is a function of (seed, round), so a game is bit-identical
// for any thread count.

#include <cstdint>
#include <vector>

#include "ilgap/walkers/ars.hpp"
#include "ilgap/walkers/bc.hpp"
#include "ilgap/walkers/discriminator.hpp"
#include "ilgap/walkers/mlp_discriminator.hpp"
#include "ilgap/walkers/replay.hpp"

namespace ilgap::walkers {

// rff: the ball {w . phi : |w| <= 1} of discriminator.hpp; mlp: the paper's
// network with a gradient penalty (mlp_discriminator.hpp). Either way the
// rounds are measured, and the output chosen, by the ball's moment distance.
enum class DiscriminatorKind { rff, mlp };

struct GameConfig {
  DiscriminatorKind discriminator = DiscriminatorKind::rff;
  MlpDiscriminatorConfig mlp;
  int rounds = 20;              // discriminator updates after the one at BC
  int ars_iterations = 2;       // ARS iterations of the policy player per round
  int directions = 8, top = 4;  // ARS's N and b
  // ARS's alpha and nu, in units of BC's coefficients: the player starts at
  // BC, near the equilibrium, and larger steps overshoot (docs/walkers.md).
  double step_size = 0.002, noise = 0.01;
  double discriminator_step = 1.0;  // eta |mu_BC - mu^| (the step in units of the gap at BC)
  bool optimistic = true;
  int n_features = 64;     // D of the discriminator's Fourier features
  double lengthscale = 0;  // 0: sqrt(obs_dim + act_dim) in normalised units
  int rollouts = 10;       // episodes of the current policy per round: mu_pi, moment distance, J
  int threads = 1;
  std::uint64_t seed = 0;
};

struct GameRound {
  int round = 0;                  // 0: BC
  long long env_steps = 0;        // the player's ARS steps so far
  double moment_distance = 0;     // the IPM |mu_pi - mu^|_2 from this round's rollouts
  double true_return = 0;         // mean task return of the same rollouts
  double discriminator_norm = 0;  // |w| (rff) or |theta|_2 (mlp) played against this round's player
};

struct GameResult {
  RidgeRegressor policy;  // the iterate with the smallest measured moment distance
  int policy_round = 0;
  RidgeRegressor last;  // the last iterate
  std::vector<GameRound> curve;
};

// env: the learner's task; start: BC (its feature map is the player's class);
// target: mu^'s weighted sample.
GameResult play_moment_game(const EnvironmentFactory& env, const RidgeRegressor& start,
                            const WeightedSample& target, const GameConfig& config);

}  // namespace ilgap::walkers
