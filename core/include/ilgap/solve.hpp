#pragma once
// One dataset, several estimators: the settings as `ilgap solve` and the
// Python module's ilgap.solve spell them, validated once here for both.

#include <cstdint>
#include <string>
#include <vector>

#include "ilgap/dataset.hpp"
#include "ilgap/estimators.hpp"
#include "ilgap/mdp.hpp"
#include "ilgap/staircase_ipm.hpp"

namespace ilgap {

struct SolveSettings {
  std::vector<std::string> algorithms{"bc", "mm", "re"};
  double split = 0.5;                // RE: |D1| = ⌊split·N⌋ clamped to [1, N−1]
  std::string replay = "exact";      // RE: "exact" (N_rep = ∞) or a number of BC rollouts
  std::uint64_t replay_seed = 0;     // RE: stream of those rollouts
  std::string second_term = "d2";    // RE: residual term over "d2" or "all" of D
  std::string fallback = "uniform";  // BC at unseen (s, t): "uniform" or an action
  // MM/RE: "clp", "staircase-ipm" (dense S x S blocks), "staircase-ipm-sparse"
  // (CHOLMOD) or "auto" (choose_lp_solver's size rule).
  std::string lp_solver = "clp";
};

// The settings as EstimatorOptions for `mdp`; InputError naming the option
// as the command line spells it (e.g. "--split: 1.5 is not in (0, 1)").
EstimatorOptions estimator_options(const SolveSettings& settings, const TabularMDP& mdp);

// The solver `name` stands for on `mdp` ("auto": choose_lp_solver); InputError
// naming --lp-solver for any other name.
LpSolverKind lp_solver_kind(const std::string& name, const TabularMDP& mdp);

// The certified TV-matching solve of `kind` on `mdp`: CLP through `lp`, the
// kept model (required for CLP; it must outlive the solver), else the staircase
// IPM with the normal equations `kind` names.
TvMatchingSolver tv_matching_solver(const TabularMDP& mdp, LpSolverKind kind, TvMatchingLp* lp);

// Runs every estimator of `settings` on `data` (which must fit `mdp`), in the
// order given, with one TV-matching solver shared among them: CLP's kept
// model, or the staircase IPM for large H·S.
std::vector<Estimate> solve_estimators(const TabularMDP& mdp, const ExpertReference& expert,
                                       const Dataset& data, const SolveSettings& settings);

}  // namespace ilgap
