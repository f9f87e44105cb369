// The LP layer's only backend: COIN-OR CLP.
#include <chrono>

#include <coin/ClpSimplex.hpp>
#include <coin/ClpSolve.hpp>
#include <coin/CoinFinite.hpp>
#include <coin/CoinPackedMatrix.hpp>

#include "ilgap/lp.hpp"

namespace ilgap {
namespace {

double to_clp(double bound) {
  if (bound == kInfinity) return COIN_DBL_MAX;
  if (bound == -kInfinity) return -COIN_DBL_MAX;
  return bound;
}

}  // namespace

// Rows and columns are collected until the first solve, which loads the model
// into CLP; later solves change bounds in place (and add columns, nonbasic) and
// warm-start the dual (or, if chosen, the primal) simplex from the previous basis.
struct LinearProgram::Backend {
  std::vector<double> column_lower, column_upper, cost;
  std::vector<double> row_lower, row_upper;
  std::vector<int> entry_row, entry_column;
  std::vector<double> entry_value;
  ClpSimplex model;
  LpAlgorithm algorithm = LpAlgorithm::automatic;
  WarmAlgorithm warm_algorithm = WarmAlgorithm::dual;
  bool loaded = false;

  // A cold solve with the chosen algorithm; `automatic` is initialSolve's
  // default (presolve on, CLP picks the simplex).
  void solve_from_scratch(bool presolve) {
    ClpSolve options;
    if (!presolve) options.setPresolveType(ClpSolve::presolveOff);
    // initialSolve would install CLP's own SIGINT handler for the solve, which
    // stops whichever model registered last (from any thread) and swallows the
    // signal: an interrupted run would record a cut-short solve as a result.
    options.setSpecialOption(2, 1);
    switch (algorithm) {
      case LpAlgorithm::dual:
        options.setSolveType(ClpSolve::useDual);
        break;
      case LpAlgorithm::primal:
        options.setSolveType(ClpSolve::usePrimal);
        break;
      case LpAlgorithm::barrier:
        options.setSolveType(ClpSolve::useBarrier);
        break;
      case LpAlgorithm::automatic:
        break;
    }
    model.initialSolve(options);
  }

