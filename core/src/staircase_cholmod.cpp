// The only file that knows CHOLMOD (SuiteSparse): the staircase IPM's sparse
// normal equations (staircase_normal.hpp). CHOLMOD is given the flow matrix
// A itself, unsymmetric, and factors A Aᵀ + βI (its A·Aᵀ mode), so the
// per-iteration work is scaling A's values by √θ; the product is never
// formed here.
#include <algorithm>
#include <cmath>
#include <vector>

#include <cholmod.h>
#include <fmt/format.h>

#include "ilgap/errors.hpp"
#include "staircase_normal.hpp"

namespace ilgap::staircase {

using Long = SuiteSparse_long;

struct SparseNormalEquations::Cholmod {
  cholmod_common common;
  cholmod_sparse* flow = nullptr;    // A, values scaled by √θ after factor()
  cholmod_factor* factor = nullptr;  // symbolic after the constructor
  std::vector<double> unscaled;      // A's values
  std::vector<double> diagonal;      // diag(A Θ Aᵀ), for the shifts
  double nonzeros = 0.0;

  Cholmod() { cholmod_l_start(&common); }
  ~Cholmod() {
    cholmod_l_free_factor(&factor, &common);
    cholmod_l_free_sparse(&flow, &common);
    cholmod_l_finish(&common);
  }

