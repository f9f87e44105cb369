// Seeded random instances for property tests (not from the paper).

#include <fmt/format.h>

#include "ilgap/instances.hpp"
#include "parameters.hpp"

namespace ilgap {

// Draw order from Rng(seed), all portable (parameters.hpp): ρ; then for
// t = 0..H−2 and (s, a) in row-major order, the successor set (partial
// Fisher–Yates) and its Dirichlet(1) weights; then r_t(s, a) ~ U[0, 1) for
// t = 0..H−1, (s, a) row-major; then π^E_t(s) uniform for t = 0..H−1, s = 0..S−1.
InstanceSpec random_instance(const InstanceParameters& p, int successors) {
  constexpr std::string_view kName = "random";
  const int S = detail::resolve(kName, "states", p.states, 4);
  const int A = detail::resolve(kName, "actions", p.actions, 3);
  detail::require_at_least(kName, "horizon", p.horizon, 1);
  if (successors < 0 || successors > S)
    detail::reject(kName, "successors", successors,
                   fmt::format("must lie in [0, states = {}] (0: all states)", S));
  const int fan_out = successors == 0 ? S : successors;
  const int H = p.horizon;
  require_memory_fits(
      fmt::format("random: steps x states x actions x successors = {} x {} x {} x {} transition "
                  "entries",
                  detail::transition_steps(H), S, A, fan_out),
      static_cast<double>(sizeof(TransitionEntry)) * detail::transition_steps(H) * S * A * fan_out);

  Rng rng(p.seed);
  InstanceSpec spec = detail::new_spec(kName, H, S, A);
  spec.initial = detail::dirichlet_one(rng, S);

  for (int t = 0; t < detail::transition_steps(H); ++t) {
    auto& list = spec.transitions.emplace_back();
    list.reserve(static_cast<std::size_t>(S * A * fan_out));
    for (int s = 0; s < S; ++s)
      for (int a = 0; a < A; ++a) {
        const auto next = detail::distinct_indices(rng, S, fan_out);
        const auto weights = detail::dirichlet_one(rng, fan_out);
        for (std::size_t k = 0; k < next.size(); ++k) list.push_back({s, a, next[k], weights[k]});
      }
  }
  for (int t = 0; t < H; ++t) {
    auto& list = spec.rewards.emplace_back();
    for (int s = 0; s < S; ++s)
      for (int a = 0; a < A; ++a) list.push_back({s, a, uniform01(rng)});
  }
  for (int t = 0; t < H; ++t) {
    auto& row = spec.expert.emplace_back(static_cast<std::size_t>(S));
    for (auto& action : row) action = detail::uniform_index(rng, A);
  }
  spec.parameters = {{"horizon", H},
                     {"states", S},
                     {"actions", A},
                     {"successors", fan_out},
                     {"seed", static_cast<double>(p.seed)}};
  return spec;
}

}  // namespace ilgap
