// Sample statistics (mean.hpp).
#include "ilgap/mean.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <stdexcept>

#include <fmt/format.h>
#include <boost/math/distributions/beta.hpp>
#include <boost/math/distributions/normal.hpp>

namespace ilgap {
double sample_mean(const std::vector<double>& values) {
  return std::accumulate(values.begin(), values.end(), 0.0) / static_cast<double>(values.size());
}

double sample_quantile(std::vector<double> values, double q) {
  if (values.empty()) throw std::invalid_argument("sample_quantile: no values");
  std::sort(values.begin(), values.end());
  const double position = q * static_cast<double>(values.size() - 1);
  const auto below = static_cast<std::size_t>(std::floor(position));
  const std::size_t above = std::min(below + 1, values.size() - 1);
  const double weight = position - static_cast<double>(below);
  return values[below] + weight * (values[above] - values[below]);
}

// [B(α/2; k, n − k + 1), B(1 − α/2; k + 1, n − k)], α = 1 − level, with the
// ends 0 at k = 0 and 1 at k = n.
Interval clopper_pearson(int k, int n, double level) {
  if (n < 1 || k < 0 || k > n || !(level > 0.0 && level < 1.0))
    throw std::invalid_argument(
        fmt::format("clopper_pearson: k = {}, n = {}, level = {}", k, n, level));
  const double alpha = 1.0 - level;
  Interval ci{0.0, 1.0};
  if (k > 0) ci.lower = boost::math::quantile(boost::math::beta_distribution<>(k, n - k + 1), alpha / 2);
  if (k < n)
    ci.upper = boost::math::quantile(boost::math::beta_distribution<>(k + 1, n - k), 1 - alpha / 2);
  return ci;
}

// Normal approximation: mean ± z·sd/√n with z the (1+level)/2 normal quantile
// and sd the sample standard deviation (n − 1); one value gives a zero-width
// interval.
MeanEstimate mean_with_ci(const std::vector<double>& values, double level) {
  if (values.empty()) throw std::invalid_argument("mean_with_ci: no values");
  if (!(level > 0.0 && level < 1.0))
    throw std::invalid_argument(fmt::format("mean_with_ci: level {} is not in (0, 1)", level));
  const double mean = sample_mean(values);
  const auto n = static_cast<double>(values.size());
  double squares = 0.0;
  for (const double v : values) squares += (v - mean) * (v - mean);
  const double sd = values.size() > 1 ? std::sqrt(squares / (n - 1.0)) : 0.0;
  const double z = boost::math::quantile(boost::math::normal(), (1.0 + level) / 2.0);
  const double half_width = z * sd / std::sqrt(n);
  return {mean, sd, {mean - half_width, mean + half_width}};
}

double pearson_correlation(const std::vector<double>& a, const std::vector<double>& b) {
  if (a.size() != b.size())
    throw std::invalid_argument(
        fmt::format("pearson_correlation: lists of {} and {} values", a.size(), b.size()));
  const double ma = sample_mean(a), mb = sample_mean(b);
  double sab = 0, saa = 0, sbb = 0;
  for (std::size_t i = 0; i < a.size(); ++i) {
    sab += (a[i] - ma) * (b[i] - mb);
    saa += (a[i] - ma) * (a[i] - ma);
    sbb += (b[i] - mb) * (b[i] - mb);
  }
  return saa > 0 && sbb > 0 ? sab / std::sqrt(saa * sbb) : 0.0;
}

}  // namespace ilgap
