#include "ilgap/tv_matching.hpp"

#include <algorithm>
#include <cmath>

#include <fmt/format.h>

#include "ilgap/certificate.hpp"
#include "ilgap/errors.hpp"

namespace ilgap {
namespace {

int occupancy_column(int t, int s, int a, int S, int A) { return (t * S + s) * A + a; }

}  // namespace

TvMatchingLp::TvMatchingLp(const TabularMDP& mdp, LpAlgorithm algorithm) : mdp_(&mdp) {
  lp_.set_algorithm(algorithm);
  const int H = mdp.horizon(), S = mdp.states(), A = mdp.actions();
  const int cells = H * S * A;
  for (int k = 0; k < cells; ++k) lp_.add_column(0.0, kInfinity, 0.0);  // d_t(s,a)
  for (int k = 0; k < cells; ++k) lp_.add_column(0.0, kInfinity, 1.0);  // w_t(s,a)

  std::vector<int> columns;
  std::vector<double> coefficients;
  // Σ_a d_0(s,a) = ρ(s).
  for (int s = 0; s < S; ++s) {
    columns.clear();
    for (int a = 0; a < A; ++a) columns.push_back(occupancy_column(0, s, a, S, A));
    coefficients.assign(columns.size(), 1.0);
    lp_.add_row(columns, coefficients, mdp.initial()(s), mdp.initial()(s));
  }
  // Flow: Σ_a d_t(s',a) − Σ_{s,a} P_{t−1}(s'|s,a) d_{t−1}(s,a) = 0.
  std::vector<std::vector<std::pair<int, double>>> inflow(static_cast<std::size_t>(S));
  for (int t = 1; t < H; ++t) {
    for (auto& list : inflow) list.clear();
    const auto& kernel = mdp.transitions(t - 1);
    for (int s = 0; s < S; ++s)
      for (int a = 0; a < A; ++a)
        for (const auto& succ : kernel.successors(s, a))
          inflow[static_cast<std::size_t>(succ.state)].emplace_back(
              occupancy_column(t - 1, s, a, S, A), -succ.probability);
    for (int s = 0; s < S; ++s) {
      columns.clear();
      coefficients.clear();
      for (int a = 0; a < A; ++a) {
        columns.push_back(occupancy_column(t, s, a, S, A));
        coefficients.push_back(1.0);
      }
      for (const auto& [column, coefficient] : inflow[static_cast<std::size_t>(s)]) {
        columns.push_back(column);
        coefficients.push_back(coefficient);
      }
      lp_.add_row(columns, coefficients, 0.0, 0.0);
    }
  }
  // Cover rows w + d ≥ τ; their lower bounds are set per solve.
  first_cover_row_ = lp_.rows();
  const double ones[2] = {1.0, 1.0};
  for (int k = 0; k < cells; ++k) {
    const int pair[2] = {k, cells + k};
    lp_.add_row(pair, ones, 0.0, kInfinity);
  }
}

TvMatchingSolution TvMatchingLp::certify(const LpSolution& lp, const Occupancy& target,
                                         const Policy& fallback, double constant) const {
  if (lp.status != LpStatus::optimal)
    throw SolverError(fmt::format("TV-matching LP on {}: solver status is not optimal ({})",
                                  mdp_->name(), static_cast<int>(lp.status)));
  TvMatchingSolution solution =
      certify_tv_matching(*mdp_, target, fallback, lp.primal, lp.objective + constant);
  solution.lp_seconds = lp.seconds;
  solution.lp_iterations = lp.iterations;
  return solution;
}

TvMatchingSolution TvMatchingLp::solve(const Occupancy& target, const Policy& fallback) {
  const auto& mdp = *mdp_;
  const int H = mdp.horizon(), S = mdp.states(), A = mdp.actions();
  double constant = 0.0;
  for (int t = 0; t < H; ++t) {
    constant += 0.5 * (1.0 - target.at(t).sum());
    for (int s = 0; s < S; ++s)
      for (int a = 0; a < A; ++a)
        lp_.set_row_bounds(first_cover_row_ + occupancy_column(t, s, a, S, A), target(t, s, a),
                           kInfinity);
  }
  return solve_certified(
      lp_, [&](const LpSolution& lp) { return certify(lp, target, fallback, constant); },
      fmt::format("TV-matching LP on {}", mdp.name()));
}

}  // namespace ilgap
