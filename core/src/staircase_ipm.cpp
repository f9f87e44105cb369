#include "ilgap/staircase_ipm.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <memory>
#include <span>
#include <vector>

#include <fmt/format.h>

#include "ilgap/certificate.hpp"
#include "ilgap/errors.hpp"
#include "staircase_kernels.hpp"
#include "staircase_normal.hpp"

namespace ilgap {
namespace {

using Eigen::MatrixXd;
using Eigen::VectorXd;
using Index = Eigen::Index;

// The flow constraints A d = b of the occupancy polytope, with rows
// r = t·S + s and columns c = r·A + a (a row's cells are contiguous; the
// order of tv_matching_occupancy_column, which certify_tv_matching reads):
//   (A d)_{t,s} = Σ_a d_t(s,a) − Σ_{s0,a0} P_{t−1}(s|s0,a0) d_{t−1}(s0,a0).
class Staircase {
 public:
  explicit Staircase(const TabularMDP& mdp)
      : mdp_(mdp), H_(mdp.horizon()), S_(mdp.states()), A_(mdp.actions()) {}

  void multiply(const VectorXd& d, VectorXd& out) const {
    out.setZero(static_cast<Index>(H_) * S_);
    for (int t = 0; t < H_; ++t)
      for_each_cell(t, [&](Index row, Index c, std::span<const Successor> next, Index next_row) {
        out[row] += d[c];
        for (const auto& e : next) out[next_row + e.state] -= e.probability * d[c];
      });
  }

  void multiply_transposed(const VectorXd& y, VectorXd& out) const {
    out.resize(static_cast<Index>(H_) * S_ * A_);
    for (int t = 0; t < H_; ++t)
      for_each_cell(t, [&](Index row, Index c, std::span<const Successor> next, Index next_row) {
        double value = y[row];
        for (const auto& e : next) value -= e.probability * y[next_row + e.state];
        out[c] = value;
      });
  }

  // Visits step t's cells with their row, their successors under P_t (none at
  // t = H − 1) and the first row of step t + 1.
  template <typename Visit>
  void for_each_cell(int t, Visit visit) const {
    const Index next_row = static_cast<Index>(t + 1) * S_;
    for (int s = 0; s < S_; ++s) {
      const Index row = static_cast<Index>(t) * S_ + s;
      for (int a = 0; a < A_; ++a)
        visit(row, row * A_ + a,
              t + 1 < H_ ? mdp_.transitions(t).successors(s, a) : std::span<const Successor>{},
              next_row);
    }
  }

 private:
  const TabularMDP& mdp_;
  int H_, S_, A_;
};

// The block-tridiagonal Cholesky factor of A diag(θ) Aᵀ: the flow rows of
// step t touch only d_{t−1} and d_t.
class DenseBlocks final : public staircase::NormalFactor {
 public:
  DenseBlocks(const TabularMDP& mdp, const staircase::BlockKernels& kernels)
      : staircase_(mdp),
        kernels_(kernels),
        H_(mdp.horizon()),
        S_(mdp.states()),
        A_(mdp.actions()),
        diagonal_(static_cast<std::size_t>(H_), MatrixXd(S_, S_)),
        below_(static_cast<std::size_t>(H_), MatrixXd(S_, S_)),
        scratch_(S_, S_) {
    // Per cell with k successors the outer product costs k(k + 1)/2 scalar
    // updates; the product Gᵀ G costs S·A·S(S + 1)/2 multiply-adds in the
    // vectorised kernel, kGramSpeedup times faster each (measured,
    // docs/performance.md). Dense transitions take the product.
    constexpr double kGramSpeedup = 16.0;
    const double product = static_cast<double>(S_) * A_ * S_ * (S_ + 1) / 2.0;
    for (int t = 0; t + 1 < H_; ++t) {
      const auto offsets = mdp.transitions(t).row_offsets();
      double pairs = 0.0;
      for (std::size_t r = 0; r + 1 < offsets.size(); ++r) {
        const auto k = static_cast<double>(offsets[r + 1] - offsets[r]);
        pairs += k * (k + 1.0) / 2.0;
      }
      gram_steps_.push_back(pairs * kGramSpeedup > product);
    }
    gram_steps_.push_back(false);
    if (std::find(gram_steps_.begin(), gram_steps_.end(), true) != gram_steps_.end())
      gram_.resize(static_cast<Index>(S_) * A_, S_);
  }

