#pragma once
// Internal to the instances library: the instance shapes that a named
// instance and a parameterised family (families.cpp) share, each built from
// real-valued parameters. Entries of probability 0 are left out, so a shape
// at a named instance's point is that instance's spec entry for entry.

#include <string_view>

#include "ilgap/mdp.hpp"

namespace ilgap::detail {

// Two states, two actions (Theorem tvlb's shape). ρ = (1 − minority,
// minority). P_0: every (s, a) but (1, 1) goes to state 1 with probability
// `mix`, else to 0; (1, 1) goes to state 1 with probability `stay`. P_t, t ≥ 1:
// every (s, a) keeps s with probability `persist`, else switches. Reward for
// t ≥ 1: 1 at state 0, `minority_reward` at state 1 (0 at t = 0). Expert: 0.
struct TwoStateShape {
  double minority = 0.0, mix = 0.5, stay = 1.0, persist = 1.0, minority_reward = 0.0;
};
InstanceSpec two_state_instance(std::string_view name, const TwoStateShape& shape, int horizon);

// Rare states 0 … S−3, common state S−2, bad state S−1; A actions (Theorem
// bclb's shape with good action 0). ρ(rare) = rare_mass each, ρ(common) = the
// rest. At a good state action 0 re-draws from ρ; any other action goes to the
// bad state with probability `to_bad`, else re-draws from ρ. The bad state
// re-draws from ρ with probability `escape`, else stays. Reward 1 for (good
// state, action 0). Expert: action 0.
struct RareStateShape {
  int states = 4, actions = 2;
  double rare_mass = 0.0, to_bad = 1.0, escape = 0.0;
};
InstanceSpec rare_state_instance(std::string_view name, const RareStateShape& shape, int horizon);

// The replay-estimation lower-bound shape (docs/re-lower-bound.md): common
// state 0, rare states 1 … k, then the good sink g = k+1 and the bad sink
// b = k+2. Both actions at the common state re-draw from ρ = (1 − k·rare_mass,
// rare_mass, …, 0, 0). At a rare state, action 0 goes to b with probability
// `split` and to g otherwise; action 1 goes to b with probability `deviate`
// and to g otherwise. The sinks keep their state with probability `stick`,
// else return to the common state. Reward 1 at g (every action, every t).
// Expert: action 0.
struct LeaverShape {
  int rare_states = 1;
  double rare_mass = 0.0, split = 0.5, deviate = 1.0, stick = 1.0;
};
InstanceSpec leaver_instance(std::string_view name, const LeaverShape& shape, int horizon);

}  // namespace ilgap::detail
