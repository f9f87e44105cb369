#pragma once
// A small LP interface: add columns and rows, solve, change bounds, re-solve.
// Only core/src/lp_clp.cpp knows the solver (COIN-OR CLP). The model is kept
// between solves, so changing row bounds and re-solving warm-starts from the
// previous basis.

#include <limits>
#include <memory>
#include <span>
#include <string>
#include <vector>

namespace ilgap {

inline constexpr double kInfinity = std::numeric_limits<double>::infinity();

enum class LpStatus { optimal, infeasible, unbounded, failed };

// The algorithm of a cold solve. `automatic` is CLP's initialSolve (presolve,
// then its choice of simplex): the default, and the path the sweeps' results
// were recorded with.
enum class LpAlgorithm { automatic, dual, primal, barrier };
std::string to_string(LpAlgorithm algorithm);

// The simplex of a warm re-solve from the previous basis. `dual` is the
// default and the path the sweeps' results were recorded with: changed bounds
// keep the basis dual feasible. `primal` repairs primal feasibility instead;
// on the capped split it needs less time (docs/performance.md), but it may end
// at another optimal vertex.
enum class WarmAlgorithm { dual, primal };
std::string to_string(WarmAlgorithm algorithm);

struct LpSolution {
  LpStatus status = LpStatus::failed;
  double objective = 0.0;
  std::vector<double> primal;
  int iterations = 0;
  double seconds = 0.0;
};

class LinearProgram {
 public:
  LinearProgram();
  ~LinearProgram();
  LinearProgram(LinearProgram&&) noexcept;
  LinearProgram& operator=(LinearProgram&&) noexcept;

  // Minimisation. Returns the column index.
  int add_column(double lower, double upper, double cost);
  // A column with entries in existing rows; after a solve it joins the kept
  // model nonbasic, so the next solve still warm-starts.
  int add_column(double lower, double upper, double cost, std::span<const int> rows,
                 std::span<const double> coefficients);
  // Σ coefficients[k] x[columns[k]] in [lower, upper]. Returns the row index.
  // After a solve it joins the kept model, which the next solve warm-starts.
  int add_row(std::span<const int> columns, std::span<const double> coefficients, double lower,
              double upper);
  void set_row_bounds(int row, double lower, double upper);
  void set_column_bounds(int column, double lower, double upper);
  void set_column_cost(int column, double cost);
  void set_algorithm(LpAlgorithm algorithm);
  void set_warm_algorithm(WarmAlgorithm algorithm);
  int columns() const;
  int rows() const;

  // Warm-starts from the previous basis when the model was solved before.
  LpSolution solve();
  // Reloads the model and solves from scratch, ignoring any previous basis;
  // without presolve, the vertex is not passed through postsolve's rounding.
  LpSolution solve_cold(bool presolve = true);

 private:
  LpSolution run(bool cold, bool presolve = true);
  struct Backend;
  std::unique_ptr<Backend> backend_;
};

}  // namespace ilgap
