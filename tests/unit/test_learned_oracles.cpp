// The tabular learned oracles, the running-average prefix, the released
// code's target and the held-out choice of Remark bothbad, against values
// computed by hand or by brute force on small instances.
#include <cmath>
#include <functional>

#include <catch2/catch.hpp>

#include "ilgap/errors.hpp"
#include "ilgap/estimators.hpp"
#include "ilgap/instances.hpp"
#include "ilgap/sweep_config.hpp"

using namespace ilgap;

namespace {

// Two states, two actions, uniform start, the expert plays 0; from either
// state either action moves to state 0 or 1 with probability ½ (rewards 1 for
// the expert's action). H steps.
TabularMDP coin_mdp(int horizon) {
  InstanceSpec spec;
  spec.name = "coin";
  spec.horizon = horizon;
  spec.states = 2;
  spec.actions = 2;
  spec.initial = {0.5, 0.5};
  std::vector<TransitionEntry> moves;
  for (int s = 0; s < 2; ++s)
    for (int a = 0; a < 2; ++a)
      for (int next = 0; next < 2; ++next) moves.push_back({s, a, next, 0.5});
  spec.transitions = {moves};
  spec.rewards = {{{0, 0, 1.0}, {1, 0, 1.0}}};
  spec.expert = {{0, 0}};
  return build_mdp(spec);
}

// Trajectories given by their states (the expert's action 0 throughout).
Dataset paths(int horizon, const std::vector<std::vector<int>>& states) {
  std::vector<int> s, a;
  for (const auto& path : states)
    for (int t = 0; t < horizon; ++t) {
      s.push_back(path[static_cast<std::size_t>(t)]);
      a.push_back(0);
    }
  return Dataset(horizon, s, a);
}

// E_{π}[1{(s_t, a_t) = (s, a)} P_t] by enumerating every path of `mdp` under
// `policy`, with P_t from soft_prefix_weights on the path itself.
Occupancy brute_force_replay(const TabularMDP& mdp, const Policy& policy,
                             const SoftOracle& oracle) {
  const int H = mdp.horizon();
  Occupancy term(H, mdp.states(), mdp.actions());
  std::vector<int> states(static_cast<std::size_t>(H)), actions(static_cast<std::size_t>(H));
  std::function<void(int, double)> walk = [&](int t, double probability) {
    if (t == H) {
      const Dataset one(H, states, actions);
      const Eigen::VectorXd p = soft_prefix_weights(oracle, one, 0);
      for (int u = 0; u < H; ++u)
        term(u, states[static_cast<std::size_t>(u)], actions[static_cast<std::size_t>(u)]) +=
            probability * p[u];
      return;
    }
    for (int s = 0; s < mdp.states(); ++s) {
      double reach = 0.0;
      if (t == 0) {
        reach = mdp.initial()(s);
      } else {
        for (const auto& [to, pr] : mdp.transitions(t - 1).successors(
                 states[static_cast<std::size_t>(t - 1)], actions[static_cast<std::size_t>(t - 1)]))
          if (to == s) reach += pr;
      }
      for (int a = 0; a < mdp.actions(); ++a) {
        const double step = reach * policy(t, s, a);
        if (step == 0.0) continue;
        states[static_cast<std::size_t>(t)] = s;
        actions[static_cast<std::size_t>(t)] = a;
        walk(t + 1, probability * step);
      }
    }
  };
  walk(0, 1.0);
  return term;
}

}  // namespace

