// BC by multiclass logistic regression in the linear-expert setting: the
// analytic gradient, consistency on separable data, convergence of θ̂ to θ*
// on the sphere family and the CLI option (docs/linear.md, "Logistic BC").
#include <algorithm>
#include <cmath>
#include <filesystem>

#include <catch2/catch.hpp>

#include "../support/run.hpp"
#include "ilgap/errors.hpp"
#include "ilgap/io.hpp"
#include "ilgap/linear_estimators.hpp"
#include "ilgap/linear_instances.hpp"

using namespace ilgap;

namespace {

double uniform(Rng& rng, double lo, double hi) { return lo + (hi - lo) * uniform01(rng); }

// Three actions and features anywhere in a box inside the unit ball: the
// multiclass case that the two-action instances do not exercise.
LinearMDP three_action_mdp(Rng& rng) {
  LinearSpec spec;
  spec.name = "three-actions";
  spec.horizon = 2;
  spec.states = 5;
  spec.actions = 3;
  spec.dimension = 4;
  spec.initial = Eigen::VectorXd::Constant(spec.states, 1.0 / spec.states);
  for (int t = 0; t < spec.horizon; ++t) {
    Eigen::MatrixXd& phi = spec.features.emplace_back(spec.states * spec.actions, spec.dimension);
    for (Eigen::Index i = 0; i < phi.size(); ++i) phi.data()[i] = uniform(rng, -0.4, 0.4);
    Eigen::VectorXd theta(spec.dimension);
    for (int j = 0; j < spec.dimension; ++j) theta(j) = uniform(rng, -1.0, 1.0);
    spec.expert_parameters.push_back(theta / theta.norm());
  }
  Eigen::VectorXd omega = Eigen::VectorXd::Zero(spec.dimension + 1);
  omega(spec.dimension) = 1.0;
  spec.reward_weights.push_back(omega);
  return build_linear_mdp(std::move(spec));
}

LinearMDP sphere(int states, int dimension, int horizon, bool shared, std::uint64_t seed) {
  LinearInstanceParameters p;
  p.states = states;
  p.dimension = dimension;
  p.horizon = horizon;
  p.dynamics = LinearDynamics::absorbing;
  p.shared_expert = shared;
  p.seed = seed;
  return build_linear_mdp(linear_instance(p));
}

}  // namespace

TEST_CASE("the logistic loss's analytic gradient matches central finite differences",
          "[linear][logistic]") {
  Rng rng(11);
  const LinearMDP mdp = three_action_mdp(rng);
  // Labels of every kind, not only the expert's: the loss is defined for any.
  std::vector<LabelledState> examples;
  for (int i = 0; i < 40; ++i)
    examples.push_back(
        {i % 2, static_cast<int>(uniform01(rng) * 5), static_cast<int>(uniform01(rng) * 3)});
  const LogisticLoss loss(mdp, examples, 0.7);
  // At θ = 0 every action has probability 1/3: f = log 3 exactly.
  CHECK(loss(Eigen::VectorXd::Zero(4), nullptr) == Approx(std::log(3.0)).epsilon(1e-15));
  for (int trial = 0; trial < 5; ++trial) {
    Eigen::VectorXd theta(4);
    for (int j = 0; j < 4; ++j) theta(j) = uniform(rng, -4.0, 4.0);
    Eigen::VectorXd gradient;
    loss(theta, &gradient);
    // Central differences: truncation O(h²·f''') ≈ 1e-10 and rounding
    // O(ε/h) ≈ 1e-10 at h = 1e-6, so 1e-7 leaves a margin of 1000.
    const double h = 1e-6;
    for (int j = 0; j < 4; ++j) {
      Eigen::VectorXd up = theta, down = theta;
      up(j) += h;
      down(j) -= h;
      const double numeric = (loss(up, nullptr) - loss(down, nullptr)) / (2.0 * h);
      CHECK(std::abs(gradient(j) - numeric) < 1e-7);
    }
  }
  CHECK_THROWS_AS(LogisticLoss(mdp, examples, 0.0), InputError);
  CHECK_THROWS_AS(LogisticLoss(mdp, {}, 1.0), InputError);
}

TEST_CASE("logistic BC classifies separable demonstrations correctly, per step and pooled",
          "[linear][logistic]") {
  for (const bool shared : {false, true}) {
    const LinearMDP mdp = sphere(4000, 4, 3, shared, 3);
    for (std::uint64_t seed = 0; seed < 3; ++seed) {
      Rng rng(seed);
      const Dataset data = sample_linear_dataset(mdp, 200, rng);
      const LinearBc bc = linear_behavioural_cloning(mdp, data, BcLearner::logistic);
      CHECK(bc.classifiers.size() == (shared ? 1u : 3u));
      for (int i = 0; i < data.size(); ++i)
        for (int t = 0; t < mdp.horizon(); ++t)
          REQUIRE(bc.policy(t, data.state(i, t), data.action(i, t)) == 1.0);
      for (const auto& c : bc.classifiers) {
        CHECK(c.margin > 0.0);
        CHECK(std::abs(c.theta.norm() - 1.0) < 1e-12);
      }
      // No classifier has a larger margin than the max-margin LP's.
      const LinearBc lp = linear_behavioural_cloning(mdp, data, BcLearner::max_margin);
      for (std::size_t k = 0; k < bc.classifiers.size(); ++k)
        CHECK(bc.classifiers[k].margin <= lp.classifiers[k].margin + 1e-9);
    }
  }
}

