// The stats/ module (fit.hpp, mean.hpp) against synthetic power laws and
// hand-computed values; every seed is fixed.
#include <cmath>
#include <stdexcept>
#include <vector>

#include <catch2/catch.hpp>

#include "ilgap/fit.hpp"
#include "ilgap/mean.hpp"
#include "ilgap/rng.hpp"

using namespace ilgap;
using Catch::Matchers::Contains;

namespace {

// y = c N^α H^β (1 + ε), ε ~ Unif[−0.3, 0.3] i.i.d., `trials` per cell.
std::vector<CellSamples> synthetic_cells(double c, double alpha, double beta,
                                         const std::vector<double>& horizons, int trials,
                                         std::uint64_t seed) {
  Rng rng(seed);
  std::vector<CellSamples> cells;
  for (const double n : {100.0, 200.0, 400.0, 800.0, 1600.0, 3200.0})
    for (const double h : horizons) {
      CellSamples cell{n, h, {}};
      for (int i = 0; i < trials; ++i)
        cell.values.push_back(c * std::pow(n, alpha) * std::pow(h, beta) *
                              (1.0 + 0.6 * (uniform01(rng) - 0.5)));
      cells.push_back(std::move(cell));
    }
  return cells;
}

}  // namespace

TEST_CASE("the exponent fitter recovers known exponents with covering intervals", "[stats]") {
  // The noise's log-mean error per cell has sd ≈ 0.17/√20 ≈ 0.04, so the OLS
  // slopes have sd ≈ 0.007 (α) and ≈ 0.01 (β): 0.05 is over 5 sd. The
  // bootstrap resamples exactly this noise, so the 95% intervals are calibrated;
  // with these fixed seeds they cover the truth.
  struct Truth {
    double alpha, beta;
    std::uint64_t seed;
  };
  for (const auto truth : {Truth{-1.0, 2.0, 11}, Truth{-0.5, 1.0, 12}}) {
    INFO("alpha = " << truth.alpha << ", beta = " << truth.beta << ", seed " << truth.seed);
    const auto cells =
        synthetic_cells(3.0, truth.alpha, truth.beta, {5, 10, 20, 40}, 20, truth.seed);
    const ExponentFit fit = fit_exponents(cells, 400, 99).fit.value();
    CHECK(fit.cells_used == 24);
    CHECK(fit.bootstrap_replicates == 400);
    CHECK(std::abs(fit.alpha - truth.alpha) < 0.05);
    REQUIRE(fit.beta.has_value());
    CHECK(std::abs(*fit.beta - truth.beta) < 0.05);
    CHECK(std::abs(std::log(fit.constant) - std::log(3.0)) < 0.5);
    CHECK(fit.alpha_ci.lower <= truth.alpha);
    CHECK(truth.alpha <= fit.alpha_ci.upper);
    REQUIRE(fit.beta_ci.has_value());
    CHECK(fit.beta_ci->lower <= truth.beta);
    CHECK(truth.beta <= fit.beta_ci->upper);
    // The interval contains the point estimate and is not degenerate.
    CHECK(fit.alpha_ci.lower < fit.alpha);
    CHECK(fit.alpha < fit.alpha_ci.upper);
    // Same seed, same bits.
    const ExponentFit again = fit_exponents(cells, 400, 99).fit.value();
    CHECK(again.alpha_ci.lower == fit.alpha_ci.lower);
    CHECK(again.alpha_ci.upper == fit.alpha_ci.upper);
  }
}