TEST_CASE("the tabular oracles' distances equal hand-computed values", "[oracles]") {
  const TabularMDP mdp = coin_mdp(2);
  // D1 visits (0, 0), (1, 1) and (0, 1); (1, 0) is never seen.
  const Dataset d1 = paths(2, {{0, 1}, {1, 1}});
  const Policy bc = behavioural_cloning(mdp, d1, BcFallback{});
  const double half = std::sqrt(0.5);  // |(½, ½) − (1, 0)|₂

  LearnedOracleOptions uniform{.ensemble = 4, .fallback = EnsembleFallback::uniform, .seed = 7};
  SECTION("M_EXP: 0 where BC has data, |u − e_0| at the unseen state") {
    const auto d = learned_oracle_distances(LearnedOracle::exp, mdp, d1, bc, uniform);
    CHECK(d(0, 0) == 0.0);
    CHECK(d(0, 1) == 0.0);
    CHECK(d(1, 1) == 0.0);
    CHECK(d(1, 0) == Approx(half).epsilon(1e-15));
  }
  SECTION("M_RND with BC's own fallback sees nothing: the imitator equals BC") {
    const auto d = learned_oracle_distances(LearnedOracle::rnd, mdp, d1, bc, uniform);
    CHECK(d.isZero(0.0));
  }
  SECTION("ensembles: zero where every resample has the state or none does") {
    // (1, 1) is in both trajectories, so every resample has it; (1, 0) in none.
    for (const auto oracle : {LearnedOracle::var, LearnedOracle::max}) {
      const auto d = learned_oracle_distances(oracle, mdp, d1, bc, uniform);
      CHECK(d(1, 1) == 0.0);
      CHECK(d(1, 0) == 0.0);
      // A resample missing trajectory 0 plays uniform at (0, 0): |e_0 − u| = √½.
      if (oracle == LearnedOracle::max) CHECK((d(0, 0) == 0.0 || d(0, 0) == Approx(half)));
    }
  }
  SECTION("the random fallback makes the ensemble disagree where D1 is silent") {
    LearnedOracleOptions random = uniform;
    random.fallback = EnsembleFallback::random;
    const auto d = learned_oracle_distances(LearnedOracle::max, mdp, d1, bc, random);
    // Member 0 plays (½, ½) at (1, 0); every other member a one-hot action.
    CHECK(d(1, 0) >= half - 1e-15);
    CHECK(d(1, 1) == 0.0);
    // M_VAR of k = 4 members: (1/k) Σ |π_i − mean|² with member 0 uniform and
    // three one-hots; each split of the one-hots gives a value in (0, ½].
    const auto v = learned_oracle_distances(LearnedOracle::var, mdp, d1, bc, random);
    CHECK(v(1, 0) > 0.0);
    CHECK(v(1, 0) <= 0.5);
  }
  SECTION("the ensemble is a function of its seed") {
    LearnedOracleOptions random = uniform;
    random.fallback = EnsembleFallback::random;
    const auto a = learned_oracle_distances(LearnedOracle::var, mdp, d1, bc, random);
    const auto b = learned_oracle_distances(LearnedOracle::var, mdp, d1, bc, random);
    CHECK(a == b);
  }
}

TEST_CASE("the tabular calibration puts μ halfway to the smallest positive distance", "[oracles]") {
  Eigen::MatrixXd d(2, 2);
  d << 0.0, std::sqrt(2.0), std::sqrt(0.5), 0.0;
  const OracleParams p = calibrate_tabular_oracle(d, 0.1);
  CHECK(p.mu == Approx(std::sqrt(0.5) / 2).epsilon(1e-15));
  CHECK(p.beta == Approx(0.1 * std::sqrt(0.5) / 2).epsilon(1e-15));
  CHECK(membership(0.0, p) == Approx(1.0 / (1.0 + std::exp(-10.0))));
  CHECK(membership(std::sqrt(0.5), p) == Approx(1.0 / (1.0 + std::exp(10.0))));
  CHECK(calibrate_tabular_oracle(Eigen::MatrixXd::Zero(2, 2), 0.1).mu == 0.5);
  CHECK_THROWS_AS(calibrate_tabular_oracle(d, 0.0), InputError);
}

TEST_CASE("the running-average replay term equals enumeration of every BC path", "[oracles]") {
  const TabularMDP mdp = coin_mdp(4);
  const Dataset d1 = paths(4, {{0, 1, 0, 0}, {1, 1, 0, 1}});
  const Policy bc = behavioural_cloning(mdp, d1, BcFallback{});
  for (const auto oracle : {LearnedOracle::exp, LearnedOracle::max, LearnedOracle::var}) {
    LearnedOracleOptions options{.ensemble = 3, .fallback = EnsembleFallback::random, .seed = 3};
    Eigen::MatrixXd d = learned_oracle_distances(oracle, mdp, d1, bc, options);
    // Soft enough that every prefix sum gives its own weight.
    const SoftOracle soft{d, {0.4, 0.3}, PrefixRule::running_average};
    const Occupancy exact = soft_replay_term_exact(mdp, bc, soft);
    const Occupancy brute = brute_force_replay(mdp, bc, soft);
    for (int t = 0; t < mdp.horizon(); ++t)
      CHECK((exact.at(t) - brute.at(t)).cwiseAbs().maxCoeff() < 1e-15);
    // The product rule goes through the Markov pass; it must agree too.
    const SoftOracle product{d, {0.4, 0.3}, PrefixRule::product};
    const Occupancy markov = soft_replay_term_exact(mdp, bc, product);
    const Occupancy brute_product = brute_force_replay(mdp, bc, product);
    for (int t = 0; t < mdp.horizon(); ++t)
      CHECK((markov.at(t) - brute_product.at(t)).cwiseAbs().maxCoeff() < 1e-15);
  }
}

