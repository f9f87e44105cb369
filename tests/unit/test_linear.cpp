// The linear-expert setting: forward passes against the tabular core, linear
// BC, the margin oracle, the linear moment-matching LP, the theory side and
// the CLI (docs/linear.md).
#include <cmath>
#include <numbers>

#include <fmt/format.h>

#include <catch2/catch.hpp>

#include "../support/run.hpp"
#include "ilgap/errors.hpp"
#include "ilgap/fit.hpp"
#include "ilgap/io.hpp"
#include "ilgap/linear_estimators.hpp"
#include "ilgap/linear_instances.hpp"
#include "ilgap/linear_theory.hpp"

using namespace ilgap;

namespace {

LinearMDP small_instance(LinearDynamics dynamics, bool shared_expert, std::uint64_t seed,
                         int states = 7, int dimension = 3, int horizon = 5,
                         double expert_failure = 0.0) {
  LinearInstanceParameters p;
  p.expert_failure = expert_failure;
  p.states = states;
  p.dimension = dimension;
  p.horizon = horizon;
  p.dynamics = dynamics;
  p.shared_expert = shared_expert;
  p.seed = seed;
  return build_linear_mdp(linear_instance(p));
}

Policy random_policy(int horizon, int states, int actions, Rng& rng) {
  Policy policy(horizon, states, actions);
  for (int t = 0; t < horizon; ++t) {
    for (int s = 0; s < states; ++s)
      for (int a = 0; a < actions; ++a) policy(t, s, a) = uniform01(rng) + 1e-3;
    policy.at(t).array().colwise() /= policy.at(t).rowwise().sum().array();
  }
  return policy;
}

double max_difference(const StepMatrices& p, const StepMatrices& q) {
  double worst = 0.0;
  for (int t = 0; t < p.horizon(); ++t)
    worst = std::max(worst, (p.at(t) - q.at(t)).cwiseAbs().maxCoeff());
  return worst;
}

}  // namespace

TEST_CASE("linear forward passes equal the tabular core's on the exported MDP", "[linear]") {
  struct Shape {
    LinearDynamics dynamics;
    double expert_failure;
  };
  for (const auto& [dynamics, failure] :
       {Shape{LinearDynamics::redraw, 0.0}, Shape{LinearDynamics::absorbing, 0.0},
        Shape{LinearDynamics::absorbing, 0.3}})
    for (const bool shared : {false, true})
      for (std::uint64_t seed = 0; seed < 4; ++seed) {
        INFO(to_string(dynamics) << ", expert_failure " << failure);
        const LinearMDP mdp = small_instance(dynamics, shared, seed, 7, 3, 5, failure);
        const TabularMDP tabular = build_mdp(linear_to_tabular(mdp));
        REQUIRE(tabular.states() == mdp.states());
        Rng rng(seed);
        const Policy policy = random_policy(mdp.horizon(), mdp.states(), mdp.actions(), rng);
        CHECK(max_difference(linear_occupancy(mdp, policy), occupancy(tabular, policy)) < 1e-14);
        CHECK(std::abs(linear_expected_reward(mdp, linear_occupancy(mdp, policy)) -
                       value(tabular, policy)) < 1e-12);
        Membership m(mdp.horizon(), mdp.states());
        for (int t = 0; t < mdp.horizon(); ++t)
          for (int s = 0; s < mdp.states(); ++s) m.at(t, s) = uniform01(rng) < 0.6 ? 1.0 : 0.0;
        CHECK(max_difference(linear_replay_term(mdp, policy, m),
                             replay_term_exact(tabular, policy, m)) < 1e-14);
        for (int t = 0; t < mdp.horizon(); ++t)
          for (int s = 0; s < mdp.states(); ++s)
            REQUIRE(tabular.expert_action(t, s) == mdp.expert_action(t, s));
        // Expert data fit the tabular MDP (every step has positive probability).
        const Dataset data = sample_linear_dataset(mdp, 20, rng);
        CHECK_NOTHROW(check_dataset_fits(tabular, data));
      }
}

