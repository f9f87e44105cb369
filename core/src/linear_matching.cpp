// Moment matching over linear discriminators (linear_estimators.hpp).
#include <algorithm>
#include <cmath>

#include <fmt/format.h>

#include "ilgap/certificate.hpp"
#include "ilgap/errors.hpp"
#include "ilgap/linear_estimators.hpp"
#include "ilgap/tv_matching.hpp"

namespace ilgap {
namespace {

int occupancy_column(const LinearMDP& mdp, int t, int s, int a) {
  return (t * mdp.good_states() + s) * mdp.actions() + a;
}

}  // namespace

LinearMatchingLp::LinearMatchingLp(const LinearMDP& mdp) : mdp_(&mdp) {
  const int H = mdp.horizon(), S = mdp.good_states(), A = mdp.actions(), d = mdp.dimension();
  for (int k = 0; k < H * S * A; ++k) lp_.add_column(0.0, kInfinity, 0.0);  // d_t(s,a)
  // Alive mass g_t for t ≥ 1 (absorbing only; g_0 = 1).
  std::vector<int> alive(static_cast<std::size_t>(H), -1);
  if (mdp.has_bad_state())
    for (int t = 1; t < H; ++t) alive[static_cast<std::size_t>(t)] = lp_.add_column(0.0, 1.0, 0.0);
  const int first_error = lp_.columns();
  for (int k = 0; k < 2 * H * (d + 1); ++k) lp_.add_column(0.0, kInfinity, 1.0);  // e±

  std::vector<int> columns;
  std::vector<double> coefficients;
  for (int t = 0; t < H; ++t) {
    // Σ_a d_t(s,a) − ρ(s) g_t = 0, or = ρ(s) where g_t is the constant 1.
    for (int s = 0; s < S; ++s) {
      columns.clear();
      coefficients.clear();
      for (int a = 0; a < A; ++a) {
        columns.push_back(occupancy_column(mdp, t, s, a));
        coefficients.push_back(1.0);
      }
      const double rho = mdp.initial()(s);
      if (const int g = alive[static_cast<std::size_t>(t)]; g >= 0) {
        columns.push_back(g);
        coefficients.push_back(-rho);
        lp_.add_row(columns, coefficients, 0.0, 0.0);
      } else {
        lp_.add_row(columns, coefficients, rho, rho);
      }
    }
    // g_t − (1 − q) Σ_s d_{t−1}(s, π^E_{t−1}(s)) = 0: only the expert's action
    // survives, with probability 1 − q.
    if (const int g = alive[static_cast<std::size_t>(t)]; g >= 0) {
      columns.assign(1, g);
      coefficients.assign(1, 1.0);
      for (int s = 0; s < S; ++s) {
        columns.push_back(occupancy_column(mdp, t - 1, s, mdp.expert_action(t - 1, s)));
        coefficients.push_back(-(1.0 - mdp.expert_failure()));
      }
      lp_.add_row(columns, coefficients, 0.0, 0.0);
    }
  }
  // Ψ_tᵀ d_t − e⁺ + e⁻ = m̂_t, one row per (t, j); right-hand sides set per solve.
  first_moment_row_ = lp_.rows();
  for (int t = 0; t < H; ++t) {
    const Eigen::MatrixXd& phi = mdp.features(t);
    for (int j = 0; j <= d; ++j) {
      columns.clear();
      coefficients.clear();
      for (int s = 0; s < S; ++s)
        for (int a = 0; a < A; ++a) {
          const double psi = j < d ? phi(static_cast<Eigen::Index>(s) * A + a, j) : 1.0;
          if (psi == 0.0) continue;
          columns.push_back(occupancy_column(mdp, t, s, a));
          coefficients.push_back(psi);
        }
      const int error = first_error + 2 * (t * (d + 1) + j);
      columns.push_back(error);
      coefficients.push_back(-1.0);
      columns.push_back(error + 1);
      coefficients.push_back(1.0);
      lp_.add_row(columns, coefficients, 0.0, 0.0);
    }
  }
}

LinearMatchingSolution LinearMatchingLp::certify(const LpSolution& lp,
                                                 const Eigen::MatrixXd& target,
                                                 const Policy& fallback) const {
  const auto& mdp = *mdp_;
  if (lp.status != LpStatus::optimal)
    throw SolverError(
        fmt::format("linear moment-matching LP on {}: solver status is not "
                    "optimal ({})",
                    mdp.name(), static_cast<int>(lp.status)));
  const int H = mdp.horizon(), S = mdp.good_states(), A = mdp.actions();
  LinearMatchingSolution solution;
  solution.lp_objective = lp.objective;
  solution.lp_seconds = lp.seconds;
  solution.policy = fallback;
  for (int t = 0; t < H; ++t)
    for (int s = 0; s < S; ++s) {
      double mass = 0.0;
      for (int a = 0; a < A; ++a)
        mass += std::max(0.0, lp.primal[static_cast<std::size_t>(occupancy_column(mdp, t, s, a))]);
      if (!(mass > 0.0)) continue;
      for (int a = 0; a < A; ++a)
        solution.policy(t, s, a) =
            std::max(0.0, lp.primal[static_cast<std::size_t>(occupancy_column(mdp, t, s, a))]) /
            mass;
    }
  solution.occupancy = linear_occupancy(mdp, solution.policy);
  solution.objective = linear_ipm(reward_feature_moments(mdp, solution.occupancy), target);
  solution.certificate_residual = std::abs(solution.objective - solution.lp_objective) /
                                  std::max(1.0, std::abs(solution.lp_objective));
  return solution;
}

LinearMatchingSolution LinearMatchingLp::solve(const Eigen::MatrixXd& target_moments,
                                               const Policy& fallback) {
  const auto& mdp = *mdp_;
  const int H = mdp.horizon(), rows = mdp.dimension() + 1;
  if (target_moments.rows() != rows || target_moments.cols() != H)
    throw InputError(
        fmt::format("linear moment matching on {}: target moments are {} x {}, "
                    "expected {} x {}",
                    mdp.name(), target_moments.rows(), target_moments.cols(), rows, H));
  for (int t = 0; t < H; ++t)
    for (int j = 0; j < rows; ++j)
      lp_.set_row_bounds(first_moment_row_ + t * rows + j, target_moments(j, t),
                         target_moments(j, t));
  return solve_certified(
      lp_, [&](const LpSolution& lp) { return certify(lp, target_moments, fallback); },
      fmt::format("linear moment-matching LP on {}", mdp.name()));
}

}  // namespace ilgap