  void check(bool ok, const char* what) const {
    if (ok && common.status >= CHOLMOD_OK) return;
    throw SolverError(fmt::format("staircase IPM (sparse): CHOLMOD {} failed ({})", what,
                                  common.status == CHOLMOD_OUT_OF_MEMORY
                                      ? "out of memory"
                                      : fmt::format("status {}", common.status)));
  }
};

namespace {

void configure(cholmod_common& common, SparseOrdering ordering, SparseFactorisation factorisation) {
  common.print = 0;  // failures are reported by status, as SolverError
  common.error_handler = nullptr;
  common.nmethods = 1;
  common.method[0].ordering = ordering == SparseOrdering::amd     ? CHOLMOD_AMD
                              : ordering == SparseOrdering::metis ? CHOLMOD_METIS
                                                                  : CHOLMOD_NESDIS;
  common.postorder = true;
  common.supernodal =
      factorisation == SparseFactorisation::supernodal ? CHOLMOD_SUPERNODAL : CHOLMOD_SIMPLICIAL;
  // LLᵀ in both forms, so that a loss of definiteness is reported, not
  // carried into D.
  common.final_ll = true;
  common.quick_return_if_not_posdef = true;
}

// The flow matrix A of the first `steps` steps: column (t, s, a) has +1 in
// row (t, s) and −P_t(s'|s, a) in rows (t + 1, s') (t + 1 < steps), rows
// ascending as CHOLMOD's sorted flag promises. `values` receives A's values.
cholmod_sparse* flow_matrix(const TabularMDP& mdp, int steps, std::vector<double>& values,
                            cholmod_common& common) {
  const int S = mdp.states(), A = mdp.actions();
  const Long rows = static_cast<Long>(steps) * S, cells = rows * A;
  Long entries = cells;
  for (int t = 0; t + 1 < steps; ++t) entries += static_cast<Long>(mdp.transitions(t).nonzeros());
  cholmod_sparse* flow = cholmod_l_allocate_sparse(
      static_cast<std::size_t>(rows), static_cast<std::size_t>(cells),
      static_cast<std::size_t>(entries), true, true, 0, CHOLMOD_REAL, &common);
  if (!flow) return nullptr;
  auto* p = static_cast<Long*>(flow->p);
  auto* i = static_cast<Long*>(flow->i);
  values.resize(static_cast<std::size_t>(entries));
  std::vector<std::pair<Long, double>> column;
  Long k = 0;
  for (int t = 0; t < steps; ++t)
    for (int s = 0; s < S; ++s)
      for (int a = 0; a < A; ++a) {
        p[(static_cast<Long>(t) * S + s) * A + a] = k;
        column.assign(1, {static_cast<Long>(t) * S + s, 1.0});
        if (t + 1 < steps)
          for (const auto& e : mdp.transitions(t).successors(s, a))
            column.emplace_back(static_cast<Long>(t + 1) * S + e.state, -e.probability);
        std::sort(column.begin() + 1, column.end());
        for (const auto& [row, value] : column) {
          i[k] = row;
          values[static_cast<std::size_t>(k++)] = value;
        }
      }
  p[cells] = k;
  std::copy(values.begin(), values.end(), static_cast<double*>(flow->x));
  return flow;
}

}  // namespace

SparseNormalEquations::SparseNormalEquations(const TabularMDP& mdp, SparseOrdering ordering,
                                             SparseFactorisation factorisation)
    : cholmod_(std::make_unique<Cholmod>()) {
  Cholmod& c = *cholmod_;
  configure(c.common, ordering, factorisation);
  c.flow = flow_matrix(mdp, mdp.horizon(), c.unscaled, c.common);
  c.check(c.flow != nullptr, "allocation of A");
  c.diagonal.resize(c.flow->nrow);
  c.factor = cholmod_l_analyze(c.flow, &c.common);
  c.check(c.factor != nullptr, "analysis of A Aᵀ");
  c.nonzeros = c.common.lnz;
}

double predicted_flop_ratio(const TabularMDP& mdp, int steps) {
  SparseNormalEquations::Cholmod c;
  configure(c.common, SparseOrdering::metis, SparseFactorisation::supernodal);
  steps = std::min(steps, mdp.horizon());
  c.flow = flow_matrix(mdp, steps, c.unscaled, c.common);
  c.check(c.flow != nullptr, "allocation of A");
  c.factor = cholmod_l_analyze(c.flow, &c.common);
  c.check(c.factor != nullptr, "analysis of A Aᵀ");
  // CHOLMOD's fl is Σ_j colcount_j² of L; for the dense blocks column i of
  // block t has S − i + 1 + S entries (S − i + 1 in the last block).
  double dense = 0.0;
  for (int i = 1; i <= mdp.states(); ++i) {
    const double column = mdp.states() - i + 1.0;
    dense += (steps - 1) * (column + mdp.states()) * (column + mdp.states()) + column * column;
  }
  return c.common.fl / dense;
}

SparseNormalEquations::~SparseNormalEquations() = default;

int SparseNormalEquations::factor(const Eigen::VectorXd& theta) {
  Cholmod& c = *cholmod_;
  const auto* p = static_cast<const Long*>(c.flow->p);
  const auto* i = static_cast<const Long*>(c.flow->i);
  auto* x = static_cast<double*>(c.flow->x);
  std::fill(c.diagonal.begin(), c.diagonal.end(), 0.0);
  for (Long col = 0; col < static_cast<Long>(c.flow->ncol); ++col) {
    const double root = std::sqrt(theta[col]);
    for (Long k = p[col]; k < p[col + 1]; ++k) {
      x[k] = root * c.unscaled[static_cast<std::size_t>(k)];
      c.diagonal[static_cast<std::size_t>(i[k])] += x[k] * x[k];
    }
  }
  const double scale = *std::max_element(c.diagonal.begin(), c.diagonal.end());
  for (double shift = 0.0;; shift = shift == 0.0 ? 1e-13 * scale : 100.0 * shift) {
    double beta[2] = {shift, 0.0};
    const int ok = cholmod_l_factorize_p(c.flow, beta, nullptr, 0, c.factor, &c.common);
    c.check(ok != 0, "numeric factorisation");  // not positive definite is a warning
    if (c.common.status == CHOLMOD_OK) return shift == 0.0 ? 0 : 1;
    if (shift > scale)
      throw SolverError("staircase IPM (sparse): the normal equations are not positive definite");
  }
}

void SparseNormalEquations::solve(Eigen::VectorXd& rhs) {
  Cholmod& c = *cholmod_;
  cholmod_dense b{};
  b.nrow = b.d = static_cast<std::size_t>(rhs.size());
  b.ncol = 1;
  b.nzmax = b.nrow;
  b.x = rhs.data();
  b.xtype = CHOLMOD_REAL;
  b.dtype = CHOLMOD_DOUBLE;
  cholmod_dense* solution = cholmod_l_solve(CHOLMOD_A, c.factor, &b, &c.common);
  c.check(solution != nullptr, "solve");
  std::copy_n(static_cast<const double*>(solution->x), rhs.size(), rhs.data());
  cholmod_l_free_dense(&solution, &c.common);
}

double SparseNormalEquations::factor_nonzeros() const { return cholmod_->nonzeros; }

}  // namespace ilgap::staircase
