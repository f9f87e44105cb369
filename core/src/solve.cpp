#include "ilgap/solve.hpp"

#include <fmt/format.h>

#include <exception>
#include <optional>
#include <stdexcept>

#include "ilgap/errors.hpp"
#include "ilgap/staircase_ipm.hpp"

namespace ilgap {
namespace {

int parse_nonnegative(const std::string& text, const std::string& option) {
  std::size_t used = 0;
  int value = -1;
  try {
    value = std::stoi(text, &used);
  } catch (const std::exception&) {
  }
  if (used != text.size() || value < 0)
    throw InputError(fmt::format("{}: '{}' is not a non-negative integer", option, text));
  return value;
}

}  // namespace

EstimatorOptions estimator_options(const SolveSettings& s, const TabularMDP& mdp) {
  EstimatorOptions options;
  if (!(s.split > 0.0 && s.split < 1.0))
    throw InputError(fmt::format("--split: {} is not in (0, 1)", s.split));
  options.split = s.split;
  options.replay_seed = s.replay_seed;
  if (s.replay != "exact") {
    options.replay_rollouts = parse_nonnegative(s.replay, "--replay");
    if (options.replay_rollouts == 0)
      throw InputError("--replay: use 'exact' or a positive number of rollouts, not 0");
  }
  if (s.second_term == "all")
    options.second_term = SecondTerm::all;
  else if (s.second_term != "d2")
    throw InputError(fmt::format("--re-second-term: '{}' is not d2 or all", s.second_term));
  if (s.fallback != "uniform") {
    options.fallback.fixed_action = parse_nonnegative(s.fallback, "--bc-fallback");
    if (options.fallback.fixed_action >= mdp.actions())
      throw InputError(fmt::format("--bc-fallback: action {} out of range [0, {})",
                                   options.fallback.fixed_action, mdp.actions()));
  }
  return options;
}

LpSolverKind lp_solver_kind(const std::string& name, const TabularMDP& mdp) {
  if (name == "auto") return choose_lp_solver(mdp);
  if (name == "clp") return LpSolverKind::clp;
  if (name == "staircase-ipm") return LpSolverKind::staircase_dense_blocks;
  if (name == "staircase-ipm-sparse") return LpSolverKind::staircase_sparse;
  throw InputError(fmt::format(
      "--lp-solver: '{}' is not clp, staircase-ipm, staircase-ipm-sparse or auto", name));
}

TvMatchingSolver tv_matching_solver(const TabularMDP& mdp, LpSolverKind kind, TvMatchingLp* lp) {
  if (kind == LpSolverKind::clp) {
    if (lp == nullptr) throw std::logic_error("tv_matching_solver: CLP needs its kept model");
    return [lp](const Occupancy& target, const Policy& fallback) {
      return lp->solve(target, fallback);
    };
  }
  StaircaseIpmOptions ipm;
  if (kind == LpSolverKind::staircase_sparse) ipm.normal_equations = NormalEquations::sparse;
  return [&mdp, ipm](const Occupancy& target, const Policy& fallback) {
    return solve_tv_matching_staircase(mdp, target, fallback, ipm).solution;
  };
}

std::vector<Estimate> solve_estimators(const TabularMDP& mdp, const ExpertReference& expert,
                                       const Dataset& data, const SolveSettings& settings) {
  std::vector<Algorithm> algorithms;
  for (const auto& name : settings.algorithms) algorithms.push_back(parse_algorithm(name));
  const LpSolverKind kind = lp_solver_kind(settings.lp_solver, mdp);
  const EstimatorOptions options = estimator_options(settings, mdp);
  std::optional<TvMatchingLp> lp;  // built only for CLP: at large H·S the model is large
  if (kind == LpSolverKind::clp) lp.emplace(mdp);
  const TvMatchingSolver solve = tv_matching_solver(mdp, kind, lp ? &*lp : nullptr);
  std::vector<Estimate> estimates;
  for (const auto algorithm : algorithms)
    estimates.push_back(estimate(algorithm, mdp, expert, data, options, solve));
  return estimates;
}

}  // namespace ilgap
