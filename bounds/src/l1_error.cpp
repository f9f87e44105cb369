// Expected L1 error of an empirical distribution: exact, by de Moivre's closed
// form for the binomial mean absolute deviation, beside Han et al.'s bound
// √((S−1)/n) and the uniform distribution's asymptote √(2(S−1)/(πn)).
#include <cmath>
#include <numbers>

#include <boost/math/distributions/binomial.hpp>

#include "ilgap/theory.hpp"
#include "validation.hpp"

namespace ilgap {

// de Moivre: E|X − np| = 2 Σ_{j ≥ k} (j − np) Pr(X = j) = 2 k (1 − p) Pr(X = k) for
// k = ⌊np⌋ + 1 (the sum telescopes, since (j − np) Pr(X = j) = T(j) − T(j+1) with
// T(j) = j (1 − p) Pr(X = j)). If np is an integer m, k = m and k = m + 1 give
// the same value, so rounding of np at integers is harmless. Boost.Math's pdf
// (via the incomplete beta derivative) stays accurate for n up to 10^6 and beyond.
double binomial_mean_absolute_deviation(int n, double p) {
  detail::require_count("binomial MAD", "n", n, 0);
  if (!(p >= 0.0 && p <= 1.0))
    throw InputError(fmt::format("binomial MAD: p = {} is not in [0, 1]", p));
  if (n == 0 || p == 0.0 || p == 1.0) return 0.0;
  const double k = std::floor(n * p) + 1.0;
  if (k > n) return 0.0;
  const boost::math::binomial_distribution<double> binomial(n, p);
  return 2.0 * k * (1.0 - p) * boost::math::pdf(binomial, k);
}

// E‖p̂_n − p‖₁ = Σ_s E|X_s/n − p_s|, X_s ~ Bin(n, p_s) the count of atom s.
double expected_l1_error(const Eigen::VectorXd& distribution, int n) {
  detail::require_count("expected L1 error", "n", n, 1);
  detail::require_distribution("expected L1 error", distribution);
  double total = 0.0;
  for (Eigen::Index s = 0; s < distribution.size(); ++s)
    total += binomial_mean_absolute_deviation(n, distribution(s));
  return total / n;
}

double expected_l1_error_uniform(int states, int n) {
  detail::require_count("expected L1 error", "states", states, 1);
  detail::require_count("expected L1 error", "n", n, 1);
  return states * binomial_mean_absolute_deviation(n, 1.0 / states) / n;
}

// Σ_s √(p_s(1−p_s)/n) ≤ √(S(1 − Σ p_s²)/n) ≤ √((S−1)/n) (Jensen, Cauchy–Schwarz).
double han_l1_bound(int states, int n) {
  detail::require_count("Han et al. bound", "states", states, 1);
  detail::require_count("Han et al. bound", "n", n, 1);
  return std::sqrt((states - 1.0) / n);
}

// S · √(2/π) · √((1/S)(1 − 1/S)/n) = √(2(S−1)/(πn)) (the CLT for each count).
double uniform_l1_asymptote(int states, int n) {
  detail::require_count("uniform L1 asymptote", "states", states, 1);
  detail::require_count("uniform L1 asymptote", "n", n, 1);
  return std::sqrt(2.0 * (states - 1.0) / (std::numbers::pi * n));
}

}  // namespace ilgap
