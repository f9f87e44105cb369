#pragma once
// The certificate of a TV-matching LP solution (DESIGN.md: "every LP solution
// is certified"), as a free function on a given primal vector, so that a
// solution can be checked - or a corrupted one shown to fail - apart from the
// solver. TvMatchingLp::solve applies the same check to every solve.

#include <span>

#include "ilgap/occupancy.hpp"
#include "ilgap/tv_matching.hpp"

namespace ilgap {

// Column of d_t(s, a) in the TV-matching LP's primal vector (tv_matching.hpp):
// the H·S·A occupancy columns come first, then the slacks w in the same order.
int tv_matching_occupancy_column(const TabularMDP& mdp, int t, int s, int a);

// Reads the policy off `primal` (π_t(a|s) ∝ max(0, d_t(s,a)), `fallback`'s row
// where d_t(s) = 0), evaluates its exact occupancy and its objective
// Σ_t TV(d^π_t, τ_t), and compares it with the claimed optimum `lp_objective`
// (Σ_t TV convention). Returns the solution; `certificate_residual` is the
// relative difference. Throws InputError if `primal` has fewer than H·S·A entries.
TvMatchingSolution certify_tv_matching(const TabularMDP& mdp, const Occupancy& target,
                                       const Policy& fallback, std::span<const double> primal,
                                       double lp_objective);

// certify_tv_matching's residual is within kCertificateTolerance.
inline bool certificate_holds(const TvMatchingSolution& solution) {
  return solution.certificate_residual <= kCertificateTolerance;
}

}  // namespace ilgap