TEST_CASE("the released code's target equals the hand-computed one", "[oracles]") {
  // H = 1, data states (0), (0), (1): D1 = the first two, D2 = all three.
  const TabularMDP mdp = coin_mdp(1);
  const Dataset data = paths(1, {{0}, {0}, {1}});
  EstimatorOptions options;
  options.target = ReplayTarget::code;
  const ReplayEstimate re = replay_estimate(mdp, data, options);
  CHECK(re.d1_size == 2);
  // α = 1 at state 0 (seen by D1), 0 at state 1. Replayed BC: (0, a0) ½,
  // (1, a0) ¼, (1, a1) ¼; D2: (0, a0) ⅔, (1, a0) ⅓. Unnormalised: ½, ⅓, 0;
  // Z = ½ + ⅓ = ⅚, so τ = (0.6, 0.4, 0).
  CHECK(re.target(0, 0, 0) == Approx(0.6).epsilon(1e-14));
  CHECK(re.target(0, 1, 0) == Approx(0.4).epsilon(1e-14));
  CHECK(re.target(0, 1, 1) == 0.0);
  CHECK(re.target(0, 0, 1) == 0.0);
  // The paper's target on the same data: D1 = (0), D2 = (0), (1). Replayed BC
  // mass ½ at state 0 (M = 1), none at state 1 (M = 0); D2's residual 1 − P
  // is 0 on (0) and 1 on (1): τ = (½, ½, 0).
  const ReplayEstimate paper = replay_estimate(mdp, data, EstimatorOptions{});
  CHECK(paper.d1_size == 1);
  CHECK(paper.target(0, 0, 0) == 0.5);
  CHECK(paper.target(0, 1, 0) == 0.5);
  CHECK(paper.target(0, 1, 1) == 0.0);
}

TEST_CASE("select returns BC's or MM's estimate on all of the data", "[oracles]") {
  for (std::uint64_t seed = 0; seed < 6; ++seed) {
    const TabularMDP mdp =
        build_mdp(make_instance("mixture", {.n = 8, .horizon = 6, .states = 4, .seed = seed}));
    const ExpertReference expert = expert_reference(mdp);
    Rng rng(seed);
    const Dataset data = sample_dataset(mdp, 8, rng);
    TvMatchingLp lp(mdp);
    const EstimatorOptions options;
    const Estimate select = estimate(Algorithm::select, mdp, expert, data, options, lp);
    const Estimate bc = estimate(Algorithm::bc, mdp, expert, data, options, lp);
    TvMatchingLp fresh(mdp);
    const Estimate mm = estimate(Algorithm::mm, mdp, expert, data, options, fresh);
    CHECK(select.algorithm == Algorithm::select);
    // MM refitted carries its estimation error; BC does not.
    if (select.estimation_error)
      CHECK(*select.estimation_error == Approx(*mm.estimation_error).margin(1e-12));
    else
      CHECK(select.gap == bc.gap);
  }
}

TEST_CASE("estimator names round-trip and unknown ones are refused", "[oracles]") {
  for (const char* name : {"bc", "mm", "re", "re-exp", "re-rnd", "re-var", "re-max", "select"})
    CHECK(to_string(parse_algorithm(name)) == name);
  CHECK_THROWS_WITH(parse_algorithm("re-foo"), Catch::Contains("re-max"));
  CHECK(is_replay(Algorithm::re_max));
  CHECK(!is_replay(Algorithm::select));
}

TEST_CASE("a sweep's oracle options are parsed and bad ones name their field", "[oracles]") {
  auto config = [](const std::string& options) {
    return nlohmann::json::parse(
        R"({"name": "o", "seed": 1, "trials": 2, "estimators": ["re-max", "select"],
            "options": )" +
        options +
        R"(, "grids": [{"instance": "mixture", "states": 4, "horizons": [6], "n": [8]}]})");
  };
  const SweepConfig ok = parse_sweep_config(
      config(R"({"re_target": "code", "oracle": {"ensemble": 3, "fallback": "uniform",
                 "prefix": "average", "beta_fraction": 0.5, "seed": 9}})"),
      "test.json");
  CHECK(ok.options.target == ReplayTarget::code);
  CHECK(ok.options.oracle.ensemble == 3);
  CHECK(ok.options.oracle.fallback == EnsembleFallback::uniform);
  CHECK(ok.options.oracle.rule == PrefixRule::running_average);
  CHECK(ok.options.oracle.beta_fraction == 0.5);
  CHECK(ok.options.oracle.seed == 9);
  const auto refused = [&](const std::string& options, const std::string& field) {
    CHECK_THROWS_WITH(parse_sweep_config(config(options), "test.json"),
                      Catch::Contains(field) && Catch::Contains("test.json"));
  };
  refused(R"({"oracle": {"fallback": "zero"}})", "options.oracle.fallback");
  refused(R"({"oracle": {"ensemble": 1}})", "options.oracle.ensemble");
  refused(R"({"oracle": {"beta_fraction": 0}})", "options.oracle.beta_fraction");
  refused(R"({"oracle": {"prefix": "sum"}})", "options.oracle.prefix");
  refused(R"({"re_target": "mine"})", "options.re_target");
  refused(R"({"oracle": {"mu": 1}})", "mu");
}
