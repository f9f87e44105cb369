// MuJoCo walkers, BC ensembles, membership oracles, prefix weights and the
// replay estimate (walkers/, docs/walkers.md). Fast: a few hundred steps.

#include <algorithm>
#include <catch2/catch.hpp>
#include <cmath>
#include <nlohmann/json.hpp>
#include <random>
#include <sstream>
#include <vector>

#include "../support/run.hpp"

#include "ilgap/errors.hpp"
#include "ilgap/nn/mlp_io.hpp"
#include "ilgap/walkers/ars.hpp"
#include "ilgap/walkers/bc.hpp"
#include "ilgap/walkers/expert_policy.hpp"
#include "ilgap/walkers/linear_policy.hpp"
#include "ilgap/walkers/mujoco_env.hpp"
#include "ilgap/walkers/oracles.hpp"
#include "ilgap/walkers/replay.hpp"
#include "ilgap/walkers/rollout.hpp"

namespace {

using namespace ilgap::walkers;

bool identical(const std::vector<Trajectory>& a, const std::vector<Trajectory>& b) {
  if (a.size() != b.size()) return false;
  for (std::size_t i = 0; i < a.size(); ++i) {
    if (a[i].length() != b[i].length() || a[i].total_return != b[i].total_return) return false;
    if (a[i].observations != b[i].observations || a[i].actions != b[i].actions) return false;
  }
  return true;
}

// A constant-output regressor: linear features whose only non-zero weight is the bias.
RidgeRegressor constant_regressor(int obs_dim, const Eigen::VectorXd& output) {
  RidgeRegressor r;
  r.features.kind = FeatureKind::linear;
  r.features.mean = Eigen::VectorXd::Zero(obs_dim);
  r.features.stddev = Eigen::VectorXd::Ones(obs_dim);
  r.coef = Eigen::MatrixXd::Zero(output.size(), obs_dim + 1);
  r.coef.col(obs_dim) = output;
  return r;
}

}  // namespace

TEST_CASE("walker models load with the Gym v4 dimensions", "[walkers][mujoco]") {
  const WalkerModel hopper(Task::hopper), walker(Task::walker2d);
  CHECK(hopper.obs_dim() == 11);
  CHECK(hopper.act_dim() == 3);
  CHECK(walker.obs_dim() == 17);
  CHECK(walker.act_dim() == 6);
  CHECK(hopper.timestep() == 0.002);
  CHECK(walker.timestep() == 0.002);
  WalkerEnv env(hopper, EnvOptions{});
  CHECK(env.dt() == Approx(0.008));
  ilgap::Rng rng(3);
  const Eigen::VectorXd obs = env.reset(rng);
  REQUIRE(obs.size() == 11);
  CHECK(obs[0] == Approx(1.25).margin(5e-3));  // z starts at 1.25 +- reset noise
  CHECK(std::abs(obs[1]) <= 5e-3);
  CHECK_THROWS_AS(WalkerModel(Task::walker2d, default_model_path(Task::hopper)), ilgap::InputError);
  CHECK_THROWS_AS(parse_task("ant"), ilgap::InputError);
}

TEST_CASE("health rules on hand-set states", "[walkers]") {
  std::vector<double> qpos(6, 0.0), qvel(6, 0.0);
  qpos[1] = 0.71;
  CHECK(is_healthy(Task::hopper, qpos, qvel));
  qpos[1] = 0.69;
  CHECK_FALSE(is_healthy(Task::hopper, qpos, qvel));
  qpos[1] = 150.0;  // z is not in Hopper's |state| < 100 check
  CHECK(is_healthy(Task::hopper, qpos, qvel));
  qpos[1] = 1.2;
  qpos[2] = 0.19;
  CHECK(is_healthy(Task::hopper, qpos, qvel));
  qpos[2] = -0.21;
  CHECK_FALSE(is_healthy(Task::hopper, qpos, qvel));
  qpos[2] = 0.0;
  qvel[0] = 100.5;  // x velocity is part of the state check
  CHECK_FALSE(is_healthy(Task::hopper, qpos, qvel));
  qvel[0] = 99.5;
  qpos[4] = -100.5;
  CHECK_FALSE(is_healthy(Task::hopper, qpos, qvel));

  std::vector<double> wq(9, 0.0), wv(9, 0.0);
  wq[1] = 1.25;
  wv[3] = 1000.0;  // Walker2d has no state-range check
  CHECK(is_healthy(Task::walker2d, wq, wv));
  wq[1] = 2.01;
  CHECK_FALSE(is_healthy(Task::walker2d, wq, wv));
  wq[1] = 0.79;
  CHECK_FALSE(is_healthy(Task::walker2d, wq, wv));
  wq[1] = 1.0;
  wq[2] = 0.99;
  CHECK(is_healthy(Task::walker2d, wq, wv));
  wq[2] = -1.01;
  CHECK_FALSE(is_healthy(Task::walker2d, wq, wv));
}

