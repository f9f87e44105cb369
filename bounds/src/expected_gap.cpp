// Exact expected gaps (expected_gap.hpp); docs/bounds.md derives each
// reduction. Probabilities of the form (1 − x)^N go through log1p so that
// N = 10^6 with x ≈ 1/N keeps its digits.

#include "ilgap/expected_gap.hpp"

#include <cmath>

#include <fmt/format.h>
#include <boost/math/distributions/binomial.hpp>

#include "ilgap/errors.hpp"
#include "ilgap/theory.hpp"

namespace ilgap {
namespace {

double power_of_complement(double x, double n) { return std::exp(n * std::log1p(-x)); }

void require_at_least(const ExpectedGapQuery& q, const char* field, int value, int minimum) {
  if (value < minimum)
    throw InputError(fmt::format("expected gap of {} on {}: {} = {} must be at least {}",
                                 to_string(q.estimator), q.instance, field, value, minimum));
}

// The probability with which BC's fallback plays action 1 at an unseen state
// of an instance whose expert plays action 0 and has two actions.
double fallback_deviation(const BcFallback& fallback) {
  return fallback.fixed_action < 0 ? 0.5 : fallback.fixed_action == 1 ? 1.0 : 0.0;
}

// mm-lower-bound, MM: gap = (H − 1)/2 · min(1/√N, (1 − 2Y/N)^+), Y = #{s_1 = 0}
// ~ Bin(N, ½) (the minimiser of the convex objective in the moved mass is
// unique for H ≥ 4). The sum runs over the ≈ √N/2 counts between the cap and
// N/2; the capped counts enter through one CDF.
ExpectedGap mm_on_mm_lower_bound(const ExpectedGapQuery& q) {
  require_at_least(q, "horizon", q.horizon, 4);
  const double N = q.n, cap = 1.0 / std::sqrt(N);
  const boost::math::binomial_distribution<double> y_law(N, 0.5);
  auto moved = [&](int y) { return 1.0 - 2.0 * y / N; };
  // The largest count whose moved mass reaches the cap (-1: none).
  int capped = static_cast<int>(std::floor(N * (1.0 - cap) / 2.0));
  while (capped >= 0 && moved(capped) < cap) --capped;
  while (capped + 1 < q.n && moved(capped + 1) >= cap) ++capped;
  double mean = capped >= 0 ? cap * boost::math::cdf(y_law, capped) : 0.0;
  for (int y = capped + 1; 2 * y < q.n; ++y) mean += moved(y) * boost::math::pdf(y_law, y);
  const double gap = 0.5 * (q.horizon - 1) * mean;
  return {gap, gap, true, 0.0,
          "Y = #{i : s_1^i = 0} ~ Bin(N, 1/2); gap = (H-1)/2 min(1/sqrt(N), (1 - 2Y/N)^+)"};
}

// mm-lower-bound, BC: only X = #{s_0 = 1} = 0 matters (Bin(N, 1/√N)); then the
// fallback's action 1 at (1, 0) keeps ρ(1) w/2 in state 1 for H − 1 steps.
ExpectedGap bc_on_mm_lower_bound(const ExpectedGapQuery& q) {
  require_at_least(q, "horizon", q.horizon, 1);
  const double p = 1.0 / std::sqrt(static_cast<double>(q.n));
  const double gap = 0.5 * (q.horizon - 1) * p * fallback_deviation(q.options.fallback) *
                     power_of_complement(p, q.n);
  return {gap, gap, true, 0.0,
          "X = #{i : s_0^i = 1} ~ Bin(N, 1/sqrt(N)); gap = (H-1)/sqrt(N) w/2 1{X = 0}"};
}

// bc-lower-bound: ρ over the good states (the bad state has no mass).
Eigen::VectorXd bc_lower_bound_initial(const ExpectedGapQuery& q) {
  Eigen::VectorXd rho(q.states - 1);
  const double denominator = q.n + 1.0;
  rho.setConstant(1.0 / denominator);
  rho(q.states - 2) = (denominator - (q.states - 2)) / denominator;
  return rho;
}

void require_bc_lower_bound(const ExpectedGapQuery& q) {
  require_at_least(q, "states", q.states, 2);
  require_at_least(q, "actions", q.actions, 2);
  require_at_least(q, "horizon", q.horizon, 1);
  require_at_least(q, "n", q.n, q.states - 2);
}

// bc-lower-bound, BC with the uniform fallback: J(π̂) = Σ_t Π_{u≤t} (1 − c m_u),
// c = 1 − 1/A, m_u the missing mass of ρ at step u; the m_u are independent
// with mean μ, so E[gap] = Σ_{k=1}^{H} (1 − (1 − cμ)^k).
ExpectedGap bc_on_bc_lower_bound(const ExpectedGapQuery& q) {
  require_bc_lower_bound(q);
  const double mu = expected_missing_mass(bc_lower_bound_initial(q), q.n);
  const double log_survival = std::log1p(-(1.0 - 1.0 / q.actions) * mu);
  double gap = 0.0;
  for (int k = 1; k <= q.horizon; ++k) gap -= std::expm1(k * log_survival);
  return {gap,
          gap,
          true,
          0.0,
          "per step t the missing mass m_t of rho in the data (independent over t); "
          "gap = H - sum_t prod_{u<=t} (1 - (1 - 1/A) m_u)",
          true};
}

// bc-lower-bound, MM: every optimum plays the expert before the last step; at
// t = H − 1 it may move any of the excess (ρ(s) − n_{H−1}(s)/N)^+ to a bad
// action at no cost, so gap ∈ [0, TV(ρ, p̂_{H−1})].
ExpectedGap mm_on_bc_lower_bound(const ExpectedGapQuery& q) {
  require_bc_lower_bound(q);
  const double upper = 0.5 * expected_l1_error(bc_lower_bound_initial(q), q.n);
  return {0.0, upper, false, 0.0,
          "n_{H-1}(s) ~ Multinomial(N, rho), the last step's counts; "
          "gap in [0, TV(rho, n_{H-1}/N)] over the LP's optimal face"};
}

// re-lower-bound, BC: each unseen (r, t), probability (1 − d_t(r))^N with
// d_t(r) = p(1 − kp)^t, moves d_t(r) w/2 from g to b for H − 1 − t steps.
ExpectedGap bc_on_re_lower_bound(const ExpectedGapQuery& q) {
  require_at_least(q, "states", q.states, 4);
  require_at_least(q, "horizon", q.horizon, 3);
  const int k = q.states - 3;
  const double p = 2.0 / (q.n + 2.0 * k), w = fallback_deviation(q.options.fallback);
  double gap = 0.0;
  for (int t = 0; t + 1 < q.horizon; ++t) {
    const double rare = p * std::pow(1.0 - k * p, t);
    gap += k * power_of_complement(rare, q.n) * rare * 0.5 * w * (q.horizon - 1 - t);
  }
  return {gap, gap, true, 0.0,
          "per rare state and step the indicator that the data never visit it; "
          "gap = sum_{unseen (r,t)} d_t(r) w/2 (H-1-t)"};
}

}  // namespace

std::optional<ExpectedGap> expected_gap(const ExpectedGapQuery& q) {
  require_at_least(q, "n", q.n, 1);
  const bool uniform_fallback = q.options.fallback.fixed_action < 0;
  if (q.instance == "mm-lower-bound") {
    if (q.estimator == Algorithm::mm) return mm_on_mm_lower_bound(q);
    if (q.estimator == Algorithm::bc) return bc_on_mm_lower_bound(q);
  } else if (q.instance == "bc-lower-bound") {
    // A fixed fallback is right or wrong depending on the instance's seeded good actions.
    if (q.estimator == Algorithm::bc && uniform_fallback) return bc_on_bc_lower_bound(q);
    if (q.estimator == Algorithm::mm) return mm_on_bc_lower_bound(q);
  } else if (q.instance == "re-lower-bound") {
    if (q.estimator == Algorithm::bc) return bc_on_re_lower_bound(q);
  }
  return std::nullopt;
}

}  // namespace ilgap
