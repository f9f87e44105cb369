// The walkers' neural learners: MLP BC and its ensembles in the membership
// oracles, the MLP discriminator with its gradient penalty, and their
// selection in the walker experiment (--bc mlp, --discriminator mlp).

#include <algorithm>
#include <catch2/catch.hpp>
#include <cmath>
#include <fstream>
#include <random>

#include <nlohmann/json.hpp>

#include "../support/run.hpp"
#include "ilgap/csv.hpp"
#include "ilgap/errors.hpp"
#include "ilgap/walkers/bc.hpp"
#include "ilgap/walkers/mlp_bc.hpp"
#include "ilgap/walkers/mlp_discriminator.hpp"
#include "ilgap/walkers/oracles.hpp"

namespace {

using namespace ilgap::walkers;
using namespace ilgap::test;

Eigen::MatrixXd gaussian(Eigen::Index rows, Eigen::Index cols, std::uint64_t seed,
                         double mean = 0) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> g(mean, 1.0);
  Eigen::MatrixXd m(rows, cols);
  for (Eigen::Index i = 0; i < m.size(); ++i) m.data()[i] = g(rng);
  return m;
}

// a = 0.8 tanh(A s): a smooth expert no linear map reproduces.
Eigen::MatrixXd expert_actions(const Eigen::MatrixXd& states) {
  Eigen::MatrixXd a(2, 3);
  a << 1.5, -1.0, 0.5, 0.3, 2.0, -1.2;
  return 0.8 * (a * states).array().tanh().matrix();
}

double mse(const MlpRegressor& r, const Eigen::MatrixXd& states, const Eigen::MatrixXd& targets) {
  double total = 0;
  for (Eigen::Index j = 0; j < states.cols(); ++j)
    total += (r.predict(states.col(j)) - targets.col(j)).squaredNorm();
  return total / static_cast<double>(states.size() / states.rows() * targets.rows());
}

TEST_CASE("MLP BC fits a nonlinear expert, bit-identically per seed", "[walkers][nn]") {
  const Eigen::MatrixXd s = gaussian(3, 400, 1), a = expert_actions(s);
  const Eigen::MatrixXd s_test = gaussian(3, 200, 2), a_test = expert_actions(s_test);
  MlpBcConfig config{.width = 64, .depth = 2, .steps = 3000, .batch = 32, .learning_rate = 1e-3};
  const MlpRegressor r = MlpRegressor::fit(s, a, config, 5);
  const double variance = (a_test.array() - a_test.mean()).square().mean();
  CHECK(mse(r, s_test, a_test) < 0.02 * variance);
  // Ridge on linear features leaves the curvature unexplained.
  BcConfig linear;
  linear.features = FeatureKind::linear;
  const RidgeRegressor ridge = RidgeRegressor::fit(s, a, linear, 5);
  double ridge_mse = 0;
  for (Eigen::Index j = 0; j < s_test.cols(); ++j)
    ridge_mse += (ridge.predict(s_test.col(j)) - a_test.col(j)).squaredNorm() /
                 static_cast<double>(a_test.size());
  CHECK(mse(r, s_test, a_test) < 0.2 * ridge_mse);
  CHECK(MlpRegressor::fit(s, a, config, 5).net.parameters == r.net.parameters);
  CHECK(MlpRegressor::fit(s, a, config, 6).net.parameters != r.net.parameters);
  config.steps = 0;  // an untrained network is far off
  CHECK(mse(MlpRegressor::fit(s, a, config, 5), s_test, a_test) > 10 * mse(r, s_test, a_test));
}

