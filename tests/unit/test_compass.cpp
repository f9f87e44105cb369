// The compass-gait walker (walkers/compass_*, docs/compass.md): energy
// conservation, the impact map's momenta, the passive limit cycle, and the
// walker environment through the shared interface. Fast: under a second.

#include <algorithm>
#include <catch2/catch.hpp>
#include <cmath>
#include <complex>
#include <fstream>
#include <nlohmann/json.hpp>
#include <random>
#include <vector>

#include "../support/run.hpp"
#include "ilgap/csv.hpp"
#include "ilgap/errors.hpp"
#include "ilgap/walkers/bc.hpp"
#include "ilgap/walkers/compass_env.hpp"
#include "ilgap/walkers/compass_expert.hpp"
#include "ilgap/walkers/compass_limit_cycle.hpp"
#include "ilgap/walkers/oracles.hpp"
#include "ilgap/walkers/replay.hpp"
#include "ilgap/walkers/rollout.hpp"

namespace {

using namespace ilgap::walkers;

// Point-mass kinematics written out independently of the library: positions
// and velocities of the hip, the stance-leg mass and the swing-leg mass, with
// the stance foot at `foot`.
struct Body {
  Eigen::Vector2d position, velocity;
  double mass;
};

Eigen::Vector2d unit(double theta) { return {std::sin(theta), std::cos(theta)}; }
Eigen::Vector2d unit_rate(double theta, double omega) {
  return omega * Eigen::Vector2d(std::cos(theta), -std::sin(theta));
}

std::vector<Body> bodies(const CompassParams& p, const CompassState& x,
                         const Eigen::Vector2d& foot) {
  const double l = p.length();
  const Eigen::Vector2d hip = foot + l * unit(x[0]);
  const Eigen::Vector2d hip_velocity = l * unit_rate(x[0], x[2]);
  return {{hip, hip_velocity, p.hip_mass},
          {foot + p.a * unit(x[0]), p.a * unit_rate(x[0], x[2]), p.leg_mass},
          {hip - p.b * unit(x[1]), hip_velocity - p.b * unit_rate(x[1], x[3]), p.leg_mass}};
}

double kinetic_energy(const std::vector<Body>& parts) {
  double total = 0;
  for (const Body& b : parts) total += 0.5 * b.mass * b.velocity.squaredNorm();
  return total;
}

double cross(const Eigen::Vector2d& r, const Eigen::Vector2d& v) {
  return r.x() * v.y() - r.y() * v.x();
}

double angular_momentum(const std::vector<Body>& parts, const Eigen::Vector2d& about) {
  double total = 0;
  for (const Body& b : parts) total += b.mass * cross(b.position - about, b.velocity);
  return total;
}

bool identical(const std::vector<Trajectory>& a, const std::vector<Trajectory>& b) {
  if (a.size() != b.size()) return false;
  for (std::size_t i = 0; i < a.size(); ++i)
    if (a[i].observations != b[i].observations || a[i].actions != b[i].actions ||
        a[i].rewards != b[i].rewards || a[i].terminated != b[i].terminated)
      return false;
  return true;
}

const CompassModel& default_model() {
  static const CompassModel model(CompassParams{}, CompassIntegration{});
  return model;
}

}  // namespace

TEST_CASE("a passive swing on level ground conserves energy to the integrator's tolerance",
          "[compass]") {
  CompassParams level;
  level.slope = 0;
  const CompassIntegration in;  // dopri5, absolute and relative tolerance 1e-10
  const CompassState start{-0.25, 0.3, 1.2, 0.4};
  const double e0 = mechanical_energy(level, start);
  // 0.35 s is most of a step but ends before the foot comes down.
  const SwingOutcome passive = simulate_swing(level, in, start, 0.0, 0.35);
  REQUIRE(passive.strikes == 0);
  REQUIRE_FALSE(passive.scuffed);
  // About a hundred steps of local error <= 1e-10 (relative to |x| ~ 1): 1e-8 bounds the drift.
  CHECK(std::abs(mechanical_energy(level, passive.state) - e0) < 1e-8 * std::abs(e0));
  CHECK(passive.state[0] - start[0] > 0.2);  // it did move
  // The test can fail: a hip torque does work and changes the energy.
  const SwingOutcome driven = simulate_swing(level, in, start, 2.0, 0.35);
  REQUIRE(driven.strikes == 0);
  CHECK(std::abs(mechanical_energy(level, driven.state) - e0) > 1e-3 * std::abs(e0));
}

