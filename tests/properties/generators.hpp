#pragma once
// RapidCheck generators for the property tests of the paper's statements.
//
// Every generator draws its sizes with rc::gen::inRange, which scales with
// RapidCheck's size parameter and shrinks towards the lower end, so failing
// cases shrink towards small S, A, H and N (S = A = H = 1, N = 1 first).
// Numbers in [0, 1] lie on the dyadic grid j/1024 (exact in binary), with the
// endpoints 0 and 1 drawn on purpose. Every generated value has a compact
// showValue so that a counter-example can be read and rebuilt by hand.

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <ostream>
#include <string>
#include <vector>

#include <fmt/format.h>
#include <fmt/ranges.h>
#include <rapidcheck.h>
#include <Eigen/Dense>

#include "ilgap/dataset.hpp"
#include "ilgap/estimators.hpp"
#include "ilgap/instances.hpp"
#include "ilgap/mdp.hpp"
#include "ilgap/occupancy.hpp"
#include "ilgap/rng.hpp"

namespace ilgap::prop {

// Bounds of the random tabular instances (the brief of tests/properties).
struct SpecLimits {
  int max_states = 5;
  int max_actions = 4;
  int max_horizon = 6;
  int min_horizon = 1;
};

// One line of a matrix: "a,b;c,d" (rows separated by ';').
inline std::string compact(const Eigen::MatrixXd& m) {
  std::string out;
  for (Eigen::Index r = 0; r < m.rows(); ++r) {
    if (r > 0) out += ';';
    for (Eigen::Index c = 0; c < m.cols(); ++c) {
      if (c > 0) out += ',';
      out += fmt::format("{:.6g}", m(r, c));
    }
  }
  return out;
}

// A number in [0, 1]: exactly 0, exactly 1, or j/1024.
inline rc::Gen<double> unit_interval() {
  return rc::gen::weightedOneOf<double>(
      {{1, rc::gen::just(0.0)},
       {1, rc::gen::just(1.0)},
       {6, rc::gen::map(rc::gen::inRange(0, 1025), [](int j) { return j / 1024.0; })}});
}

// A number in [−1, 1] on the grid j/512.
inline rc::Gen<double> signed_unit_interval() {
  return rc::gen::map(rc::gen::inRange(-512, 513), [](int j) { return j / 512.0; });
}

// A vector in the closed unit ball of R^d (entries on the grid j/512, then
// scaled into the ball when its norm exceeds 1). Call inside a property.
inline Eigen::VectorXd pick_ball_vector(int d) {
  Eigen::VectorXd v(d);
  for (int i = 0; i < d; ++i) v(i) = *signed_unit_interval();
  if (const double norm = v.norm(); norm > 1.0) v /= norm;
  return v;
}

// Integer weights in [0, 8] (or [1, 8]) normalised to a distribution; an
// all-zero draw puts all mass on the first entry.
inline std::vector<double> pick_distribution(int size, bool allow_zero) {
  std::vector<double> weights(static_cast<std::size_t>(size));
  double total = 0.0;
  for (auto& w : weights) {
    w = static_cast<double>(*rc::gen::inRange(allow_zero ? 0 : 1, 9));
    total += w;
  }
  if (total == 0.0) {
    weights[0] = 1.0;
    total = 1.0;
  }
  for (auto& w : weights) w /= total;
  return weights;
}

// A random tabular instance: S ∈ [1, 5], A ∈ [1, 4], H ∈ [1, 6]; ρ with
// possible zeros; each (t, s, a) moves to a random non-empty subset of states
// (sparse) or to all states (dense) with random weights; per-step or shared
// tables; rewards in [0, 1]; a deterministic expert.
inline rc::Gen<InstanceSpec> tabular_spec(SpecLimits limits = {}) {
  return rc::gen::exec([limits] {
    InstanceSpec spec;
    spec.name = "property";
    spec.states = *rc::gen::inRange(1, limits.max_states + 1);
    spec.actions = *rc::gen::inRange(1, limits.max_actions + 1);
    spec.horizon = *rc::gen::inRange(limits.min_horizon, limits.max_horizon + 1);
    const int S = spec.states, A = spec.actions, H = spec.horizon;
    spec.initial = pick_distribution(S, true);

    const bool dense = *rc::gen::arbitrary<bool>();
    const bool per_step_transitions = *rc::gen::arbitrary<bool>();
    const int transition_lists = H == 1 ? 0 : (per_step_transitions ? H - 1 : 1);
    for (int t = 0; t < transition_lists; ++t) {
      auto& list = spec.transitions.emplace_back();
      for (int s = 0; s < S; ++s)
        for (int a = 0; a < A; ++a) {
          // Successor set as a bit mask; 1 = {state 0} is where sparse shrinks to.
          const int mask = dense ? (1 << S) - 1 : *rc::gen::inRange(1, 1 << S);
          std::vector<int> next;
          for (int q = 0; q < S; ++q)
            if (mask & (1 << q)) next.push_back(q);
          const auto weights = pick_distribution(static_cast<int>(next.size()), false);
          for (std::size_t k = 0; k < next.size(); ++k) list.push_back({s, a, next[k], weights[k]});
        }
    }

    const bool per_step_rewards = *rc::gen::arbitrary<bool>();
    for (int t = 0; t < (per_step_rewards ? H : 1); ++t) {
      auto& list = spec.rewards.emplace_back();
      for (int s = 0; s < S; ++s)
        for (int a = 0; a < A; ++a) list.push_back({s, a, *unit_interval()});
    }

    const bool per_step_expert = *rc::gen::arbitrary<bool>();
    for (int t = 0; t < (per_step_expert ? H : 1); ++t) {
      auto& row = spec.expert.emplace_back();
      for (int s = 0; s < S; ++s) row.push_back(*rc::gen::inRange(0, A));
    }
    return spec;
  });
}

// A stochastic policy: each row is either one-hot or integer weights in [0, 8]
// normalised (rows with some zero entries included).
inline Policy pick_policy(int horizon, int states, int actions) {
  Policy policy(horizon, states, actions);
  for (int t = 0; t < horizon; ++t)
    for (int s = 0; s < states; ++s) {
      if (*rc::gen::arbitrary<bool>()) {
        policy(t, s, *rc::gen::inRange(0, actions)) = 1.0;
      } else {
        const auto row = pick_distribution(actions, true);
        for (int a = 0; a < actions; ++a) policy(t, s, a) = row[static_cast<std::size_t>(a)];
      }
    }
  return policy;
}

inline rc::Gen<Policy> stochastic_policy(int horizon, int states, int actions) {
  return rc::gen::exec([=] { return pick_policy(horizon, states, actions); });
}

// A soft membership oracle M(s, t) ∈ [0, 1] with exact 0s and 1s.
inline rc::Gen<Membership> soft_membership(int horizon, int states) {
  return rc::gen::exec([=] {
    Membership m(horizon, states);
    for (int t = 0; t < horizon; ++t)
      for (int s = 0; s < states; ++s) m.at(t, s) = *unit_interval();
    return m;
  });
}

// A discriminator / reward f_t(s, a), one S x A table per step.
struct StepFunction {
  std::vector<Eigen::MatrixXd> steps;
  const Eigen::MatrixXd& at(int t) const { return steps[static_cast<std::size_t>(t)]; }
  // Σ_t Σ_{s,a} f_t(s,a) q_t(s,a): E_q[Σ_t f_t] for an occupancy-like q.
  double integrate(const StepMatrices& q) const {
    double total = 0.0;
    for (int t = 0; t < q.horizon(); ++t) total += at(t).cwiseProduct(q.at(t)).sum();
    return total;
  }
};

// f with entries in [0, 1] (signed: [−1, 1]).
inline rc::Gen<StepFunction> step_function(int horizon, int states, int actions,
                                           bool signed_values = false) {
  return rc::gen::exec([=] {
    StepFunction f;
    for (int t = 0; t < horizon; ++t) {
      Eigen::MatrixXd table(states, actions);
      for (int s = 0; s < states; ++s)
        for (int a = 0; a < actions; ++a)
          table(s, a) = signed_values ? *signed_unit_interval() : *unit_interval();
      f.steps.push_back(std::move(table));
    }
    return f;
  });
}

// An expert dataset of N ∈ [min_n, max_n] trajectories sampled by
// ilgap::sample_dataset from Rng(seed).
struct ExpertData {
  int n = 0;
  std::uint64_t seed = 0;
  Dataset data;
};

inline Dataset sample_expert_data(const TabularMDP& mdp, int n, std::uint64_t seed) {
  Rng rng(seed);
  return sample_dataset(mdp, n, rng);
}

inline rc::Gen<ExpertData> expert_data(const TabularMDP& mdp, int min_n, int max_n) {
  return rc::gen::exec([mdp, min_n, max_n] {
    ExpertData d;
    d.n = *rc::gen::inRange(min_n, max_n + 1);
    d.seed = *rc::gen::arbitrary<std::uint64_t>();
    d.data = sample_expert_data(mdp, d.n, d.seed);
    return d;
  });
}

// The paper's instances with random (N, H) (and S, seed for bc-lower-bound).
struct PaperInstance {
  std::string name;  // mm-lower-bound, bc-lower-bound or mixture
  InstanceParameters parameters;
  InstanceSpec spec;
};

inline rc::Gen<PaperInstance> mm_lower_bound_instance(int max_n = 400, int max_horizon = 12) {
  return rc::gen::exec([=] {
    PaperInstance p{"mm-lower-bound", {}, {}};
    p.parameters.n = *rc::gen::inRange(1, max_n + 1);
    p.parameters.horizon = *rc::gen::inRange(4, max_horizon + 1);
    p.spec = mm_lower_bound(p.parameters);
    return p;
  });
}

inline rc::Gen<PaperInstance> bc_lower_bound_instance(int max_n = 200, int max_horizon = 6) {
  return rc::gen::exec([=] {
    PaperInstance p{"bc-lower-bound", {}, {}};
    p.parameters.states = *rc::gen::inRange(2, 6);
    p.parameters.actions = *rc::gen::inRange(2, 4);
    p.parameters.n = *rc::gen::inRange(std::max(1, p.parameters.states - 2), max_n + 1);
    p.parameters.horizon = *rc::gen::inRange(1, max_horizon + 1);
    p.parameters.seed = *rc::gen::arbitrary<std::uint64_t>();
    p.spec = bc_lower_bound(p.parameters);
    return p;
  });
}

inline rc::Gen<PaperInstance> mixture_instance(int max_n = 200, int max_horizon = 6) {
  return rc::gen::exec([=] {
    PaperInstance p{"mixture", {}, {}};
    p.parameters.states = *rc::gen::inRange(2, 5);
    p.parameters.n = *rc::gen::inRange(std::max(1, p.parameters.states - 2), max_n + 1);
    p.parameters.horizon = *rc::gen::inRange(4, max_horizon + 1);
    p.parameters.seed = *rc::gen::arbitrary<std::uint64_t>();
    p.spec = mixture(p.parameters);
    return p;
  });
}

// Any of the paper's instances (the mixture and bc-lower-bound need small S).
inline rc::Gen<PaperInstance> paper_instance() {
  return rc::gen::oneOf(mm_lower_bound_instance(200, 6), bc_lower_bound_instance(),
                        mixture_instance());
}

// A dataset of mm-lower-bound satisfying the events E1–E3 of Lemma 7:
//   E1: both states are visited at t = 0 and at t = 1 (hence at every t);
//   E2: state 1 is visited k ≤ √N times at t = 0 (δ' = k/N ≤ 1/√N);
//   E3: at t = 1 the empirical state distribution is (½ − δ, ½ + δ), δ ≥ 2/√N.
// States are absorbing from t = 1 and the expert plays action 0, so any
// arrangement of the t = 1 states over trajectories is a valid dataset.
struct LemmaSevenData {
  int n = 0, horizon = 0;
  int at0_state1 = 0;             // k: trajectories starting in state 1
  int at1_state0 = 0;             // m: trajectories in state 0 from t = 1 on
  std::uint64_t arrangement = 0;  // seed of the shuffle of the t = 1 states
  Dataset data;
  double delta_prime() const { return static_cast<double>(at0_state1) / n; }
  double delta() const { return 0.5 - static_cast<double>(at1_state0) / n; }
};

inline Dataset lemma7_dataset(int horizon, int n, int k, int m, std::uint64_t arrangement) {
  std::vector<int> at1(static_cast<std::size_t>(n), 1);
  for (int i = 0; i < m; ++i) at1[static_cast<std::size_t>(i)] = 0;
  Rng rng(arrangement);
  for (int i = n - 1; i > 0; --i) {  // Fisher–Yates
    const auto j = static_cast<std::size_t>(rng() % static_cast<std::uint64_t>(i + 1));
    std::swap(at1[static_cast<std::size_t>(i)], at1[j]);
  }
  std::vector<int> states, actions;
  for (int i = 0; i < n; ++i)
    for (int t = 0; t < horizon; ++t) {
      states.push_back(t == 0 ? (i < k ? 1 : 0) : at1[static_cast<std::size_t>(i)]);
      actions.push_back(0);
    }
  return Dataset(horizon, std::move(states), std::move(actions));
}

// N ∈ [20, max_n] (E3 with m ≥ 1 needs N/2 − 2√N ≥ 1), H ∈ [4, max_horizon].
inline rc::Gen<LemmaSevenData> lemma7_data(int max_n = 400, int max_horizon = 12) {
  return rc::gen::exec([=] {
    LemmaSevenData d;
    d.n = *rc::gen::inRange(20, max_n + 1);
    d.horizon = *rc::gen::inRange(4, max_horizon + 1);
    const double root = std::sqrt(static_cast<double>(d.n));
    const int max_k = static_cast<int>(std::floor(root));
    const int max_m = static_cast<int>(std::floor(d.n / 2.0 - 2.0 * root));
    d.at0_state1 = *rc::gen::inRange(1, max_k + 1);
    d.at1_state0 = *rc::gen::inRange(1, max_m + 1);
    d.arrangement = *rc::gen::arbitrary<std::uint64_t>();
    d.data = lemma7_dataset(d.horizon, d.n, d.at0_state1, d.at1_state0, d.arrangement);
    return d;
  });
}

}  // namespace ilgap::prop

