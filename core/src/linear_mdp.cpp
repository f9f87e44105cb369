#include "ilgap/linear_mdp.hpp"

#include <algorithm>
#include <cmath>

#include <fmt/format.h>

#include "ilgap/errors.hpp"

namespace ilgap {
namespace {

[[noreturn]] void reject(const LinearSpec& spec, const std::string& where,
                         const std::string& problem) {
  throw InputError(fmt::format("linear instance {}: {}: {}", spec.name, where, problem));
}

template <class T>
void check_steps(const LinearSpec& spec, const std::vector<T>& tables, const char* field) {
  if (tables.size() != 1 && tables.size() != static_cast<std::size_t>(spec.horizon))
    reject(
        spec, field,
        fmt::format("holds {} entries, expected 1 or horizon = {}", tables.size(), spec.horizon));
}

}  // namespace

std::string to_string(LinearDynamics dynamics) {
  return dynamics == LinearDynamics::redraw ? "redraw" : "absorbing";
}

LinearMDP build_linear_mdp(LinearSpec spec) {
  const int H = spec.horizon, S = spec.states, A = spec.actions, d = spec.dimension;
  if (H < 1) reject(spec, "horizon", fmt::format("{} is not at least 1", H));
  if (S < 1) reject(spec, "states", fmt::format("{} is not at least 1", S));
  if (A < 2) reject(spec, "actions", fmt::format("{} is not at least 2", A));
  if (d < 1) reject(spec, "dimension", fmt::format("{} is not at least 1", d));
  if (spec.initial.size() != S)
    reject(spec, "initial",
           fmt::format("has {} entries, expected states = {}", spec.initial.size(), S));
  for (int s = 0; s < S; ++s)
    if (!(spec.initial(s) >= 0.0))
      reject(spec, fmt::format("initial[{}]", s),
             fmt::format("{} is not a probability", spec.initial(s)));
  if (std::abs(spec.initial.sum() - 1.0) > 1e-9)
    reject(spec, "initial", fmt::format("sums to {:.17g}, not 1", spec.initial.sum()));
  if (!(spec.expert_failure >= 0.0 && spec.expert_failure < 1.0))
    reject(spec, "expert_failure", fmt::format("{} is not in [0, 1)", spec.expert_failure));
  if (spec.expert_failure > 0.0 && spec.dynamics != LinearDynamics::absorbing)
    reject(spec, "expert_failure", "needs absorbing dynamics (redraw has no bad state)");
  check_steps(spec, spec.features, "features");
  check_steps(spec, spec.expert_parameters, "expert_parameters");
  check_steps(spec, spec.reward_weights, "reward_weights");

  LinearMDP mdp;
  for (std::size_t k = 0; k < spec.features.size(); ++k) {
    const auto& phi = spec.features[k];
    if (phi.rows() != static_cast<Eigen::Index>(S) * A || phi.cols() != d)
      reject(spec, fmt::format("features[{}]", k),
             fmt::format("is {} x {}, expected (states·actions) x dimension = {} x {}", phi.rows(),
                         phi.cols(), S * A, d));
    for (Eigen::Index row = 0; row < phi.rows(); ++row) {
      const double norm = phi.row(row).norm();
      if (!std::isfinite(norm) || norm > 1.0 + 1e-12)
        reject(spec, fmt::format("features[{}] at state {}, action {}", k, row / A, row % A),
               fmt::format("has norm {:.17g}, not finite and at most 1", norm));
      mdp.lipschitz_ = std::max(mdp.lipschitz_, norm);
    }
  }
  for (std::size_t k = 0; k < spec.expert_parameters.size(); ++k) {
    const auto& theta = spec.expert_parameters[k];
    if (theta.size() != d || !(std::abs(theta.norm() - 1.0) <= 1e-9))
      reject(spec, fmt::format("expert_parameters[{}]", k),
             fmt::format("must be a unit vector of dimension {} (size {}, norm {:.17g})", d,
                         theta.size(), theta.norm()));
  }
  for (std::size_t k = 0; k < spec.reward_weights.size(); ++k)
    if (spec.reward_weights[k].size() != d + 1 || !spec.reward_weights[k].allFinite())
      reject(spec, fmt::format("reward_weights[{}]", k),
             fmt::format("must be finite of dimension + 1 = {} (size {})", d + 1,
                         spec.reward_weights[k].size()));

  mdp.spec_ = std::move(spec);
  const LinearSpec& s = mdp.spec_;
  const int total = mdp.states();
  mdp.initial_ = Eigen::VectorXd::Zero(total);
  mdp.initial_.head(S) = s.initial;

  // π^E_t(s) = argmax_a ⟨θ*_t, φ_t(s,a)⟩; one table unless θ* or φ varies with t.
  const bool shared_expert = s.expert_parameters.size() == 1 && s.features.size() == 1;
  const int expert_steps = shared_expert ? 1 : H;
  for (int t = 0; t < expert_steps; ++t) {
    auto& row = mdp.experts_.emplace_back(static_cast<std::size_t>(total), 0);
    for (int state = 0; state < S; ++state)
      row[static_cast<std::size_t>(state)] = linear_argmax(mdp, t, state, mdp.expert_parameter(t));
  }
  // r_t(s,a) = ⟨ω*_t, (φ_t(s,a), 1)⟩ at good states, 0 at b.
  const bool shared_reward = s.reward_weights.size() == 1 && s.features.size() == 1;
  for (int t = 0; t < (shared_reward ? 1 : H); ++t) {
    auto& r = mdp.rewards_.emplace_back(Eigen::MatrixXd::Zero(total, A));
    const Eigen::VectorXd& omega = mdp.reward_weights(t);
    const Eigen::VectorXd linear = mdp.features(t) * omega.head(d);
    for (int state = 0; state < S; ++state)
      for (int a = 0; a < A; ++a) {
        const double value = linear(state * A + a) + omega(d);
        if (!(value >= -1e-12 && value <= 1.0 + 1e-12))
          reject(mdp.spec_, fmt::format("reward_weights[{}] at state {}, action {}", t, state, a),
                 fmt::format("give reward {:.17g}, outside [0, 1]", value));
        r(state, a) = std::clamp(value, 0.0, 1.0);
      }
  }
  return mdp;
}

Eigen::VectorXd LinearMDP::feature(int t, int s, int a) const {
  if (s >= good_states()) return Eigen::VectorXd::Zero(dimension());
  return features(t).row(static_cast<Eigen::Index>(s) * actions() + a).transpose();
}

int linear_argmax(const LinearMDP& mdp, int t, int s, const Eigen::VectorXd& theta) {
  if (s >= mdp.good_states()) return 0;
  const int A = mdp.actions();
  const auto block = mdp.features(t).middleRows(static_cast<Eigen::Index>(s) * A, A);
  const Eigen::VectorXd scores = block * theta;
  int best = 0;
  for (int a = 1; a < A; ++a)
    if (scores(a) > scores(best)) best = a;
  return best;
}

double linear_margin(const LinearMDP& mdp, int t, int s, const Eigen::VectorXd& theta) {
  if (s >= mdp.good_states()) return 0.0;
  const int A = mdp.actions();
  const auto block = mdp.features(t).middleRows(static_cast<Eigen::Index>(s) * A, A);
  const Eigen::VectorXd scores = block * theta;
  Eigen::Index best = 0;
  scores.maxCoeff(&best);
  double runner_up = -kInfinity;
  for (Eigen::Index a = 0; a < A; ++a)
    if (a != best) runner_up = std::max(runner_up, scores(a));
  return scores(best) - runner_up;
}

Policy classifier_policy(const LinearMDP& mdp, const std::vector<Eigen::VectorXd>& thetas) {
  const int H = mdp.horizon(), S = mdp.states();
  std::vector<std::vector<int>> choice(static_cast<std::size_t>(H));
  for (int t = 0; t < H; ++t) {
    const auto& theta = thetas.size() == 1 ? thetas[0] : thetas[static_cast<std::size_t>(t)];
    auto& row = choice[static_cast<std::size_t>(t)];
    row.resize(static_cast<std::size_t>(S));
    for (int s = 0; s < S; ++s) row[static_cast<std::size_t>(s)] = linear_argmax(mdp, t, s, theta);
  }
  return Policy::deterministic(H, S, mdp.actions(), choice);
}

Policy linear_expert_policy(const LinearMDP& mdp) {
  std::vector<Eigen::VectorXd> thetas;
  for (int t = 0; t < (mdp.shared_expert() ? 1 : mdp.horizon()); ++t)
    thetas.push_back(mdp.expert_parameter(t));
  return classifier_policy(mdp, thetas);
}

namespace {

// The forward pass of linear_mdp.hpp; `weight(t, s)` multiplies the mass at s.
template <class Weight>
Occupancy weighted_forward(const LinearMDP& mdp, const Policy& policy, Weight weight) {
  const int H = mdp.horizon(), S = mdp.good_states(), A = mdp.actions();
  Occupancy term(H, mdp.states(), A);
  Eigen::VectorXd carried = mdp.initial();
  for (int t = 0; t < H; ++t) {
    for (int s = 0; s < mdp.states(); ++s)
      term.at(t).row(s) = policy.at(t).row(s) * (carried(s) * weight(t, s));
    if (t + 1 == H) break;
    if (mdp.dynamics() == LinearDynamics::redraw) {
      carried = mdp.initial() * term.at(t).sum();
      continue;
    }
    // Survivors and failures summed apart (not total − survivors), so that a
    // policy that never fails puts exactly 0 at b when q = 0.
    double expert = 0.0, failed = term.at(t).row(mdp.bad_state()).sum();
    for (int s = 0; s < S; ++s)
      for (int a = 0; a < A; ++a) (a == mdp.expert_action(t, s) ? expert : failed) += term(t, s, a);
    const double q = mdp.expert_failure();
    carried = mdp.initial() * (expert * (1.0 - q));
    carried(mdp.bad_state()) = failed + expert * q;
  }
  return term;
}

}  // namespace

Occupancy linear_occupancy(const LinearMDP& mdp, const Policy& policy) {
  return weighted_forward(mdp, policy, [](int, int) { return 1.0; });
}

Occupancy linear_replay_term(const LinearMDP& mdp, const Policy& policy, const Membership& m) {
  return weighted_forward(mdp, policy, [&](int t, int s) { return m.at(t, s); });
}

double linear_expected_reward(const LinearMDP& mdp, const Occupancy& d) {
  double total = 0.0;
  for (int t = 0; t < mdp.horizon(); ++t) total += d.at(t).cwiseProduct(mdp.reward(t)).sum();
  return total;
}

Eigen::MatrixXd reward_feature_moments(const LinearMDP& mdp, const Occupancy& d) {
  const int H = mdp.horizon(), S = mdp.good_states(), A = mdp.actions(), dim = mdp.dimension();
  Eigen::MatrixXd moments = Eigen::MatrixXd::Zero(dim + 1, H);
  for (int t = 0; t < H; ++t) {
    const Eigen::MatrixXd& phi = mdp.features(t);
    for (int s = 0; s < S; ++s)
      for (int a = 0; a < A; ++a) {
        const double mass = d(t, s, a);
        if (mass == 0.0) continue;
        moments.col(t).head(dim) +=
            mass * phi.row(static_cast<Eigen::Index>(s) * A + a).transpose();
        moments(dim, t) += mass;
      }
  }
  return moments;
}

double linear_ipm(const Eigen::MatrixXd& moments, const Eigen::MatrixXd& other) {
  return (moments - other).cwiseAbs().sum();
}

double linear_ipm_l2(const Eigen::MatrixXd& moments, const Eigen::MatrixXd& other) {
  return (moments - other).colwise().norm().sum();
}

namespace {

int draw_from(const std::vector<double>& cumulative, double u) {
  const auto it = std::upper_bound(cumulative.begin(), cumulative.end(), u);
  return static_cast<int>(std::min<std::ptrdiff_t>(
      it - cumulative.begin(), static_cast<std::ptrdiff_t>(cumulative.size()) - 1));
}

}  // namespace

Dataset sample_linear_dataset(const LinearMDP& mdp, int n, Rng& rng) {
  const int H = mdp.horizon();
  std::vector<double> cumulative(static_cast<std::size_t>(mdp.good_states()));
  double running = 0.0;
  for (int s = 0; s < mdp.good_states(); ++s)
    cumulative[static_cast<std::size_t>(s)] = running += mdp.initial()(s);
  std::vector<int> states, actions;
  states.reserve(static_cast<std::size_t>(n) * static_cast<std::size_t>(H));
  actions.reserve(states.capacity());
  const double q = mdp.expert_failure();
  for (int i = 0; i < n; ++i) {
    bool alive = true;
    for (int t = 0; t < H; ++t) {
      // The expert's action redraws from ρ, or (probability q) fails for good.
      const int s = alive ? draw_from(cumulative, uniform01(rng) * running) : mdp.bad_state();
      states.push_back(s);
      actions.push_back(mdp.expert_action(t, s));
      if (alive && q > 0.0 && t + 1 < H && uniform01(rng) < q) alive = false;
    }
  }
  return Dataset(H, std::move(states), std::move(actions));
}

InstanceSpec linear_to_tabular(const LinearMDP& mdp) {
  const int H = mdp.horizon(), S = mdp.good_states(), A = mdp.actions(), total = mdp.states();
  const bool per_step = mdp.has_bad_state() && !(mdp.shared_expert() && mdp.shared_features());
  const int kernels = H <= 1 ? 0 : (per_step ? H - 1 : 1);
  const double entries = static_cast<double>(kernels) * S * A * S;
  if (entries > 1e7)
    throw InputError(
        fmt::format("linear instance {}: {:.3g} transition entries are too many "
                    "for a tabular instance (at most 1e7)",
                    mdp.name(), entries));
  InstanceSpec spec;
  spec.name = mdp.name();
  spec.horizon = H;
  spec.states = total;
  spec.actions = A;
  spec.initial.assign(mdp.initial().data(), mdp.initial().data() + total);
  for (int t = 0; t < kernels; ++t) {
    auto& list = spec.transitions.emplace_back();
    for (int s = 0; s < S; ++s)
      for (int a = 0; a < A; ++a) {
        if (mdp.has_bad_state() && a != mdp.expert_action(t, s)) {
          list.push_back({s, a, mdp.bad_state(), 1.0});
          continue;
        }
        const double survive = 1.0 - mdp.expert_failure();
        for (int next = 0; next < S; ++next)
          if (const double p = mdp.initial()(next); p > 0.0)
            list.push_back({s, a, next, p * survive});
        if (mdp.expert_failure() > 0.0)
          list.push_back({s, a, mdp.bad_state(), mdp.expert_failure()});
      }
    if (mdp.has_bad_state())
      for (int a = 0; a < A; ++a) list.push_back({mdp.bad_state(), a, mdp.bad_state(), 1.0});
  }
  for (int t = 0; t < H; ++t) {
    auto& list = spec.rewards.emplace_back();
    for (int s = 0; s < total; ++s)
      for (int a = 0; a < A; ++a)
        if (const double r = mdp.reward(t)(s, a); r != 0.0) list.push_back({s, a, r});
    auto& row = spec.expert.emplace_back();
    for (int s = 0; s < total; ++s) row.push_back(mdp.expert_action(t, s));
  }
  spec.parameters = mdp.spec().parameters;
  return spec;
}

}  // namespace ilgap