TEST_CASE("the impact map conserves the two angular momenta", "[compass]") {
  const CompassParams p;
  for (const double alpha : {0.15, 0.27, 0.4}) {
    for (const auto& [w_st, w_sw] : {std::pair{1.4, -0.6}, {1.1, 0.9}, {0.7, -2.0}}) {
      const CompassState pre{p.slope + alpha, p.slope - alpha, w_st, w_sw};
      REQUIRE(std::abs(swing_foot_height(p, pre)) < 1e-15);
      const CompassState post = impact_map(p, pre);
      const Eigen::Vector2d old_foot(0, 0);
      const Eigen::Vector2d new_foot = p.length() * (unit(pre[0]) - unit(pre[1]));
      const auto before = bodies(p, pre, old_foot);
      const auto after = bodies(p, post, new_foot);
      // The configuration is unchanged: the legs swap roles.
      for (int i = 0; i < 3; ++i)
        REQUIRE((before[i].position - after[(3 - i) % 3].position).norm() < 1e-14);
      const double scale = p.hip_mass * p.length() * p.length() * std::abs(w_st);
      // (1) the whole system about the new contact point.
      CHECK(std::abs(angular_momentum(before, new_foot) - angular_momentum(after, new_foot)) <
            1e-13 * scale);
      // (2) the pre-impact stance leg (after[2], the new swing leg) about the hip.
      const Eigen::Vector2d hip = before[0].position;
      CHECK(std::abs(angular_momentum({before[1]}, hip) - angular_momentum({after[2]}, hip)) <
            1e-13 * scale);
      // Not conserved, as the ground impulse acts on it: the pre-impact swing leg about the hip.
      CHECK(std::abs(angular_momentum({before[2]}, hip) - angular_momentum({after[1]}, hip)) >
            1e-3 * scale);
      // Kinetic energy is lost at heel strike (the positions, so the potential, do not change).
      CHECK(kinetic_energy(after) < kinetic_energy(before));
    }
  }
}

TEST_CASE("the passive walker on 3 degrees has a stable period-one gait", "[compass]") {
  const CompassParams p;
  const CompassIntegration in = limit_cycle_integration();
  const LimitCycle& cycle = default_model().limit_cycle();
  // Goswami, Thuilot and Espiau (1996), m_H = 10, m = 5, a = b = 0.5, 3 degrees:
  // (theta_ns, theta_s, dtheta_ns, dtheta_s) = (0.3234, -0.2187, -0.3772, -1.0918),
  // their velocities with the opposite sign convention. Printed to 4 digits.
  CHECK(cycle.fixed_point[1] == Approx(0.3234).margin(1e-4));
  CHECK(cycle.fixed_point[0] == Approx(-0.2187).margin(1e-4));
  CHECK(cycle.fixed_point[3] == Approx(0.3772).margin(5e-4));
  CHECK(cycle.fixed_point[2] == Approx(1.0918).margin(1e-3));
  CHECK(cycle.residual < 1e-10);
  CHECK(cycle.period == Approx(0.7343).margin(1e-3));
  REQUIRE(cycle.eigenvalues.size() == 3);
  for (const auto& lambda : cycle.eigenvalues) CHECK(std::abs(lambda) < 1.0);
  // Heel strike is located on the ground: after the swap theta_st + theta_sw = 2 gamma.
  const SwingOutcome step = simulate_swing(p, in, cycle.fixed_point, 0.0, 5.0, true);
  REQUIRE(step.strikes == 1);
  CHECK(std::abs(step.state[0] + step.state[1] - 2 * p.slope) < 1e-10);
  // Convergence from nearby states: the largest |eigenvalue| is 0.58, so 40
  // steps shrink a perturbation of 0.02 to below 1e-6 even after a transient
  // growth of a few hundred (0.58^40 = 3.5e-10), and it keeps shrinking.
  const Eigen::Vector3d star = section_coordinates(p, cycle.fixed_point);
  for (const Eigen::Vector3d& offset :
       {Eigen::Vector3d(0.02, 0, 0), Eigen::Vector3d(0, 0.02, 0), Eigen::Vector3d(0, 0, -0.02)}) {
    Eigen::Vector3d z = star + offset;
    double at_20 = 0;
    for (int i = 1; i <= 40; ++i) {
      const StepMap f = step_map(p, in, z);
      REQUIRE(f.ok);
      z = f.next;
      if (i == 20) at_20 = (z - star).norm();
    }
    CHECK((z - star).norm() < 1e-6);
    CHECK((z - star).norm() < 1e-2 * at_20);
  }
}

