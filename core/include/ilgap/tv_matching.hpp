#pragma once
// The TV-matching LP over the occupancy polytope (paper eq. altobj):
//   min_π Σ_t TV(d_t^π, τ_t)
// with d ≥ 0, Σ_a d_0(s,a) = ρ(s) and flow conservation under P_t. Since d_t
// sums to 1, TV(d_t, τ_t) = ½(1 − Σ τ_t) + Σ_{s,a} (τ − d)^+. Two exact forms
// of the (τ − d)^+ terms (docs/performance.md):
// - cover rows: slacks w ≥ 0 and a row w + d ≥ τ per (t, s, a), cost Σ w. The
//   default: the sweeps' recorded results are its optimal vertices.
// - capped split: on the support of τ, d = x + u with 0 ≤ u ≤ τ and cost −1
//   on u, since (τ − d)^+ = τ − min(d, τ) and an optimum has u = min(d, τ);
//   off the support d = x alone, since (τ − d)^+ = 0 there for every d ≥ 0.
//   H·S rows instead of H·S·(1 + A), the target only in column bounds; the
//   same optimum, but on degenerate ties possibly another optimal vertex.

#include <string_view>
#include <vector>

#include "ilgap/lp.hpp"
#include "ilgap/mdp.hpp"
#include "ilgap/occupancy.hpp"

namespace ilgap {

enum class TvMatchingForm { cover_rows, capped_split };
std::string to_string(TvMatchingForm form);

struct TvMatchingSolution {
  Policy policy;                    // read off the optimal occupancy
  Occupancy occupancy;              // the exact occupancy of `policy`
  double lp_objective = 0;          // the LP optimum, Σ_t TV convention
  double objective = 0;             // Σ_t TV(occupancy_t, τ_t), re-evaluated exactly
  double certificate_residual = 0;  // |objective − lp_objective| / max(1, lp_objective)
  double lp_seconds = 0;
  int lp_iterations = 0;
};

// Throws InputError, naming `solver` and both shapes, unless `target` is
// H x S x A like `mdp`.
void require_target_shape(const TabularMDP& mdp, const Occupancy& target, std::string_view solver);

// Relative tolerance of the certificate.
inline constexpr double kCertificateTolerance = 1e-9;

// Keeps one LP model per instance; solve() changes bounds only (the capped
// split also adds the u columns of cells new to the support), so later solves
// warm-start from the previous basis.
class TvMatchingLp {
 public:
  // `algorithm` chooses the cold solves' algorithm, `warm` the simplex of the
  // re-solves after the first (docs/performance.md).
  explicit TvMatchingLp(const TabularMDP& mdp, LpAlgorithm algorithm = LpAlgorithm::automatic,
                        TvMatchingForm form = TvMatchingForm::cover_rows,
                        WarmAlgorithm warm = WarmAlgorithm::dual);
  // π_t(a|s) ∝ d_t(s,a) where d_t(s) > 0, else `fallback`'s row. Throws
  // SolverError on a non-optimal status or a failed certificate.
  TvMatchingSolution solve(const Occupancy& target, const Policy& fallback);

  // The least and greatest value J(π) over the optimal set of `target`'s TV
  // matching (an LP face, where optima are not unique): after solve(), two
  // solves on the face Σ w ≤ optimum (1 + 10⁻¹²), within CLP's primal
  // tolerance) with J as the objective, each end certified like an optimum.
  // Cover-rows form only (throws std::logic_error otherwise); leaves the
  // model's objective as it was, with one more row that no longer binds.
  struct ValueRange {
    TvMatchingSolution optimum;  // solve()'s
    double lowest = 0.0, highest = 0.0;
  };
  ValueRange optimal_value_range(const Occupancy& target, const Policy& fallback);

 private:
  // Reads the policy off an LP solution and re-evaluates it exactly.
  TvMatchingSolution certify(const LpSolution& lp, const Occupancy& target, const Policy& fallback,
                             double constant) const;
  // Sets the bounds (and adds the u columns) of `target`; returns the
  // objective's constant.
  double set_target(const Occupancy& target);
  // Adds u for cell (t, s, a): the same entries as its column x.
  int add_capped_column(int t, int s, int a, double cap);
  const TabularMDP* mdp_;
  TvMatchingForm form_;
  LinearProgram lp_;
  int first_cover_row_ = 0;         // cover rows: w + d ≥ τ from here, ordered (t, s, a)
  std::vector<int> capped_column_;  // capped split: column of u per (t, s, a), −1 where absent
};

}  // namespace ilgap
