// The tabular vignettes of the paper's Section 2: Fig. mm_sucks (fig2) and
// Fig. bc_sucks (fig3). Both are stationary, so every part is one shared list.

#include "ilgap/instances.hpp"
#include "parameters.hpp"

namespace ilgap {

// Fig. mm_sucks: the expert's (green) action 0 re-draws the state from
// Unif{0, 1}; the red action 1 at state 1 keeps it there (at state 0, action 1
// behaves as action 0). ρ uniform, r_t(0, ·) = 1 (the paper gives no reward;
// this one makes time spent in state 1 costly, as the text suggests).
InstanceSpec fig2(const InstanceParameters& p) {
  constexpr std::string_view kName = "fig2";
  detail::require_default_or(kName, "states", p.states, 2);
  detail::require_default_or(kName, "actions", p.actions, 2);
  detail::require_at_least(kName, "horizon", p.horizon, 1);

  InstanceSpec spec = detail::new_spec(kName, p.horizon, 2, 2);
  spec.initial = {0.5, 0.5};
  detail::set_shared_transitions(spec, {{0, 0, 0, 0.5},
                                        {0, 0, 1, 0.5},
                                        {0, 1, 0, 0.5},
                                        {0, 1, 1, 0.5},
                                        {1, 0, 0, 0.5},
                                        {1, 0, 1, 0.5},
                                        {1, 1, 1, 1.0}});
  spec.rewards = {{{0, 0, 1.0}, {0, 1, 1.0}}};
  spec.expert = {{0, 0}};
  spec.parameters = {{"horizon", p.horizon}, {"states", 2}, {"actions", 2}};
  return spec;
}

// Fig. bc_sucks: good states 0..S−2 (the paper's s_1..s_n) and the bad state
// S−1 (s_x). Action 0 (green) re-draws from Unif(good), every other action
// (red) goes to the bad state, which absorbs under every action. ρ = Unif(good),
// r(good, 0) = 1. The expert plays 0 everywhere.
InstanceSpec fig3(const InstanceParameters& p) {
  constexpr std::string_view kName = "fig3";
  const int S = detail::resolve(kName, "states", p.states, 6);
  const int A = detail::resolve(kName, "actions", p.actions, 2);
  detail::require_at_least(kName, "states", S, 2);
  detail::require_at_least(kName, "actions", A, 2);
  detail::require_at_least(kName, "horizon", p.horizon, 1);

  const int bad = S - 1;
  const double uniform_good = 1.0 / static_cast<double>(bad);
  InstanceSpec spec = detail::new_spec(kName, p.horizon, S, A);
  spec.initial.assign(static_cast<std::size_t>(S), uniform_good);
  spec.initial[static_cast<std::size_t>(bad)] = 0.0;

  std::vector<TransitionEntry> kernel;
  std::vector<RewardEntry> reward;
  for (int s = 0; s < bad; ++s) {
    for (int next = 0; next < bad; ++next) kernel.push_back({s, 0, next, uniform_good});
    for (int a = 1; a < A; ++a) kernel.push_back({s, a, bad, 1.0});
    reward.push_back({s, 0, 1.0});
  }
  for (int a = 0; a < A; ++a) kernel.push_back({bad, a, bad, 1.0});
  detail::set_shared_transitions(spec, std::move(kernel));
  spec.rewards = {std::move(reward)};
  spec.expert = {std::vector<int>(static_cast<std::size_t>(S), 0)};
  spec.parameters = {{"horizon", p.horizon}, {"states", S}, {"actions", A}};
  return spec;
}

}  // namespace ilgap
