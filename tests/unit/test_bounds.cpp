// The bounds/ module against hand-computed values, closed forms, direct
// summation and seeded Monte Carlo (docs/bounds.md). Statistical checks state
// their tolerance and why it is safe; every seed is fixed.
#include <cmath>
#include <numbers>
#include <numeric>
#include <vector>

#include <boost/math/distributions/binomial.hpp>
#include <catch2/catch.hpp>
#include <nlohmann/json.hpp>

#include "../support/run.hpp"
#include "ilgap/dataset.hpp"
#include "ilgap/errors.hpp"
#include "ilgap/estimators.hpp"
#include "ilgap/instances.hpp"
#include "ilgap/io.hpp"
#include "ilgap/rates.hpp"
#include "ilgap/rng.hpp"
#include "ilgap/theory.hpp"

using namespace ilgap;
using ilgap::test::quoted;
using ilgap::test::run_ilgap;

namespace {

// Binomial pmf from lgamma, independent of Boost.Math.
double lgamma_pmf(int n, double p, int k) {
  const double log_choose = std::lgamma(n + 1.0) - std::lgamma(k + 1.0) - std::lgamma(n - k + 1.0);
  return std::exp(log_choose + k * std::log(p) + (n - k) * std::log1p(-p));
}

// Σ_{k=lo}^{hi} pmf(k), directly.
double direct_interval(int n, double p, int lo, int hi) {
  long double total = 0.0L;
  for (int k = std::max(lo, 0); k <= std::min(hi, n); ++k) total += lgamma_pmf(n, p, k);
  return static_cast<double>(total);
}

// Σ_k |k − np| pmf(k), directly, with Boost.Math's pmf (the lgamma pmf loses
// ~1e−11 relative at n = 5000, more than the 1e−12 this sum is checked to).
double direct_mad(int n, double p) {
  const boost::math::binomial_distribution<double> binomial(n, p);
  long double total = 0.0L;
  for (int k = 0; k <= n; ++k)
    total += static_cast<long double>(std::abs(k - n * p) * boost::math::pdf(binomial, k));
  return static_cast<double>(total);
}

TabularMDP random_mdp(std::uint64_t seed, int horizon = 6, int states = 5, int actions = 3) {
  InstanceParameters p;
  p.horizon = horizon;
  p.states = states;
  p.actions = actions;
  p.seed = seed;
  return build_mdp(random_instance(p));
}

TabularMDP mm_instance(int n, int horizon = 4) {
  InstanceParameters p;
  p.n = n;
  p.horizon = horizon;
  return build_mdp(mm_lower_bound(p));
}

double mean_of(const std::vector<double>& v) {
  return std::accumulate(v.begin(), v.end(), 0.0) / static_cast<double>(v.size());
}

double standard_error_of(const std::vector<double>& v) {
  const double m = mean_of(v);
  double squares = 0.0;
  for (const double x : v) squares += (x - m) * (x - m);
  return std::sqrt(squares / (static_cast<double>(v.size()) - 1.0) / static_cast<double>(v.size()));
}

}  // namespace

// ---------------------------------------------------------------------------
// rates.hpp

