#pragma once
// A high-probability bound against measured values: how often the value
// exceeds the bound, with Clopper–Pearson's exact interval, and how loose the
// bound is where it holds.

#include <vector>

#include "ilgap/mean.hpp"

namespace ilgap {

struct BoundCheck {
  int trials = 0, violations = 0;  // violations: value > bound
  double fraction = 0;             // violations / trials
  Interval ci;                     // Clopper–Pearson at `level`
  // "Holds" when the fraction is consistent with the bound's failure
  // probability δ: the interval's lower end is at most δ.
  bool holds = true;
  // value / bound over the trials with a positive bound: median and 95th percentile
  // (0 if no trial has one).
  double looseness_median = 0, looseness_p95 = 0;
};

// Throws std::invalid_argument for lists of different lengths or none, δ or
// level outside (0, 1).
BoundCheck check_bound(const std::vector<double>& values, const std::vector<double>& bounds,
                       double delta, double level = 0.95);

}  // namespace ilgap
