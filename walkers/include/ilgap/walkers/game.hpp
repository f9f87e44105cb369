#pragma once
// Moment matching (MM) and replay estimation (RE) as policy optimisation
// (Section 5, "Practical algorithm"): the game
//   min_pi max_{|w|<=1} w . (mu_pi - mu^),   mu = E[(1/H) sum_t phi(s_t, a_t)],
// whose inner max is the integral probability metric (IPM) of the paper's
// moment matching over the class {w . phi : |w| <= 1}: the moment distance
// |mu_pi - mu^|_2 (not the staircase interior-point method of core/).
// between the discriminator of discriminator.hpp (optimistic projected
// gradient ascent on the ball) and a policy player that runs ARS (ars.hpp) on
// the reward -w . phi(s, a): either from BC in BC's class a = clip(C phi_BC(s))
// (GameStart::bc), or from the zero policy in ARS's own class, a linear policy
// on observations normalised by the running statistics of the visited states
// (GameStart::scratch, as the paper trains MM and RE). The target mu^ is a weighted sample of
// (s, a): the demonstrations (empirical_sample: MM) or the replay estimate
// (replay_estimate: RE). Instead of ARS the player may be a SAC learner
// (sac.hpp, PolicyPlayer::sac, from scratch only) that keeps its networks and
// replay buffer from round to round and trains `sac_round_steps` environment
// steps per round on the current reward, as the paper's released learner
// does. Generic over the environment interface. Every
// random stream is a function of (seed, round), so a game is bit-identical
// for any thread count.

#include <cstdint>
#include <string_view>
#include <vector>

#include "ilgap/walkers/ars.hpp"
#include "ilgap/walkers/bc.hpp"
#include "ilgap/walkers/discriminator.hpp"
#include "ilgap/walkers/mlp_discriminator.hpp"
#include "ilgap/walkers/replay.hpp"
#include "ilgap/walkers/sac.hpp"

namespace ilgap::walkers {

// Where the policy player starts, and in which class it plays (see above).
enum class GameStart { bc, scratch };
std::string_view game_start_name(GameStart start);  // "bc", "scratch"
GameStart parse_game_start(std::string_view name);  // InputError otherwise

// Which iterate the game returns: the last one, or the one with the smallest
// measured moment distance (round 0 a candidate only when it is BC);
// automatic: the last from scratch, the smallest distance from BC (the rule
// of the BC-start presets, kept so that their results stay the same).
enum class GameOutput { automatic, final_iterate, min_distance };
std::string_view game_output_name(GameOutput output);  // "auto", "final", "min_ipm"
GameOutput parse_game_output(std::string_view name);   // InputError otherwise

// ball: the ball {w . phi : |w| <= 1} of discriminator.hpp over `features`;
// mlp: the paper's network with a gradient penalty (mlp_discriminator.hpp).
// Either way the rounds are measured, and the output chosen, by the ball's
// moment distance.
enum class DiscriminatorKind { ball, mlp };

// The policy player: ARS on a linear policy, or SAC (see above).
enum class PolicyPlayer { ars, sac };
std::string_view policy_player_name(PolicyPlayer player);  // "ars", "sac"
PolicyPlayer parse_policy_player(std::string_view name);   // InputError otherwise

struct GameConfig {
  GameStart start = GameStart::bc;
  PolicyPlayer player = PolicyPlayer::ars;
  // The SAC player's settings; the game sets its seed, threads and schedule
  // length (rounds x sac_round_steps, or max_env_steps where smaller), and
  // evaluates nothing itself.
  SacConfig sac;
  long long sac_round_steps = 5000;  // the released learner's inner_steps
  DiscriminatorKind discriminator = DiscriminatorKind::ball;
  MlpDiscriminatorConfig mlp;
  GameOutput output = GameOutput::automatic;
  int rounds = 20;  // discriminator updates after the one at the start
  // The player's step budget: the game ends after the round in which its
  // environment steps reach it (0: no budget, `rounds` rounds).
  long long max_env_steps = 0;
  int ars_iterations = 2;       // K: ARS iterations of the policy player per round
  int directions = 8, top = 4;  // ARS's N and b
  // ARS's alpha and nu, in units of BC's coefficients: the player starts at
  // BC, near the equilibrium, and larger steps overshoot (docs/walkers.md).
  double step_size = 0.002, noise = 0.01;
  double discriminator_step = 1.0;  // eta |mu_BC - mu^| (the step in units of the gap at BC)
  bool optimistic = true;
  int n_features = 64;  // D of the discriminator's Fourier features
  // The ball's features: bounded_fourier, or saturated_fourier (with a saturated linear part)
  FeatureKind features = FeatureKind::bounded_fourier;
  double lengthscale = 0;  // 0: sqrt(obs_dim + act_dim) in normalised units
  int rollouts = 10;       // episodes of the current policy per round: mu_pi, moment distance, J
  int threads = 1;
  std::uint64_t seed = 0;
};

struct GameRound {
  int round = 0;               // 0: the start (BC or the zero policy)
  long long env_steps = 0;     // the player's ARS steps so far
  double moment_distance = 0;  // the IPM |mu_pi - mu^|_2 from this round's rollouts
  double true_return = 0;      // mean task return of the same rollouts
  double discriminator_norm =
      0;  // |w| (ball) or |theta|_2 (mlp) played against this round's player
};

struct GameResult {
  ContinuousPolicy policy;  // the output (config.output)
  int policy_round = 0;
  LinearPolicy last;  // ARS: the player's last iterate, on the player's observations
  // The player's iterates of rounds 1..R averaged as maps of its observations
  // before the squashing: ARS's as affine maps, clip(mean_k A_k x + mean_k b_k)
  // with A_k = W_k diag(1/std_k), b_k = -A_k mean_k; SAC's actor means,
  // tanh(mean_k mu_k(s)) (the start itself when rounds = 0).
  ContinuousPolicy average;
  double average_distance = 0;  // its moment distance, measured as the rounds' are
  std::vector<GameRound> curve;
};

// env: the learner's task; bc: BC, the start and the player's class with
// GameStart::bc (unused from scratch); target: mu^'s weighted sample.
GameResult play_moment_game(const EnvironmentFactory& env, const RidgeRegressor& bc,
                            const WeightedSample& target, const GameConfig& config);

}  // namespace ilgap::walkers
