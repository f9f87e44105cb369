#include "ilgap/walkers/game.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <memory>
#include <optional>
#include <string>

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

std::string_view game_start_name(GameStart start) {
  return start == GameStart::bc ? "bc" : "scratch";
}

GameStart parse_game_start(std::string_view name) {
  if (name == "bc") return GameStart::bc;
  if (name == "scratch") return GameStart::scratch;
  throw InputError("unknown game start '" + std::string(name) + "' (scratch, bc)");
}

std::string_view game_output_name(GameOutput output) {
  switch (output) {
    case GameOutput::automatic:
      return "auto";
    case GameOutput::final_iterate:
      return "final";
    case GameOutput::min_distance:
      return "min_ipm";
  }
  return "auto";
}

GameOutput parse_game_output(std::string_view name) {
  if (name == "auto") return GameOutput::automatic;
  if (name == "final") return GameOutput::final_iterate;
  if (name == "min_ipm") return GameOutput::min_distance;
  throw InputError("unknown game output '" + std::string(name) + "' (auto, final, min_ipm)");
}

std::string_view policy_player_name(PolicyPlayer player) {
  return player == PolicyPlayer::ars ? "ars" : "sac";
}

PolicyPlayer parse_policy_player(std::string_view name) {
  if (name == "ars") return PolicyPlayer::ars;
  if (name == "sac") return PolicyPlayer::sac;
  throw InputError("unknown policy player '" + std::string(name) + "' (ars, sac)");
}