TEST_CASE("rate functions and saturation at hand-computed points", "[bounds]") {
  // BC: min(H, S H²/N). S = 2, H = 10, N = 100: 2·100/100 = 2 < 10.
  CHECK(rate_value(Rate::bc, 2, 10, 100) == Approx(2.0));
  CHECK_FALSE(rate_saturated(Rate::bc, 2, 10, 100));
  // N = 10: 2·100/10 = 20 > H = 10, the cap.
  CHECK(rate_value(Rate::bc, 2, 10, 10) == Approx(10.0));
  CHECK(rate_saturated(Rate::bc, 2, 10, 10));
  // MM: min(H, H √(S/N)). S = 4, H = 10, N = 100: 10·0.2 = 2.
  CHECK(rate_value(Rate::mm, 4, 10, 100) == Approx(2.0));
  CHECK_FALSE(rate_saturated(Rate::mm, 4, 10, 100));
  CHECK(rate_saturated(Rate::mm, 100, 10, 100));  // tie at the cap counts as saturated
  // RE: min(H, S H^{3/2}/N, H √(S/N)). S = 2, H = 16, N = 64: 2·64/64 = 2, 16/√32 ≈ 2.83.
  CHECK(rate_value(Rate::re, 2, 16, 64) == Approx(2.0));
  CHECK_FALSE(rate_saturated(Rate::re, 2, 16, 64));
  // N = 4: fast term 32, slower term 16·√(1/2) ≈ 11.31 < H = 16.
  CHECK(rate_value(Rate::re, 2, 16, 4) == Approx(16.0 * std::sqrt(0.5)));
  CHECK(rate_saturated(Rate::re, 2, 16, 4));
  // The estimation term alone has no cap.
  CHECK(rate_value(Rate::re_estimation, 2, 16, 4) == Approx(32.0));
  CHECK_FALSE(rate_saturated(Rate::re_estimation, 2, 16, 4));

  CHECK(rate_alpha(Rate::bc) == -1.0);
  CHECK(rate_beta(Rate::bc) == 2.0);
  CHECK(rate_alpha(Rate::mm) == -0.5);
  CHECK(rate_beta(Rate::mm) == 1.0);
  CHECK(rate_alpha(Rate::re) == -1.0);
  CHECK(rate_beta(Rate::re) == 1.5);
  CHECK(rate_label(Rate::bc) == "H^2/N");
  CHECK(rate_label(Rate::mm) == "H/sqrt(N)");
  CHECK(rate_label(Rate::re) == "H^{3/2}/N");
  for (const auto rate : {Rate::bc, Rate::mm, Rate::re, Rate::re_estimation})
    CHECK(parse_rate(to_string(rate)) == rate);
  CHECK_THROWS_AS(parse_rate("dagger"), InputError);
  CHECK_THROWS_AS(rate_value(Rate::bc, 2, 10, 0), InputError);
}

TEST_CASE("Theorem RE-tabular bound at a hand-computed point", "[bounds]") {
  // S = 2, H = 16, N = 64: min(2, 2.83) · log(2·16/0.05) = 2 log 640.
  CHECK(re_tabular_bound(2, 16, 64, 0.05) == Approx(2.0 * std::log(640.0)).epsilon(1e-14));
  // N = 4: min(32, 16/√2) log 640.
  CHECK(re_tabular_bound(2, 16, 4, 0.05) ==
        Approx(16.0 / std::sqrt(2.0) * std::log(640.0)).epsilon(1e-14));
  CHECK_THROWS_AS(re_tabular_bound(2, 16, 4, 0.0), InputError);
}

// ---------------------------------------------------------------------------
// Expected L1 error of an empirical distribution

TEST_CASE("de Moivre's binomial MAD equals direct summation", "[bounds]") {
  struct Case {
    int n;
    double p;
  };
  for (const auto c : {Case{1, 0.5}, Case{10, 0.3}, Case{37, 0.77}, Case{100, 0.5},
                       Case{1000, 0.01}, Case{2500, 0.123}, Case{5000, 0.9}, Case{20, 0.05}}) {
    INFO("n = " << c.n << ", p = " << c.p);
    const double closed = binomial_mean_absolute_deviation(c.n, c.p);
    const double direct = direct_mad(c.n, c.p);
    CHECK(std::abs(closed - direct) <= 1e-12 * direct);
  }
  // np an integer: n = 100, p = 0.5 — the mean absolute deviation of Bin(100, ½)
  // is 2·51·C(100,51)/2^100·½ = 3.979461...
  CHECK(binomial_mean_absolute_deviation(100, 0.5) == Approx(direct_mad(100, 0.5)).epsilon(1e-13));
  CHECK(binomial_mean_absolute_deviation(7, 0.0) == 0.0);
  CHECK(binomial_mean_absolute_deviation(7, 1.0) == 0.0);
  CHECK(binomial_mean_absolute_deviation(1, 0.3) == Approx(2 * 0.3 * 0.7));
  CHECK_THROWS_AS(binomial_mean_absolute_deviation(5, 1.5), InputError);
}

