#include "ilgap/dataset.hpp"

#include <fmt/format.h>

#include "ilgap/errors.hpp"

namespace ilgap {

std::string stream_key(const TabularMDP& mdp) {
  return mdp.name() + "/S=" + std::to_string(mdp.states()) + "/A=" + std::to_string(mdp.actions());
}
namespace {

// Inverse-CDF draw from a sparse row; the last positive entry absorbs rounding.
int draw_successor(std::span<const Successor> row, double u) {
  double cumulative = 0.0;
  for (const auto& succ : row) {
    cumulative += succ.probability;
    if (u < cumulative) return succ.state;
  }
  return row.back().state;
}

int draw_index(const Eigen::Ref<const Eigen::RowVectorXd>& weights, double u) {
  double cumulative = 0.0;
  Eigen::Index last = 0;
  for (Eigen::Index i = 0; i < weights.size(); ++i) {
    if (weights(i) <= 0.0) continue;
    last = i;
    cumulative += weights(i);
    if (u < cumulative) return static_cast<int>(i);
  }
  return static_cast<int>(last);
}

int draw_initial(const TabularMDP& mdp, Rng& rng) {
  return draw_index(mdp.initial().transpose(), uniform01(rng));
}

}  // namespace

Dataset::Dataset(int horizon, std::vector<int> states, std::vector<int> actions)
    : horizon_(horizon),
      size_(horizon == 0 ? 0 : static_cast<int>(states.size()) / horizon),
      steps_(std::make_shared<const Steps>(Steps{std::move(states), std::move(actions)})) {}

Dataset Dataset::slice(int begin, int end) const {
  Dataset part = *this;
  part.first_ = first_ + begin;
  part.size_ = end - begin;
  return part;
}

bool Dataset::operator==(const Dataset& other) const {
  if (horizon_ != other.horizon_ || size_ != other.size_) return false;
  for (int i = 0; i < size_; ++i)
    for (int t = 0; t < horizon_; ++t)
      if (state(i, t) != other.state(i, t) || action(i, t) != other.action(i, t)) return false;
  return true;
}

// The expert is deterministic: one draw per step, for the successor (the same
// stream as sample_rollouts with expert_policy(mdp)).
void require_dataset_fits(std::string_view what, double n, double horizon) {
  require_memory_fits(fmt::format("{} = {} trajectories x H = {} steps", what, n, horizon),
                      2.0 * sizeof(int) * n * horizon);
}

Dataset sample_dataset(const TabularMDP& mdp, int n, Rng& rng) {
  const int H = mdp.horizon();
  require_dataset_fits("N", n, H);
  std::vector<int> states(static_cast<std::size_t>(n) * static_cast<std::size_t>(H));
  std::vector<int> actions(states.size());
  std::size_t k = 0;
  for (int i = 0; i < n; ++i) {
    int s = draw_initial(mdp, rng);
    for (int t = 0; t < H; ++t, ++k) {
      const int action = mdp.expert_action(t, s);
      states[k] = s;
      actions[k] = action;
      if (t + 1 < H) s = draw_successor(mdp.transitions(t).successors(s, action), uniform01(rng));
    }
  }
  return Dataset(H, std::move(states), std::move(actions));
}

Dataset sample_rollouts(const TabularMDP& mdp, const Policy& policy, int n, Rng& rng) {
  const int H = mdp.horizon();
  require_dataset_fits("rollouts", n, H);
  std::vector<int> states, actions;
  states.reserve(static_cast<std::size_t>(n) * static_cast<std::size_t>(H));
  actions.reserve(states.capacity());
  for (int i = 0; i < n; ++i) {
    int s = draw_initial(mdp, rng);
    for (int t = 0; t < H; ++t) {
      const auto row = policy.at(t).row(s);
      // A deterministic row needs no draw, so expert data uses one draw per step.
      Eigen::Index a = 0;
      const int action =
          row.maxCoeff(&a) == 1.0 ? static_cast<int>(a) : draw_index(row, uniform01(rng));
      states.push_back(s);
      actions.push_back(action);
      if (t + 1 < H) s = draw_successor(mdp.transitions(t).successors(s, action), uniform01(rng));
    }
  }
  return Dataset(H, std::move(states), std::move(actions));
}

Occupancy empirical_occupancy(const TabularMDP& mdp, const Dataset& data) {
  Occupancy d(mdp.horizon(), mdp.states(), mdp.actions());
  const double weight = 1.0 / data.size();
  for (int i = 0; i < data.size(); ++i)
    for (int t = 0; t < data.horizon(); ++t) d(t, data.state(i, t), data.action(i, t)) += weight;
  return d;
}

void check_dataset_fits(const TabularMDP& mdp, const Dataset& data) {
  if (data.horizon() != mdp.horizon())
    throw InputError(fmt::format("dataset has horizon {}, the instance has horizon {}",
                                 data.horizon(), mdp.horizon()));
  if (data.size() < 1) throw InputError("dataset has no trajectories");
  for (int i = 0; i < data.size(); ++i)
    for (int t = 0; t < data.horizon(); ++t) {
      const int s = data.state(i, t), a = data.action(i, t);
      const auto where = fmt::format("trajectory {}, t {}", i, t);
      if (s < 0 || s >= mdp.states())
        throw InputError(fmt::format("{}: state {} out of range [0, {})", where, s, mdp.states()));
      if (a < 0 || a >= mdp.actions())
        throw InputError(
            fmt::format("{}: action {} out of range [0, {})", where, a, mdp.actions()));
      if (a != mdp.expert_action(t, s))
        throw InputError(fmt::format("{}: action {} is not the expert's action {} at state {}",
                                     where, a, mdp.expert_action(t, s), s));
      if (t == 0 && mdp.initial()(s) <= 0.0)
        throw InputError(fmt::format("{}: initial state {} has probability 0", where, s));
      if (t > 0) {
        const int previous = data.state(i, t - 1), played = data.action(i, t - 1);
        bool reachable = false;
        for (const auto& succ : mdp.transitions(t - 1).successors(previous, played))
          reachable = reachable || succ.state == s;
        if (!reachable)
          throw InputError(fmt::format("{}: state {} cannot follow (state {}, action {}) at t {}",
                                       where, s, previous, played, t - 1));
      }
    }
}

}  // namespace ilgap
