// Composite instances: the disjoint union of two MDPs and the mixture of
// Remark bothbad.

#include <fmt/format.h>
#include <cmath>

#include "ilgap/errors.hpp"
#include "ilgap/instances.hpp"
#include "parameters.hpp"

namespace ilgap {
namespace {

// The list a spec uses at step t: its only list when shared, else list t.
template <class Entry>
const std::vector<Entry>& list_at(const std::vector<std::vector<Entry>>& lists, int t) {
  return lists.size() == 1 ? lists.front() : lists[static_cast<std::size_t>(t)];
}

// One list per step unless both parts share theirs, in which case one list.
template <class Entry, class Combine>
std::vector<std::vector<Entry>> combine_lists(const std::vector<std::vector<Entry>>& first,
                                              const std::vector<std::vector<Entry>>& second,
                                              int steps, Combine combine) {
  std::vector<std::vector<Entry>> lists;
  if (steps <= 0) return lists;
  const int count = (first.size() == 1 && second.size() == 1) ? 1 : steps;
  for (int t = 0; t < count; ++t) lists.push_back(combine(list_at(first, t), list_at(second, t)));
  return lists;
}

}  // namespace

// States 0..S1−1 are the first instance's, S1..S1+S2−1 the second's (shifted
// by S1); ρ = (weight·ρ1, (1 − weight)·ρ2). Both parts are validated first.
InstanceSpec disjoint_union(const InstanceSpec& first, const InstanceSpec& second, double weight,
                            const std::string& name) {
  if (!std::isfinite(weight) || weight < 0.0 || weight > 1.0)
    throw InputError(fmt::format("{}: weight = {} must lie in [0, 1]", name, weight));
  if (first.horizon != second.horizon)
    throw InputError(fmt::format("{}: horizon = {} (\"{}\") differs from horizon = {} (\"{}\")",
                                 name, first.horizon, first.name, second.horizon, second.name));
  if (first.actions != second.actions)
    throw InputError(fmt::format("{}: actions = {} (\"{}\") differs from actions = {} (\"{}\")",
                                 name, first.actions, first.name, second.actions, second.name));
  (void)build_mdp(first);  // throws InputError naming the field
  (void)build_mdp(second);

  const int shift = first.states;
  const int H = first.horizon;
  InstanceSpec spec = detail::new_spec(name, H, first.states + second.states, first.actions);
  for (const double q : first.initial) spec.initial.push_back(weight * q);
  for (const double q : second.initial) spec.initial.push_back((1.0 - weight) * q);

  spec.transitions = combine_lists(
      first.transitions, second.transitions, detail::transition_steps(H),
      [shift](const std::vector<TransitionEntry>& a, const std::vector<TransitionEntry>& b) {
        auto list = a;
        for (auto e : b) {
          e.state += shift;
          e.next_state += shift;
          list.push_back(e);
        }
        return list;
      });
  spec.rewards =
      combine_lists(first.rewards, second.rewards, H,
                    [shift](const std::vector<RewardEntry>& a, const std::vector<RewardEntry>& b) {
                      auto list = a;
                      for (auto e : b) {
                        e.state += shift;
                        list.push_back(e);
                      }
                      return list;
                    });
  spec.expert = combine_lists(first.expert, second.expert, H,
                              [](const std::vector<int>& a, const std::vector<int>& b) {
                                auto row = a;
                                row.insert(row.end(), b.begin(), b.end());
                                return row;
                              });

  spec.parameters["weight"] = weight;
  for (const auto& [key, value] : first.parameters) spec.parameters["first." + key] = value;
  for (const auto& [key, value] : second.parameters) spec.parameters["second." + key] = value;
  return spec;
}

// Remark bothbad: a fair coin picks mm-lower-bound (states 0, 1) or
// bc-lower-bound (states 2..S+1).
InstanceSpec mixture(const InstanceParameters& p) {
  constexpr std::string_view kName = "mixture";
  detail::require_default_or(kName, "actions", p.actions, 2);
  InstanceParameters mm = p;
  mm.states = 2;
  mm.actions = 2;
  InstanceParameters bc = p;
  bc.actions = 2;
  InstanceSpec mm_part, bc_part;
  try {
    mm_part = mm_lower_bound(mm);
    bc_part = bc_lower_bound(bc);
  } catch (const InputError& error) {
    throw InputError(fmt::format("{}: {}", kName, error.what()));
  }
  auto spec = disjoint_union(mm_part, bc_part, 0.5, std::string(kName));
  spec.parameters["n"] = p.n;
  spec.parameters["horizon"] = p.horizon;
  spec.parameters["states"] = bc_part.states;  // the bc part's S, as InstanceParameters
  spec.parameters["actions"] = 2;
  spec.parameters["seed"] = static_cast<double>(p.seed);
  return spec;
}

}  // namespace ilgap
