// The NLopt drivers of the worst-case search.

#include <algorithm>
#include <exception>

#include <fmt/format.h>
#include <nlopt.hpp>

#include "ilgap/errors.hpp"
#include "ilgap/search.hpp"

namespace ilgap {
namespace {

// Evaluations, the best point so far and the first exception raised inside
// NLopt's callback (rethrown once NLopt has returned).
struct SearchState {
  const SearchProblem* problem;
  const SearchProgress* progress;
  SearchResult* result;
  std::exception_ptr error;
};

double objective(unsigned dimension, const double* x, double* gradient, void* data) {
  (void)gradient;  // derivative-free algorithms only
  auto& state = *static_cast<SearchState*>(data);
  try {
    PointValue value = evaluate_point(*state.problem, std::span<const double>(x, dimension));
    auto& result = *state.result;
    if (result.history.empty() || value.normalised_gap > result.best.normalised_gap)
      result.best = value;
    result.history.push_back(value);
    if (*state.progress)
      (*state.progress)(static_cast<int>(result.history.size()), value, result.best);
    return value.normalised_gap;
  } catch (...) {
    state.error = std::current_exception();
    throw nlopt::forced_stop();
  }
}

// Runs one NLopt algorithm from `start` for at most `evaluations` evaluations.
void run_optimiser(nlopt::algorithm algorithm, SearchState& state, std::vector<double> start,
                   int evaluations, double tolerance) {
  if (evaluations < 1) return;
  const auto& parameters = state.problem->family.parameters;
  std::vector<double> lower, upper, step;
  for (const auto& p : parameters) {
    lower.push_back(p.lower);
    upper.push_back(p.upper);
    step.push_back(0.25 * (p.upper - p.lower));
  }
  nlopt::opt optimiser(algorithm, static_cast<unsigned>(parameters.size()));
  optimiser.set_lower_bounds(lower);
  optimiser.set_upper_bounds(upper);
  optimiser.set_max_objective(objective, &state);
  optimiser.set_maxeval(evaluations);
  if (algorithm == nlopt::LN_SBPLX) {
    optimiser.set_xtol_rel(tolerance);
    // Steps that would leave the box at once are halved by NLopt itself.
    optimiser.set_initial_step(step);
  }
  double best = 0.0;
  try {
    optimiser.optimize(start, best);
  } catch (const nlopt::forced_stop&) {
  } catch (const nlopt::roundoff_limited&) {
    // A result, not a failure: the best point so far stands.
  }
  if (state.error) std::rethrow_exception(state.error);
}

std::vector<double> box_centre(const InstanceFamily& family) {
  std::vector<double> centre;
  for (const auto& p : family.parameters) centre.push_back(0.5 * (p.lower + p.upper));
  return centre;
}

}  // namespace

std::string to_string(SearchMethod method) {
  return method == SearchMethod::local ? "local" : "global";
}

SearchMethod parse_search_method(const std::string& name) {
  if (name == "local") return SearchMethod::local;
  if (name == "global") return SearchMethod::global;
  throw InputError(fmt::format("method: '{}' is not local or global", name));
}

SearchResult search_worst_case(const SearchProblem& problem, const SearchSettings& settings,
                               const SearchProgress& progress) {
  if (settings.evaluations < 1)
    throw InputError(fmt::format("evaluations: {} must be at least 1", settings.evaluations));
  if (problem.trials < 1)
    throw InputError(fmt::format("trials: {} must be at least 1", problem.trials));
  const std::vector<double> start =
      settings.start.empty() ? box_centre(problem.family) : settings.start;
  SearchResult result;
  result.reference = evaluate_point(problem, reference_point(problem.family));
  result.start = evaluate_point(problem, start);
  SearchState state{&problem, &progress, &result, nullptr};
  if (settings.method == SearchMethod::local) {
    run_optimiser(nlopt::LN_SBPLX, state, start, settings.evaluations, settings.tolerance);
  } else {
    // ISRES's stochastic ranking draws from NLopt's generator: seed it.
    nlopt::srand(problem.seed);
    const int global = std::max(1, settings.evaluations * 3 / 4);
    run_optimiser(nlopt::GN_ISRES, state, start, global, settings.tolerance);
    const int used = static_cast<int>(result.history.size());
    run_optimiser(nlopt::LN_SBPLX, state, result.best.theta, settings.evaluations - used,
                  settings.tolerance);
  }
  return result;
}

}  // namespace ilgap