TEST_CASE("reward and observation formulas", "[walkers][mujoco]") {
  const EnvOptions options;
  const std::vector<double> action{0.5, -1.0, 0.0};
  CHECK(step_reward(0.0, 0.016, 0.008, action, options) ==
        Approx(2.0 + 1.0 - 1e-3 * 1.25).epsilon(1e-12));
  const std::vector<double> qpos{7.0, 1.1, 0.1, -0.2, -0.3, 0.4};
  const std::vector<double> qvel{12.0, -11.0, 0.5, 1.0, -2.0, 9.5};
  const Eigen::VectorXd obs = make_observation(Task::hopper, qpos, qvel);
  REQUIRE(obs.size() == 11);
  CHECK(obs[0] == 1.1);  // x is dropped
  CHECK(obs[5] == 10.0);
  CHECK(obs[6] == -10.0);
  CHECK(obs[10] == 9.5);

  // The environment's reward equals the formula on its own x displacement,
  // with the action clipped to [-1, 1] before it is applied and costed.
  const WalkerModel model(Task::hopper);
  WalkerEnv env(model, options);
  ilgap::Rng rng(1);
  env.reset(rng);
  const double x_before = env.qpos()[0];
  Eigen::VectorXd a(3);
  a << 2.0, -0.5, 0.25;
  const StepResult r = env.step(a, rng);
  const std::vector<double> applied{1.0, -0.5, 0.25};
  CHECK(r.reward ==
        Approx(step_reward(x_before, env.qpos()[0], env.dt(), applied, options)).epsilon(1e-12));
  CHECK_FALSE(r.terminated);

  // A hand-set fallen state terminates after one step.
  std::vector<double> fallen{0.0, 0.3, 0.0, 0.0, 0.0, 0.0};
  env.set_state(fallen, std::vector<double>(6, 0.0));
  CHECK(env.step(Eigen::VectorXd::Zero(3), rng).terminated);
}

TEST_CASE("episodes truncate at max_steps", "[walkers][mujoco]") {
  const WalkerModel model(Task::hopper);
  EnvOptions options;
  options.max_steps = 5;
  WalkerEnv env(model, options);
  const LinearPolicy zero = LinearPolicy::zeros(11, 3);
  const Trajectory t = rollout(env, zero.as_policy(), 9);
  CHECK(t.length() == 5);
  CHECK_FALSE(t.terminated);
  CHECK(t.observations.cols() == 5);
  CHECK(t.rewards.sum() == Approx(t.total_return));
}

TEST_CASE("the shipped experts walk", "[walkers][mujoco]") {
  // 300 noise-free steps from a reset: healthy throughout, and a return above
  // the healthy bonus alone (300), i.e. the walker moves forward.
  for (const Task task : {Task::hopper, Task::walker2d}) {
    const WalkerModel model(task);
    const LinearPolicy expert = read_linear_policy(default_expert_path(task), task);
    EnvOptions options;
    options.max_steps = 300;
    WalkerEnv env(model, options);
    const Trajectory t = rollout(env, expert.as_policy(), 3);
    INFO(std::string(task_name(task)));
    CHECK(t.length() == 300);
    CHECK_FALSE(t.terminated);
    CHECK(t.total_return > 450.0);
  }
}

