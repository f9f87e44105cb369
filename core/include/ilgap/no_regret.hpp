#pragma once
// An approximate TV-matching solver for instances no LP can hold: the game
//   min_π max_{‖f‖∞ ≤ 1} ½ Σ_t ⟨f_t, d_t^π − τ_t⟩   (= min_π Σ_t TV(d_t^π, τ_t))
// played by a no-regret discriminator (optimistic Hedge between ±1 on every
// (t, s, a) coordinate, i.e. f = tanh(η · optimistic cumulative gain)) against
// a learner that best-responds exactly by backward induction (cost f, ties to
// the smallest action, as ilgap::backward_induction). The average of the
// learner's occupancies lies in the occupancy polytope; the policy read off it
// reproduces it, so its objective is an upper bound on the optimum, and every
// best-response value is a lower bound (weak duality): upper − lower bounds
// the distance to the LP optimum without solving the LP.
//
// Memory: besides the caller's target, one H·S·A table of running sums and the
// returned policy (another H·S·A table); the per-iteration state is H·S.

#include <vector>

#include "ilgap/mdp.hpp"
#include "ilgap/occupancy.hpp"

namespace ilgap {

struct NoRegretOptions {
  int iterations = 1000;
  // Hedge step η_k = step / √k on gains d − τ ∈ [−1, 1].
  double step = 1.0;
  bool optimistic = true;  // predict the next gain by the last one
  int report_every = 0;    // record the bounds every so many iterations (0: last only)
};

struct NoRegretPoint {
  int iteration = 0;
  double upper = 0.0;  // Σ_t TV(d̄_t, τ_t) of the averaged occupancy
  double lower = 0.0;  // best dual value so far
  double seconds = 0.0;
};

struct NoRegretSolution {
  Policy policy;           // read off the averaged occupancy (fallback where it is 0)
  double objective = 0.0;  // Σ_t TV(d_t^policy, τ_t), re-evaluated by a forward pass
  double lower_bound = 0.0;
  std::vector<NoRegretPoint> history;
};

// Solves min_π Σ_t TV(d_t^π, τ_t) approximately. `fallback` gives the policy's
// rows where the averaged occupancy has no mass.
NoRegretSolution solve_tv_matching_no_regret(const TabularMDP& mdp, const Occupancy& target,
                                             const Policy& fallback,
                                             const NoRegretOptions& options = {});

}  // namespace ilgap
