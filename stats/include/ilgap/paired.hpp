#pragma once
// Paired differences (the same seed seen by two estimators) with Student-t
// confidence intervals, and the power of the two-sided paired t-test: the
// minimum detectable effect at a given number of pairs and the number of
// pairs needed for a given effect (noncentral t, Boost.Math).

#include <optional>
#include <vector>

#include "ilgap/mean.hpp"

namespace ilgap {

// The mean of d_i = a_i − b_i over n pairs, its sample standard deviation
// (n − 1), standard error sd/√n and the Student-t interval
// mean ± t_{(1+level)/2, n−1}·se. With one pair there is no interval
// (df = 0, `ci` empty).
struct PairedDifference {
  int pairs = 0;
  double mean = 0, sd = 0, se = 0;
  int df = 0;
  std::optional<Interval> ci;
};
// Throws std::invalid_argument for lists of different lengths, no pairs or a
// level outside (0, 1).
PairedDifference paired_difference(const std::vector<double>& a, const std::vector<double>& b,
                                   double level = 0.95);
// The same for one sample (the differences themselves): its mean with the
// Student-t interval (e.g. a band over seeds). Throws as above.
PairedDifference student_t_mean(const std::vector<double>& values, double level = 0.95);
// The same interval at another level, for simultaneous (Bonferroni) intervals.
std::optional<Interval> paired_interval(const PairedDifference& d, double level);

// Power of the two-sided level-alpha paired t-test with n ≥ 2 pairs against a
// true mean difference `effect` when the differences' sd is `sd` > 0:
// P(|T'| > t_{1−α/2, n−1}), T' noncentral t with n − 1 degrees of freedom and
// noncentrality effect·√n/sd.
double paired_t_power(double effect, double sd, int pairs, double alpha = 0.05);

// The smallest |effect| the test detects with probability `power` at n ≥ 2
// pairs (the root of paired_t_power = power); 0 when sd = 0.
double minimum_detectable_effect(double sd, int pairs, double alpha = 0.05, double power = 0.8);
// The normal approximation of the same: (z_{1−α/2} + z_power)·sd/√n.
double normal_minimum_detectable_effect(double sd, int pairs, double alpha = 0.05,
                                        double power = 0.8);

// The smallest n ≥ 2 whose paired t-test detects `effect` > 0 with
// probability `power` (2 when sd = 0); none if more than `max_pairs` are needed.
std::optional<int> pairs_needed(double effect, double sd, double alpha = 0.05,
                                double power = 0.8, int max_pairs = 1000000);

}  // namespace ilgap