  // Factors A diag(θ) Aᵀ = L Lᵀ step by step: block t of L is the lower
  // triangle of diagonal_[t], and below_[t] couples steps t and t − 1. Step
  // t's cells are added to the blocks of t + 1 right after block t is
  // factored, while they are in cache. A block whose Cholesky fails is
  // shifted; returns how many were.
  int factor(const VectorXd& theta) override {
    int shifted = 0;
    diagonal_[0].setZero();
    for (int t = 0; t < H_; ++t) {
      MatrixXd& block = diagonal_[static_cast<std::size_t>(t)];
      staircase_.for_each_cell(t, [&](Index row, Index c, std::span<const Successor>, Index) {
        block(row % S_, row % S_) += theta[c];
      });
      // Shifts are relative to M_tt's own diagonal: the Schur complement's
      // may have cancelled to nothing.
      const double scale = block.diagonal().maxCoeff();
      if (t > 0) {
        // C_t = B_t L_{t−1}^{−T}, then the Schur complement M_tt − C_t C_tᵀ.
        kernels_.schur_update(S_, diagonal_[static_cast<std::size_t>(t - 1)].data(),
                              below_[static_cast<std::size_t>(t)].data(), block.data());
      }
      shifted += factor_block(block, scale) ? 0 : 1;
      if (t + 1 == H_) break;
      MatrixXd& next = diagonal_[static_cast<std::size_t>(t + 1)];
      MatrixXd& coupling = below_[static_cast<std::size_t>(t + 1)];
      next.setZero();
      coupling.setZero();
      if (gram_steps_[static_cast<std::size_t>(t)]) {
        // M_{t+1,t+1} += P_tᵀ Θ_t P_t as one product of G = Θ_t^{1/2} P_t.
        gram_.setZero();
        const Index first = static_cast<Index>(t) * S_ * A_;
        staircase_.for_each_cell(t,
                                 [&](Index row, Index c, std::span<const Successor> succ, Index) {
                                   const double w = theta[c], root = std::sqrt(w);
                                   for (const auto& i : succ) {
                                     coupling(i.state, row % S_) -= w * i.probability;
                                     gram_(c - first, i.state) = root * i.probability;
                                   }
                                 });
        kernels_.gram_update(S_, S_ * A_, gram_.data(), next.data());
      } else {
        staircase_.for_each_cell(
            t, [&](Index row, Index c, std::span<const Successor> succ, Index) {
              const Index s = row % S_;
              const double w = theta[c];
              for (const auto& i : succ) {
                coupling(i.state, s) -= w * i.probability;
                for (const auto& j : succ)
                  if (i.state >= j.state)
                    next(i.state, j.state) += w * i.probability * j.probability;
              }
            });
      }
    }
    return shifted;
  }

  void solve(VectorXd& rhs) override {
    const auto block = [&](int t) { return rhs.data() + static_cast<Index>(t) * S_; };
    for (int t = 0; t < H_; ++t)
      kernels_.forward(S_, diagonal_[static_cast<std::size_t>(t)].data(),
                       below_[static_cast<std::size_t>(t)].data(), t > 0 ? block(t - 1) : nullptr,
                       block(t));
    for (int t = H_ - 1; t >= 0; --t)
      kernels_.backward(S_, diagonal_[static_cast<std::size_t>(t)].data(),
                        t + 1 < H_ ? below_[static_cast<std::size_t>(t + 1)].data() : nullptr,
                        t + 1 < H_ ? block(t + 1) : nullptr, block(t));
  }