TEST_CASE("logistic BC's angle to θ* shrinks as N grows on the sphere family",
          "[linear][logistic]") {
  const LinearMDP mdp = sphere(4000, 4, 3, false, 3);
  double angle_small = 0.0, angle_large = 0.0;
  for (std::uint64_t seed = 0; seed < 5; ++seed) {
    Rng rng(seed);
    const Dataset small = sample_linear_dataset(mdp, 40, rng);
    const Dataset large = sample_linear_dataset(mdp, 640, rng);
    for (const Dataset* data : {&small, &large}) {
      const LinearBc bc = linear_behavioural_cloning(mdp, *data, BcLearner::logistic);
      for (int t = 0; t < mdp.horizon(); ++t)
        (data == &small ? angle_small : angle_large) +=
            parameter_error(bc.at(t).theta, mdp.expert_parameter(t)).angle;
    }
  }
  // 16× the data: a 1/N rate shrinks the angle 16-fold, even a 1/√N rate
  // 4-fold; a factor 2 is missed only by a fit that does not converge.
  CHECK(angle_large < angle_small / 2.0);
}

TEST_CASE("ilgap linear run --bc and the sweep's \"bc\" select the learner, bad names exit 2",
          "[linear][logistic][cli]") {
  using test::quoted;
  test::TempDir dir("linear-logistic");
  const auto instance = dir / "instance.json";
  write_file_atomically(instance, R"({"family": "sphere", "states": 400, "dimension": 3,
                                      "horizon": 3, "seed": 2})");
  const std::string run = "linear run " + quoted(instance) + " -n 60 --seed 3 --no-lp";
  const test::Run logistic = test::run_ilgap(run + " --bc logistic");
  const test::Run lp = test::run_ilgap(run + " --bc max-margin");
  const test::Run fallback = test::run_ilgap(run);
  INFO(logistic.err);
  REQUIRE(logistic.exit_code == 0);
  REQUIRE(lp.exit_code == 0);
  REQUIRE(fallback.exit_code == 0);
  CHECK(fallback.out == lp.out);  // the default is the max-margin LP
  const auto a = nlohmann::json::parse(logistic.out)["bc"];
  const auto b = nlohmann::json::parse(lp.out)["bc"];
  CHECK(a["angle"].get<double>() != b["angle"].get<double>());  // another learner ran
  CHECK(a["angle"].get<double>() < 0.5);
  // Step means of a chord and its arc: 0 < ‖θ̂ − θ*‖₂ ≤ angle.
  CHECK(a["parameter_error"].get<double>() > 0.0);
  CHECK(a["parameter_error"].get<double>() <= a["angle"].get<double>() + 1e-12);

  const test::Run bad = test::run_ilgap(run + " --bc svm");
  CHECK(bad.exit_code == 2);
  CHECK_THAT(bad.err, Catch::Contains("--bc") && Catch::Contains("svm"));

  const std::string sweep = R"({"name": "tiny", "seed": 1, "trials": 2,
      "instance": {"family": "sphere", "states": 200, "seed": 4},
      "estimators": {"solve_lp": false, "bc": "BC"},
      "grids": [{"dimensions": [2], "horizons": [4], "n": [20, 40]}]})";
  write_file_atomically(dir / "bad-sweep.json", sweep);
  const test::Run bad_sweep = test::run_ilgap("linear sweep " + quoted(dir / "bad-sweep.json") +
                                              " --out " + quoted(dir / "bad") + " -q");
  CHECK(bad_sweep.exit_code == 2);
  CHECK_THAT(bad_sweep.err, Catch::Contains("estimators.bc") && Catch::Contains("\"BC\""));
  CHECK_FALSE(std::filesystem::exists(dir / "bad" / "trials.csv"));

  std::string good = sweep;
  good.replace(good.find("\"BC\""), 4, "\"logistic\"");
  write_file_atomically(dir / "sweep.json", good);
  const test::Run swept = test::run_ilgap("linear sweep " + quoted(dir / "sweep.json") + " --out " +
                                          quoted(dir / "out") + " -q");
  REQUIRE(swept.exit_code == 0);
  const std::string csv = test::slurp(dir / "out" / "trials.csv");
  CHECK(std::count(csv.begin(), csv.end(), '\n') == 5);  // 2 N × 2 trials plus the header
}
