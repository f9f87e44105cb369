// Statistical statements computed exactly by the bounds module, checked against
// Monte Carlo: Lemma 7's event probabilities on mm-lower-bound and the expected
// missing mass of the proof of Theorem RE-tabular (Lemma A.3 of Rajaraman et
// al. 2020).
//
// Each Monte Carlo comparison is a test whose false-failure probability under a
// correct implementation is at most kDelta = 1e-9 per comparison (exact binomial
// tails for event counts, Bernstein's inequality for means of bounded
// variables), so a run of C cases with k comparisons each fails spuriously with
// probability ≤ C·k·1e-9 (union bound): ≤ 5e-6 at RC_PARAMS="max_success=1000"
// for Lemma 7 (5 events), ≤ 2e-6 for the missing mass. The datasets are drawn
// from generated 64-bit seeds, so a failure replays with the printed RapidCheck
// seed.
#include <cmath>
#include <cstdint>
#include <numbers>
#include <vector>

#include <rapidcheck/catch.h>
#include <boost/math/distributions/binomial.hpp>

#include "checks.hpp"
#include "generators.hpp"
#include "ilgap/theory.hpp"

using namespace ilgap;
using namespace ilgap::prop;

namespace {

constexpr double kDelta = 1e-9;  // false-failure probability per comparison

// Exact two-sided binomial test: with X ~ Bin(K, p), both one-sided p-values
// Pr(X ≤ count) and Pr(X ≥ count) must exceed δ/2. Each tail is a valid p-value
// (Pr(F(X) ≤ α) ≤ α for a discrete X), so a correct p is rejected with
// probability ≤ δ. For moderate p this accepts about ±6.1 standard errors.
bool binomial_count_plausible(int datasets, double p, long long count, double delta) {
  if (p <= 0.0) return count == 0;
  if (p >= 1.0) return count == datasets;
  const boost::math::binomial_distribution<double> binomial(datasets, p);
  const double at_most = boost::math::cdf(binomial, static_cast<double>(count));
  const double at_least =
      count == 0
          ? 1.0
          : boost::math::cdf(boost::math::complement(binomial, static_cast<double>(count - 1)));
  return at_most > delta / 2.0 && at_least > delta / 2.0;
}

// Bernstein: K i.i.d. variables with |Z − EZ| ≤ range and Var Z ≤ variance;
// Pr(|mean − EZ| ≥ ε) ≤ 2 exp(−K ε² / (2 variance + 2 range ε / 3)) = δ at
//   ε = (range L/3 + √(range² L²/9 + 2 K variance L)) / K,  L = ln(2/δ).
double bernstein_radius(int samples, double variance, double range, double delta) {
  const double log_term = std::log(2.0 / delta);
  const double linear = range * log_term / 3.0;
  return (linear + std::sqrt(linear * linear + 2.0 * samples * variance * log_term)) / samples;
}

// Pr(lo ≤ X ≤ hi), X ~ Bin(n, q), by summing the pmf from lgamma (independent of
// the bounds module's Boost cdf-based computation).
double binomial_interval_by_sum(int n, double q, int lo, int hi) {
  double total = 0.0;
  for (int k = std::max(lo, 0); k <= std::min(hi, n); ++k) {
    const double log_choose =
        std::lgamma(n + 1.0) - std::lgamma(k + 1.0) - std::lgamma(n - k + 1.0);
    const double log_q = k == 0 ? 0.0 : k * std::log(q);
    const double log_rest = n - k == 0 ? 0.0 : (n - k) * std::log1p(-q);
    total += std::exp(log_choose + log_q + log_rest);
  }
  return total;
}

// The events read literally from one mm-lower-bound dataset (0-based; E1 at
// every t), written independently of bounds/src/lemma7.cpp:
//   E1: both states occur at every t;
//   E2: δ' = X/N ≤ 1/√N, i.e. X ≤ ⌊√N⌋ (⌊√N⌋ by an integer search);
//   E3: d^D_1 = (½ − δ, ½ + δ) with δ ≥ c/√N, δ = ½ − Y/N, Y = #{s_1 = 0};
//       4c² is dyadic for the generated c, so (N − 2Y)² ≥ 4c²N is exact.
struct LiteralEvents {
  bool e1 = false, e2 = false, e3 = false;
};

int integer_sqrt(int n) {
  int r = 0;
  while ((r + 1) * (r + 1) <= n) ++r;
  return r;
}

LiteralEvents literal_events(const Dataset& data, double c) {
  const int n = data.size();
  LiteralEvents e;
  e.e1 = true;
  for (int t = 0; t < data.horizon(); ++t) {
    int ones = 0;
    for (int i = 0; i < n; ++i) ones += data.state(i, t);
    e.e1 = e.e1 && ones > 0 && ones < n;
  }
  int x = 0, y = 0;
  for (int i = 0; i < n; ++i) {
    x += data.state(i, 0) == 1;
    y += data.state(i, 1) == 0;
  }
  e.e2 = x <= integer_sqrt(n);
  const int gap = n - 2 * y;  // 2Nδ
  e.e3 = gap >= 0 && static_cast<double>(gap) * gap >= 4.0 * c * c * n;
  return e;
}

}  // namespace