TEST_CASE("compass walker: passive walking, the expert, failure rules", "[compass]") {
  const CompassModel& model = default_model();
  const CompassParams& p = model.params();
  CompassOptions options;
  const CompassWalker walker(model, options);
  const ContinuousPolicy zero = [](const Eigen::VectorXd&) { return Eigen::VectorXd::Zero(1); };
  const auto passive = rollout_batch(walker, zero, 4, 3, 1);
  const LimitCycle& cycle = model.limit_cycle();
  const double speed = cycle.step_length / cycle.period;
  for (const auto& e : passive) {
    REQUIRE(e.length() == options.max_steps);
    CHECK_FALSE(e.terminated);
    // Return = distance walked: the gait's speed over 10 s, within a step.
    CHECK(e.total_return ==
          Approx(speed * options.max_steps * options.control_period).margin(cycle.step_length));
  }
  // The expert is zero on the limit cycle and bounded.
  const LimitCycleTracker expert =
      make_tracking_expert(model, TrackingGains{}, options.torque_limit);
  const Eigen::Vector4d on_cycle(cycle.fixed_point[0], cycle.fixed_point[1], cycle.fixed_point[2],
                                 cycle.fixed_point[3]);
  CHECK(std::abs(expert.act(on_cycle)[0]) < 1e-9);
  CHECK(std::abs(expert.act(Eigen::Vector4d(0.0, 0.5, 0.4, 5.0))[0]) == 1.0);
  // With action noise the expert keeps walking where the passive walker falls
  // (50 episodes each, fixed seeds; the measured fall counts are 0-2 and ~49).
  options.action_noise_sigma = 0.6;
  const CompassWalker noisy(model, options);
  int expert_falls = 0, passive_falls = 0;
  for (const auto& e : rollout_batch(noisy, expert.as_policy(), 50, 11, 2))
    expert_falls += e.terminated;
  for (const auto& e : rollout_batch(noisy, zero, 50, 11, 2)) passive_falls += e.terminated;
  CHECK(expert_falls <= 5);
  CHECK(passive_falls >= 40);
  // A walker leaning back past the hip-height threshold has fallen.
  CompassEnv env(model, CompassOptions{});
  env.set_state({p.slope - 0.9, p.slope + 0.9, -0.5, 0.0});
  ilgap::Rng rng(1);
  CHECK(env.step(Eigen::VectorXd::Zero(1), rng).terminated);
  CompassOptions bad;
  bad.control_period = 0;
  CHECK_THROWS_AS(CompassWalker(model, bad), ilgap::InputError);
}

