// The moment-matching game (walkers/discriminator.hpp, game.hpp): the
// discriminator's best response in closed form, optimistic against plain
// gradient play on a bilinear game, and a small game on the compass walker.

#include <catch2/catch.hpp>
#include <cmath>
#include <random>
#include <vector>

#include "ilgap/walkers/bc.hpp"
#include "ilgap/walkers/compass_env.hpp"
#include "ilgap/walkers/compass_expert.hpp"
#include "ilgap/walkers/discriminator.hpp"
#include "ilgap/walkers/environment_maps.hpp"
#include "ilgap/walkers/game.hpp"
#include "ilgap/walkers/replay.hpp"
#include "ilgap/walkers/rollout.hpp"

namespace {

using namespace ilgap::walkers;

const CompassModel& default_model() {
  static const CompassModel model(CompassParams{}, CompassIntegration{});
  return model;
}

// A small MM game on the compass walker (standard task, H = 80): BC on 3
// demonstrations, target = their empirical sample.
struct SmallGame {
  CompassOptions options;
  std::unique_ptr<CompassWalker> walker;
  std::vector<Trajectory> demos;
  RidgeRegressor bc;
  explicit SmallGame(FeatureKind kind = FeatureKind::fourier, int h = 80, int n = 3) {
    options.max_steps = h;
    walker = std::make_unique<CompassWalker>(default_model(), options);
    const ContinuousPolicy expert =
        make_tracking_expert(default_model(), TrackingGains{}, options.torque_limit).as_policy();
    demos = rollout_batch(*walker, expert, n, 41, 1);
    BcConfig config;
    config.features = kind;
    config.n_fourier = 16;
    config.ridge = 1e-5;
    bc = RidgeRegressor::fit(stack_observations(demos), stack_actions(demos), config, 3);
  }
  GameResult play(int threads, int rounds = 4) const {
    GameConfig config;
    config.rounds = rounds;
    config.ars_iterations = 2;
    config.directions = 4;
    config.top = 2;
    config.n_features = 32;
    config.rollouts = 4;
    config.threads = threads;
    config.seed = 17;
    return play_moment_game(*walker, bc, empirical_sample(demos, options.max_steps), config);
  }
};

}  // namespace

TEST_CASE("the discriminator's best response is (mu_pi - mu^) / |mu_pi - mu^|", "[game]") {
  // Independent maximisation of w . g over the unit ball by random search:
  // 200000 uniform points of the ball never beat the closed form, and the best
  // of 200000 uniform points of the sphere comes within 1e-3 of it (in d = 3 a
  // cap 1 - cos < e holds a fraction e/2 of the sphere: missing it 200000
  // times at e = 1e-3 has probability e^-100).
  std::mt19937_64 rng(5);
  std::normal_distribution<double> gauss(0.0, 1.0);
  std::uniform_real_distribution<double> uniform(0.0, 1.0);
  for (int trial = 0; trial < 5; ++trial) {
    Eigen::VectorXd gap(3);
    for (int i = 0; i < 3; ++i) gap[i] = gauss(rng);
    const Eigen::VectorXd w = best_response(gap);
    CHECK(w.norm() == Approx(1.0).epsilon(1e-14));
    CHECK(w.dot(gap) == Approx(gap.norm()).epsilon(1e-14));
    double best_ball = -HUGE_VAL, best_sphere = -HUGE_VAL;
    for (int k = 0; k < 200000; ++k) {
      Eigen::VectorXd v(3);
      for (int i = 0; i < 3; ++i) v[i] = gauss(rng);
      v /= v.norm();
      best_sphere = std::max(best_sphere, v.dot(gap));
      best_ball = std::max(best_ball, std::cbrt(uniform(rng)) * v.dot(gap));
    }
    CHECK(best_ball <= w.dot(gap) + 1e-12);
    CHECK(best_sphere <= w.dot(gap) + 1e-12);
    CHECK(best_sphere >= w.dot(gap) - 1e-3 * gap.norm());
  }
  CHECK(best_response(Eigen::VectorXd::Zero(4)).norm() == 0);
  // Projection: inside points stay, outside points land on the sphere along their ray.
  Eigen::VectorXd inside(2), outside(2);
  inside << 0.3, -0.4;
  outside << 3.0, 4.0;
  CHECK(project_to_ball(inside) == inside);
  CHECK(project_to_ball(outside).isApprox(Eigen::Vector2d(0.6, 0.8), 1e-15));
}