TEST_CASE("linear instances are validated and described", "[linear]") {
  LinearSpec spec = small_instance(LinearDynamics::absorbing, false, 1).spec();
  spec.features[0](3, 1) = 2.0;
  CHECK_THROWS_WITH(build_linear_mdp(spec), Catch::Contains("features[0] at state 1, action 1"));
  spec = small_instance(LinearDynamics::absorbing, false, 1).spec();
  spec.expert_parameters[2] *= 2.0;
  CHECK_THROWS_WITH(build_linear_mdp(spec), Catch::Contains("expert_parameters[2]"));
  spec = small_instance(LinearDynamics::absorbing, false, 1).spec();
  spec.reward_weights[0](spec.dimension) = 3.0;
  CHECK_THROWS_WITH(build_linear_mdp(spec), Catch::Contains("outside [0, 1]"));

  const auto document = nlohmann::json::parse(
      R"({"family": "subspace", "states": 50, "dimension": 4, "horizon": 3, "dynamics": "redraw",
          "expert": "shared", "seed": 9})");
  const LinearInstanceParameters p = parse_linear_instance(document, "x.json");
  CHECK(p.shared_expert);
  CHECK(p.dynamics == LinearDynamics::redraw);
  CHECK(parse_linear_instance(linear_instance_to_json(p), "y").seed == 9);
  CHECK_FALSE(bounded_density(p).holds);
  CHECK_THROWS_WITH(parse_linear_instance(nlohmann::json::parse(R"({"dimensoin": 3})"), "x.json"),
                    Catch::Contains("dimensoin"));
  CHECK_THROWS_WITH(
      parse_linear_instance(nlohmann::json::parse(R"({"dynamics": "stay"})"), "x.json"),
      Catch::Contains("dynamics"));
  // The subspace family's directions lie in the first k = 2 coordinates.
  const LinearMDP sub = build_linear_mdp(linear_instance(p));
  CHECK(sub.features(0).rightCols(2).cwiseAbs().maxCoeff() == 0.0);
  CHECK(sub.lipschitz() == Approx(0.5));
}

TEST_CASE("max-margin BC is consistent and its parameter error shrinks with N", "[linear]") {
  const LinearMDP mdp = small_instance(LinearDynamics::absorbing, false, 3, 4000, 4, 3);
  double error_small = 0.0, error_large = 0.0;
  for (std::uint64_t seed = 0; seed < 5; ++seed) {
    Rng rng(seed);
    const Dataset small = sample_linear_dataset(mdp, 40, rng);
    const Dataset large = sample_linear_dataset(mdp, 640, rng);
    for (const Dataset* data : {&small, &large}) {
      const LinearBc bc = linear_behavioural_cloning(mdp, *data);
      // Consistent: every demonstrated action is BC's, with a positive margin.
      for (int i = 0; i < data->size(); ++i)
        for (int t = 0; t < mdp.horizon(); ++t)
          REQUIRE(bc.policy(t, data->state(i, t), data->action(i, t)) == 1.0);
      for (const auto& c : bc.classifiers) {
        CHECK(c.margin > 0.0);
        CHECK(std::abs(c.theta.norm() - 1.0) < 1e-12);
      }
      double error = 0.0;
      for (int t = 0; t < mdp.horizon(); ++t)
        error += parameter_error(bc.at(t).theta, mdp.expert_parameter(t)).distance;
      (data == &small ? error_small : error_large) += error;
    }
  }
  // 16× the data: the error should fall roughly 16-fold (∝ d/N); a factor 4 is
  // a loose bound that a consistent-but-not-converging fit would miss.
  CHECK(error_large < error_small / 4.0);
}