TEST_CASE("the from-scratch testbed: under the noisy variant zero torque and random policies fall "
          "far short of the expert",
          "[compass]") {
  // The noisy variant's sigma = 0.5 (instances/walkers/compass.json): a game
  // from scratch starts at the zero policy, so imitation must learn feedback.
  CompassOptions options;
  options.action_noise_sigma = 0.5;
  const CompassWalker noisy(default_model(), options);
  const auto mean_return = [&](const ContinuousPolicy& policy) {
    return return_stats(rollout_batch(noisy, policy, 50, 23, 2)).mean;
  };
  const double expert = mean_return(
      make_tracking_expert(default_model(), TrackingGains{}, options.torque_limit).as_policy());
  CHECK(expert > 6.5);  // measured 7.15 over 200 episodes, none falling
  const double zero =
      mean_return([](const Eigen::VectorXd&) { return Eigen::VectorXd::Zero(1); });
  CHECK(zero < 0.5 * expert);  // measured 2.45: 199 of 200 episodes fall
  // Random linear policies on the cycle-normalised state, a = clip(W (s - s*) / 0.1).
  std::mt19937_64 rng(9);
  std::normal_distribution<double> gauss(0.0, 1.0);
  const Eigen::Vector4d centre(default_model().limit_cycle().fixed_point[0],
                               default_model().limit_cycle().fixed_point[1],
                               default_model().limit_cycle().fixed_point[2],
                               default_model().limit_cycle().fixed_point[3]);
  for (int k = 0; k < 5; ++k) {
    Eigen::RowVector4d w;
    for (auto& v : w) v = gauss(rng);
    const double random = mean_return([w, centre](const Eigen::VectorXd& s) {
      return Eigen::VectorXd::Constant(1, std::clamp(w.dot(s - centre) / 0.1, -1.0, 1.0));
    });
    INFO("random policy " << k << ": " << random << " against the expert's " << expert);
    CHECK(random < 0.5 * expert);
  }
}

TEST_CASE("compass rollouts are bit-identical per seed for any thread count", "[compass]") {
  const CompassModel& model = default_model();
  CompassOptions options;
  options.action_noise_sigma = 0.5;
  options.init_velocity_sigma = 0.1;
  options.max_steps = 60;
  const CompassWalker walker(model, options);
  const ContinuousPolicy policy =
      make_tracking_expert(model, TrackingGains{}, options.torque_limit).as_policy();
  const auto one = rollout_batch(walker, policy, 6, 21, 1);
  const auto two = rollout_batch(walker, policy, 6, 21, 2);
  const auto again = rollout_batch(walker, policy, 6, 21, 2);
  CHECK(identical(one, two));
  CHECK(identical(two, again));
  CHECK_FALSE(identical(one, rollout_batch(walker, policy, 6, 22, 2)));
}

TEST_CASE("BC, the oracles and the replay estimate run on the compass walker", "[compass]") {
  const CompassModel& model = default_model();
  CompassOptions options;
  options.action_noise_sigma = 0.5;
  options.max_steps = 80;
  const CompassWalker walker(model, options);
  const ContinuousPolicy expert =
      make_tracking_expert(model, TrackingGains{}, options.torque_limit).as_policy();
  const auto demos = rollout_batch(walker, expert, 6, 5, 2);
  const std::vector<Trajectory> d1(demos.begin(), demos.begin() + 4),
      d2(demos.begin() + 4, demos.end());
  BcConfig config;
  config.n_fourier = 32;
  config.ridge = 1e-5;  // the actions are O(0.3): 1e-3 over-regularises
  const BcEnsemble ensemble = train_ensemble(d1, config, 3, 9);
  const Regressor rnd = train_rnd(ensemble, d1, config, 10);
  const OracleModels models{&ensemble, &rnd, &expert};
  const auto replay = rollout_batch(walker, ensemble.bc().as_policy(), 5, 7, 2);
  for (const OracleKind kind : kAllOracles) {
    const WeightedSample sample =
        replay_estimate(replay, d2, models, {kind, {0.1, 0.05}, PrefixRule::product, 80});
    CHECK(sample.weights.minCoeff() >= 0);
    // Per step at most E_rep[P_t] + E_D2[1 - P_t] <= 2, over H steps of weight 1/H.
    CHECK(sample.total_weight() > 0);
    CHECK(sample.total_weight() <= 2.0);
  }
  // BC explains most of the expert's actions on its training data: its mean
  // absolute error is under half that of the best constant (the mean action).
  const double mean_action = d1[0].actions.mean();
  double error = 0, baseline = 0;
  for (Eigen::Index t = 0; t < d1[0].length(); ++t) {
    error += std::abs(ensemble.bc().predict(d1[0].observations.col(t))[0] - d1[0].actions(0, t));
    baseline += std::abs(mean_action - d1[0].actions(0, t));
  }
  CHECK(error < 0.5 * baseline);
}

