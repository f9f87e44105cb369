#pragma once
// A primal–dual interior-point solver for the capped-split TV-matching LP
// (tv_matching.hpp) that exploits its time staircase: the flow rows of step t
// touch only d_{t−1} and d_t, so the normal equations A Θ Aᵀ are block
// tridiagonal in t with S x S blocks, and one dense Cholesky factorisation per
// step (H·S³ work, H·S² memory) replaces a general sparse one.
//
// Mehrotra's predictor–corrector on
//   min −Σ u   s.t.  A (x + u) = b,  x ≥ 0,  0 ≤ u ≤ τ (on the support of τ).
// The result is not a vertex, so it is certified by bounds rather than by a
// basis: the policy read off d = x + u is re-evaluated exactly (its objective
// is an upper bound on the optimum), and the discriminator f = 1 − 2·clamp(q)
// built from the duals q = −Aᵀy gives the weak-duality lower bound
// ½(min_π ⟨f, d^π⟩ − ⟨f, τ⟩), computed exactly by backward induction. The
// solve succeeds when the two bounds agree to kCertificateTolerance.

#include <string>

#include "ilgap/mdp.hpp"
#include "ilgap/occupancy.hpp"
#include "ilgap/tv_matching.hpp"

namespace ilgap {

struct StaircaseIpmOptions {
  int max_iterations = 200;
  // The certificate is tried once the primal and dual residuals are below
  // this and the iterate's relative duality gap below ½ kCertificateTolerance.
  double tolerance = 1e-9;
  // Gondzio centrality correctors per iteration. Each costs one more solve
  // with the iteration's factorisation and is kept only if it lengthens the
  // step; at S = 100 the iterations they save cost more than they gain
  // (docs/performance.md), so none by default.
  int correctors = 0;
  // The dense kernels: "" for the widest instruction set this CPU runs, or
  // "baseline", "avx2", "avx512" (the results agree to the certificate, not
  // bit for bit).
  std::string kernels = {};
};

struct StaircaseIpmSolution {
  // policy, its exact occupancy and objective (the upper bound), the IPM's
  // primal objective as lp_objective, iterations and seconds; its
  // certificate_residual is relative_gap.
  TvMatchingSolution solution;
  double lower_bound = 0.0;    // ½(min_π ⟨f, d^π⟩ − ⟨f, τ⟩), exact
  double relative_gap = 0.0;   // (objective − lower_bound) / max(1, objective)
  int regularised_blocks = 0;  // Cholesky blocks that needed a diagonal shift
  std::string kernels;         // the dense kernels' ISA: baseline, avx2 or avx512
};

// Solves min_π Σ_t TV(d_t^π, τ_t) on `mdp`. `fallback` gives the policy's rows
// where d_t(s) = 0. Throws InputError on a target of the wrong shape or with a
// negative or non-finite entry, SolverError when the bounds do not meet within
// max_iterations.
StaircaseIpmSolution solve_tv_matching_staircase(const TabularMDP& mdp, const Occupancy& target,
                                                 const Policy& fallback,
                                                 const StaircaseIpmOptions& options = {});

}  // namespace ilgap