TEST_CASE("the margin oracle with θ̂ = θ* makes RE's target the expert's occupancy", "[linear]") {
  const LinearMDP mdp = small_instance(LinearDynamics::absorbing, false, 5, 300, 3, 6);
  const Policy expert = linear_expert_policy(mdp);
  const Occupancy d_expert = linear_occupancy(mdp, expert);
  std::vector<Eigen::VectorXd> thetas;
  for (int t = 0; t < mdp.horizon(); ++t) thetas.push_back(mdp.expert_parameter(t));
  const Membership m = margin_membership(mdp, thetas, {0.0});
  for (int s = 0; s < mdp.good_states(); ++s) CHECK(m.at(0, s) == 1.0);
  CHECK(m.at(0, mdp.bad_state()) == 0.0);  // no margin at b
  // With M = 1 on every expert state the replay term is d^E and the residual is 0.
  const double replay_difference = max_difference(linear_replay_term(mdp, expert, m), d_expert);
  INFO(fmt::format("difference {:.17g}", replay_difference));
  CHECK(replay_difference == 0.0);
}

TEST_CASE("the margin oracle's ε without θ*: Lemma Etheta's bound, and the held-out calibration",
          "[linear]") {
  CHECK(MarginOracleOptions{}.rule == EpsilonRule::bound);  // the default reads no θ*
  const int d = 4, H = 4;
  const LinearMDP mdp = small_instance(LinearDynamics::absorbing, false, 3, 2000, d, H);
  const double two_l = 2.0 * mdp.lipschitz();
  int wrong_states = 0;
  for (std::uint64_t seed = 0; seed < 5; ++seed) {
    Rng rng(seed);
    const Dataset data = sample_linear_dataset(mdp, 200, rng);
    const Dataset d1 = data.slice(0, 100), d2 = data.slice(100, 200);
    const LinearBc bc = linear_behavioural_cloning(mdp, d1);

    const auto bound = oracle_epsilons(mdp, bc, {.rule = EpsilonRule::bound}, d2);
    for (int t = 0; t < H; ++t) {
      const double n = bc.at(t).examples;  // 100 alive demonstrations at most
      CHECK(bound[t] == Approx(std::numbers::pi * (d + std::log(H / 0.1)) * std::log(n) / n));
    }

    const auto exact = oracle_epsilons(mdp, bc, {.rule = EpsilonRule::exact}, d2);
    const auto held_out = oracle_epsilons(mdp, bc, {.rule = EpsilonRule::held_out}, d2);
    std::vector<double> thresholds;
    for (int t = 0; t < H; ++t) {
      // A held-out error at margin m forces ‖θ̂ − θ*‖ ≥ m/2L: never above the truth.
      CHECK(held_out[t] <= exact[t]);
      thresholds.push_back(two_l * held_out[t]);
    }
    const Membership m = margin_membership(mdp, bc.thetas(), thresholds);
    std::vector<double> largest(H, 0.0);
    for (int i = 0; i < d2.size(); ++i)
      for (int t = 0; t < H; ++t) {
        const int s = d2.state(i, t);
        if (s >= mdp.good_states() || bc.policy(t, s, d2.action(i, t)) == 1.0) continue;
        ++wrong_states;
        CHECK(m.at(t, s) == 0.0);  // every held-out error is masked
        largest[t] = std::max(largest[t], linear_margin(mdp, t, s, bc.at(t).theta));
      }
    // ... and no smaller ε would mask them all.
    for (int t = 0; t < H; ++t) CHECK(thresholds[t] == Approx(largest[t]).epsilon(1e-11));
  }
  CHECK(wrong_states > 0);  // the calibration had something to mask
}