TEST_CASE("an MLP ensemble feeds the oracles: members disagree off the data", "[walkers][nn]") {
  std::vector<Trajectory> d1;
  for (int i = 0; i < 4; ++i) {
    Trajectory t;
    t.observations = gaussian(3, 50, 10 + i);
    t.actions = expert_actions(t.observations);
    t.rewards = Eigen::VectorXd::Ones(50);
    d1.push_back(t);
  }
  BcConfig config;
  config.learner = BcLearner::mlp;
  config.mlp = {.width = 32, .depth = 2, .steps = 2000, .batch = 32, .learning_rate = 1e-3};
  const BcEnsemble ensemble = train_ensemble(d1, config, 3, 7);
  REQUIRE(ensemble.members.size() == 3);
  const Regressor rnd = train_rnd(ensemble, d1, config, 8);
  const ContinuousPolicy expert = [](const Eigen::VectorXd& s) {
    return Eigen::VectorXd(expert_actions(s));
  };
  const OracleModels models{&ensemble, &rnd, &expert};
  // Mean distances on D1's states against states four standard deviations out
  // (random directions): the members agree where they were trained (VAR,
  // MAX); EXP and RND are finite everywhere.
  const Eigen::MatrixXd near = d1[0].observations;
  Eigen::MatrixXd far = gaussian(3, 50, 99);
  for (Eigen::Index j = 0; j < far.cols(); ++j) far.col(j) *= 4.0 / far.col(j).norm();
  for (const OracleKind kind : kAllOracles) {
    const double on_data = oracle_distances(kind, models, near).mean();
    const double off_data = oracle_distances(kind, models, far).mean();
    CHECK(on_data >= 0);
    CHECK(std::isfinite(off_data));
    if (kind == OracleKind::var || kind == OracleKind::max) CHECK(off_data > 2 * on_data);
  }
  // Member 0 is BC on all of D1 with member 0's seed.
  const MlpRegressor bc = MlpRegressor::fit(stack_observations(d1), stack_actions(d1), config.mlp,
                                            ensemble_member_seed(7, 0));
  CHECK(ensemble.bc().predict(far.col(0)) == bc.predict(far.col(0)));
}

TEST_CASE("the MLP discriminator separates learner from target under its gradient penalty",
          "[walkers][nn]") {
  // 2-d "observations" and 1-d "actions"; the learner is shifted by 1.5.
  WeightedSample target, learner;
  const auto fill = [](WeightedSample& w, std::uint64_t seed, double shift) {
    const Eigen::MatrixXd x = gaussian(3, 500, seed, shift);
    w.observations = x.topRows(2);
    w.actions = x.bottomRows(1);
    w.weights = Eigen::VectorXd::Constant(500, 1.0 / 500);
  };
  fill(target, 1, 0.0);
  fill(learner, 2, 1.5);
  MlpDiscriminatorConfig config{
      .width = 32, .depth = 2, .steps = 300, .batch = 256, .learning_rate = 3e-3};
  MlpDiscriminator f(Eigen::VectorXd::Zero(3), Eigen::VectorXd::Ones(3), config, 4);
  const auto gap = [&] {
    double g = 0;
    for (Eigen::Index i = 0; i < 500; ++i)
      g += (f(learner.observations.col(i), learner.actions.col(i)) -
            f(target.observations.col(i), target.actions.col(i))) /
           500;
    return g;
  };
  const double before = gap();
  f.update(learner, target, config.learning_rate, 9);
  const double after = gap();
  CHECK(after > before + 0.5);
  // The penalty holds |grad f| near 0.4 on the interpolates: f cannot exceed
  // ~0.4 x the distance between the means (1.5 sqrt 3 = 2.6) by much.
  CHECK(after < 2.0);
  CHECK(f.last_penalty() < 0.05);
  // Without the penalty the same steps run far past it.
  config.penalty_weight = 0;
  MlpDiscriminator free(Eigen::VectorXd::Zero(3), Eigen::VectorXd::Ones(3), config, 4);
  free.update(learner, target, config.learning_rate, 9);
  double free_gap = 0;
  for (Eigen::Index i = 0; i < 500; ++i)
    free_gap += (free(learner.observations.col(i), learner.actions.col(i)) -
                 free(target.observations.col(i), target.actions.col(i))) /
                500;
  CHECK(free_gap > 2 * after);
}

