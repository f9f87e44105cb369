#pragma once
// The TV-matching LP over the occupancy polytope (paper eq. altobj):
//   min_π Σ_t TV(d_t^π, τ_t)
// with d ≥ 0, Σ_a d_0(s,a) = ρ(s) and flow conservation under P_t. Since d_t
// sums to 1, Σ_{s,a} |d − τ| = (1 − Σ τ_t) + 2 Σ (τ − d)^+, so with slacks
// w ≥ 0, w + d ≥ τ the objective is Σ_t ½(1 − Σ τ_t) + Σ w: one row per
// (t, s, a) and only the right-hand sides depend on the target.

#include "ilgap/lp.hpp"
#include "ilgap/mdp.hpp"
#include "ilgap/occupancy.hpp"

namespace ilgap {

struct TvMatchingSolution {
  Policy policy;            // read off the optimal occupancy
  Occupancy occupancy;      // the exact occupancy of `policy`
  double lp_objective = 0;  // the LP optimum, Σ_t TV convention
  double objective = 0;     // Σ_t TV(occupancy_t, τ_t), re-evaluated exactly
  double certificate_residual = 0;  // |objective − lp_objective| / max(1, lp_objective)
  double lp_seconds = 0;
  int lp_iterations = 0;
};

// Relative tolerance of the certificate.
inline constexpr double kCertificateTolerance = 1e-9;

// Keeps one LP model per instance; solve() changes only the right-hand side.
class TvMatchingLp {
 public:
  // `algorithm` chooses the cold solves' algorithm (docs/performance.md).
  explicit TvMatchingLp(const TabularMDP& mdp, LpAlgorithm algorithm = LpAlgorithm::automatic);
  // π_t(a|s) ∝ d_t(s,a) where d_t(s) > 0, else `fallback`'s row. Throws
  // SolverError on a non-optimal status or a failed certificate.
  TvMatchingSolution solve(const Occupancy& target, const Policy& fallback);

 private:
  // Reads the policy off an LP solution and re-evaluates it exactly.
  TvMatchingSolution certify(const LpSolution& lp, const Occupancy& target, const Policy& fallback,
                             double constant) const;
  const TabularMDP* mdp_;
  LinearProgram lp_;
  int first_cover_row_ = 0;  // rows of w + d ≥ τ start here, ordered (t, s, a)
};

}  // namespace ilgap
