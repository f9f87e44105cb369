#pragma once
// Exact per-trial upper bounds on the imitation gap, evaluated on the policy an
// estimator returned (no constants hidden).

#include "ilgap/estimators.hpp"

namespace ilgap {

// Ross & Bagnell's reduction for BC: J(π^E) − J(π) ≤ H Σ_t E_{s ~ d^E_t}[TV(π^E_t(·|s), π_t(·|s))]
// for rewards in [0, 1].
double behaviour_cloning_reduction_bound(const TabularMDP& mdp, const ExpertReference& expert,
                                         const Policy& policy);

// The bound an estimate carries: BC, the reduction above; MM and RE,
// 2 Σ_t TV(d^E_t, τ_t) (eq. final-decomp for MM, eq. MD for RE).
double trial_gap_bound(const TabularMDP& mdp, const ExpertReference& expert, const Estimate& e);

}  // namespace ilgap