TEST_CASE("ilgap walker compass: cycle, the quick experiment, bad instance files",
          "[compass][cli]") {
  using ilgap::test::quoted;
  using ilgap::test::run_ilgap;
  const auto cycle = run_ilgap("walker compass cycle");
  REQUIRE(cycle.exit_code == 0);
  const auto j = nlohmann::json::parse(cycle.out);
  CHECK(j["fixed_point"]["theta_st"].get<double>() == Approx(-0.2187).margin(1e-4));
  CHECK(j["eigenvalues"].size() == 3);

  ilgap::test::TempDir dir("compass");
  const auto quick = run_ilgap(
      "walker compass experiment --preset quick --seeds 2 --no-plot --threads 2 --out-dir " +
      quoted(dir / "out"));
  REQUIRE(quick.exit_code == 0);
  const auto summary = nlohmann::json::parse(ilgap::test::slurp(dir / "out" / "summary.json"));
  CHECK(summary["metrics"].contains("value_error_re_max"));
  for (const char* game : {"mm_gap", "re_exp_gap", "re_rnd_gap", "re_var_gap", "re_max_gap"})
    CHECK(summary["metrics"].contains(game));
  CHECK(summary["expert_return"]["mean"].get<double>() > 5.0);  // the expert walks ~7 m
  // Paired over the 2 seeds: 4 RE games − MM, MM − BC, 4 RE games − BC, at both N, df = 1.
  REQUIRE(summary["paired"].size() == 9);
  CHECK(summary["paired"][4]["difference"] == "MM − BC");
  for (const auto& comparison : summary["paired"]) {
    REQUIRE(comparison["by_n"].size() == 2);
    CHECK(comparison["by_n"][0]["df"] == 1);
  }
  const std::string trials = ilgap::test::slurp(dir / "out" / "trials.csv");
  CHECK(std::count(trials.begin(), trials.end(), '\n') == 1 + 2 * 2);  // header + seeds x N
  // The same experiment on one thread writes the same trials, byte for byte.
  REQUIRE(
      run_ilgap(
          "walker compass experiment --preset quick --seeds 2 --no-plot --threads 1 --out-dir " +
          quoted(dir / "one"))
          .exit_code == 0);
  CHECK(ilgap::test::slurp(dir / "one" / "trials.csv") == trials);
  // Learning curves: 2 seeds x 2 N x 5 games x (rounds + 1) rows, identical too.
  const std::string curves = ilgap::test::slurp(dir / "out" / "curves.csv");
  CHECK(std::count(curves.begin(), curves.end(), '\n') == 1 + 2 * 2 * 5 * 3);
  CHECK(ilgap::test::slurp(dir / "one" / "curves.csv") == curves);
  // The game's output on fresh rollouts and its IPM are in trials.csv.
  CHECK(trials.find(",mm_return,mm_ipm,mm_bc_ipm,") != std::string::npos);
  const auto no_game = run_ilgap(
      "walker compass experiment --preset quick --seeds 1 --ns 4 --no-game --no-plot --out-dir " +
      quoted(dir / "bc"));
  REQUIRE(no_game.exit_code == 0);
  CHECK_FALSE(std::filesystem::exists(dir / "bc" / "curves.csv"));
  CHECK(run_ilgap(
            "walker compass experiment --preset quick --bc-features cubic --no-plot --out-dir " +
            quoted(dir / "bad"))
            .exit_code == 2);
  CHECK_FALSE(std::filesystem::exists(dir / "bad"));

  std::ofstream(dir / "bad.json")
      << R"({"format": "ilgap-compass-1", "control": {"control_period": -1}})";
  const auto bad = run_ilgap("walker compass cycle --instance " + quoted(dir / "bad.json"));
  CHECK(bad.exit_code == 2);
  CHECK(bad.err.find("control_period") != std::string::npos);
  std::ofstream(dir / "typo.json") << R"({"format": "ilgap-compass-1", "walker": {"hip_mas": 10}})";
  const auto typo = run_ilgap("walker compass cycle --instance " + quoted(dir / "typo.json"));
  CHECK(typo.exit_code == 2);
  CHECK(typo.err.find("hip_mas") != std::string::npos);
}