TEST_CASE("rollouts are bit-identical across runs and thread counts", "[walkers][mujoco]") {
  const WalkerModel model(Task::hopper);
  const LinearPolicy expert = read_linear_policy(default_expert_path(Task::hopper), Task::hopper);
  EnvOptions options;
  options.max_steps = 60;
  options.action_noise_sigma = paper_action_noise(Task::hopper);
  options.init_velocity_sigma = 1e-3;
  const ContinuousPolicy policy = expert.as_policy();
  const auto one = rollout_batch(MujocoWalker(model, options), policy, 4, 17, 1);
  const auto two = rollout_batch(MujocoWalker(model, options), policy, 4, 17, 2);
  const auto again = rollout_batch(MujocoWalker(model, options), policy, 4, 17, 2);
  CHECK(identical(one, two));
  CHECK(identical(two, again));
  const auto other = rollout_batch(MujocoWalker(model, options), policy, 4, 18, 2);
  CHECK_FALSE(identical(one, other));
  CHECK(one[0].observations != one[1].observations);  // episodes draw distinct streams
}

TEST_CASE("an expert file is a linear policy or a SAC actor, by its format", "[walkers]") {
  // Hopper: 11 observations, 3 actions. A SAC actor's file (sizes 11, 5, 6)
  // acts as tanh of its first three outputs (not of the log sigma ones); the linear expert as
  // before; an actor of another task's size is refused naming the file and "sizes".
  ilgap::test::TempDir dir("expert-policy");
  const auto actor = ilgap::nn::Mlp<float>::orthogonal(ilgap::nn::mlp_shape(11, 5, 1, 6), 3);
  ilgap::nn::write_mlp(actor, dir / "sac.json");
  const ContinuousPolicy sac = read_expert_policy(dir / "sac.json", Task::hopper);
  Eigen::VectorXd s(11);
  for (int i = 0; i < 11; ++i) s[i] = 0.1 * (i - 5);
  const Eigen::VectorXf mu = actor(s.cast<float>()).topRows(3);
  const Eigen::VectorXd a = sac(s);
  REQUIRE(a.size() == 3);
  // float32 tanh (Eigen's) against double's, to float precision.
  for (int k = 0; k < 3; ++k)
    CHECK(a[k] == Approx(std::tanh(static_cast<double>(mu[k]))).epsilon(1e-6));
  const auto expert_path = default_expert_path(Task::hopper);
  CHECK(read_expert_policy(expert_path, Task::hopper)(s) ==
        read_linear_policy(expert_path, Task::hopper).act(s));
  try {
    read_expert_policy(dir / "sac.json", Task::walker2d);
    FAIL("a Hopper actor was accepted for Walker2d");
  } catch (const ilgap::InputError& e) {
    CHECK_THAT(e.what(), Catch::Contains("sac.json") && Catch::Contains("\"sizes\""));
  }
}

TEST_CASE("scalar action noise adds one draw to every action dimension", "[walkers][mujoco]") {
  // After identical resets, a step of the zero action under scalar noise
  // equals a noise-free step of the constant action (e, ..., e), e the one
  // N(0, sigma^2) draw the step takes from its stream; per-dimension noise
  // does not.
  const WalkerModel model(Task::walker2d);
  EnvOptions scalar, plain, per_dimension;
  scalar.action_noise_sigma = per_dimension.action_noise_sigma = 0.5;
  scalar.scalar_action_noise = true;
  const auto first_step = [&](const EnvOptions& options, const Eigen::VectorXd& action,
                              ilgap::Rng& rng) {
    auto env = MujocoWalker(model, options).make();
    env->reset(rng);
    env->step(action, rng);
    return env->observation();
  };
  ilgap::Rng a(5), b(5), c(5);
  const Eigen::VectorXd zero = Eigen::VectorXd::Zero(model.act_dim());
  const Eigen::VectorXd noisy = first_step(scalar, zero, a);
  auto env = MujocoWalker(model, plain).make();
  env->reset(b);
  ilgap::Rng draw = b;  // the stream as the noisy step found it
  const double e = std::normal_distribution<double>(0.0, 0.5)(draw);
  env->step(Eigen::VectorXd::Constant(model.act_dim(), e), b);
  CHECK(env->observation() == noisy);
  CHECK(first_step(per_dimension, zero, c) != noisy);
}

