// Soft actor-critic (walkers/sac.hpp) on a 1-d reaching task whose optimal
// policy is known, its independence of the thread count, and SAC as the
// moment game's policy player (game.hpp) on the same task.

#include <algorithm>
#include <catch2/catch.hpp>
#include <cmath>

#include "ilgap/walkers/game.hpp"
#include "ilgap/walkers/replay.hpp"
#include "ilgap/walkers/rollout.hpp"
#include "ilgap/walkers/sac.hpp"

namespace {

using namespace ilgap::walkers;

// x_0 ~ U(-1, 1), x_{t+1} = x_t + 0.25 a_t (a clipped to [-1, 1]), reward
// -|x_{t+1}|, 10 steps. Every reward is maximised by the greedy
// a = clip(-4 x, -1, 1), which is therefore optimal.
class Reach : public Environment {
 public:
  Eigen::VectorXd reset(ilgap::Rng& rng) override {
    x_ = 2 * ilgap::uniform01(rng) - 1;
    t_ = 0;
    return observation();
  }
  StepResult step(const Eigen::VectorXd& action, ilgap::Rng&) override {
    x_ += 0.25 * std::clamp(action[0], -1.0, 1.0);
    ++t_;
    return {-std::abs(x_), false, t_ >= 10, false};
  }
  Eigen::VectorXd observation() const override { return Eigen::VectorXd::Constant(1, x_); }

 private:
  double x_ = 0;
  int t_ = 0;
};

class ReachTask : public EnvironmentFactory {
 public:
  std::unique_ptr<Environment> make() const override { return std::make_unique<Reach>(); }
  int obs_dim() const override { return 1; }
  int act_dim() const override { return 1; }
  int max_steps() const override { return 10; }
};

SacConfig small_config(int threads) {
  SacConfig c;
  c.width = 32;
  c.batch = 64;
  c.train_freq = 8;
  c.gradient_steps = 8;
  c.gamma = 0.9;
  c.learning_rate = 3e-3;
  c.total_steps = 6000;
  c.learning_starts = 500;
  c.eval_every = 3000;
  c.eval_episodes = 20;
  c.threads = threads;
  c.seed = 3;
  return c;
}

// The optimal policy clip(-4x, -1, 1).
ContinuousPolicy greedy_policy() {
  return [](const Eigen::VectorXd& s) {
    return Eigen::VectorXd::Constant(1, std::clamp(-4 * s[0], -1.0, 1.0));
  };
}

double mean_return(const ReachTask& task, const ContinuousPolicy& policy) {
  return return_stats(rollout_batch(task, policy, 200, 77, 1, false)).mean;
}

TEST_CASE("SAC learns the 1-d reaching task's optimal policy", "[sac][nn]") {
  const ReachTask task;
  const SacResult r = train_sac(task, small_config(1));
  const double optimum = mean_return(task, greedy_policy());
  const double idle =
      mean_return(task, [](const Eigen::VectorXd&) { return Eigen::VectorXd::Zero(1); });
  const double learned = mean_return(task, r.policy());
  INFO("optimum " << optimum << ", idle " << idle << ", SAC " << learned);
  CHECK(learned > optimum - 0.05 * (optimum - idle));
  CHECK(r.updates == 688 * 8);  // after steps 504, 512, ..., 6000
  REQUIRE(r.curve.size() == 2);
  CHECK(r.curve[1].alpha < r.curve[0].alpha * 10);  // the temperature stays finite
  // The greedy action near x = 0.5 is -1 (saturated) and near x = 0.1 is -0.4.
  CHECK(r.policy()(Eigen::VectorXd::Constant(1, 0.5))[0] < -0.9);
  CHECK(r.policy()(Eigen::VectorXd::Constant(1, 0.1))[0] == Approx(-0.4).margin(0.1));
}

TEST_CASE("SAC training is bit-identical for 1 and 2 threads", "[sac][nn]") {
  const ReachTask task;
  SacConfig c = small_config(1);
  c.total_steps = 1500;
  c.eval_every = 500;
  const SacResult one = train_sac(task, c);
  c.threads = 2;
  const SacResult two = train_sac(task, c);
  CHECK(one.actor.parameters == two.actor.parameters);
  REQUIRE(one.curve.size() == two.curve.size());
  for (std::size_t i = 0; i < one.curve.size(); ++i)
    CHECK(one.curve[i].eval_return == two.curve[i].eval_return);
  c.seed = 4;
  CHECK(train_sac(task, c).actor.parameters != one.actor.parameters);
}

// MM from scratch with the SAC player against the expert clip(-4x): 10
// demonstrations, 6 rounds of 1000 steps.
GameResult sac_game(int threads, int rounds = 6) {
  const ReachTask task;
  const auto demos = rollout_batch(task, greedy_policy(), 10, 41, 1);
  GameConfig config;
  config.start = GameStart::scratch;
  config.player = PolicyPlayer::sac;
  config.sac = small_config(threads);
  config.sac_round_steps = 1000;
  config.rounds = rounds;
  config.rollouts = 20;
  config.n_features = 32;
  config.threads = threads;
  config.seed = 17;
  const RidgeRegressor unused;  // from scratch the game does not read BC
  return play_moment_game(task, unused, empirical_sample(demos, task.max_steps()), config);
}

TEST_CASE("MM with the SAC player lowers the IPM to the demonstrations on fresh rollouts",
          "[sac][game]") {
  // The final iterate's IPM to the demonstrations on 50 fresh rollouts,
  // against a ball with other features than the game's, must be below half
  // the zero policy's (which never moves), and its return above it.
  const ReachTask task;
  const GameResult r = sac_game(1);
  REQUIRE(r.curve.size() == 7);
  CHECK(r.curve.back().env_steps == 6000);
  CHECK(r.policy_round == 6);  // the final iterate
  const auto demos = rollout_batch(task, greedy_policy(), 10, 41, 1);
  const WeightedSample target = empirical_sample(demos, task.max_steps());
  const MomentFeatures features = MomentFeatures::fit(target, 64, 0, 99);
  const Eigen::VectorXd mu_hat = feature_moments(features, target);
  const auto fresh_distance = [&](const ContinuousPolicy& policy) {
    const auto episodes = rollout_batch(task, policy, 50, 4321, 1);
    return (feature_moments(features, empirical_sample(episodes, task.max_steps())) - mu_hat)
        .norm();
  };
  const ContinuousPolicy zero = [](const Eigen::VectorXd&) { return Eigen::VectorXd::Zero(1); };
  const double start = fresh_distance(zero), end = fresh_distance(r.policy);
  INFO("fresh IPM: zero policy " << start << ", final iterate " << end << ", average iterate "
                                 << fresh_distance(r.average));
  CHECK(end < 0.5 * start);
  CHECK(mean_return(task, r.policy) > mean_return(task, zero));
}

TEST_CASE("a moment game with the SAC player is bit-identical for 1 and 2 threads", "[sac][game]") {
  const GameResult one = sac_game(1, 2), two = sac_game(2, 2);
  REQUIRE(one.curve.size() == 3);
  REQUIRE(two.curve.size() == 3);
  for (std::size_t i = 0; i < one.curve.size(); ++i) {
    CHECK(one.curve[i].moment_distance == two.curve[i].moment_distance);
    CHECK(one.curve[i].true_return == two.curve[i].true_return);
  }
  const Eigen::VectorXd s = Eigen::VectorXd::Constant(1, 0.3);
  CHECK(one.policy(s) == two.policy(s));
  CHECK(one.average(s) == two.average(s));
}

}  // namespace
