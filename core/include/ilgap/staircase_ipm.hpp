#pragma once
// A primal–dual interior-point solver for the capped-split TV-matching LP
// (tv_matching.hpp) that exploits its time staircase: the flow rows of step t
// touch only d_{t−1} and d_t, so the normal equations A Θ Aᵀ are block
// tridiagonal in t with S x S blocks, and one dense Cholesky factorisation per
// step (H·S³ work, H·S² memory) replaces a general sparse one.
//
// With NormalEquations::sparse the same normal equations are instead one
// sparse matrix factored by CHOLMOD with a fill-reducing ordering (symbolic
// analysis once per solve, numeric factorisation per iteration); the
// iteration and the certificate are the same.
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

// How the normal equations A Θ Aᵀ are factored: as H dense S x S blocks
// (H·S³ work, H·S² memory), or as one sparse matrix by CHOLMOD.
enum class NormalEquations { dense_blocks, sparse };
// CHOLMOD's fill-reducing orderings of A Aᵀ: approximate minimum degree, METIS
// nested dissection, and CHOLMOD's own nested dissection (METIS bisection
// with constrained minimum degree on the parts).
enum class SparseOrdering { amd, metis, nested_dissection };
enum class SparseFactorisation { supernodal, simplicial };

struct StaircaseIpmOptions {
  int max_iterations = 200;
  // The certificate is tried once the primal residual and the dual one
  // (relative to each cell's terms) are below this and the iterate's
  // relative duality gap below ½ kCertificateTolerance.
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
  NormalEquations normal_equations = NormalEquations::dense_blocks;
  // The sparse path's ordering and factorisation (docs/performance.md
  // compares them).
  SparseOrdering ordering = SparseOrdering::amd;
  SparseFactorisation factorisation = SparseFactorisation::supernodal;
};

struct StaircaseIpmSolution {
  // policy, its exact occupancy and objective (the upper bound), the IPM's
  // primal objective as lp_objective, iterations and seconds; its
  // certificate_residual is relative_gap.
  TvMatchingSolution solution;
  double lower_bound = 0.0;   // ½(min_π ⟨f, d^π⟩ − ⟨f, τ⟩), exact
  double relative_gap = 0.0;  // (objective − lower_bound) / max(1, objective)
  // Dense blocks: Cholesky blocks that needed a diagonal shift; sparse: whole
  // factorisations that did.
  int regularised_blocks = 0;
  std::string kernels;  // the dense kernels' ISA: baseline, avx2 or avx512 (dense path)
  // nnz(L) of the normal equations' Cholesky factor: the stored blocks
  // (H·S(S+1)/2 + (H−1)·S²) on the dense path, CHOLMOD's count on the sparse.
  double factor_nonzeros = 0.0;
};

// Solves min_π Σ_t TV(d_t^π, τ_t) on `mdp`. `fallback` gives the policy's rows
// where d_t(s) = 0. Throws InputError on a target of the wrong shape or with a
// negative or non-finite entry, SolverError when the bounds do not meet within
// max_iterations.
StaircaseIpmSolution solve_tv_matching_staircase(const TabularMDP& mdp, const Occupancy& target,
                                                 const Policy& fallback,
                                                 const StaircaseIpmOptions& options = {});

// The exact TV-matching solvers: CLP (an optimal vertex, tv_matching.hpp) or
// the staircase IPM with either normal equations.
enum class LpSolverKind { clp, staircase_dense_blocks, staircase_sparse };
// "clp", "staircase-ipm", "staircase-ipm-sparse" (the names of ilgap solve's
// --lp-solver).
std::string to_string(LpSolverKind kind);

// The size rule of `ilgap solve --lp-solver auto`, from the crossovers
// measured in docs/performance.md: CLP (an exact vertex) while the LP has at
// most kClpCells occupancy columns H·S·A, where its simplex takes < 0.1 s;
// beyond, the staircase IPM (20–50× faster than CLP there). Its sparse
// normal equations are chosen when CHOLMOD's symbolic analysis of the first
// kPredictionSteps steps counts fewer than kSparseFlopRatio of the dense
// blocks' Cholesky flops: the sparse factorisation runs about 15× fewer
// flops per second than the dense blocks' vectorised kernels, so it pays
// only where the transitions are local (chains, rings, grids). Random
// transitions fill the blocks in whatever their number of successors, and
// keep the dense blocks.
inline constexpr double kClpCells = 1000;
inline constexpr int kPredictionSteps = 100;
inline constexpr double kSparseFlopRatio = 0.07;
LpSolverKind choose_lp_solver(const TabularMDP& mdp);

}  // namespace ilgap