TEST_CASE("a compass preset chooses its games and calibrates the oracles, as a walker preset does",
          "[compass][cli]") {
  using ilgap::test::quoted;
  using ilgap::test::run_ilgap;
  using ilgap::test::slurp;
  ilgap::test::TempDir dir("compass-games");
  const auto run = [&](const std::string& name) {
    return run_ilgap("walker compass experiment --preset scratch-paper --seeds 2 --ns 4 --rounds 2 "
                     "--no-plot --out-dir " +
                     quoted(dir / name));
  };
  REQUIRE(run("out").exit_code == 0);
  const std::string trials = slurp(dir / "out" / "trials.csv");
  const std::string header = trials.substr(0, trials.find('\n'));
  CHECK_THAT(header, Catch::Contains(",mm_return,") && Catch::Contains(",re_exp_return,") &&
                         Catch::Contains(",re_max_return,") &&
                         Catch::Contains(",re_max_code_return,") &&
                         Catch::Contains(",re_max_mu,re_max_beta"));
  CHECK_THAT(header, !Catch::Contains("re_rnd_return") && !Catch::Contains("re_var_return"));
  const auto summary = nlohmann::json::parse(slurp(dir / "out" / "summary.json"));
  CHECK(summary["config"]["oracle_calibration"]["quantile"] == 0.9);
  CHECK(summary["config"]["code_d1"] == 2);
  // Each trial's calibrated mu is its own, not the instance file's 0.18.
  const ilgap::CsvTable table = ilgap::parse_csv(trials, "trials.csv");
  const std::size_t mu = table.column("re_max_mu", "trials.csv");
  REQUIRE(table.records.size() == 2);
  const double mu0 = std::stod(table.records[0].fields[mu]),
               mu1 = std::stod(table.records[1].fields[mu]);
  CHECK(mu0 > 0);
  CHECK(mu0 != mu1);
  CHECK(mu0 != 0.18);
  // The preset's fields are checked like a walker preset's.
  nlohmann::json preset = nlohmann::json::parse(
      slurp(std::filesystem::path(ILGAP_SOURCE_DIR) / "benches/sweeps/compass/scratch-paper.json"));
  preset["games"] = {"mm", "re_median"};
  std::ofstream(dir / "bad.json") << preset.dump();
  const auto bad = run_ilgap("walker compass experiment --preset " + quoted(dir / "bad.json") +
                             " --no-plot --out-dir " + quoted(dir / "bad"));
  CHECK(bad.exit_code == 2);
  CHECK_THAT(bad.err, Catch::Contains("games") && Catch::Contains("re_median"));
}

TEST_CASE("compass presets are validated JSON files", "[compass][cli]") {
  using ilgap::test::quoted;
  using ilgap::test::run_ilgap;
  ilgap::test::TempDir dir("compass-presets");
  const auto source = std::filesystem::path(ILGAP_SOURCE_DIR) / "benches/sweeps/compass/quick.json";
  const auto refused = [&](const std::string& name, const nlohmann::json& document) {
    std::ofstream(dir / (name + ".json")) << document.dump(1);
    return run_ilgap("walker compass experiment --preset " + quoted(dir / (name + ".json")) +
                     " --no-plot --out-dir " + quoted(dir / name));
  };
  nlohmann::json preset = nlohmann::json::parse(ilgap::test::slurp(source));
  preset["seed"] = 3;  // not a preset field (the base seed is --seed)
  const auto unknown = refused("unknown", preset);
  CHECK(unknown.exit_code == 2);
  CHECK(unknown.err.find("seed: unknown field") != std::string::npos);
  preset = nlohmann::json::parse(ilgap::test::slurp(source));
  preset["variant"] = "sideways";
  const auto variant = refused("variant", preset);
  CHECK(variant.exit_code == 2);
  CHECK(variant.err.find("variant: unknown variant 'sideways'") != std::string::npos);
  preset = nlohmann::json::parse(ilgap::test::slurp(source));
  preset["split"] = 1.5;
  const auto split = refused("split", preset);
  CHECK(split.exit_code == 2);
  CHECK(split.err.find("split") != std::string::npos);
  const auto missing =
      run_ilgap("walker compass experiment --preset huge --no-plot --out-dir " + quoted(dir / "x"));
  CHECK(missing.exit_code == 2);
  CHECK(missing.err.find("unknown preset 'huge' (known: compass, quick") != std::string::npos);
}