// Lemma 7 (Appendix, lower bound for MM): Pr(E1 ∩ E2 ∩ E3) ≥ C on
// mm-lower-bound. The bounds module computes Pr(E1), Pr(E2), Pr(E3),
// Pr(E2 ∩ E3) and Pr(E1 ∩ E2 ∩ E3) exactly (docs/bounds.md, "Lemma 7") from
// X ~ Bin(N, 1/√N) and Y ~ Bin(N, ½). With the paper's δ ≥ 2/√N, Pr(E3) ≈ 3e-5
// and Monte Carlo sees nothing, so E3 is read with δ ≥ c/√N for
// c ∈ {¼, ½, 1} (and the paper's c = 2 now and then), at N ∈ [9, 40] where the
// events are common and E1 fails often (Pr(X = 0) = (1 − 1/√N)^N ≈ 0.03 at N = 9).
// Per case:
//   (i) the exact probabilities equal an independent pmf summation over the
//       counting reading of the events (1e-12), and e2_e3 = e2·e3,
//       e1_e2_e3 ≤ min(e1, e2_e3);
//  (ii) lemma7_monte_carlo on K = 1000 datasets counts exactly the events read
//       literally on the same datasets (same seed, recounted here);
// (iii) each of the five counts passes the exact two-sided binomial test at
//       δ = 1e-9 against the exact probability (union bound in the file header).
TEST_CASE(
    "Lemma 7: the exact Pr(E1), Pr(E2), Pr(E3), Pr(E1 E2 E3) agree with Monte Carlo on "
    "mm-lower-bound",
    "[property][lemma7][statistical]") {
  rc::prop("exact = pmf sum; Monte Carlo counts = literal events; exact binomial test at 1e-9", [] {
    const int n = *rc::gen::inRange(9, 41);
    const int horizon = *rc::gen::inRange(4, 7);
    const double c = *rc::gen::weightedElement<double>({{3, 0.5}, {2, 0.25}, {2, 1.0}, {1, 2.0}});
    const auto seed = *rc::gen::arbitrary<std::uint64_t>();
    RC_LOG() << "N = " << n << ", H = " << horizon << ", c = " << c << ", seed = " << seed << "\n";
    const TabularMDP mdp = build_mdp(mm_lower_bound({n, horizon, 0, 0, 0}));

    // (i) exact, against an independent summation.
    const Lemma7Probabilities exact = lemma7_probabilities(n, c);
    const double q = 1.0 / std::sqrt(static_cast<double>(n));
    const int x_max = integer_sqrt(n);
    int y_max = -1;
    for (int y = 0; y <= n; ++y) {
      const int gap = n - 2 * y;
      if (gap >= 0 && static_cast<double>(gap) * gap >= 4.0 * c * c * n) y_max = y;
    }
    RC_ASSERT(exact.e2_max_count == x_max);
    RC_ASSERT(exact.e3_max_count == y_max);
    ILGAP_RC_NEAR(
        exact.e1,
        binomial_interval_by_sum(n, q, 1, n - 1) * binomial_interval_by_sum(n, 0.5, 1, n - 1),
        1e-12);
    ILGAP_RC_NEAR(exact.e2, binomial_interval_by_sum(n, q, 0, x_max), 1e-12);
    ILGAP_RC_NEAR(exact.e3, binomial_interval_by_sum(n, 0.5, 0, y_max), 1e-12);
    ILGAP_RC_NEAR(exact.e2_e3, exact.e2 * exact.e3, 1e-15);
    ILGAP_RC_NEAR(exact.e1_e2_e3,
                  binomial_interval_by_sum(n, q, 1, std::min(x_max, n - 1)) *
                      binomial_interval_by_sum(n, 0.5, 1, std::min(y_max, n - 1)),
                  1e-12);
    ILGAP_RC_LE(exact.e1_e2_e3, std::min(exact.e1, exact.e2_e3), 1e-15);

    // (ii) Monte Carlo, recounted literally on the same stream of datasets.
    constexpr int kDatasets = 1000;
    Rng rng(seed);
    const Lemma7Estimate mc = lemma7_monte_carlo(mdp, n, kDatasets, rng, c);
    RC_ASSERT(mc.datasets == kDatasets);
    Rng replay(seed);
    long long counts[5] = {0, 0, 0, 0, 0};
    for (int k = 0; k < kDatasets; ++k) {
      const LiteralEvents e = literal_events(sample_dataset(mdp, n, replay), c);
      counts[0] += e.e1;
      counts[1] += e.e2;
      counts[2] += e.e3;
      counts[3] += e.e2 && e.e3;
      counts[4] += e.e1 && e.e2 && e.e3;
    }
    const EventFrequency* frequencies[5] = {&mc.e1, &mc.e2, &mc.e3, &mc.e2_e3, &mc.e1_e2_e3};
    const double probabilities[5] = {exact.e1, exact.e2, exact.e3, exact.e2_e3, exact.e1_e2_e3};
    const char* names[5] = {"E1", "E2", "E3", "E2 E3", "E1 E2 E3"};
    for (int i = 0; i < 5; ++i) {
      const double p_hat = frequencies[i]->probability;
      RC_LOG() << names[i] << ": exact " << probabilities[i] << ", Monte Carlo " << p_hat << " ("
               << counts[i] << "/" << kDatasets << ")\n";
      ILGAP_RC_NEAR(p_hat * kDatasets, static_cast<double>(counts[i]), 1e-9);
      ILGAP_RC_NEAR(frequencies[i]->standard_error, std::sqrt(p_hat * (1.0 - p_hat) / kDatasets),
                    1e-12);
      // (iii) the exact binomial test.
      if (!binomial_count_plausible(kDatasets, probabilities[i], counts[i], kDelta))
        RC_FAIL(
            fmt::format("{}: {} of {} datasets, exact probability {:.6g} (two-sided p-value "
                        "below {:g})",
                        names[i], counts[i], kDatasets, probabilities[i], kDelta));
    }
  });
}

