#pragma once
// Sample statistics of a list of values: the mean with a normal-approximation
// confidence interval, quantiles, a proportion's exact interval, and
// Pearson's correlation of two lists.

#include <vector>

namespace ilgap {

struct Interval {
  double lower = 0, upper = 0;
};

// The values' sum, in order, over their count (NaN for none).
double sample_mean(const std::vector<double>& values);

// Mean, sample standard deviation (n − 1; 0 for one value) and a
// normal-approximation confidence interval of one cell's samples.
struct MeanEstimate {
  double mean = 0;
  double sd = 0;
  Interval ci;
};
// mean ± z·sd/√n with z the (1+level)/2 normal quantile. Throws
// std::invalid_argument for no values or a level outside (0, 1).
MeanEstimate mean_with_ci(const std::vector<double>& values, double level = 0.95);

// The q-quantile of the values (0 ≤ q ≤ 1), interpolating linearly between
// order statistics (Hyndman–Fan type 7). Throws std::invalid_argument for no values.
double sample_quantile(std::vector<double> values, double q);

// Clopper–Pearson's exact interval for a binomial proportion: k of n trials
// (0 ≤ k ≤ n, n ≥ 1) at `level`, from Beta quantiles. Throws std::invalid_argument otherwise.
Interval clopper_pearson(int k, int n, double level = 0.95);

// Pearson's correlation of two lists of one length; 0 when either is constant
// or empty (the correlation is undefined). Throws std::invalid_argument for
// lists of different lengths.
double pearson_correlation(const std::vector<double>& a, const std::vector<double>& b);

}  // namespace ilgap