TEST_CASE("ARS is deterministic per seed for any thread count", "[walkers][mujoco]") {
  const WalkerModel model(Task::hopper);
  EnvOptions options;
  options.max_steps = 40;
  ArsConfig config;
  config.iterations = 2;
  config.directions = 2;
  config.top = 1;
  config.eval_every = 2;
  config.eval_episodes = 1;
  config.seed = 5;
  config.threads = 1;
  const MujocoWalker env(model, options);
  const ArsResult a = train_ars(env, env, config);
  config.threads = 2;
  const ArsResult b = train_ars(env, env, config);
  CHECK(a.env_steps == b.env_steps);
  CHECK(a.best.weights == b.best.weights);
  CHECK(a.best.weights.norm() > 0);
  config.top = 3;
  CHECK_THROWS_AS(train_ars(env, env, config), ilgap::InputError);
}

TEST_CASE("linear policy files round-trip", "[walkers]") {
  LinearPolicy p = LinearPolicy::zeros(11, 3);
  p.weights(1, 2) = 0.5;
  p.mean[3] = -0.25;
  p.stddev[4] = 2.0;
  const LinearPolicy q = linear_policy_from_json(to_json(p, Task::hopper, {}), Task::hopper);
  CHECK(q.weights == p.weights);
  CHECK(q.mean == p.mean);
  CHECK(q.stddev == p.stddev);
  CHECK_THROWS_AS(linear_policy_from_json(to_json(p, Task::hopper, {}), Task::walker2d),
                  ilgap::InputError);
  Eigen::VectorXd s = Eigen::VectorXd::Zero(11);
  s[2] = 10.0;
  CHECK(p.act(s)[1] == 1.0);  // 0.5 * 10 clipped to 1
}

TEST_CASE("ridge BC recovers a linear map inside the action box", "[walkers]") {
  ilgap::Rng rng(2);
  const int n = 200;
  Eigen::MatrixXd states(4, n), targets(2, n);
  Eigen::MatrixXd w(2, 4);
  w << 0.1, -0.2, 0.05, 0.0, 0.0, 0.1, 0.1, -0.1;
  for (int j = 0; j < n; ++j) {
    for (int i = 0; i < 4; ++i) states(i, j) = 2 * ilgap::uniform01(rng) - 1;
    targets.col(j) = w * states.col(j);
  }
  BcConfig config;
  config.features = FeatureKind::linear;
  config.ridge = 1e-10;
  const RidgeRegressor r = RidgeRegressor::fit(states, targets, config, 0);
  Eigen::VectorXd s(4);
  s << 0.3, -0.4, 0.5, 0.1;
  CHECK((r.predict(s) - w * s).norm() < 1e-6);
  config.features = FeatureKind::fourier;
  config.n_fourier = 16;
  const RidgeRegressor f = RidgeRegressor::fit(states, targets, config, 0);
  CHECK(f.features.dim() == 4 + 1 + 16);
}

TEST_CASE("membership oracles on constructed cases", "[walkers]") {
  const OracleParams params{0.25, 0.1};
  CHECK(sigmoid(0.0) == 0.5);
  CHECK(membership(0.25, params) == 0.5);
  double previous = 1.0;
  for (double d = 0; d <= 2.0; d += 0.05) {  // in [0, 1] and decreasing in the distance
    const double m = membership(d, params);
    CHECK(m >= 0.0);
    CHECK(m <= 1.0);
    CHECK(m < previous);
    previous = m;
  }
  CHECK(sigmoid(-800.0) >= 0.0);
  CHECK(sigmoid(800.0) == 1.0);

  Eigen::VectorXd out(3);
  out << 0.3, 0.4, 0.0;
  const Eigen::VectorXd s = Eigen::VectorXd::Constant(11, 0.7);
  // Identical members: M_MAX = M_VAR = sigmoid(mu / beta); BC equal to the expert: same for M_EXP.
  BcEnsemble same;
  for (int i = 0; i < 5; ++i) same.members.push_back(constant_regressor(11, out));
  const ContinuousPolicy expert = same.bc().as_policy();
  const Regressor rnd = constant_regressor(11, out);
  const OracleModels models{&same, &rnd, &expert};
  const double top = sigmoid(params.mu / params.beta);
  for (const OracleKind kind : kAllOracles) {
    CHECK(oracle_distance(kind, models, s) == 0.0);
    CHECK(membership(oracle_distance(kind, models, s), params) == Approx(top).epsilon(1e-15));
  }
  // Two members 0 and (0.3, 0.4, 0): max distance 0.5, ensemble variance 0.25^2.
  BcEnsemble pair;
  pair.members.push_back(constant_regressor(11, Eigen::VectorXd::Zero(3)));
  pair.members.push_back(constant_regressor(11, out));
  const OracleModels pair_models{&pair, &rnd, &expert};
  CHECK(oracle_distance(OracleKind::max, pair_models, s) == Approx(0.5));
  CHECK(oracle_distance(OracleKind::var, pair_models, s) == Approx(0.0625));
  CHECK(oracle_distance(OracleKind::rnd, pair_models, s) == Approx(0.5));  // bc = member 0
  CHECK(oracle_distance(OracleKind::exp, pair_models, s) == Approx(0.5));
  const OracleModels no_expert{&pair, &rnd, nullptr};
  CHECK_THROWS_AS(oracle_distance(OracleKind::exp, no_expert, s), ilgap::InputError);
  CHECK(paper_oracle_params(Task::walker2d, OracleKind::max).mu == 0.35);
  CHECK(paper_oracle_params(Task::hopper, OracleKind::exp).beta == 0.8);
}