// showValue overloads, found by argument-dependent lookup from rc::show.
namespace ilgap {

inline void showValue(const InstanceSpec& spec, std::ostream& os) {
  os << fmt::format("{{S={} A={} H={} rho=[{}]", spec.states, spec.actions, spec.horizon,
                    fmt::join(spec.initial, ","));
  for (std::size_t t = 0; t < spec.transitions.size(); ++t) {
    os << (spec.transitions.size() == 1 ? " P(all t):" : fmt::format(" P{}:", t));
    int last_s = -1, last_a = -1;
    for (const auto& e : spec.transitions[t]) {
      if (e.state != last_s || e.action != last_a)
        os << fmt::format(" ({},{})->", e.state, e.action);
      else
        os << ',';
      os << fmt::format("{}:{:.4g}", e.next_state, e.probability);
      last_s = e.state;
      last_a = e.action;
    }
  }
  for (std::size_t t = 0; t < spec.rewards.size(); ++t) {
    os << (spec.rewards.size() == 1 ? " r(all t):" : fmt::format(" r{}:", t));
    for (const auto& e : spec.rewards[t])
      if (e.reward != 0.0) os << fmt::format(" ({},{})={:.6g}", e.state, e.action, e.reward);
  }
  os << " expert:";
  for (const auto& row : spec.expert) os << fmt::format(" [{}]", fmt::join(row, ","));
  os << '}';
}

inline void showValue(const Policy& policy, std::ostream& os) {
  os << "{policy rows a|s per t:";
  for (int t = 0; t < policy.horizon(); ++t)
    os << fmt::format(" t{}[{}]", t, prop::compact(policy.at(t)));
  os << '}';
}

inline void showValue(const Membership& m, std::ostream& os) {
  os << "{M(t,s), one [..] per t:";
  for (int t = 0; t < m.horizon(); ++t) {
    os << " [";
    for (int s = 0; s < m.states(); ++s) os << (s ? "," : "") << fmt::format("{:.6g}", m.at(t, s));
    os << ']';
  }
  os << '}';
}

inline void showValue(const Dataset& data, std::ostream& os) {
  os << fmt::format("{{N={} H={} states by trajectory:", data.size(), data.horizon());
  const int shown = std::min(data.size(), 12);
  for (int i = 0; i < shown; ++i) {
    os << " ";
    for (int t = 0; t < data.horizon(); ++t) os << (t ? "," : "") << data.state(i, t);
  }
  if (shown < data.size()) os << " ...";
  os << '}';
}

}  // namespace ilgap

namespace ilgap::prop {

inline void showValue(const StepFunction& f, std::ostream& os) {
  os << "{f_t(s,a):";
  for (std::size_t t = 0; t < f.steps.size(); ++t)
    os << fmt::format(" t{}[{}]", t, compact(f.steps[t]));
  os << '}';
}

inline void showValue(const ExpertData& d, std::ostream& os) {
  os << fmt::format("{{sample_dataset N={} seed={}: ", d.n, d.seed);
  ilgap::showValue(d.data, os);
  os << '}';
}

inline void showValue(const PaperInstance& p, std::ostream& os) {
  os << fmt::format("{{{} n={} horizon={} states={} actions={} seed={}}}", p.name, p.parameters.n,
                    p.parameters.horizon, p.parameters.states, p.parameters.actions,
                    p.parameters.seed);
}

inline void showValue(const LemmaSevenData& d, std::ostream& os) {
  os << fmt::format(
      "{{E1-E3 data N={} H={} k(state 1 at t=0)={} m(state 0 at t>=1)={} arrangement={} "
      "delta'={:.6g} delta={:.6g}}}",
      d.n, d.horizon, d.at0_state1, d.at1_state0, d.arrangement, d.delta_prime(), d.delta());
}

}  // namespace ilgap::prop