  // The stored blocks: H lower triangles and H − 1 full couplings.
  double factor_nonzeros() const override {
    const double s = S_;
    return H_ * s * (s + 1.0) / 2.0 + (H_ - 1) * s * s;
  }

 private:
  // In-place Cholesky of a block's lower triangle; on failure it retries with
  // diagonal shifts growing from 1e-13·scale (a dual regularisation that the infeasible
  // iteration absorbs). Returns whether the block factored unshifted.
  bool factor_block(MatrixXd& block, double scale) {
    scratch_ = block;
    for (double shift = 0.0;; shift = shift == 0.0 ? 1e-13 * scale : 100.0 * shift) {
      if (shift > 0.0) {
        block = scratch_;
        block.diagonal().array() += shift;
      }
      if (kernels_.cholesky(S_, block.data())) return shift == 0.0;
      if (shift > scale)
        throw SolverError("staircase IPM: a normal-equation block is not positive definite");
    }
  }

  Staircase staircase_;
  const staircase::BlockKernels& kernels_;
  int H_, S_, A_;
  std::vector<MatrixXd> diagonal_, below_;
  MatrixXd scratch_;
  std::vector<bool> gram_steps_;  // per step: assemble M_{t+1,t+1} as a product
  MatrixXd gram_;                 // G = Θ_t^{1/2} P_t (S·A x S), if a step uses it
};

// A Newton direction of the primal–dual system.
struct Direction {
  VectorXd x, u, sx, su, wu, y;
};

// Right-hand sides of the three complementarity rows.
struct Complementarity {
  VectorXd xs, us, vw;
};

// Scaled residuals and objectives of the current iterate.
struct Measures {
  double primal_residual, dual_residual, primal, dual, mu;
};

// The primal–dual iterate of
//   min −Σ u  s.t.  A (x + u) = b,  x ≥ 0,  0 ≤ u ≤ τ,
// per cell c: x with dual slack sx; on the support of τ also u, its upper
// slack v = τ − u and their duals su, wu (all four are 0 off the support).
class InteriorPoint {
 public:
  InteriorPoint(const TabularMDP& mdp, const VectorXd& cap,
                std::unique_ptr<staircase::NormalFactor> normal)
      : staircase_(mdp),
        normal_(std::move(normal)),
        cap_(cap),
        n_(cap.size()),
        b_(VectorXd::Zero(static_cast<Index>(mdp.horizon()) * mdp.states())) {
    const int H = mdp.horizon(), S = mdp.states(), A = mdp.actions();
    b_.head(S) = mdp.initial();
    // Start: x from the uniform policy's occupancy (kept off the boundary),
    // u and v at τ/2, unit dual slacks and wu = 2 (so u's dual row holds).
    const Occupancy start = occupancy(mdp, Policy::uniform(H, S, A));
    const double margin = 0.1 / (static_cast<double>(S) * A);
    x_.resize(n_);
    for (int t = 0; t < H; ++t)
      for (int s = 0; s < S; ++s)
        for (int a = 0; a < A; ++a) {
          const Index c = tv_matching_occupancy_column(mdp, t, s, a);
          x_[c] = std::max(start(t, s, a) - 0.5 * cap_[c], 0.0) + margin;
        }
    u_ = 0.5 * cap_;
    v_ = 0.5 * cap_;
    sx_ = VectorXd::Ones(n_);
    for (auto* z : {&su_, &wu_}) z->resize(n_);
    for (Index c = 0; c < n_; ++c) {
      su_[c] = cap_[c] > 0.0 ? 1.0 : 0.0;
      wu_[c] = 2.0 * su_[c];
    }
    y_ = VectorXd::Zero(b_.size());
    pairs_ = static_cast<double>(n_) + 2.0 * static_cast<double>((cap_.array() > 0.0).count());
    for (auto* w : {&rcx_, &rcu_, &theta_x_, &theta_u_, &rho_x_, &rho_u_, &work_}) w->resize(n_);
  }