  void load() {
    CoinPackedMatrix matrix(true, entry_row.data(), entry_column.data(), entry_value.data(),
                            static_cast<CoinBigIndex>(entry_value.size()));
    // The matrix constructor sizes itself from the largest index used; empty
    // trailing rows or columns still count.
    matrix.setDimensions(static_cast<int>(row_lower.size()), static_cast<int>(cost.size()));
    model.setLogLevel(0);
    model.loadProblem(matrix, column_lower.data(), column_upper.data(), cost.data(),
                      row_lower.data(), row_upper.data());
    // Tight tolerances: solutions are certified to 1e-9 afterwards.
    model.setPrimalTolerance(1e-10);
    model.setDualTolerance(1e-10);
    // CLP's default, written out because the recorded vertices depend on it: 100
    // perturbs the costs only if the simplex stalls (50 would always, 102 never).
    model.setPerturbation(100);
    loaded = true;
  }
};

LinearProgram::LinearProgram() : backend_(std::make_unique<Backend>()) {}
LinearProgram::~LinearProgram() = default;
LinearProgram::LinearProgram(LinearProgram&&) noexcept = default;
LinearProgram& LinearProgram::operator=(LinearProgram&&) noexcept = default;

int LinearProgram::add_column(double lower, double upper, double cost) {
  auto& b = *backend_;
  b.column_lower.push_back(to_clp(lower));
  b.column_upper.push_back(to_clp(upper));
  b.cost.push_back(cost);
  return static_cast<int>(b.cost.size()) - 1;
}

int LinearProgram::add_column(double lower, double upper, double cost, std::span<const int> rows,
                              std::span<const double> coefficients) {
  auto& b = *backend_;
  const int column = add_column(lower, upper, cost);
  for (std::size_t k = 0; k < rows.size(); ++k) {
    b.entry_row.push_back(rows[k]);
    b.entry_column.push_back(column);
    b.entry_value.push_back(coefficients[k]);
  }
  if (b.loaded)
    b.model.addColumn(static_cast<int>(rows.size()), rows.data(), coefficients.data(),
                      to_clp(lower), to_clp(upper), cost);
  return column;
}

int LinearProgram::add_row(std::span<const int> columns, std::span<const double> coefficients,
                           double lower, double upper) {
  auto& b = *backend_;
  const int row = static_cast<int>(b.row_lower.size());
  for (std::size_t k = 0; k < columns.size(); ++k) {
    b.entry_row.push_back(row);
    b.entry_column.push_back(columns[k]);
    b.entry_value.push_back(coefficients[k]);
  }
  b.row_lower.push_back(to_clp(lower));
  b.row_upper.push_back(to_clp(upper));
  if (b.loaded)
    b.model.addRow(static_cast<int>(columns.size()), columns.data(), coefficients.data(),
                   to_clp(lower), to_clp(upper));
  return row;
}

void LinearProgram::set_row_bounds(int row, double lower, double upper) {
  auto& b = *backend_;
  b.row_lower[static_cast<std::size_t>(row)] = to_clp(lower);
  b.row_upper[static_cast<std::size_t>(row)] = to_clp(upper);
  if (b.loaded) b.model.setRowBounds(row, to_clp(lower), to_clp(upper));
}

void LinearProgram::set_column_bounds(int column, double lower, double upper) {
  auto& b = *backend_;
  b.column_lower[static_cast<std::size_t>(column)] = to_clp(lower);
  b.column_upper[static_cast<std::size_t>(column)] = to_clp(upper);
  if (b.loaded) b.model.setColumnBounds(column, to_clp(lower), to_clp(upper));
}

void LinearProgram::set_column_cost(int column, double cost) {
  auto& b = *backend_;
  b.cost[static_cast<std::size_t>(column)] = cost;
  if (b.loaded) b.model.setObjectiveCoefficient(column, cost);
}

void LinearProgram::set_algorithm(LpAlgorithm algorithm) { backend_->algorithm = algorithm; }

void LinearProgram::set_warm_algorithm(WarmAlgorithm algorithm) {
  backend_->warm_algorithm = algorithm;
}

std::string to_string(WarmAlgorithm algorithm) {
  return algorithm == WarmAlgorithm::dual ? "dual" : "primal";
}

std::string to_string(LpAlgorithm algorithm) {
  switch (algorithm) {
    case LpAlgorithm::automatic:
      return "automatic";
    case LpAlgorithm::dual:
      return "dual";
    case LpAlgorithm::primal:
      return "primal";
    case LpAlgorithm::barrier:
      return "barrier";
  }
  return "?";
}

int LinearProgram::columns() const { return static_cast<int>(backend_->cost.size()); }
int LinearProgram::rows() const { return static_cast<int>(backend_->row_lower.size()); }

LpSolution LinearProgram::solve() { return backend_->loaded ? run(false) : run(true); }

LpSolution LinearProgram::solve_cold(bool presolve) { return run(true, presolve); }

LpSolution LinearProgram::run(bool cold, bool presolve) {
  auto& b = *backend_;
  const auto start = std::chrono::steady_clock::now();
  if (cold) {
    b.model = ClpSimplex();
    b.load();
    b.solve_from_scratch(presolve);
  } else if (b.warm_algorithm == WarmAlgorithm::primal) {
    b.model.primal();
  } else {
    b.model.dual();
  }
  LpSolution solution;
  solution.seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  solution.iterations = b.model.numberIterations();
  switch (b.model.status()) {
    case 0:
      solution.status = LpStatus::optimal;
      break;
    case 1:
      solution.status = LpStatus::infeasible;
      break;
    case 2:
      solution.status = LpStatus::unbounded;
      break;
    default:
      solution.status = LpStatus::failed;
      break;
  }
  if (solution.status == LpStatus::optimal) {
    solution.objective = b.model.objectiveValue();
    const double* x = b.model.primalColumnSolution();
    solution.primal.assign(x, x + b.model.numberColumns());
  }
  return solution;
}

}  // namespace ilgap
