#include "ilgap/bound_check.hpp"

#include <stdexcept>

#include <fmt/format.h>

namespace ilgap {

BoundCheck check_bound(const std::vector<double>& values, const std::vector<double>& bounds,
                       double delta, double level) {
  if (values.size() != bounds.size() || values.empty())
    throw std::invalid_argument(fmt::format("check_bound: {} values and {} bounds", values.size(),
                                            bounds.size()));
  if (!(delta > 0.0 && delta < 1.0))
    throw std::invalid_argument(fmt::format("check_bound: delta {} is not in (0, 1)", delta));
  BoundCheck check;
  check.trials = static_cast<int>(values.size());
  std::vector<double> ratios;
  for (std::size_t i = 0; i < values.size(); ++i) {
    check.violations += values[i] > bounds[i];
    if (bounds[i] > 0.0) ratios.push_back(values[i] / bounds[i]);
  }
  check.fraction = static_cast<double>(check.violations) / check.trials;
  check.ci = clopper_pearson(check.violations, check.trials, level);
  check.holds = check.ci.lower <= delta;
  if (!ratios.empty()) {
    check.looseness_median = sample_quantile(ratios, 0.5);
    check.looseness_p95 = sample_quantile(ratios, 0.95);
  }
  return check;
}

}  // namespace ilgap
