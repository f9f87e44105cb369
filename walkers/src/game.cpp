#include "ilgap/walkers/game.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <optional>

#include "ilgap/errors.hpp"
#include "ilgap/walkers/environment_maps.hpp"
#include "ilgap/walkers/streams.hpp"

namespace ilgap::walkers {

namespace {

struct Measurement {
  Eigen::VectorXd gap;  // mu_pi - mu^
  double true_return = 0;
  WeightedSample sample;  // the rollouts' (s, a), for the MLP discriminator
};

}  // namespace

GameResult play_moment_game(const EnvironmentFactory& env, const RidgeRegressor& start,
                            const WeightedSample& target, const GameConfig& config) {
  if (config.rounds < 0 || config.ars_iterations < 1 || config.rollouts < 1)
    throw InputError("moment game: needs rounds >= 0, ars_iterations >= 1, rollouts >= 1");
  if (target.weights.size() == 0) throw InputError("moment game: empty target");
  const int horizon = env.max_steps();
  const MomentFeatures features =
      MomentFeatures::fit(target, config.n_features, config.lengthscale,
                          stream_seed(config.seed, Stream::game_features, 0));
  const Eigen::VectorXd target_moments = feature_moments(features, target);

  // The current policy's rollouts (the same seeds every round: common random
  // numbers make the rounds' IPM values comparable).
  const auto measure = [&](const RidgeRegressor& policy) {
    const auto episodes =
        rollout_batch(env, policy.as_policy(), config.rollouts,
                      stream_seed(config.seed, Stream::game_rollouts, 0), config.threads, true);
    WeightedSample sample = empirical_sample(episodes, horizon);
    return Measurement{feature_moments(features, sample) - target_moments,
                       return_stats(episodes).mean, std::move(sample)};
  };
  std::optional<MlpDiscriminator> mlp;
  if (config.discriminator == DiscriminatorKind::mlp)
    mlp.emplace(features.map.mean, features.map.stddev, config.mlp,
                stream_seed(config.seed, Stream::game_mlp));

  GameResult result;
  result.policy = start;
  result.last = start;
  BallAscent discriminator(Eigen::VectorXd::Zero(features.dim()), 0.0, config.optimistic);
  const int p = start.features.dim();
  const ObservationFeatures player_features = [&start](const Eigen::VectorXd& s) {
    return start.features(s);
  };
  LinearPolicy player{Eigen::VectorXd::Zero(p), Eigen::VectorXd::Ones(p), start.coef};
  long long env_steps = 0;
  double best_distance = HUGE_VAL;
  for (int round = 0; round <= config.rounds; ++round) {
    const Eigen::VectorXd w = discriminator.play();
    if (round > 0) {
      // The policy player: ARS on -w . phi from the current iterate, in BC's class.
      const RewardMap game_env(
          env, [&features, &mlp, w](const Eigen::VectorXd& s, const Eigen::VectorXd& a) {
            return mlp ? -(*mlp)(s, a) : -w.dot(features(s, a));
          });
      const ObservationMap player_env(game_env, player_features, p);
      ArsConfig ars;
      ars.iterations = config.ars_iterations;
      ars.directions = config.directions;
      ars.top = config.top;
      ars.step_size = config.step_size;
      ars.noise = config.noise;
      ars.shift = 0;
      ars.eval_episodes = 0;
      ars.threads = config.threads;
      ars.seed = stream_seed(config.seed, Stream::game_ars, round);
      ars.initial = player;
      ars.normalise = false;
      const ArsResult trained = train_ars(player_env, player_env, ars);
      player = trained.last;
      env_steps += trained.env_steps;
      result.last.coef = player.weights;
    }
    const Measurement m = measure(result.last);
    const double distance = m.gap.norm();  // the IPM over the discriminator ball
    if (round == 0) discriminator.set_step(config.discriminator_step / std::max(distance, 1e-12));
    const double played_norm = mlp ? mlp->network().parameters.norm() : w.norm();
    if (mlp) {
      // Step eta_0 / k in round k >= 1, as the released learner's outer loop.
      mlp->update(m.sample, target, config.mlp.learning_rate / std::max(round, 1),
                  stream_seed(config.seed, Stream::game_mlp, round));
    } else {
      discriminator.update(m.gap);
    }
    result.curve.push_back({round, env_steps, distance, m.true_return, played_norm});
    if (distance < best_distance) {
      best_distance = distance;
      result.policy = result.last;
      result.policy_round = round;
    }
  }
  return result;
}

}  // namespace ilgap::walkers
