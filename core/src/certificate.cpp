#include "ilgap/certificate.hpp"

#include <algorithm>
#include <cmath>

#include <fmt/format.h>

#include "ilgap/errors.hpp"

namespace ilgap {

int tv_matching_occupancy_column(const TabularMDP& mdp, int t, int s, int a) {
  return (t * mdp.states() + s) * mdp.actions() + a;
}

TvMatchingSolution certify_tv_matching(const TabularMDP& mdp, const Occupancy& target,
                                       const Policy& fallback, std::span<const double> primal,
                                       double lp_objective) {
  const int H = mdp.horizon(), S = mdp.states(), A = mdp.actions();
  const auto cells =
      static_cast<std::size_t>(H) * static_cast<std::size_t>(S) * static_cast<std::size_t>(A);
  if (primal.size() < cells)
    throw InputError(
        fmt::format("certificate: the primal vector has {} entries, expected at "
                    "least H x S x A = {}",
                    primal.size(), cells));
  TvMatchingSolution solution;
  solution.lp_objective = lp_objective;
  solution.policy = Policy(H, S, A);
  const auto mass_at = [&](int t, int s, int a) {
    return std::max(0.0,
                    primal[static_cast<std::size_t>(tv_matching_occupancy_column(mdp, t, s, a))]);
  };
  for (int t = 0; t < H; ++t)
    for (int s = 0; s < S; ++s) {
      double mass = 0.0;
      for (int a = 0; a < A; ++a) mass += mass_at(t, s, a);
      for (int a = 0; a < A; ++a)
        solution.policy(t, s, a) = mass > 0.0 ? mass_at(t, s, a) / mass : fallback(t, s, a);
    }
  solution.occupancy = occupancy(mdp, solution.policy);
  solution.objective = summed_total_variation(solution.occupancy, target);
  solution.certificate_residual =
      std::abs(solution.objective - lp_objective) / std::max(1.0, std::abs(lp_objective));
  return solution;
}

}  // namespace ilgap