TEST_CASE("linear moment matching is exact on the expert's moments and certified", "[linear]") {
  for (const auto& [dynamics, failure] :
       {std::pair{LinearDynamics::absorbing, 0.0}, std::pair{LinearDynamics::redraw, 0.0},
        std::pair{LinearDynamics::absorbing, 0.1}}) {
    INFO(to_string(dynamics) << ", expert_failure " << failure);
    const LinearMDP mdp = small_instance(dynamics, false, 2, 200, 3, 6, failure);
    const Policy expert = linear_expert_policy(mdp);
    const Occupancy d_expert = linear_occupancy(mdp, expert);
    LinearMatchingLp lp(mdp);
    const auto exact = lp.solve(reward_feature_moments(mdp, d_expert), expert);
    CHECK(exact.objective < 1e-9);
    CHECK(exact.certificate_residual <= kCertificateTolerance);
    // The class contains the true reward, so matching its moments matches the value.
    CHECK(std::abs(linear_expected_reward(mdp, exact.occupancy) -
                   linear_expected_reward(mdp, d_expert)) < 1e-9);

    // A noisy target: the optimum is at most the expert's distance to it
    // (the expert is feasible), and the gap at most twice that (Theorem main's
    // argument with the class bound ‖ψ‖₁ ≤ 1 + √d/2 and ω* in it).
    Rng rng(4);
    const Dataset data = sample_linear_dataset(mdp, 30, rng);
    LinearEstimatorOptions options;
    const LinearOutcome out = run_linear_estimators(mdp, d_expert, data, options, &lp);
    REQUIRE(out.mm_gap);
    CHECK(*out.mm_objective <= out.mm_estimation_error + 1e-9);
    CHECK(*out.re_objective <= out.re_estimation_error + 1e-9);
    CHECK(*out.mm_gap <= out.mm_estimation_error + *out.mm_objective + 1e-9);
    CHECK(*out.re_gap <= out.re_estimation_error + *out.re_objective + 1e-9);
    CHECK(out.re_agreement_violations == 0.0);  // ε = ‖θ̂ − θ*‖: memdef's lemma
    // The worst-case gap is the sup over a class that holds ω* (‖ω*‖∞ ≤ 1), so
    // it bounds the gap; and by the triangle inequality it is at most the
    // target's distance to the expert plus the LP's distance to the target.
    REQUIRE(out.re_worst_case_gap);
    CHECK(out.bc_worst_case_gap >= std::abs(out.bc_gap) - 1e-12);
    CHECK(*out.mm_worst_case_gap >= std::abs(*out.mm_gap) - 1e-12);
    CHECK(*out.re_worst_case_gap >= std::abs(*out.re_gap) - 1e-12);
    CHECK(*out.mm_worst_case_gap <= out.mm_estimation_error + *out.mm_objective + 1e-9);
    CHECK(*out.re_worst_case_gap <= out.re_estimation_error + *out.re_objective + 1e-9);
    // ‖·‖₂ ≤ ‖·‖₁ ≤ √(d+1)‖·‖₂ step by step, so the same for the sums.
    const double root = std::sqrt(mdp.dimension() + 1.0);
    CHECK(out.re_estimation_error_l2 <= out.re_estimation_error + 1e-15);
    CHECK(out.re_estimation_error <= root * out.re_estimation_error_l2 + 1e-12);
    CHECK(out.mm_estimation_error_l2 <= out.mm_estimation_error + 1e-15);
  }
}

TEST_CASE("with expert failure the demonstrations die at rate q and the LP keeps its row",
          "[linear]") {
  // The expert's survival to step t is (1 − q)^t exactly, and so is the
  // fraction of 20000 sampled trajectories alive at t, within 4 binomial
  // standard errors (a false alarm about once in 15000 checks).
  constexpr double q = 0.2;
  constexpr int n = 20000;
  const LinearMDP mdp = small_instance(LinearDynamics::absorbing, false, 3, 50, 3, 6, q);
  const Occupancy expert = linear_occupancy(mdp, linear_expert_policy(mdp));
  Rng rng(12);
  const Dataset data = sample_linear_dataset(mdp, n, rng);
  for (int t = 0; t < mdp.horizon(); ++t) {
    const double alive = std::pow(1.0 - q, t);
    CHECK(expert.at(t).topRows(mdp.good_states()).sum() == Approx(alive).epsilon(1e-12));
    int sampled = 0;
    for (int i = 0; i < n; ++i) sampled += data.state(i, t) < mdp.good_states() ? 1 : 0;
    const double se = std::sqrt(alive * (1 - alive) / n);
    CHECK(std::abs(sampled / double(n) - alive) <= 4 * se + 1e-12);
  }
  // J(π^E) = Σ_t (1 − q)^t under the survival reward.
  double value = 0.0;
  for (int t = 0; t < mdp.horizon(); ++t) value += std::pow(1.0 - q, t);
  CHECK(linear_expected_reward(mdp, expert) == Approx(value).epsilon(1e-12));
  // BC ignores the features-free steps at b and still learns from the rest.
  const LinearBc bc = linear_behavioural_cloning(mdp, data.slice(0, 200));
  CHECK(bc.at(mdp.horizon() - 1).margin > 0.0);

  LinearInstanceParameters p;
  p.dynamics = LinearDynamics::redraw;
  p.expert_failure = 0.1;
  CHECK_THROWS_WITH(build_linear_mdp(linear_instance(p)), Catch::Contains("expert_failure"));
  p.dynamics = LinearDynamics::absorbing;
  p.expert_failure = 1.0;
  CHECK_THROWS_WITH(build_linear_mdp(linear_instance(p)), Catch::Contains("not in [0, 1)"));
}

