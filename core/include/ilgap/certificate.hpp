#pragma once
// The certificate of a TV-matching LP solution (docs/conventions.md: "every LP solution
// is certified"), as a free function on a given primal vector, so that a
// solution can be checked - or a corrupted one shown to fail - apart from the
// solver. TvMatchingLp::solve applies the same check to every solve.

#include <span>
#include <string_view>

#include <fmt/format.h>

#include "ilgap/errors.hpp"
#include "ilgap/lp.hpp"
#include "ilgap/occupancy.hpp"
#include "ilgap/tv_matching.hpp"

namespace ilgap {

// Index of d_t(s, a) in the occupancy vector certify_tv_matching reads: the
// H·S·A occupancies in (t, s, a) order, as the LP's first columns (any further
// entries, such as the cover rows' slacks w, are ignored).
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

// Solves `lp` warm and certifies the result; a warm re-solve may end at a
// vertex whose small primal residuals fail the certificate (or with a
// non-optimal status), and is then repeated from scratch, and if postsolve's
// residuals still fail it, from scratch without presolve. `certify` maps an
// LpSolution to a solution with certificate_residual, objective, lp_objective
// and lp_seconds. Throws SolverError naming `what` when every attempt fails.
template <typename Certify>
auto solve_certified(LinearProgram& lp, Certify certify, std::string_view what) {
  const LpSolution warm = lp.solve();
  if (warm.status == LpStatus::optimal) {
    auto solution = certify(warm);
    if (solution.certificate_residual <= kCertificateTolerance) return solution;
  }
  const LpSolution cold = lp.solve_cold();
  auto solution = certify(cold);
  solution.lp_seconds += warm.seconds;
  if (solution.certificate_residual <= kCertificateTolerance) return solution;
  solution = certify(lp.solve_cold(false));
  solution.lp_seconds += warm.seconds + cold.seconds;
  if (!(solution.certificate_residual <= kCertificateTolerance))
    throw SolverError(fmt::format(
        "{}: certificate failed, the extracted policy's objective {:.17g} differs from the LP "
        "optimum {:.17g} (relative residual {:.3g} > {:g})",
        what, solution.objective, solution.lp_objective, solution.certificate_residual,
        kCertificateTolerance));
  return solution;
}

}  // namespace ilgap