// A quick-preset file with small networks, so that the run takes seconds.
std::filesystem::path small_preset(const std::filesystem::path& dir, const std::string& extra) {
  const auto path = dir / "preset.json";
  std::ofstream(path) << R"({"name": "neural", "description": "test", "envs": ["hopper"],
    "variants": ["standard"], "ns": [4], "seeds": 2, "horizon": 40, "ensemble": 2, "n_rep": 2,
    "eval_episodes": 2, "truth_episodes": 4,
    "bc": {"features": "fourier", "n_fourier": 16, "ridge": 0.001,
           "mlp": {"width": 16, "steps": 200}},
    "game": {"rounds": 1, "ars_iterations": 1, "directions": 1, "top": 1, "n_features": 8,
             "rollouts": 2, "mlp": {"width": 16, "steps": 3, "batch": 64})"
                      << extra << "}}";
  return path;
}

std::string experiment(const std::filesystem::path& preset, const std::filesystem::path& out,
                       const std::string& flags) {
  return "walker experiment " + quoted(preset) + " --no-plot --quiet " + flags + " --out " +
         quoted(out);
}

TEST_CASE(
    "walker experiment with --bc mlp and --discriminator mlp: other results, the same for 1 and 2 "
    "threads",
    "[walkers][cli][mujoco][nn]") {
  TempDir dir("neural-experiment");
  const auto preset = small_preset(dir.path(), "");
  REQUIRE(run_ilgap(experiment(preset, dir / "ridge", "")).exit_code == 0);
  REQUIRE(run_ilgap(experiment(preset, dir / "one", "--bc mlp --discriminator mlp --threads 1"))
              .exit_code == 0);
  REQUIRE(run_ilgap(experiment(preset, dir / "two", "--bc mlp --discriminator mlp --threads 2"))
              .exit_code == 0);
  const std::string ridge = slurp(dir / "ridge" / "trials.csv"),
                    one = slurp(dir / "one" / "trials.csv");
  CHECK(one != ridge);
  CHECK(slurp(dir / "two" / "trials.csv") == one);
  CHECK(slurp(dir / "two" / "curves.csv") == slurp(dir / "one" / "curves.csv"));
  const std::string config = slurp(dir / "one" / "sweep.json");
  CHECK_THAT(config, Catch::Contains("\"learner\"") && Catch::Contains("\"discriminator\""));
  CHECK_THAT(slurp(dir / "ridge" / "sweep.json"), !Catch::Contains("\"learner\""));
  // Bad values name the field.
  const auto bad = run_ilgap(
      experiment(small_preset(dir.path(), R"(, "discriminator": "svm")"), dir / "bad", ""));
  CHECK(bad.exit_code == 2);
  CHECK_THAT(bad.err, Catch::Contains("game.discriminator") && Catch::Contains("svm"));
  CHECK(run_ilgap(experiment(preset, dir / "bad2", "--bc deep")).exit_code != 0);
}