// Missing mass (proof of Theorem RE-tabular; Lemma A.3 of Rajaraman et al.):
// for n i.i.d. samples from ρ, E[Σ_s ρ(s) 1{s unseen}] = Σ_s ρ(s)(1 − ρ(s))^n
// ≤ |supp ρ|/(e n) ≤ S/(e n). On random ρ over S ∈ [1, 8] atoms (zeros allowed,
// and now and then one light atom of mass 1/(n+1), the maximiser of ρ(1 − ρ)^n)
// and n ∈ [1, 60]: expected_missing_mass equals the formula (1e-12), is ≤
// missing_mass_bound(|supp ρ|, n) ≤ missing_mass_bound(S, n), is 1 at n = 0, and
// the mean missing mass of K = 1000 samples of size n (drawn here by inverse cdf
// from uniform01) is within the Bernstein radius at δ = 1e-9, with Var ≤ μ(1 − μ)
// (the missing mass lies in [0, 1]) and range 1.
TEST_CASE(
    "missing mass: E[missing mass] = sum_s rho(s)(1 - rho(s))^n <= S/(e n), and agrees with Monte "
    "Carlo",
    "[property][missing-mass][statistical]") {
  rc::prop("random distributions and n", [] {
    const int S = *rc::gen::inRange(1, 9);
    const int n = *rc::gen::inRange(1, 61);
    std::vector<double> weights = pick_distribution(S, true);
    if (S > 1 && *rc::gen::weightedElement<bool>({{3, false}, {1, true}})) {
      // One atom of mass 1/(n+1), the rest rescaled.
      const double light = 1.0 / (n + 1.0);
      for (auto& w : weights) w *= 1.0 - light;
      weights[static_cast<std::size_t>(S - 1)] += light;
    }
    const auto seed = *rc::gen::arbitrary<std::uint64_t>();
    const Eigen::VectorXd rho = Eigen::Map<const Eigen::VectorXd>(weights.data(), S);
    RC_LOG() << fmt::format("rho = [{}], n = {}, seed = {}\n", fmt::join(weights, ","), n, seed);

    double formula = 0.0;
    int support = 0;
    for (int s = 0; s < S; ++s) {
      formula += rho(s) * std::pow(1.0 - rho(s), n);
      support += rho(s) > 0.0;
    }
    const double exact = expected_missing_mass(rho, n);
    ILGAP_RC_NEAR(exact, formula, 1e-12);
    ILGAP_RC_NEAR(expected_missing_mass(rho, 0), 1.0, 1e-12);
    ILGAP_RC_NEAR(missing_mass_bound(S, n), S / (std::numbers::e * n), 1e-15);
    ILGAP_RC_LE(exact, missing_mass_bound(support, n), 1e-15);
    ILGAP_RC_LE(missing_mass_bound(support, n), missing_mass_bound(S, n), 0.0);

    constexpr int kSamples = 1000;
    Rng rng(seed);
    std::vector<double> cdf(static_cast<std::size_t>(S));
    double running = 0.0;
    for (int s = 0; s < S; ++s) cdf[static_cast<std::size_t>(s)] = running += rho(s);
    double mean = 0.0;
    std::vector<char> seen(static_cast<std::size_t>(S));
    for (int k = 0; k < kSamples; ++k) {
      std::fill(seen.begin(), seen.end(), 0);
      for (int i = 0; i < n; ++i) {
        const double u = uniform01(rng) * running;
        int s = 0;
        while (s + 1 < S && (u >= cdf[static_cast<std::size_t>(s)] || rho(s) == 0.0)) ++s;
        seen[static_cast<std::size_t>(s)] = 1;
      }
      double missing = 0.0;
      for (int s = 0; s < S; ++s) missing += seen[static_cast<std::size_t>(s)] ? 0.0 : rho(s);
      mean += missing / kSamples;
    }
    const double radius = bernstein_radius(kSamples, exact * (1.0 - exact), 1.0, kDelta);
    RC_LOG() << "exact " << exact << ", Monte Carlo " << mean << ", radius " << radius << "\n";
    ILGAP_RC_NEAR(mean, exact, radius);
  });
}

