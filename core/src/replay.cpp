#include "ilgap/estimators.hpp"

#include <algorithm>
#include <cmath>

namespace ilgap {
namespace {

// Visits weighted by each trajectory's inclusive prefix weights mapped through `map`.
template <class Map>
Occupancy prefix_weighted_visits(int states, int actions, const Membership& m, const Dataset& data,
                                 Map map) {
  return weighted_visits(states, actions, data, [&](int i) {
    auto weights = prefix_weights(m, data, i);
    for (auto& w : weights) w = map(w);
    return weights;
  });
}

}  // namespace

Occupancy weighted_visits(int states, int actions, const Dataset& data,
                          const std::function<std::vector<double>(int)>& weights) {
  Occupancy visits(data.horizon(), states, actions);
  const double scale = 1.0 / data.size();
  for (int i = 0; i < data.size(); ++i) {
    const auto w = weights(i);
    for (int t = 0; t < data.horizon(); ++t)
      visits(t, data.state(i, t), data.action(i, t)) += scale * w[static_cast<std::size_t>(t)];
  }
  return visits;
}

Membership tabular_membership(const TabularMDP& mdp, const Dataset& d1) {
  Membership m(mdp.horizon(), mdp.states());
  for (int i = 0; i < d1.size(); ++i)
    for (int t = 0; t < d1.horizon(); ++t) m.at(t, d1.state(i, t)) = 1.0;
  return m;
}

// The running product is kept as mantissa · 2^exponent with the mantissa in
// [0.5, 1) (frexp), i.e. in log space with an exact base-2 integer part, and
// rounded to a double once per step by ldexp. So a long soft prefix never
// underflows on the way: P_t is exactly 0 only when M hits 0 or when the true
// value is below half the smallest subnormal (e.g. 0.99^(10^5) ≈ e^-1005), and
// a subnormal P_t is rounded once instead of at every step (a plain running
// product of 0.99s sticks at 50 · 2^-1074 forever). While P_t stays normal the
// result is bit-identical to the plain product: scaling by 2^k is exact.
// Tabular memberships are 0 or 1, so two shortcuts give the same bits without
// frexp/ldexp: after t = 0 (the mantissa is then normalised or 0) a factor 1
// leaves mantissa, exponent and weight as they were, and once the mantissa is
// 0 every later weight stays 0, the vector's initial value.
std::vector<double> prefix_weights(const Membership& m, const Dataset& data, int trajectory) {
  std::vector<double> weights(static_cast<std::size_t>(data.horizon()));
  double mantissa = 1.0;
  long exponent = 0;  // Σ of at most H frexp exponents of [0, 1] factors: fits easily
  for (int t = 0; t < data.horizon(); ++t) {
    const double factor = m.at(t, data.state(trajectory, t));  // inclusive: P_t includes M(t, s_t)
    if (t > 0 && factor == 1.0) {
      weights[static_cast<std::size_t>(t)] = weights[static_cast<std::size_t>(t) - 1];
      continue;
    }
    mantissa *= factor;
    if (mantissa == 0.0) break;
    int scale = 0;
    mantissa = std::frexp(mantissa, &scale);
    exponent += scale;
    // ldexp takes an int; below -2^20 every double rounds to 0 anyway.
    const int clamped = static_cast<int>(std::max(exponent, -(1L << 20)));
    weights[static_cast<std::size_t>(t)] = std::ldexp(mantissa, clamped);
  }
  return weights;
}

// Algorithm 1, lines 4-6 with N_rep = ∞: q_t is the BC mass still carrying
// prefix weight; at each step it is weighted by M(t, s) and pushed through P_t.
Occupancy replay_term_exact(const TabularMDP& mdp, const Policy& bc, const Membership& m) {
  Occupancy term(mdp.horizon(), mdp.states(), mdp.actions());
  Eigen::VectorXd carried = mdp.initial();
  for (int t = 0; t < mdp.horizon(); ++t) {
    Eigen::VectorXd weighted = carried;
    for (int s = 0; s < mdp.states(); ++s) weighted(s) *= m.at(t, s);
    term.at(t) = bc.at(t).array().colwise() * weighted.array();
    if (t + 1 < mdp.horizon()) carried = propagate(mdp.transitions(t), term.at(t));
  }
  return term;
}

Occupancy replay_term_sampled(const TabularMDP& mdp, const Policy& bc, const Membership& m,
                              int rollouts, Rng& rng) {
  const Dataset replay = sample_rollouts(mdp, bc, rollouts, rng);
  return prefix_weighted_visits(mdp.states(), mdp.actions(), m, replay, [](double p) { return p; });
}

Occupancy empirical_residual_term(const TabularMDP& mdp, const Membership& m, const Dataset& data) {
  return empirical_residual_term(mdp.states(), mdp.actions(), m, data);
}

Occupancy empirical_residual_term(int states, int actions, const Membership& m,
                                  const Dataset& data) {
  return prefix_weighted_visits(states, actions, m, data, [](double p) { return 1.0 - p; });
}

}  // namespace ilgap