TEST_CASE("optimistic gradient play converges on min_x max_y x.y where plain play cycles",
          "[game]") {
  // Both players on the unit ball of R^2, simultaneous updates, step 0.1,
  // start (x, y) = ((0.5, 0), (0, 0.5)). The
  // unique equilibrium is (0, 0). Plain projected gradient play rotates and
  // expands (|(x, y)| grows by sqrt(1 + eta^2) per step) until the ball stops
  // it: it never approaches the equilibrium. Optimistic play contracts to it.
  const auto run = [](bool optimistic, int steps) {
    BallAscent x(Eigen::Vector2d(0.5, 0.0), 0.1, optimistic),
        y(Eigen::Vector2d(0.0, 0.5), 0.1, optimistic);
    double late = 0;  // the largest distance from equilibrium over the last 100 steps
    for (int t = 0; t < steps; ++t) {
      const Eigen::VectorXd gx = -y.play();  // x minimises x.y: ascent on -x.y
      const Eigen::VectorXd gy = x.play();
      x.update(gx);
      y.update(gy);
      const double distance = std::hypot(x.play().norm(), y.play().norm());
      if (t >= steps - 100) late = std::max(late, distance);
    }
    return late;
  };
  CHECK(run(true, 2000) < 1e-3);
  CHECK(run(false, 2000) > 0.5);
  CHECK(run(false, 2000) <= std::sqrt(2.0) + 1e-12);  // held by the ball, not divergent
}

TEST_CASE("ObservationMap and RewardMap keep the dynamics and change only what they map",
          "[game]") {
  CompassOptions options;
  options.max_steps = 30;
  options.action_noise_sigma = 0.3;
  const CompassWalker walker(default_model(), options);
  const ObservationMap doubled(
      walker, [](const Eigen::VectorXd& s) { return Eigen::VectorXd(2 * s); }, 4);
  const RewardMap unit(doubled, [](const Eigen::VectorXd&, const Eigen::VectorXd&) { return 1.0; });
  const ContinuousPolicy expert =
      make_tracking_expert(default_model(), TrackingGains{}, options.torque_limit).as_policy();
  const ContinuousPolicy halved = [&](const Eigen::VectorXd& s) {
    return expert(Eigen::VectorXd(s / 2));
  };
  const auto plain = rollout_batch(walker, expert, 3, 8, 1);
  const auto mapped = rollout_batch(unit, halved, 3, 8, 1);
  for (std::size_t i = 0; i < plain.size(); ++i) {
    CHECK(mapped[i].observations == 2 * plain[i].observations);
    CHECK(mapped[i].actions == plain[i].actions);
    CHECK(mapped[i].total_return == mapped[i].length());
    CHECK(mapped[i].length() == plain[i].length());
  }
}

TEST_CASE("a small MM game on the compass walker is bit-identical for 1 and 2 threads", "[game]") {
  const SmallGame game;
  const GameResult one = game.play(1), two = game.play(2);
  REQUIRE(one.curve.size() == 5);
  REQUIRE(two.curve.size() == one.curve.size());
  for (std::size_t i = 0; i < one.curve.size(); ++i) {
    CHECK(one.curve[i].moment_distance == two.curve[i].moment_distance);
    CHECK(one.curve[i].true_return == two.curve[i].true_return);
    CHECK(one.curve[i].env_steps == two.curve[i].env_steps);
  }
  CHECK(one.last.weights == two.last.weights);
  CHECK(one.policy_round == two.policy_round);
  // The player did move (ARS steps were taken and changed the policy).
  CHECK(one.curve.back().env_steps > 0);
  CHECK(one.last.weights != game.bc.coef);
  // Round 0 is BC, against no discriminator; later rounds play |w| <= 1.
  CHECK(one.curve[0].discriminator_norm == 0);
  for (std::size_t i = 1; i < one.curve.size(); ++i)
    CHECK(one.curve[i].discriminator_norm <= 1 + 1e-12);
}