TEST_CASE("prefix weights: product and running average on a hand sequence", "[walkers]") {
  const OracleParams params{1.0, 1.0};
  Eigen::VectorXd d(3);
  d << 0.0, 1.0, 2.0;  // memberships sigmoid(1), 1/2, sigmoid(-1)
  const double s1 = 1.0 / (1.0 + std::exp(-1.0));
  const Eigen::VectorXd product = soft_prefix_weights(d, params, PrefixRule::product);
  CHECK(product[0] == Approx(s1));
  CHECK(product[1] == Approx(s1 * 0.5));
  CHECK(product[2] == Approx(s1 * 0.5 * (1.0 - s1)));
  const Eigen::VectorXd average = soft_prefix_weights(d, params, PrefixRule::running_average);
  CHECK(average[0] == Approx(s1));                            // mean 0
  CHECK(average[1] == Approx(1.0 / (1.0 + std::exp(-0.5))));  // mean 1/2
  CHECK(average[2] == Approx(0.5));                           // mean 1
}

TEST_CASE("calibration maps an oracle's quantiles onto M_EXP's", "[walkers]") {
  Eigen::VectorXd exp_d(5), other(5);
  exp_d << 0.1, 0.2, 0.3, 0.4, 0.5;
  other = 3.0 * exp_d.array() + 1.0;
  const OracleParams e{0.3, 0.1};
  const OracleParams c = calibrate_to_exp(other, exp_d, e);
  for (Eigen::Index i = 0; i < 5; ++i)
    CHECK(membership(other[i], c) == Approx(membership(exp_d[i], e)));
}

TEST_CASE("replay estimate weights D_rep by P and D2 by 1 - P", "[walkers]") {
  auto make = [](int length, double value) {
    Trajectory t;
    t.observations = Eigen::MatrixXd::Constant(11, length, value);
    t.actions = Eigen::MatrixXd::Constant(3, length, value);
    t.rewards = Eigen::VectorXd::Zero(length);
    return t;
  };
  const std::vector<Trajectory> replay{make(4, 1.0), make(2, 1.0)};
  const std::vector<Trajectory> d2{make(4, 3.0)};
  Eigen::VectorXd zero = Eigen::VectorXd::Zero(3), far(3);
  far << 1.0, 0.0, 0.0;
  BcEnsemble pair;
  pair.members.push_back(constant_regressor(11, zero));
  pair.members.push_back(constant_regressor(11, far));  // max distance 1 everywhere
  const OracleModels models{&pair, nullptr, nullptr};
  ReplayConfig config;
  config.oracle = OracleKind::max;
  config.rule = PrefixRule::product;
  config.horizon = 4;
  config.params = {1.0, 1.0};  // membership 1/2 at every state: P_t = 2^-(t+1)
  const WeightedSample w = replay_estimate(replay, d2, models, config);
  REQUIRE(w.weights.size() == 10);
  CHECK(w.weights[0] == Approx(0.5 / (2 * 4)));
  CHECK(w.weights[3] == Approx(0.0625 / (2 * 4)));
  CHECK(w.weights[6] == Approx((1 - 0.5) / 4));
  CHECK(w.weights[9] == Approx((1 - 0.0625) / 4));
  CHECK(w.source[6] == 1);
  CHECK(w.steps[9] == 3);
  // Moments of a constant-observation sample are (sum of weights) x value.
  const Eigen::VectorXd m = state_action_moments(w);
  const double replay_mass = w.weights.head(6).sum(), d2_mass = w.weights.tail(4).sum();
  CHECK(m[0] == Approx(replay_mass * 1.0 + d2_mass * 3.0));
  CHECK(empirical_sample(d2, 4).total_weight() == Approx(1.0));
}