TEST_CASE("weak-margin and covering quantities match closed forms", "[linear]") {
  // d = 3: ⟨θ, U⟩ is uniform on [−1, 1] (Archimedes), so Pr(|⟨θ,U⟩| < η) = η.
  for (const double eta : {0.01, 0.3, 0.9})
    CHECK(sphere_margin_cdf(3, eta) == Approx(eta).epsilon(1e-12));
  // d = 2: ⟨θ, U⟩ = cos of a uniform angle: Pr(|cos| < η) = 1 − (2/π) acos(η).
  CHECK(sphere_margin_cdf(2, 0.5) == Approx(1.0 - 2.0 / std::numbers::pi * std::acos(0.5)));
  // For d = 3 F(η)/η = 1 exactly, so μ = 1 (below the lemma's 2√3).
  CHECK(sphere_weak_margin(3, 0.01) == Approx(1.0).epsilon(1e-6));
  CHECK(weak_margin_lemma_mu(4, 1.0) == 4.0);
  // Margins k/1000, k = 1..1000, equally likely: Pr(margin ≤ k/1000) = k/1000, so μ = 1.
  std::vector<double> margins, weights;
  for (int k = 1; k <= 1000; ++k) {
    margins.push_back(k / 1000.0);
    weights.push_back(1e-3);
  }
  CHECK(measured_weak_margin(margins, weights, 0.01) == Approx(1.0).epsilon(1e-6));
  // Half the mass at margin 0.02: μ solves F(η) ≤ μη on [0.01, 1/μ]: 0.5/0.02 = 25.
  std::vector<double> m2{0.02, 1.0}, w2{0.5, 0.5};
  CHECK(measured_weak_margin(m2, w2, 0.01) == Approx(25.0).epsilon(1e-6));

  for (int d = 1; d <= 3; ++d)
    for (const double xi : {1.0, 0.5, 0.2}) {
      const auto net = linear_cover(d, xi);
      CHECK(static_cast<double>(net.size()) <= linear_cover_bound(d, xi));
      for (const auto& c : net) CHECK(c.norm() <= 1.0 + 1e-12);
    }
  CHECK(linear_cover(1, 0.5).size() == 3);  // {−1, 0, 1}
}

TEST_CASE("exponent fits recover an exact power law in N, H and d", "[linear][bounds]") {
  std::vector<CellSamples> cells;
  for (const double n : {50.0, 200.0})
    for (const double h : {4.0, 16.0})
      for (const double d : {2.0, 8.0})
        cells.push_back({n, h, {3.0 * std::pow(h, 1.5) * std::pow(d, 1.25) / n}, d});
  const ExponentFit fit = fit_exponents(cells, 20, 1).fit.value();
  CHECK(fit.alpha == Approx(-1.0));
  REQUIRE(fit.beta);
  CHECK(*fit.beta == Approx(1.5));
  REQUIRE(fit.gamma);
  CHECK(*fit.gamma == Approx(1.25));
  CHECK(fit.constant == Approx(3.0));
  // Without dimensions the fit is the tabular one.
  for (auto& c : cells) c.dimension = 0.0;
  CHECK_FALSE(fit_exponents(cells, 5, 1).fit.value().gamma);
}

