#pragma once
// Argument checks shared by the bounds sources (private to the library).

#include <cmath>
#include <string_view>

#include <fmt/format.h>
#include <Eigen/Dense>

#include "ilgap/errors.hpp"

namespace ilgap::detail {

// Throws InputError unless every entry is in [0, 1] and they sum to 1 ± 1e-9.
inline void require_distribution(std::string_view where, const Eigen::VectorXd& p) {
  if (p.size() == 0) throw InputError(fmt::format("{}: the distribution is empty", where));
  for (Eigen::Index s = 0; s < p.size(); ++s)
    if (!(p(s) >= 0.0 && p(s) <= 1.0))
      throw InputError(fmt::format("{}: p[{}] = {} is not in [0, 1]", where, s, p(s)));
  if (std::abs(p.sum() - 1.0) > 1e-9)
    throw InputError(fmt::format("{}: the probabilities sum to {}, not 1", where, p.sum()));
}

inline void require_count(std::string_view where, std::string_view name, long long value,
                          long long minimum) {
  if (value < minimum)
    throw InputError(fmt::format("{}: {} = {} must be at least {}", where, name, value, minimum));
}

}  // namespace ilgap::detail