TEST_CASE("MM from BC does not make the policy's IPM to the demonstrations worse", "[game]") {
  // Linear BC (the misspecified class: its IPM to the demonstrations is twice
  // Fourier BC's) on 3 demonstrations, H = 80, 8 rounds. The game's own
  // measurement (10 rollouts, the same seeds every round) must fall by 10%
  // from BC's, and on 20 fresh rollouts the returned policy's IPM must not
  // exceed BC's. (Measured: 0.068 -> 0.046 over 12 rounds.)
  const SmallGame game(FeatureKind::linear);
  GameConfig config;
  config.rounds = 8;
  config.seed = 17;
  const WeightedSample target = empirical_sample(game.demos, game.options.max_steps);
  const GameResult r = play_moment_game(*game.walker, game.bc, target, config);
  REQUIRE(r.curve.size() == 9);
  CHECK(r.curve.back().moment_distance < 0.9 * r.curve.front().moment_distance);
  CHECK(r.curve[static_cast<std::size_t>(r.policy_round)].moment_distance <=
        r.curve.back().moment_distance);
  const MomentFeatures features = MomentFeatures::fit(target, config.n_features, 0, 99);
  const Eigen::VectorXd mu_hat = feature_moments(features, target);
  const auto moment_distance = [&](const ContinuousPolicy& policy) {
    const auto episodes = rollout_batch(*game.walker, policy, 20, 1234, 2);
    return (feature_moments(features, empirical_sample(episodes, game.options.max_steps)) - mu_hat)
        .norm();
  };
  CHECK(moment_distance(r.policy) <= moment_distance(game.bc.as_policy()));
}

TEST_CASE("MM from scratch on the noisy compass walker lowers the IPM on fresh rollouts",
          "[game]") {
  // Under N(0, 0.5^2) action noise the zero policy falls in almost every
  // episode and the expert in none (compass.md): the player must learn a
  // feedback law. 4 demonstrations, H = 200, 12 rounds of one ARS iteration
  // (8 directions); the returned (final) iterate's IPM to the demonstrations,
  // on 20 fresh rollouts against a discriminator with other features than the
  // game's, must be below 0.8 of the start's (the zero policy).
  CompassOptions options;
  options.action_noise_sigma = 0.5;
  const CompassWalker walker(default_model(), options);
  const ContinuousPolicy expert =
      make_tracking_expert(default_model(), TrackingGains{}, options.torque_limit).as_policy();
  const auto demos = rollout_batch(walker, expert, 4, 41, 1);
  const WeightedSample target = empirical_sample(demos, options.max_steps);
  GameConfig config;
  config.start = GameStart::scratch;
  config.features = FeatureKind::saturated_fourier;
  config.rounds = 12;
  config.ars_iterations = 1;
  config.directions = 8;
  config.top = 4;
  config.step_size = 0.1;
  config.noise = 0.2;
  config.rollouts = 5;
  config.seed = 17;
  const RidgeRegressor unused;  // from scratch the game does not read BC
  const GameResult r = play_moment_game(walker, unused, target, config);
  REQUIRE(r.curve.size() == 13);
  CHECK(r.policy_round == 12);  // the final iterate, not a pick
  const MomentFeatures features =
      MomentFeatures::fit(target, 64, 0, 99, FeatureKind::saturated_fourier);
  const Eigen::VectorXd mu_hat = feature_moments(features, target);
  const auto fresh_distance = [&](const ContinuousPolicy& policy) {
    const auto episodes = rollout_batch(walker, policy, 20, 4321, 2);
    return (feature_moments(features, empirical_sample(episodes, options.max_steps)) - mu_hat)
        .norm();
  };
  const ContinuousPolicy zero = [](const Eigen::VectorXd&) { return Eigen::VectorXd::Zero(1); };
  const double start = fresh_distance(zero), end = fresh_distance(r.policy);
  INFO("fresh IPM: zero policy " << start << ", final iterate " << end << ", average iterate "
                                 << fresh_distance(r.average));
  CHECK(end < 0.8 * start);
}