TEST_CASE("walker experiment with --policy-player sac: a SAC game, the same for 1 and 2 threads",
          "[walkers][cli][mujoco][nn][sac]") {
  TempDir dir("sac-experiment");
  const auto preset = small_preset(dir.path(), R"(, "start": "scratch", "output": "final",
      "sac": {"width": 8, "round_steps": 40, "batch": 16, "learning_starts": 10,
              "train_freq": 4, "gradient_steps": 4})");
  REQUIRE(run_ilgap(experiment(preset, dir / "ars", "")).exit_code == 0);
  REQUIRE(run_ilgap(experiment(preset, dir / "one", "--policy-player sac --threads 1")).exit_code ==
          0);
  REQUIRE(run_ilgap(experiment(preset, dir / "two", "--policy-player sac --threads 2")).exit_code ==
          0);
  const std::string one = slurp(dir / "one" / "trials.csv");
  CHECK(one != slurp(dir / "ars" / "trials.csv"));
  CHECK(slurp(dir / "two" / "trials.csv") == one);
  CHECK(slurp(dir / "two" / "curves.csv") == slurp(dir / "one" / "curves.csv"));
  // One round of 40 steps: round 1 of every game is at 40 steps.
  CHECK_THAT(slurp(dir / "one" / "curves.csv"), Catch::Contains(",mm,1,40,"));
  CHECK_THAT(slurp(dir / "one" / "sweep.json"),
             Catch::Contains("\"policy_player\"") && Catch::Contains("\"round_steps\""));
  CHECK_THAT(slurp(dir / "ars" / "sweep.json"), !Catch::Contains("\"policy_player\""));
  // A constant learning rate is a different learner, and is recorded.
  const auto constant = small_preset(dir.path(), R"(, "start": "scratch", "output": "final",
      "sac": {"width": 8, "round_steps": 40, "batch": 16, "learning_starts": 10,
              "train_freq": 4, "gradient_steps": 4, "schedule": "constant"})");
  REQUIRE(run_ilgap(experiment(constant, dir / "constant", "--policy-player sac")).exit_code == 0);
  CHECK(slurp(dir / "constant" / "trials.csv") != one);
  CHECK_THAT(slurp(dir / "constant" / "sweep.json"), Catch::Contains("\"constant\""));
  CHECK_THAT(slurp(dir / "one" / "sweep.json"), Catch::Contains("\"linear\""));
  // Bad values name the field; SAC from BC is refused.
  const auto tau = run_ilgap(experiment(
      small_preset(dir.path(), R"(, "start": "scratch", "sac": {"tau": 2})"), dir / "bad", ""));
  CHECK(tau.exit_code == 2);
  CHECK_THAT(tau.err, Catch::Contains("game.sac.tau") && Catch::Contains("2"));
  const auto schedule = run_ilgap(experiment(
      small_preset(dir.path(), R"(, "start": "scratch", "sac": {"schedule": "cubic"})"),
      dir / "bad3", ""));
  CHECK(schedule.exit_code == 2);
  CHECK_THAT(schedule.err, Catch::Contains("game.sac.schedule") && Catch::Contains("cubic"));
  const auto from_bc = run_ilgap(
      experiment(small_preset(dir.path(), ""), dir / "bad2", "--policy-player sac --start bc"));
  CHECK(from_bc.exit_code == 2);
  CHECK_THAT(from_bc.err, Catch::Contains("scratch"));
}

TEST_CASE("walker train-sac writes its best evaluated actor, an expert file walker eval reads",
          "[walkers][cli][mujoco][nn][sac]") {
  TempDir dir("train-sac");
  const std::string flags =
      " --env hopper --steps 600 --learning-starts 100 --width 8 --batch 16 --train-freq 4"
      " --gradient-steps 4 --eval-every 200 --eval-episodes 1 --final-episodes 2 --seed 5";
  const auto run = [&](const std::string& name, const std::string& threads) {
    return run_ilgap("walker train-sac" + flags + threads + " --out " +
                     quoted(dir / (name + ".json")) + " --log " + quoted(dir / (name + ".csv")));
  };
  REQUIRE(run("one", " --threads 1").exit_code == 0);
  REQUIRE(run("two", " --threads 2").exit_code == 0);
  const auto one = nlohmann::json::parse(slurp(dir / "one.json"));
  const auto two = nlohmann::json::parse(slurp(dir / "two.json"));
  CHECK(one["format"] == "ilgap-mlp-1");
  CHECK(one["layers"] == two["layers"]);  // the same actor for any thread count
  const auto& metadata = one["metadata"];
  CHECK(metadata["trainer"] == "SAC");
  CHECK(metadata["final_eval"]["episodes"] == 2);
  CHECK(metadata["env_steps"] == 600);
  // The log has one row per evaluation, and the kept actor is the best one's.
  const auto log = slurp(dir / "one.csv");
  CHECK(std::count(log.begin(), log.end(), '\n') == 1 + 3);
  const ilgap::CsvTable table = ilgap::parse_csv(log, "one.csv");
  const std::size_t returns = table.column("eval_return", "one.csv");
  double best = -1e300;
  for (const auto& record : table.records) best = std::max(best, std::stod(record.fields[returns]));
  CHECK(metadata["training_eval_return"].get<double>() == Approx(best).epsilon(1e-5));
  const auto eval =
      run_ilgap("walker eval --env hopper --episodes 2 --expert " + quoted(dir / "one.json"));
  CHECK(eval.exit_code == 0);
  CHECK(run_ilgap("walker eval --env walker2d --episodes 2 --expert " + quoted(dir / "one.json"))
            .exit_code == 2);
  CHECK(run_ilgap("walker train-sac --env hopper --tau 2 --out " + quoted(dir / "bad.json"))
            .exit_code != 0);
}

}  // namespace
