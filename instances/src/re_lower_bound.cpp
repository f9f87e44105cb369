// re-lower-bound: an instance on which replay estimation's imitation gap grows
// as H^{3/2}/N (docs/re-lower-bound.md derives it).

#include "ilgap/instances.hpp"
#include "parameters.hpp"
#include "shapes.hpp"

namespace ilgap {

InstanceSpec re_lower_bound(const InstanceParameters& p) {
  constexpr std::string_view kName = "re-lower-bound";
  const int S = detail::resolve(kName, "states", p.states, 4);
  detail::require_at_least(kName, "states", S, 4);
  detail::require_default_or(kName, "actions", p.actions, 2);
  detail::require_at_least(kName, "horizon", p.horizon, 3);
  detail::require_at_least(kName, "n", p.n, 1);
  detail::LeaverShape shape;
  shape.rare_states = S - 3;
  // k rare states of mass 2/(N + 2k) each leave the common state 1 − 2k/(N + 2k) > 0.
  shape.rare_mass = 2.0 / (static_cast<double>(p.n) + 2.0 * shape.rare_states);
  InstanceSpec spec = detail::leaver_instance(kName, shape, p.horizon);
  spec.parameters = {{"n", p.n}, {"horizon", p.horizon}, {"states", S}, {"actions", 2}};
  return spec;
}

}  // namespace ilgap