TEST_CASE("with one H the fit has no beta, unusable cells are left out", "[stats]") {
  auto cells = synthetic_cells(2.0, -0.5, 1.0, {10}, 20, 5);
  const ExponentFit fit = fit_exponents(cells, 200, 1).fit.value();
  CHECK_FALSE(fit.beta.has_value());
  CHECK_FALSE(fit.beta_ci.has_value());
  CHECK(std::abs(fit.alpha + 0.5) < 0.05);
  // The constant absorbs H^β = 10^1 when β is not fitted.
  CHECK(std::abs(std::log(fit.constant) - std::log(20.0)) < 0.2);
  CHECK(fit.cells_used == 6);

  cells.push_back({50.0, 10.0, {0.0, 0.0}});  // mean 0: cannot be logged
  cells.push_back({70.0, 10.0, {}});          // no trials
  CHECK(fit_exponents(cells, 10, 1).fit.value().cells_used == 6);

  // One distinct N is not enough: no fit, and the reason says so.
  std::vector<CellSamples> one_n{{100.0, 10.0, {1.0, 2.0}}, {100.0, 20.0, {3.0, 4.0}}};
  const FitOutcome too_few = fit_exponents(one_n, 10, 1);
  CHECK_FALSE(too_few.fit);
  CHECK_THAT(too_few.no_fit_reason, Contains("at least two distinct N"));
  // Two distinct N, but one of them only in a cell whose mean is 0.
  std::vector<CellSamples> zero_mean{{100.0, 10.0, {1.0}}, {200.0, 10.0, {0.0, 0.0}}};
  CHECK_THAT(fit_exponents(zero_mean, 10, 1).no_fit_reason, Contains("1 of 2 cells"));
  // log N and log H collinear: α and β are not identifiable.
  std::vector<CellSamples> collinear{
      {10.0, 10.0, {1.0}}, {100.0, 100.0, {2.0}}, {1000.0, 1000.0, {3.0}}};
  const FitOutcome unidentified = fit_exponents(collinear, 10, 1);
  CHECK_FALSE(unidentified.fit);
  CHECK_THAT(unidentified.no_fit_reason, Contains("collinear"));
  // A fit leaves the reason empty.
  CHECK(fit_exponents(cells, 10, 1).no_fit_reason.empty());
  // A bad level is a caller's error, not an outcome.
  CHECK_THROWS_AS(fit_exponents(cells, 10, 1, 1.5), std::invalid_argument);
}

TEST_CASE("an exact power law is fitted exactly", "[stats]") {
  std::vector<CellSamples> cells;
  for (const double n : {10.0, 40.0, 160.0})
    for (const double h : {4.0, 8.0})
      cells.push_back({n, h, {5.0 * std::pow(n, -1.0) * std::pow(h, 1.5)}});
  const ExponentFit fit = fit_exponents(cells, 50, 3).fit.value();
  CHECK(fit.alpha == Approx(-1.0).epsilon(1e-12));
  CHECK(*fit.beta == Approx(1.5).epsilon(1e-12));
  CHECK(fit.constant == Approx(5.0).epsilon(1e-12));
  // One trial per cell: every replicate is the data itself.
  CHECK(fit.alpha_ci.lower == Approx(-1.0).epsilon(1e-12));
  CHECK(fit.alpha_ci.upper == Approx(-1.0).epsilon(1e-12));
}

TEST_CASE("mean_with_ci is mean ± z sd/√n", "[stats]") {
  // {1,..,5}: mean 3, sd √2.5, z_{0.975} = 1.959963984540054.
  const MeanEstimate m = mean_with_ci({1, 2, 3, 4, 5});
  const double half = 1.959963984540054 * std::sqrt(2.5) / std::sqrt(5.0);
  CHECK(m.mean == Approx(3.0));
  CHECK(m.sd == Approx(std::sqrt(2.5)).epsilon(1e-15));
  CHECK(mean_with_ci({7.0}).sd == 0.0);
  CHECK(m.ci.lower == Approx(3.0 - half).epsilon(1e-12));
  CHECK(m.ci.upper == Approx(3.0 + half).epsilon(1e-12));
  // 90%: z = 1.6448536269514722.
  const MeanEstimate m90 = mean_with_ci({1, 2, 3, 4, 5}, 0.9);
  CHECK(m90.ci.upper - 3.0 == Approx(1.6448536269514722 * std::sqrt(0.5)).epsilon(1e-12));
  CHECK_THROWS_AS(mean_with_ci({}), std::invalid_argument);
}

TEST_CASE("pearson_correlation: ±1 on lines, 0 for a constant list, hand-computed between",
          "[stats]") {
  CHECK(pearson_correlation({1, 2, 3, 4}, {3, 5, 7, 9}) == Approx(1.0).epsilon(1e-15));
  CHECK(pearson_correlation({1, 2, 3, 4}, {8, 6, 4, 2}) == Approx(-1.0).epsilon(1e-15));
  CHECK(pearson_correlation({1, 2, 3}, {5, 5, 5}) == 0.0);
  CHECK(pearson_correlation({}, {}) == 0.0);
  // {1,2,3} with {1,3,2}: covariance sum 1, squares 2 and 2: r = 1/2.
  CHECK(pearson_correlation({1, 2, 3}, {1, 3, 2}) == Approx(0.5).epsilon(1e-15));
  CHECK_THROWS_AS(pearson_correlation({1, 2}, {1}), std::invalid_argument);
}
