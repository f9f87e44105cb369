// The shapes shared by named instances and families (shapes.hpp).

#include "shapes.hpp"

#include "parameters.hpp"

namespace ilgap::detail {
namespace {

// Appends (s, a) → next with probability p unless p is 0.
void add(std::vector<TransitionEntry>& list, int s, int a, int next, double p) {
  if (p > 0.0) list.push_back({s, a, next, p});
}

}  // namespace

InstanceSpec two_state_instance(std::string_view name, const TwoStateShape& shape, int horizon) {
  InstanceSpec spec = new_spec(name, horizon, 2, 2);
  spec.initial = {1.0 - shape.minority, shape.minority};

  std::vector<TransitionEntry> first_step;
  for (int s = 0; s < 2; ++s)
    for (int a = 0; a < 2; ++a) {
      const double to_minority = s == 1 && a == 1 ? shape.stay : shape.mix;
      add(first_step, s, a, 0, 1.0 - to_minority);
      add(first_step, s, a, 1, to_minority);
    }
  std::vector<TransitionEntry> later;
  for (int s = 0; s < 2; ++s)
    for (int a = 0; a < 2; ++a) {
      add(later, s, a, s, shape.persist);
      add(later, s, a, 1 - s, 1.0 - shape.persist);
    }
  if (transition_steps(horizon) > 0) spec.transitions.push_back(std::move(first_step));
  for (int t = 1; t < transition_steps(horizon); ++t) spec.transitions.push_back(later);

  std::vector<RewardEntry> reward{{0, 0, 1.0}, {0, 1, 1.0}};
  if (shape.minority_reward > 0.0) {
    reward.push_back({1, 0, shape.minority_reward});
    reward.push_back({1, 1, shape.minority_reward});
  }
  spec.rewards.emplace_back();
  for (int t = 1; t < horizon; ++t) spec.rewards.push_back(reward);
  spec.expert = {{0, 0}};
  return spec;
}

InstanceSpec rare_state_instance(std::string_view name, const RareStateShape& shape, int horizon) {
  const int S = shape.states, A = shape.actions, bad = S - 1, common = S - 2;
  InstanceSpec spec = new_spec(name, horizon, S, A);
  spec.initial.assign(static_cast<std::size_t>(S), shape.rare_mass);
  spec.initial[static_cast<std::size_t>(common)] = 1.0 - shape.rare_mass * common;
  spec.initial[static_cast<std::size_t>(bad)] = 0.0;

  std::vector<TransitionEntry> kernel;
  auto redraw = [&](int s, int a, double weight) {
    for (int next = 0; next < bad; ++next)
      add(kernel, s, a, next, weight * spec.initial[static_cast<std::size_t>(next)]);
  };
  for (int s = 0; s < bad; ++s)
    for (int a = 0; a < A; ++a) {
      if (a == 0) {
        redraw(s, a, 1.0);
      } else {
        redraw(s, a, 1.0 - shape.to_bad);
        add(kernel, s, a, bad, shape.to_bad);
      }
    }
  for (int a = 0; a < A; ++a) {
    redraw(bad, a, shape.escape);
    add(kernel, bad, a, bad, 1.0 - shape.escape);
  }
  set_shared_transitions(spec, std::move(kernel));

  auto& reward = spec.rewards.emplace_back();
  for (int s = 0; s < bad; ++s) reward.push_back({s, 0, 1.0});
  spec.expert = {std::vector<int>(static_cast<std::size_t>(S), 0)};
  return spec;
}

InstanceSpec leaver_instance(std::string_view name, const LeaverShape& shape, int horizon) {
  const int k = shape.rare_states, good = k + 1, bad = k + 2, S = k + 3;
  InstanceSpec spec = new_spec(name, horizon, S, 2);
  spec.initial.assign(static_cast<std::size_t>(S), 0.0);
  spec.initial[0] = 1.0 - shape.rare_mass * k;
  for (int r = 1; r <= k; ++r) spec.initial[static_cast<std::size_t>(r)] = shape.rare_mass;

  std::vector<TransitionEntry> kernel;
  for (int a = 0; a < 2; ++a)
    for (int next = 0; next <= k; ++next)
      add(kernel, 0, a, next, spec.initial[static_cast<std::size_t>(next)]);
  for (int r = 1; r <= k; ++r)
    for (int a = 0; a < 2; ++a) {
      const double to_bad = a == 0 ? shape.split : shape.deviate;
      add(kernel, r, a, good, 1.0 - to_bad);
      add(kernel, r, a, bad, to_bad);
    }
  for (const int sink : {good, bad})
    for (int a = 0; a < 2; ++a) {
      add(kernel, sink, a, 0, 1.0 - shape.stick);
      add(kernel, sink, a, sink, shape.stick);
    }
  set_shared_transitions(spec, std::move(kernel));
  spec.rewards = {{{good, 0, 1.0}, {good, 1, 1.0}}};
  spec.expert = {std::vector<int>(static_cast<std::size_t>(S), 0)};
  return spec;
}

}  // namespace ilgap::detail
