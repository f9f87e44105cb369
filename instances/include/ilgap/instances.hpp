#pragma once
// The paper's tabular instances, built as InstanceSpecs (then build_mdp).
// Paper states/actions s_1, s_2, a_1, a_2 are our 0-based 0, 1.

#include <cstdint>
#include <string>
#include <vector>

#include "ilgap/mdp.hpp"

namespace ilgap {

struct InstanceParameters {
  int n = 100;  // number of expert trajectories the instance is tuned to
  int horizon = 20;
  int states = 0;   // 0: the instance's default
  int actions = 0;  // 0: the instance's default
  std::uint64_t seed = 0;
};

// Theorem tvlb (Fig. mm-lowerbound): ρ = (1 − 1/√N, 1/√N); at t = 0 every action
// but (1, 1) goes to Unif(S), action 1 at state 1 stays; absorbing from t = 1;
// r_t(0, ·) = 1 for t ≥ 1. Expert: action 0. Needs H ≥ 4, S = A = 2.
InstanceSpec mm_lower_bound(const InstanceParameters& p);

// Theorem bclb (Rajaraman et al. 2020): good states 0..S−2, bad absorbing S−1;
// ρ(s) = 1/(N+1) for s ≤ S−3, ρ(S−2) = 1 − (S−2)/(N+1); one good action per
// (s, t) drawn from the seed re-draws the state from ρ, all others go to the
// bad state; reward 1 for (good state, good action). Defaults S = 6, A = 2.
InstanceSpec bc_lower_bound(const InstanceParameters& p);

// docs/re-lower-bound.md: a common state that re-draws itself or one of
// k = S − 3 rare states (mass 2/(N + 2k) each); a rare state's expert action
// splits evenly between a rewarding sink and a bad sink, its other action goes
// to the bad sink. Replay estimation's gap is Θ(H^{3/2}/N). Default S = 4, A = 2.
InstanceSpec re_lower_bound(const InstanceParameters& p);

// Remark bothbad: a fair coin between mm-lower-bound and bc-lower-bound as one
// MDP (disjoint union, ρ halved). `states` is the bc part's S; A = 2.
InstanceSpec mixture(const InstanceParameters& p);

// Fig. mm_sucks: two states, action 0 sends both to Unif, action 1 at state 1
// stays (at state 0 it acts as action 0); ρ uniform; reward 1 at state 0.
InstanceSpec fig2(const InstanceParameters& p);

// Fig. bc_sucks: S−1 good states and a bad absorbing one; action 0 goes to
// Unif(good), every other action to the bad state; ρ = Unif(good); reward 1
// for (good, 0). Defaults S = 6, A = 2.
InstanceSpec fig3(const InstanceParameters& p);

// Random test instance, seeded: Dirichlet(1) initial distribution and
// transition rows over `successors` next states drawn without replacement
// (0: all states, dense), rewards uniform on [0, 1], a uniformly random
// deterministic expert. Defaults S = 4, A = 3.
InstanceSpec random_instance(const InstanceParameters& p, int successors = 0);

// The disjoint union of two instances with the same H and A, starting in the
// first with probability `weight`.
InstanceSpec disjoint_union(const InstanceSpec& first, const InstanceSpec& second, double weight,
                            const std::string& name);

// Names accepted by make_instance, in a stable order.
const std::vector<std::string>& instance_names();
// Builds a named instance; throws InputError for unknown names or parameters
// out of range (naming the parameter and its value). `successors` is
// random_instance's (the other instances have none and ignore it).
InstanceSpec make_instance(const std::string& name, const InstanceParameters& p,
                           int successors = 0);

}  // namespace ilgap