namespace {

// A trajectory whose observation i is (d_i, 0) with action 0 (obs_dim 2, act_dim 1).
Trajectory distance_trajectory(std::vector<double> distances) {
  Trajectory t;
  const auto n = static_cast<Eigen::Index>(distances.size());
  t.observations = Eigen::MatrixXd::Zero(2, n);
  for (Eigen::Index i = 0; i < n; ++i)
    t.observations(0, i) = distances[static_cast<std::size_t>(i)];
  t.actions = Eigen::MatrixXd::Zero(1, n);
  t.rewards = Eigen::VectorXd::Zero(n);
  return t;
}

}  // namespace

TEST_CASE("both replay targets equal hand-computed weights on a constructed case", "[walkers]") {
  // BC always plays 0 and the expert plays obs[0], so M_EXP's distance at a
  // state is |obs[0]|: replay rollouts A (d = 0, 2) and B (d = 1), D2 = {C (d = 2, 0)}.
  BcEnsemble bc;
  bc.members.push_back(constant_regressor(2, Eigen::VectorXd::Zero(1)));
  const ContinuousPolicy expert = [](const Eigen::VectorXd& s) {
    return Eigen::VectorXd::Constant(1, s[0]);
  };
  const OracleModels models{&bc, nullptr, &expert};
  const std::vector<Trajectory> replay{distance_trajectory({0, 2}), distance_trajectory({1})},
      d2{distance_trajectory({2, 0})};
  ReplayConfig config;
  config.oracle = OracleKind::exp;
  config.params = {1.0, 1.0};  // M = sigmoid(1 - d)
  config.horizon = 2;
  const double s1 = 1.0 / (1.0 + std::exp(-1.0)), s0 = 0.5, sm1 = 1.0 - s1;
  SECTION("paper: running-average prefix weights, P/(N_rep H) and (1 - P)/(|D2| H)") {
    config.target = ReplayTarget::paper;
    const WeightedSample w = replay_estimate(replay, d2, models, config);
    REQUIRE(w.weights.size() == 5);
    // A: running means 0, 1; B: 1; C: 2, 1.
    CHECK(w.weights[0] == Approx(s1 / 4));
    CHECK(w.weights[1] == Approx(s0 / 4));
    CHECK(w.weights[2] == Approx(s0 / 4));
    CHECK(w.weights[3] == Approx((1 - sm1) / 2));
    CHECK(w.weights[4] == Approx((1 - s0) / 2));
  }
  SECTION("code: per-state alpha, self-normalised by mean alpha + mean (1 - alpha)") {
    config.target = ReplayTarget::code;
    const WeightedSample w = replay_estimate(replay, d2, models, config);
    REQUIRE(w.weights.size() == 5);
    // alpha: A (s1, sm1), B (s0), C (sm1, s1); mean over the 3 replay states
    // 1/2, mean of 1 - alpha over D2's 2 states 1/2: Z = 1.
    CHECK(w.weights[0] == Approx(s1 / 3));
    CHECK(w.weights[1] == Approx(sm1 / 3));
    CHECK(w.weights[2] == Approx(s0 / 3));
    CHECK(w.weights[3] == Approx((1 - sm1) / 2));
    CHECK(w.weights[4] == Approx((1 - s1) / 2));
    CHECK(w.total_weight() == Approx(1.0));
    // Scaling every replay alpha changes Z, and the total stays 1.
    config.params = {3.0, 1.0};
    CHECK(replay_estimate(replay, d2, models, config).total_weight() == Approx(1.0));
  }
  CHECK(parse_replay_target("code") == ReplayTarget::code);
  CHECK_THROWS_AS(parse_replay_target("both"), ilgap::InputError);
}

