#include "ilgap/mdp.hpp"

#include <fmt/format.h>
#include <cmath>
#include <set>
#include <utility>

#include "ilgap/errors.hpp"

namespace ilgap {
namespace {

// Probabilities in a row may differ from 1 by this much (docs/formats.md).
constexpr double kRowTolerance = 1e-9;
// Refuse instances whose policy/occupancy tables alone exceed this.
constexpr double kMaxTableBytes = 8.0 * 1024 * 1024 * 1024;

[[noreturn]] void fail(const std::string& message) { throw InputError(message); }

void require_count(std::size_t count, std::size_t per_step, std::size_t shared, const char* field) {
  if (count != shared && count != per_step)
    fail(fmt::format("{}: has {} lists, expected {} (one per step) or 1 (shared by all steps)",
                     field, count, per_step));
}

void require_index(int value, int bound, const std::string& where, const char* what) {
  if (value < 0 || value >= bound)
    fail(fmt::format("{}: {} {} out of range [0, {})", where, what, value, bound));
}

}  // namespace

TransitionKernel::TransitionKernel(int states, int actions,
                                   const std::vector<TransitionEntry>& entries)
    : actions_(actions), offsets_(static_cast<std::size_t>(states * actions) + 1, 0) {
  for (const auto& e : entries)
    if (e.probability > 0.0) ++offsets_[static_cast<std::size_t>(e.state * actions + e.action) + 1];
  for (std::size_t i = 1; i < offsets_.size(); ++i) offsets_[i] += offsets_[i - 1];
  successors_.resize(offsets_.back());
  auto cursor = offsets_;
  for (const auto& e : entries)
    if (e.probability > 0.0)
      successors_[cursor[static_cast<std::size_t>(e.state * actions + e.action)]++] = {
          e.next_state, e.probability};
}

double step_matrices_bytes(int horizon, int states, int actions) {
  return 8.0 * static_cast<double>(horizon) * static_cast<double>(states) *
         static_cast<double>(actions);
}

void require_memory_fits(std::string_view subject, double bytes, std::string_view per) {
  if (!(bytes <= kMaxTableBytes))
    fail(fmt::format("{} needs {:.3g} GiB{}, more than the {:.0f} GiB limit", subject,
                     bytes / (1024.0 * 1024 * 1024), per, kMaxTableBytes / (1024.0 * 1024 * 1024)));
}

void require_tables_fit(int horizon, int states, int actions) {
  if (horizon < 1) fail(fmt::format("horizon: {} must be at least 1", horizon));
  if (states < 1) fail(fmt::format("states: {} must be at least 1", states));
  if (actions < 1) fail(fmt::format("actions: {} must be at least 1", actions));
  require_memory_fits(
      fmt::format("horizon x states x actions: {} x {} x {}", horizon, states, actions),
      step_matrices_bytes(horizon, states, actions), " per policy table");
}

TabularMDP build_mdp(const InstanceSpec& spec) {
  const int H = spec.horizon, S = spec.states, A = spec.actions;
  require_tables_fit(H, S, A);

  TabularMDP mdp;
  mdp.name_ = spec.name;
  mdp.horizon_ = H;
  mdp.states_ = S;
  mdp.actions_ = A;
  mdp.parameters_ = spec.parameters;

  if (spec.initial.size() != static_cast<std::size_t>(S))
    fail(fmt::format("initial: has {} entries, expected states = {}", spec.initial.size(), S));
  double total = 0.0;
  for (int s = 0; s < S; ++s) {
    const double p = spec.initial[static_cast<std::size_t>(s)];
    if (!std::isfinite(p) || p < 0.0 || p > 1.0)
      fail(fmt::format("initial[{}]: probability {} is not in [0, 1]", s, p));
    total += p;
  }
  if (std::abs(total - 1.0) > kRowTolerance)
    fail(fmt::format("initial: probabilities sum to {:.17g}, not 1 (tolerance 1e-9)", total));
  mdp.initial_ = Eigen::Map<const Eigen::VectorXd>(spec.initial.data(), S);

  // Transitions: H−1 lists (or 1 shared). With H = 1 there are none; accept 0 or 1 lists.
  const auto steps = static_cast<std::size_t>(H - 1);
  if (!(H == 1 && spec.transitions.empty()))
    require_count(spec.transitions.size(), steps, 1, "transitions");
  std::vector<TransitionKernel> kernels;
  for (std::size_t t = 0; t < spec.transitions.size(); ++t) {
    const auto& list = spec.transitions[t];
    std::vector<double> row_sum(static_cast<std::size_t>(S * A), 0.0);
    std::set<std::tuple<int, int, int>> seen;
    for (std::size_t k = 0; k < list.size(); ++k) {
      const auto& e = list[k];
      const auto where = fmt::format("transitions[{}][{}]", t, k);
      require_index(e.state, S, where, "state");
      require_index(e.action, A, where, "action");
      require_index(e.next_state, S, where, "next state");
      if (!std::isfinite(e.probability) || e.probability < 0.0 || e.probability > 1.0)
        fail(fmt::format("{}: probability {} is not in [0, 1]", where, e.probability));
      if (!seen.emplace(e.state, e.action, e.next_state).second)
        fail(fmt::format("{}: duplicate entry for (state {}, action {}, next state {})", where,
                         e.state, e.action, e.next_state));
      row_sum[static_cast<std::size_t>(e.state * A + e.action)] += e.probability;
    }
    for (int s = 0; s < S; ++s)
      for (int a = 0; a < A; ++a) {
        const double sum = row_sum[static_cast<std::size_t>(s * A + a)];
        if (std::abs(sum - 1.0) > kRowTolerance)
          fail(
              fmt::format("transitions[{}]: row (state {}, action {}) sums to {:.17g}, not 1 "
                          "(tolerance 1e-9)",
                          t, s, a, sum));
      }
    kernels.emplace_back(S, A, list);
  }
  mdp.transitions_ = StepTables<TransitionKernel>(std::move(kernels), H - 1);

  require_count(spec.rewards.size(), static_cast<std::size_t>(H), 1, "rewards");
  std::vector<Eigen::MatrixXd> rewards;
  for (std::size_t t = 0; t < spec.rewards.size(); ++t) {
    Eigen::MatrixXd r = Eigen::MatrixXd::Zero(S, A);
    std::set<std::pair<int, int>> seen;
    const auto& list = spec.rewards[t];
    for (std::size_t k = 0; k < list.size(); ++k) {
      const auto& e = list[k];
      const auto where = fmt::format("rewards[{}][{}]", t, k);
      require_index(e.state, S, where, "state");
      require_index(e.action, A, where, "action");
      if (!std::isfinite(e.reward) || e.reward < 0.0 || e.reward > 1.0)
        fail(fmt::format("{}: reward {} is not in [0, 1]", where, e.reward));
      if (!seen.emplace(e.state, e.action).second)
        fail(
            fmt::format("{}: duplicate entry for (state {}, action {})", where, e.state, e.action));
      r(e.state, e.action) = e.reward;
    }
    rewards.push_back(std::move(r));
  }
  mdp.rewards_ = StepTables<Eigen::MatrixXd>(std::move(rewards), H);

  require_count(spec.expert.size(), static_cast<std::size_t>(H), 1, "expert");
  for (std::size_t t = 0; t < spec.expert.size(); ++t) {
    const auto& list = spec.expert[t];
    if (list.size() != static_cast<std::size_t>(S))
      fail(fmt::format("expert[{}]: has {} actions, expected states = {}", t, list.size(), S));
    for (std::size_t s = 0; s < list.size(); ++s)
      require_index(list[s], A, fmt::format("expert[{}][{}]", t, s), "action");
  }
  mdp.experts_ = StepTables<std::vector<int>>(spec.expert, H);
  return mdp;
}

InstanceSpec describe(const TabularMDP& mdp) {
  InstanceSpec spec;
  spec.name = mdp.name();
  spec.horizon = mdp.horizon();
  spec.states = mdp.states();
  spec.actions = mdp.actions();
  spec.parameters = mdp.parameters();
  spec.initial.assign(mdp.initial().data(), mdp.initial().data() + mdp.states());
  for (const auto& kernel : mdp.transition_tables().tables()) {
    auto& list = spec.transitions.emplace_back();
    for (int s = 0; s < mdp.states(); ++s)
      for (int a = 0; a < mdp.actions(); ++a)
        for (const auto& next : kernel.successors(s, a))
          list.push_back({s, a, next.state, next.probability});
  }
  for (const auto& r : mdp.reward_tables().tables()) {
    auto& list = spec.rewards.emplace_back();
    for (int s = 0; s < mdp.states(); ++s)
      for (int a = 0; a < mdp.actions(); ++a)
        if (r(s, a) != 0.0) list.push_back({s, a, r(s, a)});
  }
  spec.expert = mdp.expert_tables().tables();
  return spec;
}

}  // namespace ilgap
