// Paired differences and the power of the paired t-test (paired.hpp).
#include "ilgap/paired.hpp"

#include <cmath>
#include <stdexcept>

#include <fmt/format.h>
#include <boost/math/distributions/non_central_t.hpp>
#include <boost/math/distributions/normal.hpp>
#include <boost/math/distributions/students_t.hpp>
#include <boost/math/tools/roots.hpp>

namespace ilgap {

namespace {

void check_probability(const char* what, double p) {
  if (!(p > 0.0 && p < 1.0))
    throw std::invalid_argument(fmt::format("{}: {} is not in (0, 1)", what, p));
}

void check_test(const char* what, double sd, int pairs, double alpha, double power) {
  if (pairs < 2) throw std::invalid_argument(fmt::format("{}: {} pairs (need 2)", what, pairs));
  if (!(sd >= 0.0) || !std::isfinite(sd))
    throw std::invalid_argument(fmt::format("{}: sd {} is not finite and ≥ 0", what, sd));
  check_probability(what, alpha);
  check_probability(what, power);
}

}  // namespace

PairedDifference paired_difference(const std::vector<double>& a, const std::vector<double>& b,
                                   double level) {
  if (a.size() != b.size())
    throw std::invalid_argument(
        fmt::format("paired_difference: lists of {} and {} values", a.size(), b.size()));
  if (a.empty()) throw std::invalid_argument("paired_difference: no pairs");
  std::vector<double> d(a.size());
  for (std::size_t i = 0; i < a.size(); ++i) d[i] = a[i] - b[i];
  return student_t_mean(d, level);
}

PairedDifference student_t_mean(const std::vector<double>& values, double level) {
  if (values.empty()) throw std::invalid_argument("student_t_mean: no values");
  check_probability("student_t_mean: level", level);
  const MeanEstimate m = mean_with_ci(values, level);
  PairedDifference out;
  out.pairs = static_cast<int>(values.size());
  out.mean = m.mean;
  out.sd = m.sd;
  out.se = m.sd / std::sqrt(static_cast<double>(values.size()));
  out.df = out.pairs - 1;
  out.ci = paired_interval(out, level);
  return out;
}

std::optional<Interval> paired_interval(const PairedDifference& d, double level) {
  check_probability("paired_interval: level", level);
  if (d.df < 1) return std::nullopt;
  const double t =
      boost::math::quantile(boost::math::students_t(d.df), (1.0 + level) / 2.0);
  return Interval{d.mean - t * d.se, d.mean + t * d.se};
}

double paired_t_power(double effect, double sd, int pairs, double alpha) {
  check_test("paired_t_power", sd, pairs, alpha, 0.5);
  if (!(sd > 0.0)) throw std::invalid_argument("paired_t_power: sd must be > 0");
  const double df = pairs - 1;
  const double critical = boost::math::quantile(boost::math::students_t(df), 1.0 - alpha / 2.0);
  const double noncentrality = effect * std::sqrt(static_cast<double>(pairs)) / sd;
  // Far out Boost's series fail (a near-zero sd of identical returns); there
  // T' = (Z + λ)/√(χ²/df) stays below the critical value only if Z < −40 or
  // √(χ²/df) > 1000, each of probability 0 in double precision: the power is 1.
  if (std::abs(noncentrality) > 1000.0 * critical + 40.0) return 1.0;
  const boost::math::non_central_t shifted(df, noncentrality);
  return boost::math::cdf(boost::math::complement(shifted, critical)) +
         boost::math::cdf(shifted, -critical);
}

double normal_minimum_detectable_effect(double sd, int pairs, double alpha, double power) {
  check_test("normal_minimum_detectable_effect", sd, pairs, alpha, power);
  const boost::math::normal z;
  return (boost::math::quantile(z, 1.0 - alpha / 2.0) + boost::math::quantile(z, power)) * sd /
         std::sqrt(static_cast<double>(pairs));
}

// The power rises with the effect from alpha at 0: bracket the root by
// doubling from the normal approximation, then TOMS 748 to 1e-10 relative.
double minimum_detectable_effect(double sd, int pairs, double alpha, double power) {
  check_test("minimum_detectable_effect", sd, pairs, alpha, power);
  if (sd == 0.0) return 0.0;
  const auto gap = [&](double effect) { return paired_t_power(effect, sd, pairs, alpha) - power; };
  double high = normal_minimum_detectable_effect(sd, pairs, alpha, power);
  while (gap(high) < 0) high *= 2;
  std::uintmax_t iterations = 200;
  const auto [low_end, high_end] = boost::math::tools::toms748_solve(
      gap, 0.0, high, boost::math::tools::eps_tolerance<double>(34), iterations);
  return (low_end + high_end) / 2;
}

// The power rises with n: double until it suffices, then bisect.
std::optional<int> pairs_needed(double effect, double sd, double alpha, double power,
                                int max_pairs) {
  check_test("pairs_needed", sd, 2, alpha, power);
  if (!(effect > 0.0)) throw std::invalid_argument("pairs_needed: effect must be > 0");
  if (sd == 0.0) return 2;
  const auto enough = [&](int n) { return paired_t_power(effect, sd, n, alpha) >= power; };
  int low = 1, high = 2;  // enough(high) is tested; low never suffices (n = 1 has no test)
  while (!enough(high)) {
    if (high >= max_pairs) return std::nullopt;
    low = high;
    high = std::min(2 * high, max_pairs);
  }
  while (high - low > 1) {
    const int mid = low + (high - low) / 2;
    (enough(mid) ? high : low) = mid;
  }
  return high;
}

}  // namespace ilgap