TEST_CASE("the binomial MAD stays accurate for n up to 10^6", "[bounds]") {
  // Against the lgamma pmf at k = ⌊np⌋ + 1: both are accurate to ~1e-10 here.
  for (const double p : {0.5, 0.1, 1e-3}) {
    const int n = 1000000;
    const double k = std::floor(n * p) + 1.0;
    const double reference = 2.0 * k * (1.0 - p) * lgamma_pmf(n, p, static_cast<int>(k));
    INFO("p = " << p);
    CHECK(binomial_mean_absolute_deviation(n, p) == Approx(reference).epsilon(1e-8));
    // Normal approximation √(2 n p (1−p)/π) to within 0.1%.
    CHECK(binomial_mean_absolute_deviation(n, p) ==
          Approx(std::sqrt(2.0 * n * p * (1.0 - p) / std::numbers::pi)).epsilon(1e-3));
  }
}

TEST_CASE("expected L1 error equals enumeration of the multinomial", "[bounds]") {
  // S = 3, n = 6: Σ over all count vectors of multinomial probability × L1.
  const Eigen::Vector3d p(0.2, 0.3, 0.5);
  const int n = 6;
  double enumerated = 0.0;
  for (int a = 0; a <= n; ++a)
    for (int b = 0; a + b <= n; ++b) {
      const int c = n - a - b;
      const double log_coefficient =
          std::lgamma(n + 1.0) - std::lgamma(a + 1.0) - std::lgamma(b + 1.0) - std::lgamma(c + 1.0);
      const double probability =
          std::exp(log_coefficient) * std::pow(p(0), a) * std::pow(p(1), b) * std::pow(p(2), c);
      enumerated += probability * (std::abs(a / 6.0 - p(0)) + std::abs(b / 6.0 - p(1)) +
                                   std::abs(c / 6.0 - p(2)));
    }
  CHECK(expected_l1_error(p, n) == Approx(enumerated).epsilon(1e-12));
  CHECK_THROWS_AS(expected_l1_error(Eigen::Vector2d(0.5, 0.6), 10), InputError);
}

TEST_CASE("the uniform L1 error approaches sqrt(2(S-1)/(pi n)) and stays below sqrt((S-1)/n)",
          "[bounds]") {
  for (const int states : {2, 5, 10, 50}) {
    INFO("S = " << states);
    const Eigen::VectorXd uniform = Eigen::VectorXd::Constant(states, 1.0 / states);
    CHECK(expected_l1_error_uniform(states, 500) ==
          Approx(expected_l1_error(uniform, 500)).epsilon(1e-12));
    // S = 2, n = 1 attains the bound (both sides are 1), hence the 1e−12 slack.
    for (const int n : {1, 3, 10, 100, 1000, 100000, 1000000})
      CHECK(expected_l1_error_uniform(states, n) <= han_l1_bound(states, n) * (1.0 + 1e-12));
    CHECK(expected_l1_error_uniform(states, 100) < 0.9 * han_l1_bound(states, 100));
    const double ratio =
        expected_l1_error_uniform(states, 1000000) / uniform_l1_asymptote(states, 1000000);
    CHECK(std::abs(ratio - 1.0) < 0.01);
  }
  // Han et al.'s bound holds for non-uniform distributions too.
  const Eigen::Vector4d skewed(0.7, 0.2, 0.07, 0.03);
  for (const int n : {1, 5, 50, 5000}) CHECK(expected_l1_error(skewed, n) < han_l1_bound(4, n));
  // Hand-computed: S = 2, n = 1: p̂ is (1, 0) or (0, 1), at L1 distance 1 from (½, ½).
  CHECK(expected_l1_error_uniform(2, 1) == Approx(1.0));
}

// ---------------------------------------------------------------------------
// Missing mass

