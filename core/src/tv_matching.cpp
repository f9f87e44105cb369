#include "ilgap/tv_matching.hpp"

#include <algorithm>
#include <stdexcept>

#include <fmt/format.h>

#include "ilgap/certificate.hpp"
#include "ilgap/errors.hpp"

namespace ilgap {

void require_target_shape(const TabularMDP& mdp, const Occupancy& target, std::string_view solver) {
  if (target.horizon() != mdp.horizon() || target.states() != mdp.states() ||
      target.actions() != mdp.actions())
    throw InputError(fmt::format("{} on {}: target is {} x {} x {}, the instance is {} x {} x {}",
                                 solver, mdp.name(), target.horizon(), target.states(),
                                 target.actions(), mdp.horizon(), mdp.states(), mdp.actions()));
}
namespace {

int occupancy_column(int t, int s, int a, int S, int A) { return (t * S + s) * A + a; }

// Row of (t, s): Σ_a d_0(s,a) = ρ(s) at t = 0, flow conservation into s at t ≥ 1.
int state_row(int t, int s, int S) { return t * S + s; }

}  // namespace

std::string to_string(TvMatchingForm form) {
  return form == TvMatchingForm::cover_rows ? "cover-rows" : "capped-split";
}

TvMatchingLp::TvMatchingLp(const TabularMDP& mdp, LpAlgorithm algorithm, TvMatchingForm form,
                           WarmAlgorithm warm)
    : mdp_(&mdp), form_(form) {
  lp_.set_algorithm(algorithm);
  lp_.set_warm_algorithm(warm);
  const int H = mdp.horizon(), S = mdp.states(), A = mdp.actions();
  const int cells = H * S * A;
  for (int k = 0; k < cells; ++k) lp_.add_column(0.0, kInfinity, 0.0);  // d_t(s,a) (x)
  if (form == TvMatchingForm::cover_rows)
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
  if (form == TvMatchingForm::capped_split) {
    capped_column_.assign(static_cast<std::size_t>(cells), -1);  // u: added per target
    return;
  }
  // Cover rows w + d ≥ τ; their lower bounds are set per solve.
  first_cover_row_ = lp_.rows();
  const double ones[2] = {1.0, 1.0};
  for (int k = 0; k < cells; ++k) {
    const int pair[2] = {k, cells + k};
    lp_.add_row(pair, ones, 0.0, kInfinity);
  }
}

int TvMatchingLp::add_capped_column(int t, int s, int a, double cap) {
  const auto& mdp = *mdp_;
  const int S = mdp.states();
  std::vector<int> rows{state_row(t, s, S)};
  std::vector<double> coefficients{1.0};
  if (t + 1 < mdp.horizon())
    for (const auto& succ : mdp.transitions(t).successors(s, a)) {
      rows.push_back(state_row(t + 1, succ.state, S));
      coefficients.push_back(-succ.probability);
    }
  return lp_.add_column(0.0, cap, -1.0, rows, coefficients);
}

TvMatchingSolution TvMatchingLp::certify(const LpSolution& lp, const Occupancy& target,
                                         const Policy& fallback, double constant) const {
  if (lp.status != LpStatus::optimal)
    throw SolverError(fmt::format("TV-matching LP on {}: solver status is not optimal ({})",
                                  mdp_->name(), static_cast<int>(lp.status)));
  auto certified = [&](std::span<const double> occupancy) {
    TvMatchingSolution solution =
        certify_tv_matching(*mdp_, target, fallback, occupancy, lp.objective + constant);
    solution.lp_seconds = lp.seconds;
    solution.lp_iterations = lp.iterations;
    return solution;
  };
  if (form_ == TvMatchingForm::cover_rows) return certified(lp.primal);
  // d = x + u.
  std::vector<double> occupancy(
      lp.primal.begin(), lp.primal.begin() + static_cast<std::ptrdiff_t>(capped_column_.size()));
  for (std::size_t k = 0; k < capped_column_.size(); ++k)
    if (capped_column_[k] >= 0)
      occupancy[k] += lp.primal[static_cast<std::size_t>(capped_column_[k])];
  return certified(occupancy);
}

double TvMatchingLp::set_target(const Occupancy& target) {
  require_target_shape(*mdp_, target, "TV-matching LP");
  const int H = mdp_->horizon(), S = mdp_->states(), A = mdp_->actions();
  double constant = 0.0;
  for (int t = 0; t < H; ++t) {
    constant += 0.5 * (1.0 - target.at(t).sum());
    for (int s = 0; s < S; ++s)
      for (int a = 0; a < A; ++a) {
        const int cell = occupancy_column(t, s, a, S, A);
        const double tau = target(t, s, a);
        if (form_ == TvMatchingForm::cover_rows) {
          lp_.set_row_bounds(first_cover_row_ + cell, tau, kInfinity);
          continue;
        }
        int& column = capped_column_[static_cast<std::size_t>(cell)];
        if (tau > 0.0) {
          constant += tau;
          if (column < 0)
            column = add_capped_column(t, s, a, tau);
          else
            lp_.set_column_bounds(column, 0.0, tau);
        } else if (column >= 0) {
          lp_.set_column_bounds(column, 0.0, 0.0);  // off this target's support
        }
      }
  }
  return constant;
}

TvMatchingSolution TvMatchingLp::solve(const Occupancy& target, const Policy& fallback) {
  const double constant = set_target(target);
  return solve_certified(
      lp_, [&](const LpSolution& lp) { return certify(lp, target, fallback, constant); },
      fmt::format("TV-matching LP on {}", mdp_->name()));
}

TvMatchingLp::ValueRange TvMatchingLp::optimal_value_range(const Occupancy& target,
                                                           const Policy& fallback) {
  if (form_ != TvMatchingForm::cover_rows)
    throw std::logic_error("TvMatchingLp::optimal_value_range needs the cover-rows form");
  ValueRange range{solve(target, fallback)};
  const auto& mdp = *mdp_;
  const int H = mdp.horizon(), S = mdp.states(), A = mdp.actions(), cells = H * S * A;
  const double constant = set_target(target);  // unchanged: solve() set the same target
  const double face = range.optimum.lp_objective - constant;
  std::vector<int> slacks(static_cast<std::size_t>(cells));
  for (int k = 0; k < cells; ++k) slacks[static_cast<std::size_t>(k)] = cells + k;
  const std::vector<double> ones(slacks.size(), 1.0);
  const int face_row = lp_.add_row(slacks, ones, -kInfinity, face + 1e-12 * std::max(1.0, face));
  auto extreme_value = [&](double sign) {
    for (int t = 0; t < H; ++t)
      for (int s = 0; s < S; ++s)
        for (int a = 0; a < A; ++a)
          lp_.set_column_cost(occupancy_column(t, s, a, S, A), sign * mdp.reward(t)(s, a));
    for (const int w : slacks) lp_.set_column_cost(w, 0.0);
    const TvMatchingSolution end = solve_certified(
        lp_,
        [&](const LpSolution& lp) {
          return certify(lp, target, fallback, range.optimum.lp_objective - lp.objective);
        },
        fmt::format("TV-matching LP on {}, the value's range over the optimal set", mdp.name()));
    return expected_reward(mdp, end.occupancy);
  };
  range.lowest = extreme_value(1.0);
  range.highest = extreme_value(-1.0);
  for (int k = 0; k < cells; ++k) lp_.set_column_cost(k, 0.0);
  for (const int w : slacks) lp_.set_column_cost(w, 1.0);
  lp_.set_row_bounds(face_row, -kInfinity, kInfinity);
  return range;
}

}  // namespace ilgap
