// The two lower-bound instances of the paper's Section 3: mm-lower-bound
// (Theorem tvlb, Fig. mm-lowerbound) and bc-lower-bound (Theorem bclb, the
// instance of Rajaraman et al. 2020, Theorem 6.1). See docs/instances.md.

#include <fmt/format.h>
#include <cmath>

#include "ilgap/instances.hpp"
#include "parameters.hpp"
#include "shapes.hpp"

namespace ilgap {

// Theorem tvlb, Appendix "Lower bounding the imitation gap of Empirical Moment
// Matching" (0-based: the paper's s_1, s_2, a_1, a_2, t = 1 are our 0, 1, 0, 1, t = 0).
InstanceSpec mm_lower_bound(const InstanceParameters& p) {
  constexpr std::string_view kName = "mm-lower-bound";
  detail::require_default_or(kName, "states", p.states, 2);
  detail::require_default_or(kName, "actions", p.actions, 2);
  detail::require_at_least(kName, "horizon", p.horizon, 4);
  detail::require_at_least(kName, "n", p.n, 1);

  // ρ = (1 − 1/√N, 1/√N); P_0 re-draws from Unif{0, 1} except (1, 1), which
  // stays; absorbing from t = 1; eq. reward: r_t(0, ·) = 1 for t ≥ 1.
  detail::TwoStateShape shape;
  shape.minority = 1.0 / std::sqrt(static_cast<double>(p.n));
  InstanceSpec spec = detail::two_state_instance(kName, shape, p.horizon);
  spec.parameters = {{"n", p.n}, {"horizon", p.horizon}, {"states", 2}, {"actions", 2}};
  return spec;
}

// Theorem bclb (Section "Lower bounding the Imitation gap of Behavior Cloning").
// The good action g_t(s) is drawn for t = 0..H−1 (outer) and s = 0..S−2 (inner)
// from Rng(seed) by uniform_index.
InstanceSpec bc_lower_bound(const InstanceParameters& p) {
  constexpr std::string_view kName = "bc-lower-bound";
  const int S = detail::resolve(kName, "states", p.states, 6);
  const int A = detail::resolve(kName, "actions", p.actions, 2);
  detail::require_at_least(kName, "states", S, 2);
  detail::require_at_least(kName, "actions", A, 2);
  detail::require_at_least(kName, "horizon", p.horizon, 1);
  detail::require_at_least(kName, "n", p.n, 1);
  // ρ(S−2) = 1 − (S−2)/(N+1) > 0  ⇔  N ≥ S − 2.
  if (static_cast<long long>(p.n) < static_cast<long long>(S) - 2)
    detail::reject(kName, "n", p.n,
                   fmt::format("is too small for states = {}: rho(S-2) = 1 - (S-2)/(n+1) = "
                               "1 - {}/{} must be positive, which needs n >= states - 2 = {}",
                               S, S - 2, static_cast<long long>(p.n) + 1, S - 2));

  const int H = p.horizon;
  const int bad = S - 1;
  const double denominator = static_cast<double>(p.n) + 1.0;

  InstanceSpec spec = detail::new_spec(kName, H, S, A);
  spec.initial.assign(static_cast<std::size_t>(S), 0.0);
  for (int s = 0; s + 1 < bad; ++s) spec.initial[static_cast<std::size_t>(s)] = 1.0 / denominator;
  spec.initial[static_cast<std::size_t>(bad - 1)] =
      (denominator - static_cast<double>(S - 2)) / denominator;

  Rng rng(p.seed);
  std::vector<std::vector<int>> good(static_cast<std::size_t>(H));
  for (auto& row : good) {
    row.assign(static_cast<std::size_t>(S), 0);  // the bad state's entry stays 0
    for (int s = 0; s < bad; ++s) row[static_cast<std::size_t>(s)] = detail::uniform_index(rng, A);
  }

  for (int t = 0; t < detail::transition_steps(H); ++t) {
    auto& list = spec.transitions.emplace_back();
    for (int s = 0; s < bad; ++s)
      for (int a = 0; a < A; ++a) {
        if (a == good[static_cast<std::size_t>(t)][static_cast<std::size_t>(s)]) {
          for (int next = 0; next < bad; ++next)
            if (const double q = spec.initial[static_cast<std::size_t>(next)]; q > 0.0)
              list.push_back({s, a, next, q});
        } else {
          list.push_back({s, a, bad, 1.0});
        }
      }
    for (int a = 0; a < A; ++a) list.push_back({bad, a, bad, 1.0});
  }
  for (int t = 0; t < H; ++t) {
    auto& list = spec.rewards.emplace_back();
    for (int s = 0; s < bad; ++s)
      list.push_back({s, good[static_cast<std::size_t>(t)][static_cast<std::size_t>(s)], 1.0});
  }
  spec.expert = std::move(good);
  spec.parameters = {{"n", p.n},
                     {"horizon", H},
                     {"states", S},
                     {"actions", A},
                     {"seed", static_cast<double>(p.seed)}};
  return spec;
}

}  // namespace ilgap