TEST_CASE("missing mass at hand-computed points and below S/(e n)", "[bounds]") {
  // ρ = (½, ½), n = 1: 2 · ½ · ½ = ½.
  CHECK(expected_missing_mass(Eigen::Vector2d(0.5, 0.5), 1) == Approx(0.5));
  // ρ = (0.9, 0.1), n = 3: 0.9·0.1³ + 0.1·0.9³ = 0.0009 + 0.0729.
  CHECK(expected_missing_mass(Eigen::Vector2d(0.9, 0.1), 3) == Approx(0.0738));
  CHECK(expected_missing_mass(Eigen::Vector2d(0.9, 0.1), 0) == Approx(1.0));
  CHECK(missing_mass_bound(2, 10) == Approx(2.0 / (std::numbers::e * 10.0)));
  CHECK_THROWS_AS(expected_missing_mass(Eigen::Vector2d(0.9, 0.3), 3), InputError);
  // The worst single atom: ρ = 1/(n+1) maximises ρ(1−ρ)^n, still ≤ 1/(e n).
  for (const int n : {1, 10, 1000, 100000}) {
    const double p = 1.0 / (n + 1.0);
    CHECK(expected_missing_mass(Eigen::Vector2d(p, 1.0 - p), n) <= missing_mass_bound(2, n));
  }
  for (const std::uint64_t seed : {1u, 2u, 3u}) {
    const TabularMDP mdp = random_mdp(seed);
    for (const int n : {1, 2, 5, 20, 200}) {
      const auto per_step = expected_missing_mass_per_step(mdp, n);
      REQUIRE(per_step.size() == static_cast<std::size_t>(mdp.horizon()));
      for (const double m : per_step) CHECK(m <= missing_mass_bound(mdp.states(), n));
    }
  }
}

TEST_CASE("exact missing mass matches Monte Carlo over tabular oracles", "[bounds]") {
  // Σ_t E_E[1 − M(s_t,t)] for the tabular oracle on n sampled trajectories has
  // expectation Σ_t Σ_s d^E_t(s)(1 − d^E_t(s))^n. 3000 datasets; tolerance 4
  // standard errors (a correct implementation fails with probability ≈ 6e−5,
  // and the seed is fixed).
  const TabularMDP mdp = random_mdp(7, 6, 8, 2);
  for (const int n : {3, 12}) {
    Rng rng(1000 + static_cast<std::uint64_t>(n));
    std::vector<double> samples;
    for (int k = 0; k < 3000; ++k) {
      const Dataset data = sample_dataset(mdp, n, rng);
      samples.push_back(expected_non_membership(mdp, tabular_membership(mdp, data)));
    }
    const double exact = expected_missing_mass(mdp, n);
    INFO("n = " << n << ", exact " << exact << ", Monte Carlo " << mean_of(samples));
    CHECK(exact > 0.05);  // the check has something to detect
    CHECK(std::abs(mean_of(samples) - exact) <= 4.0 * standard_error_of(samples));
  }
}

// ---------------------------------------------------------------------------
// Theorem main / main-general, Lemma B1

TEST_CASE("L1 vanishes for the tabular oracle with BC on D1", "[bounds]") {
  // Theorem RE-tabular's proof: M(s,t) = 1 only where D1 shows the expert's
  // action, and there BC plays it, so Lemma B1's bound is 0.
  for (const std::uint64_t seed : {21u, 22u, 23u, 24u, 25u}) {
    const TabularMDP mdp = random_mdp(seed);
    Rng rng(seed);
    const Dataset d1 = sample_dataset(mdp, 6, rng);
    const Membership m = tabular_membership(mdp, d1);
    for (const int fixed : {-1, 0}) {
      const Policy bc = behavioural_cloning(mdp, d1, BcFallback{fixed});
      CHECK(lemma_b1_bound(mdp, m, bc) == 0.0);
      const TheoremMainTerms terms = theorem_main_terms(mdp, m, bc, {12, 0, 3.0, 0.05});
      CHECK(terms.l1 == 0.0);
      CHECK(terms.l3 == 0.0);
      CHECK(terms.non_membership > 0.0);  // 6 trajectories do not cover 5 states × 6 steps
    }
  }
}

