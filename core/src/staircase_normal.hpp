#pragma once
// The staircase IPM's normal equations A Θ Aᵀ, behind one interface: the
// dense-block factorisation (staircase_ipm.cpp) and the sparse one, one
// matrix by CHOLMOD (staircase_cholmod.cpp, the only file that knows
// CHOLMOD's API). The flow matrix A (rows t·S + s, columns
// (t·S + s)·A + a, as in staircase_ipm.cpp) is built once and analysed once
// (fill-reducing ordering and symbolic factor of A Aᵀ); each iteration
// scales A's columns by √θ and refactors numerically.

#include <memory>

#include <Eigen/Core>

#include "ilgap/mdp.hpp"
#include "ilgap/staircase_ipm.hpp"

namespace ilgap::staircase {

class NormalFactor {
 public:
  virtual ~NormalFactor() = default;
  // Factors A diag(θ) Aᵀ; returns how many pieces (blocks, or the whole
  // matrix) needed a diagonal shift.
  virtual int factor(const Eigen::VectorXd& theta) = 0;
  // Overwrites rhs with (A diag(θ) Aᵀ)^{−1} rhs by the last factorisation.
  virtual void solve(Eigen::VectorXd& rhs) = 0;
  virtual double factor_nonzeros() const = 0;  // nnz(L)
};

class SparseNormalEquations final : public NormalFactor {
 public:
  SparseNormalEquations(const TabularMDP& mdp, SparseOrdering ordering,
                        SparseFactorisation factorisation);
  ~SparseNormalEquations();
  SparseNormalEquations(const SparseNormalEquations&) = delete;
  SparseNormalEquations& operator=(const SparseNormalEquations&) = delete;

  // Factors A diag(θ) Aᵀ = L Lᵀ. If it is not numerically positive definite
  // it is refactored as A diag(θ) Aᵀ + δ I, δ = 10^{−13}, 10^{−11}, … times
  // its largest diagonal entry (the dense blocks' rule, here for the whole
  // matrix); returns 1 if a shift was needed. Throws SolverError when even δ
  // = that entry fails, or when CHOLMOD runs out of memory.
  int factor(const Eigen::VectorXd& theta) override;
  void solve(Eigen::VectorXd& rhs) override;
  // CHOLMOD's nnz(L) of the symbolic analysis (without the explicit zeros
  // of supernodal amalgamation).
  double factor_nonzeros() const override;

 private:
  friend double predicted_flop_ratio(const TabularMDP& mdp, int steps);
  struct Cholmod;
  std::unique_ptr<Cholmod> cholmod_;
};

// The flops of the sparse factorisation over those of the dense blocks on
// the first `steps` steps of `mdp` (CHOLMOD's symbolic analysis with METIS,
// no numeric work): how much of the S x S blocks the transitions fill in.
double predicted_flop_ratio(const TabularMDP& mdp, int steps);

}  // namespace ilgap::staircase