TEST_CASE("ilgap linear run, instance and sweep", "[linear][cli]") {
  using test::quoted;
  test::TempDir dir("linear");
  const auto instance = dir / "instance.json";
  write_file_atomically(instance, R"({"family": "sphere", "states": 60, "dimension": 3,
                                      "horizon": 4, "seed": 2})");
  const test::Run described = test::run_ilgap("linear instance " + quoted(instance) +
                                              " --tabular " + quoted(dir / "tabular.json"));
  REQUIRE(described.exit_code == 0);
  const auto info = nlohmann::json::parse(described.out);
  CHECK(info["bounded_density"]["holds"] == true);
  CHECK(info["expert_value"].get<double>() == Approx(4.0));  // survival reward, H = 4
  CHECK(read_instance(dir / "tabular.json").states() == 61);

  const test::Run ran = test::run_ilgap("linear run " + quoted(instance) + " -n 10 --seed 3");
  REQUIRE(ran.exit_code == 0);
  const auto out = nlohmann::json::parse(ran.out);
  CHECK(out["bc"]["gap"].get<double>() >= -1e-12);
  CHECK(out["re"]["agreement_violations"].get<double>() == 0.0);

  write_file_atomically(dir / "bad.json", R"({"family": "sphere", "states": -3})");
  const test::Run bad = test::run_ilgap("linear run " + quoted(dir / "bad.json") + " -n 10");
  CHECK(bad.exit_code == 2);
  CHECK_THAT(bad.err, Catch::Contains("states = -3"));
  const test::Run bad_epsilon =
      test::run_ilgap("linear run " + quoted(instance) + " -n 10 --epsilon tight");
  CHECK(bad_epsilon.exit_code == 2);
  CHECK_THAT(bad_epsilon.err, Catch::Contains("--epsilon") && Catch::Contains("\"tight\""));

  write_file_atomically(dir / "sweep.json", R"({"name": "tiny", "seed": 1, "trials": 3,
      "instance": {"family": "sphere", "states": 200, "seed": 4},
      "estimators": {"solve_lp": false},
      "grids": [{"dimensions": [2, 4], "horizons": [4, 8], "n": [20, 40]}]})");
  const test::Run swept = test::run_ilgap("linear sweep " + quoted(dir / "sweep.json") + " --out " +
                                          quoted(dir / "out") + " -q");
  REQUIRE(swept.exit_code == 0);
  const auto summary = nlohmann::json::parse(test::slurp(dir / "out" / "summary.json"));
  CHECK(summary["fits"].size() >= 6);
  CHECK(summary["fits"][0]["fit"]["gamma"].is_number());
  // 2 dimensions × 2 horizons × 2 N × 3 trials rows plus the header.
  const std::string csv = test::slurp(dir / "out" / "trials.csv");
  CHECK(std::count(csv.begin(), csv.end(), '\n') == 25);

  // --epsilon overrides the configuration's oracle as the same key in the file would.
  write_file_atomically(dir / "exact.json", R"({"name": "tiny", "seed": 1, "trials": 3,
      "instance": {"family": "sphere", "states": 200, "seed": 4},
      "estimators": {"solve_lp": false, "epsilon": "exact"},
      "grids": [{"dimensions": [2, 4], "horizons": [4, 8], "n": [20, 40]}]})");
  for (const auto& [config, extra] : {std::pair{"exact.json", ""}, {"sweep.json", " --epsilon exact"}})
    REQUIRE(test::run_ilgap("linear sweep " + quoted(dir / config) + extra + " --out " +
                            quoted(dir / (std::string(config) + ".out")) + " -q")
                .exit_code == 0);
  const std::string exact_csv = test::slurp(dir / "exact.json.out" / "trials.csv");
  CHECK(exact_csv == test::slurp(dir / "sweep.json.out" / "trials.csv"));
  CHECK(exact_csv != csv);  // θ* changes the oracle
  const auto stamp = nlohmann::json::parse(test::slurp(dir / "sweep.json.out" / "sweep.json"));
  CHECK(stamp["config"]["estimators"]["epsilon"] == "exact");
}
