// The theorems' bounds at confidence δ (bounds/confidence_bounds.hpp) and their
// check against measured gaps (stats/bound_check.hpp): Clopper–Pearson's ends
// in closed form, the bounds' formulas by hand, and a bound whose constant is
// tightened on purpose reported violated.
#include <cmath>
#include <vector>

#include <catch2/catch.hpp>

#include "ilgap/bound_check.hpp"
#include "ilgap/confidence_bounds.hpp"
#include "ilgap/estimators.hpp"
#include "ilgap/instances.hpp"
#include "ilgap/mean.hpp"
#include "ilgap/rng.hpp"

using namespace ilgap;

namespace {

// Pr(X ≥ k) for X ~ Bin(n, p), summed from lgamma terms.
double upper_tail(int k, int n, double p) {
  double total = 0.0;
  for (int j = k; j <= n; ++j)
    total += std::exp(std::lgamma(n + 1.0) - std::lgamma(j + 1.0) - std::lgamma(n - j + 1.0) +
                      j * std::log(p) + (n - j) * std::log1p(-p));
  return total;
}

struct Measured {
  std::vector<double> gaps;
  std::vector<ConfidenceBounds> bounds;
};

Measured measure(const TabularMDP& mdp, Algorithm algorithm, int n, int datasets,
                 std::uint64_t seed) {
  const ExpertReference expert = expert_reference(mdp);
  const EstimatorOptions options;
  Rng rng(seed);
  Measured m;
  for (int k = 0; k < datasets; ++k) {
    const Dataset data = sample_dataset(mdp, n, rng);
    TvMatchingLp lp(mdp);
    m.gaps.push_back(estimate(algorithm, mdp, expert, data, options, lp).gap);
    m.bounds.push_back(confidence_bounds(mdp, data, options, 0.1));
  }
  return m;
}

std::vector<double> scaled(const Measured& m, double ConfidenceBounds::*field, double factor) {
  std::vector<double> out;
  for (const auto& b : m.bounds) out.push_back(factor * (b.*field));
  return out;
}

}  // namespace

TEST_CASE("Clopper-Pearson: closed-form ends and the binomial tails at its limits", "[stats]") {
  const Interval none = clopper_pearson(0, 10);
  CHECK(none.lower == 0.0);
  CHECK(none.upper == Approx(1.0 - std::pow(0.025, 0.1)).epsilon(1e-12));
  const Interval all = clopper_pearson(10, 10);
  CHECK(all.upper == 1.0);
  CHECK(all.lower == Approx(std::pow(0.025, 0.1)).epsilon(1e-12));
  // 7 of 40: Pr(X ≥ 7 | lower) = Pr(X ≤ 7 | upper) = 0.025.
  const Interval mid = clopper_pearson(7, 40);
  CHECK(upper_tail(7, 40, mid.lower) == Approx(0.025).epsilon(1e-9));
  CHECK(1.0 - upper_tail(8, 40, mid.upper) == Approx(0.025).epsilon(1e-9));
  CHECK(sample_quantile({3, 1, 2, 4}, 0.5) == 2.5);
}

TEST_CASE("the bounds at confidence delta follow their formulas", "[bounds]") {
  const TabularMDP mdp = build_mdp(make_instance("bc-lower-bound", {200, 10, 6, 2, 3}));
  Rng rng(5);
  const Dataset data = sample_dataset(mdp, 200, rng);
  const ConfidenceBounds b = confidence_bounds(mdp, data, EstimatorOptions{}, 0.1);
  const double S = 6, H = 10, N = 200;
  CHECK(b.behaviour_cloning == Approx(std::min(H, S * H * H * std::log(S * H / 0.1) / N)));
  CHECK(b.folklore ==
        Approx(H * std::sqrt((S - 1) / N) + H * std::sqrt(2 * std::log(10.0) / N)));
  CHECK(b.re_tabular == Approx(std::min(S * std::pow(H, 1.5) / N, H * std::sqrt(S / N)) *
                               std::log(S * H / (0.1 / 3))));
  // Each c_t ≤ 1 and ≥ 0: the Bernstein form lies between its n₂-only part and
  // the same with c_t = 1 at every step (n₂ = 100).
  const double L = std::log(2 * S * H / 0.1), tail = H * 2 * S * L / (3 * 100);
  CHECK(b.re_bernstein >= tail);
  CHECK(b.re_bernstein <= tail + H * std::sqrt(2 * S * L / 100));
  EstimatorOptions all;
  all.second_term = SecondTerm::all;
  CHECK(std::isnan(confidence_bounds(mdp, data, all, 0.1).re_bernstein));
  CHECK_THROWS(confidence_bounds(mdp, data, EstimatorOptions{}, 1.0));
}

TEST_CASE("the precise bounds hold on sampled datasets and a tightened one is violated",
          "[bounds]") {
  const TabularMDP bc_instance = build_mdp(make_instance("bc-lower-bound", {400, 10, 6, 2, 3}));
  const Measured bc = measure(bc_instance, Algorithm::bc, 400, 200, 11);
  const BoundCheck holds = check_bound(bc.gaps, scaled(bc, &ConfidenceBounds::behaviour_cloning, 1),
                                       0.1);
  CHECK(holds.trials == 200);
  CHECK(holds.holds);
  CHECK(holds.looseness_p95 < 1.0);
  // The same bound with its constant cut a thousandfold: most gaps exceed it.
  const BoundCheck tightened =
      check_bound(bc.gaps, scaled(bc, &ConfidenceBounds::behaviour_cloning, 1e-3), 0.1);
  CHECK_FALSE(tightened.holds);
  CHECK(tightened.ci.lower > 0.1);
  CHECK(tightened.violations > 100);

  const TabularMDP re_instance = build_mdp(make_instance("re-lower-bound", {64, 12}));
  const Measured re = measure(re_instance, Algorithm::re, 64, 150, 12);
  const BoundCheck bernstein =
      check_bound(re.gaps, scaled(re, &ConfidenceBounds::re_bernstein, 1), 0.1);
  CHECK(bernstein.holds);
  CHECK(bernstein.violations == 0);
  const Measured mm = measure(build_mdp(make_instance("mm-lower-bound", {100, 8})), Algorithm::mm,
                              100, 150, 13);
  CHECK(check_bound(mm.gaps, scaled(mm, &ConfidenceBounds::folklore, 1), 0.1).violations == 0);
}