GameResult play_moment_game(const EnvironmentFactory& env, const RidgeRegressor& bc,
                            const WeightedSample& target, const GameConfig& config) {
  if (config.rounds < 0 || config.ars_iterations < 1 || config.rollouts < 1)
    throw InputError("moment game: needs rounds >= 0, ars_iterations >= 1, rollouts >= 1");
  if (target.weights.size() == 0) throw InputError("moment game: empty target");
  const int horizon = env.max_steps();
  const MomentFeatures features =
      MomentFeatures::fit(target, config.n_features, config.lengthscale,
                          stream_seed(config.seed, Stream::game_features, 0), config.features);
  const Eigen::VectorXd target_moments = feature_moments(features, target);

  // The current policy's rollouts (the same seeds every round: common random
  // numbers make the rounds' IPM values comparable).
  const auto measure = [&](const ContinuousPolicy& policy) {
    const auto episodes =
        rollout_batch(env, policy, config.rollouts,
                      stream_seed(config.seed, Stream::game_rollouts, 0), config.threads, true);
    WeightedSample sample = empirical_sample(episodes, horizon);
    return Measurement{feature_moments(features, sample) - target_moments,
                       return_stats(episodes).mean, std::move(sample)};
  };
  std::optional<MlpDiscriminator> mlp;
  if (config.discriminator == DiscriminatorKind::mlp)
    mlp.emplace(features.map.mean, features.map.stddev, config.mlp,
                stream_seed(config.seed, Stream::game_mlp));

  // The player's observations: BC's features from BC, the task's own from scratch.
  const bool from_bc = config.start == GameStart::bc;
  const bool pick_smallest = config.output == GameOutput::min_distance ||
                             (config.output == GameOutput::automatic && from_bc);
  const ObservationFeatures player_features =
      from_bc ? ObservationFeatures([map = std::make_shared<const FeatureMap>(bc.features)](
                                        const Eigen::VectorXd& s) { return (*map)(s); })
              : ObservationFeatures([](const Eigen::VectorXd& s) { return s; });
  const int p = from_bc ? bc.features.dim() : env.obs_dim();
  LinearPolicy player =
      from_bc ? LinearPolicy{Eigen::VectorXd::Zero(p), Eigen::VectorXd::Ones(p), bc.coef}
              : LinearPolicy::zeros(p, env.act_dim());
  ObservationStatistics statistics(p);
  // From BC the player's policy is BC's regressor with the player's
  // coefficients (exactly the computation of the BC-start presets).
  const auto as_policy = [&](const LinearPolicy& iterate) {
    return from_bc ? RidgeRegressor{bc.features, iterate.weights}.as_policy() : iterate.as_policy();
  };

  // The SAC player's schedule spans the rounds the budget lets it play.
  std::optional<SacLearner> sac;
  std::vector<nn::Mlp<float>> sac_iterates;
  if (config.player == PolicyPlayer::sac) {
    if (from_bc)
      throw InputError("moment game: the SAC policy player starts from scratch (start: scratch)");
    if (config.sac_round_steps < 1)
      throw InputError("moment game: the SAC player needs sac_round_steps >= 1");
    long long rounds = config.rounds;
    if (config.max_env_steps > 0)
      rounds = std::min(
          rounds, (config.max_env_steps + config.sac_round_steps - 1) / config.sac_round_steps);
    SacConfig c = config.sac;
    c.total_steps = std::max(1LL, rounds * config.sac_round_steps);
    c.eval_every = 0;
    c.threads = config.threads;
    c.seed = stream_seed(config.seed, Stream::game_sac);
    sac.emplace(env.obs_dim(), env.act_dim(), c);
  }
  const auto current_policy = [&] { return sac ? sac->policy() : as_policy(player); };

  GameResult result;
  result.policy = current_policy();
  result.last = player;
  Eigen::MatrixXd sum_gain = Eigen::MatrixXd::Zero(env.act_dim(), p);
  Eigen::VectorXd sum_offset = Eigen::VectorXd::Zero(env.act_dim());
  BallAscent discriminator(Eigen::VectorXd::Zero(features.dim()), 0.0, config.optimistic);
  long long env_steps = 0;
  double best_distance = HUGE_VAL;
  int played = 0;  // the player's rounds (the average's denominator)
  for (int round = 0; round <= config.rounds; ++round) {
    if (round > 0 && config.max_env_steps > 0 && env_steps >= config.max_env_steps) break;
    const Eigen::VectorXd w = discriminator.play();
    if (round > 0) {
      // The policy player on -w . phi (or -f): SAC's next steps, or K
      // iterations of ARS from the current iterate.
      const RewardMap game_env(
          env, [&features, &mlp, w](const Eigen::VectorXd& s, const Eigen::VectorXd& a) {
            return mlp ? -(*mlp)(s, a) : -w.dot(features(s, a));
          });
      if (sac) {
        sac->learn(game_env, config.sac_round_steps);
        env_steps += config.sac_round_steps;
        sac_iterates.push_back(sac->actor());
        ++played;
      } else {
        const ObservationMap bc_env(game_env, player_features, p);
        const EnvironmentFactory& player_env =
            from_bc ? static_cast<const EnvironmentFactory&>(bc_env) : game_env;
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
        // From BC: V1, BC's normalisation fixed. From scratch: V2, the running
        // statistics carried over the whole game.
        ars.normalise = !from_bc;
        if (!from_bc) ars.statistics = statistics;
        ArsResult trained = train_ars(player_env, player_env, ars);
        player = std::move(trained.last);
        statistics = std::move(trained.statistics);
        env_steps += trained.env_steps;
        result.last = player;
        const Eigen::MatrixXd gain = player.weights * player.stddev.cwiseInverse().asDiagonal();
        sum_gain += gain;
        sum_offset -= gain * player.mean;
        ++played;
      }
    }
    const ContinuousPolicy current = current_policy();
    const Measurement m = measure(current);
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
    const bool candidate = from_bc || round > 0;
    if (!pick_smallest || (candidate && distance < best_distance)) {
      best_distance = distance;
      result.policy = current;
      result.policy_round = round;
    }
  }
  if (played == 0) {
    result.average = current_policy();
  } else if (sac) {
    auto actors = std::make_shared<const std::vector<nn::Mlp<float>>>(std::move(sac_iterates));
    const int act = env.act_dim();
    result.average = [actors, act](const Eigen::VectorXd& s) {
      const Eigen::VectorXf x = s.cast<float>();
      Eigen::VectorXf mean = Eigen::VectorXf::Zero(act);
      for (const auto& actor : *actors) mean += actor(x).topRows(act);
      mean /= static_cast<float>(actors->size());
      return Eigen::VectorXd(mean.array().tanh().matrix().cast<double>());
    };
  } else {
    auto gain = std::make_shared<const Eigen::MatrixXd>(sum_gain / played);
    auto offset = std::make_shared<const Eigen::VectorXd>(sum_offset / played);
    result.average = [player_features, gain, offset](const Eigen::VectorXd& s) {
      return Eigen::VectorXd(((*gain) * player_features(s) + *offset).cwiseMax(-1.0).cwiseMin(1.0));
    };
  }
  result.average_distance = measure(result.average).gap.norm();
  return result;
}

}  // namespace ilgap::walkers