TEST_CASE("Theorem main's terms at hand-computable oracles", "[bounds]") {
  const TabularMDP mdp = random_mdp(3, 5, 4, 3);  // H = 5, A = 3
  const int H = 5;
  Policy uniform(H, 4, 3);
  for (int t = 0; t < H; ++t) uniform.at(t).setConstant(1.0 / 3.0);
  Membership everywhere(H, 4);
  for (int t = 0; t < H; ++t)
    for (int s = 0; s < 4; ++s) everywhere.at(t, s) = 1.0;
  const Membership nowhere(H, 4);

  // M ≡ 1, BC uniform: TV(δ_{a*}, Unif) = 1 − 1/3 at every state, so
  // L1 = H · H · 2/3 and Σ_t E[1 − M] = 0.
  const double log_factor = 2.0 + std::log(5.0) - std::log(0.1);
  const TheoremMainTerms a = theorem_main_terms(mdp, everywhere, uniform, {100, 400, 2.0, 0.1});
  CHECK(a.l1 == Approx(25.0 * 2.0 / 3.0).epsilon(1e-12));
  CHECK(a.non_membership == Approx(0.0).margin(1e-15));
  CHECK(a.l2 == Approx(0.0).margin(1e-12));
  CHECK(a.log_factor == Approx(log_factor).epsilon(1e-14));
  CHECK(a.l3 == Approx(5.0 * std::sqrt(log_factor / 400) + 5.0 * log_factor / 400));
  CHECK(a.tail == Approx(log_factor / 100));
  CHECK(a.total() == Approx(a.l1 + a.l2 + a.l3 + a.tail));

  // M ≡ 0: L1 = 0 and Σ_t E[1 − M] = H, so L2 = H^{3/2} √(log/N).
  const TheoremMainTerms b = theorem_main_terms(mdp, nowhere, uniform, {100, 0, 2.0, 0.1});
  CHECK(b.l1 == 0.0);
  CHECK(b.non_membership == Approx(5.0).epsilon(1e-12));
  CHECK(b.l2 == Approx(std::pow(5.0, 1.5) * std::sqrt(log_factor / 100)).epsilon(1e-12));
  CHECK(b.l3 == 0.0);

  CHECK_THROWS_AS(theorem_main_terms(mdp, Membership(H, 3), uniform, {100, 0, 2.0, 0.1}),
                  InputError);
  CHECK_THROWS_AS(theorem_main_terms(mdp, nowhere, uniform, {0, 0, 2.0, 0.1}), InputError);
  CHECK_THROWS_AS(theorem_main_terms(mdp, nowhere, uniform, {10, 0, 2.0, 1.5}), InputError);
}

// ---------------------------------------------------------------------------
// Lemma 7

TEST_CASE("Lemma 7's exact probability equals direct summation of binomial pmfs", "[bounds]") {
  // X ~ Bin(N, 1/√N), Y ~ Bin(N, ½): E2 ⇔ X ≤ √N, E3 ⇔ Y ≤ N/2 − 2√N.
  struct Case {
    int n, x_max, y_max;
  };
  for (const auto c : {Case{100, 10, 30}, Case{6400, 80, 3040}}) {
    INFO("N = " << c.n);
    const Lemma7Probabilities p = lemma7_probabilities(c.n);
    CHECK(p.e2_max_count == c.x_max);
    CHECK(p.e3_max_count == c.y_max);
    const double q = 1.0 / std::sqrt(static_cast<double>(c.n));
    const double e2 = direct_interval(c.n, q, 0, c.x_max);
    const double e3 = direct_interval(c.n, 0.5, 0, c.y_max);
    const double joint =
        direct_interval(c.n, q, 1, c.x_max) * direct_interval(c.n, 0.5, 1, c.y_max);
    const double e1 = direct_interval(c.n, q, 1, c.n - 1) * direct_interval(c.n, 0.5, 1, c.n - 1);
    CHECK(p.e2 == Approx(e2).epsilon(1e-9));
    CHECK(p.e3 == Approx(e3).epsilon(1e-9));
    CHECK(p.e2_e3 == Approx(e2 * e3).epsilon(1e-9));
    CHECK(p.e1_e2_e3 == Approx(joint).epsilon(1e-9));
    CHECK(p.e1 == Approx(e1).epsilon(1e-9));
    // The paper's median argument: Pr(E2) ≥ ½.
    CHECK(p.e2 >= 0.5);
  }
  // Bin(100, ½) ≤ 30 has probability 3.925e−5 (tables).
  CHECK(lemma7_probabilities(100).e3 == Approx(3.9251e-5).epsilon(1e-4));
}