TEST_CASE("the demonstration calibration puts mu at its quantile and beta at a fraction of the IQR",
          "[walkers]") {
  // 0, 1, ..., 100: the 0.9 quantile is 90, the IQR 75 - 25 = 50.
  Eigen::VectorXd d(101);
  for (Eigen::Index i = 0; i <= 100; ++i) d[i] = static_cast<double>(100 - i);
  const OracleParams p = calibrate_on_demonstrations(d, {0.9, 0.5});
  CHECK(p.mu == Approx(90.0));
  CHECK(p.beta == Approx(25.0));
  // On a skewed sample, the share of held-out states with M >= 1/2 is the quantile.
  std::mt19937_64 rng(5);
  std::lognormal_distribution<double> draw(0.0, 1.0);
  Eigen::VectorXd skewed(2001);
  for (auto& v : skewed) v = draw(rng);
  for (const double q : {0.5, 0.8, 0.95}) {
    const OracleParams c = calibrate_on_demonstrations(skewed, {q, 0.25});
    const double inside =
        static_cast<double>((skewed.array() <= c.mu).count()) / static_cast<double>(skewed.size());
    CHECK(inside == Approx(q).margin(1.0 / 2000));
    CHECK(membership(c.mu, c) == Approx(0.5));
  }
  CHECK_THROWS_AS(calibrate_on_demonstrations(d, {1.0, 0.5}), ilgap::InputError);
}

TEST_CASE(
    "ilgap walker replay: the written sample is the study's, the histograms count every BC step",
    "[walkers][cli][mujoco]") {
  using ilgap::test::quoted;
  ilgap::test::TempDir dir("walker-replay");
  const auto run = ilgap::test::run_ilgap(
      "walker replay --n 4 --n-rep 3 --k 2 --truth-episodes 2 --n-fourier 16 --rule product "
      "--oracle var "
      "--out-dir " +
      quoted(dir / "out"));
  REQUIRE(run.exit_code == 0);
  const auto study = nlohmann::json::parse(ilgap::test::slurp(dir / "out" / "replay.json"));
  CHECK(study["n1"] == 2);  // Table datasplit: N - 2
  std::istringstream csv(ilgap::test::slurp(dir / "out" / "weighted_sample.csv"));
  std::string line;
  std::getline(csv, line);
  CHECK(line.rfind("source,t,weight,obs_0,", 0) == 0);
  double total = 0;
  int replay_rows = 0;
  while (std::getline(csv, line)) {
    const auto first = line.find(','), second = line.find(',', first + 1),
               third = line.find(',', second + 1);
    total += std::stod(line.substr(second + 1, third - second - 1));
    replay_rows += line.compare(0, first, "replay") == 0;
  }
  CHECK(total ==
        Approx(study["replay_total_weight"]["product"]["var"].get<double>()).epsilon(1e-12));
  for (const auto* rule : {"product", "average"})
    for (const auto* oracle : {"exp", "rnd", "var", "max"}) {
      int counted = 0;
      for (const int c : study["prefix_weights"][rule][oracle]["histogram_20_bins"]) counted += c;
      CHECK(counted == replay_rows);
    }
  // M_EXP's prefix weights correlate perfectly with themselves.
  CHECK(study["prefix_weights"]["average"]["exp"]["correlation_with_exp"].get<double>() ==
        Approx(1.0));
}

#ifndef ILGAP_WITH_MUJOCO
TEST_CASE("without MuJoCo the Hopper and Walker2d commands exit 2 with one line saying so",
          "[walkers][cli]") {
  ilgap::test::TempDir dir("no-mujoco");
  const std::vector<std::string> commands{
      "walker eval --env walker2d --episodes 1",
      "walker train-expert --env hopper --out " + ilgap::test::quoted(dir.path() / "e.json"),
      "walker experiment quick --no-plot --quiet --out " + ilgap::test::quoted(dir.path() / "x")};
  for (const std::string& command : commands) {
    const auto run = ilgap::test::run_ilgap(command);
    INFO(command << ": " << run.err);
    CHECK(run.exit_code == 2);
    CHECK(run.err.find("built without MuJoCo (ILGAP_WITH_MUJOCO=OFF)") != std::string::npos);
    CHECK(std::count(run.err.begin(), run.err.end(), '\n') == 1);
  }
}
#endif