  // Residuals rb = b − A(x + u), rc = c − Aᵀy − s + w (the dual one
  // relative, cell by cell), objectives and μ.
  Measures measure() {
    staircase_.multiply_transposed(y_, aty_);
    Measures m{0.0, 0.0, 0.0, 0.0, 0.0};
    double complementarity = 0.0;
    for (Index c = 0; c < n_; ++c) {
      rcx_[c] = -aty_[c] - sx_[c];
      rcu_[c] = cap_[c] > 0.0 ? -1.0 - aty_[c] - su_[c] + wu_[c] : 0.0;
      // Relative to the row's own terms: the dual of a row no flow reaches
      // is free on one side (y → −∞, sx → +∞ keeps its row feasible), so
      // −Aᵀy and sx can drift to 1e8 and leave an absolute residual at
      // their rounding, 1e-8, forever.
      m.dual_residual =
          std::max({m.dual_residual, std::abs(rcx_[c]) / (1.0 + std::abs(aty_[c]) + sx_[c]),
                    std::abs(rcu_[c]) / (1.0 + std::abs(aty_[c]) + su_[c] + wu_[c])});
      m.primal -= u_[c];
      m.dual -= cap_[c] * wu_[c];
      complementarity += x_[c] * sx_[c] + u_[c] * su_[c] + v_[c] * wu_[c];
      work_[c] = x_[c] + u_[c];
    }
    staircase_.multiply(work_, rb_);
    rb_ = b_ - rb_;
    m.primal_residual = rb_.lpNorm<Eigen::Infinity>();
    m.dual += b_.dot(y_);
    m.mu = complementarity / pairs_;
    return m;
  }

  int factor() {
    for (Index c = 0; c < n_; ++c) {
      theta_x_[c] = x_[c] / sx_[c];
      theta_u_[c] = cap_[c] > 0.0 ? 1.0 / (su_[c] / u_[c] + wu_[c] / v_[c]) : 0.0;
      work_[c] = theta_x_[c] + theta_u_[c];
    }
    return normal_->factor(work_);
  }

  // The complementarity right-hand sides μ − x·sx, μ − u·su, μ − v·wu, less
  // the affine direction's second-order terms when `affine` is given
  // (Mehrotra's corrector).
  void centring(double mu, const Direction* affine, Complementarity& r) const {
    for (auto* z : {&r.xs, &r.us, &r.vw}) z->resize(n_);
    for (Index c = 0; c < n_; ++c) {
      r.xs[c] = mu - x_[c] * sx_[c] - (affine ? affine->x[c] * affine->sx[c] : 0.0);
      if (cap_[c] > 0.0) {
        r.us[c] = mu - u_[c] * su_[c] - (affine ? affine->u[c] * affine->su[c] : 0.0);
        r.vw[c] = mu - v_[c] * wu_[c] + (affine ? affine->u[c] * affine->wu[c] : 0.0);  // Δv = −Δu
      } else {
        r.us[c] = r.vw[c] = 0.0;
      }
    }
  }

  // Gondzio's centrality correction: the products of the point reached by
  // steps (ap, ad) along d are pulled into [0.1 μ, 10 μ] by adding the
  // differences to r.
  void correct_centrality(const Direction& d, double ap, double ad, double mu,
                          Complementarity& r) const {
    const auto target = [mu](double product) {
      if (product < 0.1 * mu) return 0.1 * mu - product;
      if (product > 10.0 * mu) return std::max(10.0 * mu - product, -10.0 * mu);
      return 0.0;
    };
    for (Index c = 0; c < n_; ++c) {
      r.xs[c] += target((x_[c] + ap * d.x[c]) * (sx_[c] + ad * d.sx[c]));
      if (cap_[c] > 0.0) {
        r.us[c] += target((u_[c] + ap * d.u[c]) * (su_[c] + ad * d.su[c]));
        r.vw[c] += target((v_[c] - ap * d.u[c]) * (wu_[c] + ad * d.wu[c]));
      }
    }
  }