// The same on random tabular MDPs, through the library's own pipeline: with the
// tabular oracle (eq. tabular) on n sampled expert trajectories,
// E_D Σ_t E_E[1 − M(s_t, t)] = Σ_t Σ_s d^E_t(s)(1 − d^E_t(s))^n
// = expected_missing_mass(mdp, n) ≤ H·S/(e n). The per-step values equal the
// formula on the forward-pass marginals (1e-12); the mean of
// expected_non_membership(tabular_membership(D)) over K = 1000 datasets from
// sample_dataset is within the Bernstein radius at δ = 1e-9 (the sum over t
// lies in [0, H], so Var ≤ μ(H − μ), range H).
TEST_CASE(
    "missing mass: expected_missing_mass(mdp, n) agrees with Monte Carlo over tabular oracles",
    "[property][missing-mass][statistical]") {
  rc::prop("random instances and n", [] {
    const TabularMDP mdp = build_mdp(*tabular_spec());
    const int H = mdp.horizon(), S = mdp.states();
    const int n = *rc::gen::inRange(1, 41);
    const auto seed = *rc::gen::arbitrary<std::uint64_t>();
    RC_LOG() << "n = " << n << ", seed = " << seed << "\n";
    const Occupancy expert = occupancy(mdp, expert_policy(mdp));
    const std::vector<double> per_step = expected_missing_mass_per_step(mdp, n);
    RC_ASSERT(per_step.size() == static_cast<std::size_t>(H));
    double exact = 0.0;
    for (int t = 0; t < H; ++t) {
      double formula = 0.0;
      for (int s = 0; s < S; ++s) {
        const double p = expert.state_marginal(t)(s);
        formula += p * std::pow(1.0 - p, n);
      }
      ILGAP_RC_NEAR(per_step[static_cast<std::size_t>(t)], formula, 1e-12);
      ILGAP_RC_LE(per_step[static_cast<std::size_t>(t)], missing_mass_bound(S, n), 1e-15);
      exact += formula;
    }
    ILGAP_RC_NEAR(expected_missing_mass(mdp, n), exact, 1e-12);

    constexpr int kDatasets = 1000;
    Rng rng(seed);
    double mean = 0.0;
    for (int k = 0; k < kDatasets; ++k) {
      const Dataset data = sample_dataset(mdp, n, rng);
      mean += expected_non_membership(mdp, tabular_membership(mdp, data)) / kDatasets;
    }
    const double radius =
        bernstein_radius(kDatasets, std::max(0.0, exact * (H - exact)), H, kDelta);
    RC_LOG() << "exact " << exact << ", Monte Carlo " << mean << ", radius " << radius << "\n";
    ILGAP_RC_NEAR(mean, exact, radius);
  });
}