TEST_CASE("Lemma 7's probability is a constant, but a tiny one", "[bounds]") {
  // Pr(E3) → Φ(−4) ≈ 3.17e−5 and Pr(E2) → about ½ (X is nearly Poisson(√N)),
  // so the joint probability settles near 1.7e−5 without vanishing.
  for (const int n : {100, 400, 1600, 6400, 25600, 102400}) {
    INFO("N = " << n);
    const double joint = lemma7_probabilities(n).e1_e2_e3;
    CHECK(joint > 1e-5);
    CHECK(joint < 3e-5);
  }
  // Over every N in [100, 5000] (not only squares) it stays above 5e−6; the
  // smallest value, ≈ 9.2e−6, is at N = 117.
  double smallest = 1.0;
  for (int n = 100; n <= 5000; ++n) smallest = std::min(smallest, lemma7_probabilities(n).e1_e2_e3);
  CHECK(smallest > 5e-6);
  CHECK(smallest < 1e-5);
  // The proof's median argument gives Pr(E2) ≥ ½ only when √N is an integer:
  // E2 is X ≤ ⌊√N⌋ while the median may be ⌈√N⌉. At N = 99, Pr(E2) ≈ 0.458.
  CHECK(lemma7_probabilities(99).e2 < 0.5);
  CHECK(lemma7_probabilities(99).e2 > 0.4);
  // E3 with E1 needs 1 ≤ Y ≤ N/2 − 2√N: impossible below N = 20.
  CHECK(lemma7_probabilities(19).e1_e2_e3 == 0.0);
  CHECK(lemma7_probabilities(20).e3_max_count == 1);
  CHECK(lemma7_probabilities(20).e1_e2_e3 > 0.0);
  CHECK(lemma7_probabilities(15).e3_max_count == -1);
  CHECK(lemma7_probabilities(16).e3_max_count == 0);
  CHECK_THROWS_AS(lemma7_probabilities(0), InputError);
}

TEST_CASE("Lemma 7 exact matches Monte Carlo on sampled mm-lower-bound datasets", "[bounds]") {
  // 4000 datasets per setting. For events of moderate probability the tolerance
  // is 4 standard errors √(p(1−p)/K) of the exact p (false failure ≈ 6e−5; the
  // seed is fixed). c = ½ makes E3 common so that the joint event is tested;
  // N = 9 makes E1 fail often (Pr(X = 0) = (2/3)^9 ≈ 0.026).
  struct Setting {
    int n;
    double c;
  };
  for (const auto setting : {Setting{100, 0.5}, Setting{9, 0.5}, Setting{100, 2.0}}) {
    INFO("N = " << setting.n << ", c = " << setting.c);
    const int datasets = 4000;
    const TabularMDP mdp = mm_instance(setting.n, 5);
    Rng rng(4242 + static_cast<std::uint64_t>(setting.n));
    const Lemma7Estimate mc = lemma7_monte_carlo(mdp, setting.n, datasets, rng, setting.c);
    const Lemma7Probabilities exact = lemma7_probabilities(setting.n, setting.c);
    CHECK(mc.datasets == datasets);
    const auto close = [&](double p, const EventFrequency& f) {
      const double se = std::sqrt(p * (1.0 - p) / datasets);
      if (p * datasets >= 20.0) return std::abs(f.probability - p) <= 4.0 * se;
      // Rare events (c = 2: Pr(E3) ≈ 3.9e−5, 0.16 expected hits): at most 3 hits;
      // Pr(Poisson(0.16) ≥ 4) ≈ 3e−5.
      return f.probability * datasets <= 3.0 + 1e-9;
    };
    CHECK(close(exact.e1, mc.e1));
    CHECK(close(exact.e2, mc.e2));
    CHECK(close(exact.e3, mc.e3));
    CHECK(close(exact.e2_e3, mc.e2_e3));
    CHECK(close(exact.e1_e2_e3, mc.e1_e2_e3));
  }
  // The moderate settings really are moderate (the checks above can fail).
  CHECK(lemma7_probabilities(100, 0.5).e1_e2_e3 > 0.05);
  CHECK(lemma7_probabilities(9, 0.5).e1 < 0.98);
}