  // The Newton direction with the residuals of the last measure() and the
  // complementarity right-hand sides r.
  void direction(const Complementarity& r, Direction& d) {
    for (Index c = 0; c < n_; ++c) {
      rho_x_[c] = rcx_[c] - r.xs[c] / x_[c];
      work_[c] = theta_x_[c] * rho_x_[c];
      if (cap_[c] > 0.0) {
        rho_u_[c] = rcu_[c] - r.us[c] / u_[c] + r.vw[c] / v_[c];
        work_[c] += theta_u_[c] * rho_u_[c];
      }
    }
    staircase_.multiply(work_, d.y);
    d.y += rb_;
    normal_->solve(d.y);
    staircase_.multiply_transposed(d.y, work_);  // Aᵀ Δy
    for (auto* z : {&d.x, &d.u, &d.sx, &d.su, &d.wu}) z->resize(n_);
    for (Index c = 0; c < n_; ++c) {
      d.x[c] = theta_x_[c] * (work_[c] - rho_x_[c]);
      d.sx[c] = (r.xs[c] - sx_[c] * d.x[c]) / x_[c];
      if (cap_[c] > 0.0) {
        d.u[c] = theta_u_[c] * (work_[c] - rho_u_[c]);
        d.su[c] = (r.us[c] - su_[c] * d.u[c]) / u_[c];
        d.wu[c] = (r.vw[c] + wu_[c] * d.u[c]) / v_[c];
      } else {
        d.u[c] = d.su[c] = d.wu[c] = 0.0;
      }
    }
  }

  // The largest primal and dual steps in (0, 1] that keep the iterate ≥ 0.
  std::pair<double, double> steps(const Direction& d) const {
    double primal = 1.0, dual = 1.0;
    const auto limit = [](double& alpha, double z, double dz) {
      if (dz < 0.0) alpha = std::min(alpha, -z / dz);
    };
    for (Index c = 0; c < n_; ++c) {
      limit(primal, x_[c], d.x[c]);
      limit(dual, sx_[c], d.sx[c]);
      if (cap_[c] > 0.0) {
        limit(primal, u_[c], d.u[c]);
        limit(primal, v_[c], -d.u[c]);
        limit(dual, su_[c], d.su[c]);
        limit(dual, wu_[c], d.wu[c]);
      }
    }
    return {primal, dual};
  }

  // μ after steps (ap, ad) along d.
  double mu_after(const Direction& d, double ap, double ad) const {
    double total = 0.0;
    for (Index c = 0; c < n_; ++c)
      total += (x_[c] + ap * d.x[c]) * (sx_[c] + ad * d.sx[c]) +
               (u_[c] + ap * d.u[c]) * (su_[c] + ad * d.su[c]) +
               (v_[c] - ap * d.u[c]) * (wu_[c] + ad * d.wu[c]);
    return total / pairs_;
  }

  void take(const Direction& d, double ap, double ad) {
    x_ += ap * d.x;
    u_ += ap * d.u;
    v_ -= ap * d.u;
    y_ += ad * d.y;
    sx_ += ad * d.sx;
    su_ += ad * d.su;
    wu_ += ad * d.wu;
  }

  VectorXd occupancy_vector() const { return x_ + u_; }
  double factor_nonzeros() const { return normal_->factor_nonzeros(); }
  // −Aᵀy of the last measure(): the duals' discriminator weights.
  double reduced_cost(Index c) const { return -aty_[c]; }

