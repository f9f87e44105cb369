// Soft actor-critic (walkers/sac.hpp) on a 1-d reaching task whose optimal
// policy is known, and its independence of the thread count.

#include <algorithm>
#include <catch2/catch.hpp>
#include <cmath>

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

double mean_return(const ReachTask& task, const ContinuousPolicy& policy) {
  return return_stats(rollout_batch(task, policy, 200, 77, 1, false)).mean;
}

TEST_CASE("SAC learns the 1-d reaching task's optimal policy", "[sac][nn]") {
  const ReachTask task;
  const SacResult r = train_sac(task, small_config(1));
  const double optimum = mean_return(task, [](const Eigen::VectorXd& s) {
    return Eigen::VectorXd::Constant(1, std::clamp(-4 * s[0], -1.0, 1.0));
  });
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

}  // namespace