TEST_CASE("Lemma 7's events on hand-made datasets", "[bounds]") {
  // N = 100, H = 4: X = 10 trajectories start in state 1, Y = 30 are in state 0 from t = 1.
  const int n = 100, horizon = 4;
  std::vector<int> states, actions;
  for (int i = 0; i < n; ++i)
    for (int t = 0; t < horizon; ++t) {
      states.push_back(t == 0 ? (i < 10 ? 1 : 0) : (i % 10 < 3 ? 0 : 1));
      actions.push_back(0);
    }
  const Lemma7Events events = lemma7_events(Dataset(horizon, states, actions));
  CHECK(events.e1);
  CHECK(events.e2);
  CHECK(events.e3);
  // Y = 31 breaks E3 (31/100 > ½ − 2/10), X = 11 breaks E2.
  states[static_cast<std::size_t>(3 * horizon + 1)] = 0;  // trajectory 3 (t ≥ 1 was state 1)
  for (int t = 2; t < horizon; ++t) states[static_cast<std::size_t>(3 * horizon + t)] = 0;
  states[static_cast<std::size_t>(10 * horizon)] = 1;
  const Lemma7Events broken = lemma7_events(Dataset(horizon, states, actions));
  CHECK_FALSE(broken.e2);
  CHECK_FALSE(broken.e3);
  CHECK(broken.e1);
}

// ---------------------------------------------------------------------------
// CLI

TEST_CASE("ilgap bounds prints the same numbers as the library", "[bounds]") {
  const auto rates = run_ilgap("bounds rates --states 2 --horizon 16 --n 64 --json");
  REQUIRE(rates.exit_code == 0);
  const auto r = nlohmann::json::parse(rates.out);
  CHECK(r["rates"]["bc"]["value"].get<double>() == Approx(8.0));  // 2·256/64
  CHECK(r["rates"]["re"]["value"].get<double>() == Approx(2.0));
  CHECK(r["re_tabular_bound"].get<double>() == Approx(2.0 * std::log(640.0)));

  const auto lemma = run_ilgap("bounds lemma7 --n 100 --json");
  REQUIRE(lemma.exit_code == 0);
  const auto l = nlohmann::json::parse(lemma.out);
  CHECK(l["e3_max_count"].get<int>() == 30);
  CHECK(l["events"]["E1&E2&E3"]["exact"].get<double>() ==
        Approx(lemma7_probabilities(100).e1_e2_e3).epsilon(1e-12));

  const auto l1 = run_ilgap("bounds l1-error --probs 0.2,0.3,0.5 --n 6 --json");
  REQUIRE(l1.exit_code == 0);
  CHECK(nlohmann::json::parse(l1.out)["expected_l1_error"].get<double>() ==
        Approx(expected_l1_error(Eigen::Vector3d(0.2, 0.3, 0.5), 6)).epsilon(1e-12));
  const auto bad = run_ilgap("bounds l1-error --probs 0.5,0.6 --n 10");
  CHECK(bad.exit_code == 2);

  test::TempDir dir("bounds");
  const auto instance = dir / "mm.json", data = dir / "mm.csv";
  REQUIRE(run_ilgap("instance mm-lower-bound --n 100 --horizon 8 --out " + quoted(instance))
              .exit_code == 0);
  // 10 trajectories (|D1| = 5) leave state 1 unseen at t = 0 with probability 0.9^5.
  REQUIRE(
      run_ilgap("sample --instance " + quoted(instance) + " --n 10 --seed 1 --out " + quoted(data))
          .exit_code == 0);
  const auto main_run = run_ilgap("bounds theorem-main --instance " + quoted(instance) +
                                  " --data " + quoted(data) + " --json");
  REQUIRE(main_run.exit_code == 0);
  const auto m = nlohmann::json::parse(main_run.out);
  CHECK(m["L1"].get<double>() == 0.0);
  CHECK(m["L3"].get<double>() == 0.0);
  CHECK(m["d1"].get<int>() == 5);
  CHECK(m["log_fmax"].get<double>() == 2.0);  // default: S
  const double log_factor = 2.0 + std::log(8.0) - std::log(0.05);
  CHECK(m["L2"].get<double>() ==
        Approx(std::pow(8.0, 1.5) *
               std::sqrt(log_factor / 10 * m["non_membership"].get<double>() / 8.0))
            .epsilon(1e-12));
  const auto mass =
      run_ilgap("bounds missing-mass --instance " + quoted(instance) + " --n 5 --json");
  REQUIRE(mass.exit_code == 0);
  CHECK(nlohmann::json::parse(mass.out)["total"].get<double>() ==
        Approx(m["expected_missing_mass_d1"].get<double>()).epsilon(1e-12));
}