 private:
  Staircase staircase_;
  std::unique_ptr<staircase::NormalFactor> normal_;
  const VectorXd& cap_;
  Index n_;
  VectorXd b_, x_, u_, v_, sx_, su_, wu_, y_;
  VectorXd aty_, rb_, rcx_, rcu_, theta_x_, theta_u_, rho_x_, rho_u_, work_;
  double pairs_ = 0.0;
};

// The certificate of the current iterate, into `result`: the exact objective
// of the extracted policy (the upper bound), and the weak-duality bound of the
// discriminator f = 1 − 2·clamp(−Aᵀy, 0, 1). An interior point leaves a little
// mass on every action; over a long horizon that mass costs more than the
// tolerance, so the policy is also read off d with the actions below 1e-8 of
// their state's mass dropped, and the better of the two exact evaluations is
// kept.
void certify_iterate(const TabularMDP& mdp, const Occupancy& target, const Policy& fallback,
                     const InteriorPoint& ipm, double primal, StaircaseIpmSolution& result) {
  const int H = mdp.horizon(), S = mdp.states(), A = mdp.actions();
  const auto certify = [&](const VectorXd& d) {
    return certify_tv_matching(
        mdp, target, fallback,
        std::span<const double>(d.data(), static_cast<std::size_t>(d.size())), primal);
  };
  VectorXd d = ipm.occupancy_vector();
  result.solution = certify(d);
  for (Index row = 0; row < static_cast<Index>(H) * S; ++row) {
    const double mass = d.segment(row * A, A).sum();
    for (Index c = row * A; c < (row + 1) * A; ++c)
      if (d[c] < 1e-8 * mass) d[c] = 0.0;
  }
  if (TvMatchingSolution purified = certify(d); purified.objective < result.solution.objective)
    result.solution = std::move(purified);
  std::vector<MatrixXd> reward(static_cast<std::size_t>(H), MatrixXd(S, A));
  double pairing = 0.0;  // ⟨f, τ⟩
  for (int t = 0; t < H; ++t)
    for (int s = 0; s < S; ++s)
      for (int a = 0; a < A; ++a) {
        const double f =
            1.0 - 2.0 * std::clamp(ipm.reduced_cost(tv_matching_occupancy_column(mdp, t, s, a)),
                                   0.0, 1.0);
        reward[static_cast<std::size_t>(t)](s, a) = -f;  // max_π ⟨−f, d^π⟩ = −min_π ⟨f, d^π⟩
        pairing += f * target(t, s, a);
      }
  result.lower_bound = 0.5 * (-backward_induction(mdp, reward).value - pairing);
  result.relative_gap =
      (result.solution.objective - result.lower_bound) / std::max(1.0, result.solution.objective);
  result.solution.certificate_residual = result.relative_gap;
}

}  // namespace

StaircaseIpmSolution solve_tv_matching_staircase(const TabularMDP& mdp, const Occupancy& target,
                                                 const Policy& fallback,
                                                 const StaircaseIpmOptions& options) {
  const auto start = std::chrono::steady_clock::now();
  require_target_shape(mdp, target, "staircase IPM");
  const int H = mdp.horizon(), S = mdp.states(), A = mdp.actions();
  const Index n = static_cast<Index>(H) * S * A;
  VectorXd cap(n);
  double constant = 0.0;  // Σ_t ½(1 + Σ τ_t): the objective is constant − Σ u
  for (int t = 0; t < H; ++t) {
    constant += 0.5;
    for (int s = 0; s < S; ++s)
      for (int a = 0; a < A; ++a) {
        const double tau = target(t, s, a);
        if (!std::isfinite(tau) || tau < 0.0)
          throw InputError(
              fmt::format("staircase IPM on {}: target(t={}, s={}, a={}) = {} must "
                          "be finite and non-negative",
                          mdp.name(), t, s, a, tau));
        cap[tv_matching_occupancy_column(mdp, t, s, a)] = tau;
        constant += 0.5 * tau;
      }
  }
  // Caps below 1e-13 of the largest are solved as 0: a cap near the
  // underflow range (replay targets at long horizons reach 1e-200) makes its
  // complementarity pair unscalable. This changes the optimum by at most
  // their sum, and the certificate's bounds are computed for the given
  // target, so they stay exact.
  const double negligible = 1e-13 * cap.maxCoeff();
  for (Index c = 0; c < n; ++c)
    if (cap[c] < negligible) cap[c] = 0.0;

  StaircaseIpmSolution result;
  std::unique_ptr<staircase::NormalFactor> normal;
  if (options.normal_equations == NormalEquations::sparse) {
    normal = std::make_unique<staircase::SparseNormalEquations>(mdp, options.ordering,
                                                                options.factorisation);
  } else {
    const staircase::BlockKernels& kernels = staircase::staircase_kernels(options.kernels);
    result.kernels = kernels.isa;
    normal = std::make_unique<DenseBlocks>(mdp, kernels);
  }
  InteriorPoint ipm(mdp, cap, std::move(normal));
  result.factor_nonzeros = ipm.factor_nonzeros();
  Direction affine, step, trial;
  Complementarity rhs, trial_rhs;
  for (int k = 0;; ++k) {
    const Measures m = ipm.measure();
    const double primal = constant + m.primal;
    // The certificate is tried once the iterate is nearly optimal and decides.
    const bool nearly_optimal = m.primal_residual <= options.tolerance &&
                                m.dual_residual <= options.tolerance &&
                                std::abs(m.primal - m.dual) <=
                                    0.5 * kCertificateTolerance * std::max(1.0, std::abs(primal));
    if (nearly_optimal || k == options.max_iterations) {
      certify_iterate(mdp, target, fallback, ipm, primal, result);
      result.solution.lp_iterations = k;
      if (result.relative_gap <= kCertificateTolerance) break;
      if (k == options.max_iterations)
        throw SolverError(fmt::format(
            "staircase IPM on {}: after {} iterations the extracted policy's objective {:.17g} "
            "and the lower bound {:.17g} differ by {:.3g} (relative), more than {:g}",
            mdp.name(), k, result.solution.objective, result.lower_bound, result.relative_gap,
            kCertificateTolerance));
    }
    result.regularised_blocks += ipm.factor();
    // Predictor (affine scaling), Mehrotra's centring corrector, then up to
    // options.correctors centrality corrections while they lengthen the step.
    ipm.centring(0.0, nullptr, rhs);
    ipm.direction(rhs, affine);
    const auto [ap, ad] = ipm.steps(affine);
    const double mu_target = std::pow(ipm.mu_after(affine, ap, ad) / m.mu, 3.0) * m.mu;
    ipm.centring(mu_target, &affine, rhs);
    ipm.direction(rhs, step);
    auto [sp, sd] = ipm.steps(step);
    for (int j = 0; j < options.correctors && std::min(sp, sd) < 0.999; ++j) {
      trial_rhs = rhs;
      ipm.correct_centrality(step, std::min(1.0, 1.5 * sp), std::min(1.0, 1.5 * sd), mu_target,
                             trial_rhs);
      ipm.direction(trial_rhs, trial);
      const auto [tp, td] = ipm.steps(trial);
      if (std::min(tp, td) < 1.01 * std::min(sp, sd)) break;
      std::swap(step, trial);
      std::swap(rhs, trial_rhs);
      sp = tp;
      sd = td;
    }
    ipm.take(step, std::min(1.0, 0.995 * sp), std::min(1.0, 0.995 * sd));
  }
  result.solution.lp_seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return result;
}

std::string to_string(LpSolverKind kind) {
  switch (kind) {
    case LpSolverKind::clp:
      return "clp";
    case LpSolverKind::staircase_dense_blocks:
      return "staircase-ipm";
    case LpSolverKind::staircase_sparse:
      return "staircase-ipm-sparse";
  }
  return "?";
}

LpSolverKind choose_lp_solver(const TabularMDP& mdp) {
  const double cells = static_cast<double>(mdp.horizon()) * mdp.states() * mdp.actions();
  if (cells <= kClpCells) return LpSolverKind::clp;
  return staircase::predicted_flop_ratio(mdp, kPredictionSteps) < kSparseFlopRatio
             ? LpSolverKind::staircase_sparse
             : LpSolverKind::staircase_dense_blocks;
}

}  // namespace ilgap
